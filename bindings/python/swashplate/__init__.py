"""Exact kinematics and inverse dynamics of any single-rotor swashplate.

Python interface of the swashplate C++ library: the flybar-less swashplate of
Liu et al. (Symmetry 2020, 12, 1849) and any helicopter with 3 or 4 servos and
1 to 8 blades (docs/model.md). A mechanism is a :class:`Params` (Table 1 of the
paper by default, :meth:`Params.template` for the named helicopters, or a TOML
file); every function takes ``model=`` (a :class:`Model`, a :class:`Params`, the
path of a parameter file or None for Table 1) and sizes its arrays from it: n servo angles, n_b blade
pitches. SI units and radians everywhere. Every function takes single values
or whole batches: inputs broadcast over their leading dimensions (numpy rules)
and the loop runs in C++. Failures of the mechanism raise
:class:`KinematicsError`; bad input (a non-finite number, a wrong shape, an
unknown option) raises :class:`InputError`; both are ``ValueError`` and name
the cause, the failing row and the amount; ``errors="mask"`` returns
``(result, ok)`` instead, with the failing rows left at zero. No function ever
returns NaN.

See docs/python.md for the reference and examples.
"""

from ._swashplate import (
    Blade,
    CompareOptions,
    Error,
    InputError,
    KinematicsError,
    LinearMixer,
    Model,
    PARTS,
    Params,
    ParamsError,
    ParamsWarning,
    Plate,
    Rotor,
    Scenario,
    Servo,
    ServoTrajectory,
    SizingGrid,
    WaveTerm,
    WorkspaceOptions,
    __version__,
    assembly_modes,
    assembly_resultant,
    binding,
    blade_pitch,
    calibrate,
    closure_residual,
    collective_range,
    command_feasible,
    compare_mixers,
    cyclic_limit,
    cyclic_workspace,
    dependent_motion,
    design_command,
    direct_kinematics,
    inverse_dynamics,
    limit_command,
    linear_mix,
    linearize,
    measured_quantities,
    mechanism_points,
    mix,
    mix_harmonic,
    pitch_curve,
    plate_pose,
    plate_pose_harmonic,
    pose_accelerations,
    pose_from_tilt,
    pose_rates,
    rotor_bias,
    rotor_jacobian,
    servo_angles,
    servo_bias,
    servo_jacobian,
    simulate,
    tolerance,
    size_servos,
    sizing_torques,
    slope,
    stack_uncertainty,
    templates,
    tilt_angles,
    track_pose,
)

#: The rotating-side closures every ``closure=`` argument accepts
#: (``Model.closures``: the ones a given rotor takes).
CLOSURES = ("exact", "paper")


def stack_parts(by_part, parts=PARTS):
    """Stack a ``{part: {"tau", "tau_t", ...}}`` dict (``result["parts"]``,
    ``["inertia"]`` or ``["gravity"]``) into one array of shape
    ``(..., len(parts), n + 1)`` whose last axis is (tau_1, ..., tau_n, tau_t)."""
    import numpy as np

    rows = []
    for name in parts:
        t = by_part[name]
        rows.append(np.concatenate([np.asarray(t["tau"]), np.asarray(t["tau_t"])[..., None]], axis=-1))
    return np.stack(rows, axis=-2)


def radians(degrees):
    """Degrees to radians (a number or any array-like), for the functions that
    take radians: ``mix(radians(6), radians(8), radians(2))``. InputError for
    a non-finite value (no function of this package returns NaN)."""
    return _convert(degrees, "radians", True)


def degrees(radians):
    """Radians to degrees (a number or any array-like), to read what the
    functions return: ``degrees(mix(0.1))``. InputError for a non-finite value."""
    return _convert(radians, "degrees", False)


def _convert(x, name, to_radians):
    import numpy as np

    a = np.asarray(x, dtype=float)
    if not np.isfinite(a).all():
        raise InputError("%s: non-finite input" % name)
    out = np.radians(a) if to_radians else np.degrees(a)
    return float(out) if out.ndim == 0 else out


def reference_available():
    """True when this build has the Simbody reference (``swashplate.reference``)."""
    try:
        from . import _reference  # noqa: F401
    except ImportError:
        return False
    return True


__all__ = [
    "Blade",
    "CLOSURES",
    "CompareOptions",
    "Error",
    "InputError",
    "KinematicsError",
    "LinearMixer",
    "Model",
    "PARTS",
    "Params",
    "ParamsError",
    "ParamsWarning",
    "Plate",
    "Rotor",
    "Scenario",
    "Servo",
    "ServoTrajectory",
    "SizingGrid",
    "WaveTerm",
    "WorkspaceOptions",
    "__version__",
    "assembly_modes",
    "assembly_resultant",
    "binding",
    "blade_pitch",
    "calibrate",
    "closure_residual",
    "collective_range",
    "degrees",
    "command_feasible",
    "compare_mixers",
    "cyclic_limit",
    "cyclic_workspace",
    "dependent_motion",
    "design_command",
    "direct_kinematics",
    "inverse_dynamics",
    "limit_command",
    "linear_mix",
    "linearize",
    "measured_quantities",
    "mechanism_points",
    "mix",
    "mix_harmonic",
    "pitch_curve",
    "plate_pose",
    "plate_pose_harmonic",
    "pose_accelerations",
    "pose_from_tilt",
    "pose_rates",
    "radians",
    "reference_available",
    "rotor_bias",
    "rotor_jacobian",
    "servo_angles",
    "servo_bias",
    "servo_jacobian",
    "simulate",
    "tolerance",
    "size_servos",
    "sizing_torques",
    "slope",
    "stack_parts",
    "stack_uncertainty",
    "templates",
    "tilt_angles",
    "track_pose",
]
