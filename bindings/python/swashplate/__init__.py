"""Exact kinematics and inverse dynamics of the flybar-less swashplate.

Python interface of the swashplate C++ library (Liu et al., Symmetry 2020, 12,
1849; conventions of MODEL.md). SI units and radians everywhere. Every function
takes single values or whole batches: inputs broadcast over their leading
dimensions (numpy rules) and the loop runs in C++. Failures of the mechanism
raise :class:`KinematicsError`; bad input (a non-finite number, a wrong shape,
an unknown option) raises :class:`InputError`; both are ``ValueError`` and name
the cause, the failing row and the amount; ``errors="mask"`` returns ``(result, ok)`` instead, with the
failing rows left at zero. No function ever returns NaN.

See docs/python.md for the reference and examples.
"""

from ._swashplate import (
    PARTS,
    CompareOptions,
    Error,
    Geometry,
    Inertia,
    InputError,
    KinematicsError,
    LinearMixer,
    MassData,
    Model,
    Params,
    ParamsError,
    RockerMass,
    Scenario,
    ServoRange,
    ServoTrajectory,
    SizingGrid,
    WaveTerm,
    WorkspaceOptions,
    __version__,
    assembly_modes,
    assembly_resultant,
    blade_pitch,
    closure_residual,
    collective_range,
    command_feasible,
    compare_mixers,
    cyclic_limit,
    cyclic_workspace,
    dependent_motion,
    direct_kinematics,
    euler_from_tilt,
    inverse_dynamics,
    limit_command,
    linear_mix,
    linearize,
    mix,
    nr_bias,
    nr_jacobian,
    nr_pose_accelerations,
    nr_pose_rates,
    pitch_curve,
    plate_pose,
    rotor_bias,
    rotor_jacobian,
    servo_angles,
    simulate,
    size_servos,
    sizing_torques,
    slope,
    tilt_angles,
    track_pose,
)

#: The rotating-submodule closures every ``variant=`` argument accepts.
VARIANTS = ("exact", "paper")


def stack_parts(by_part, parts=PARTS):
    """Stack a ``{part: {"tau", "tau_t"}}`` dict (``result["parts"]``,
    ``["inertia"]`` or ``["gravity"]``) into one array of shape
    ``(..., len(parts), 4)`` whose last axis is (tau_1, tau_2, tau_3, tau_t)."""
    import numpy as np

    rows = []
    for name in parts:
        t = by_part[name]
        rows.append(np.concatenate([np.asarray(t["tau"]), np.asarray(t["tau_t"])[..., None]], axis=-1))
    return np.stack(rows, axis=-2)


def reference_available():
    """True when this build has the Simbody reference (``swashplate.reference``)."""
    try:
        from . import _reference  # noqa: F401
    except ImportError:
        return False
    return True


__all__ = [
    "CompareOptions",
    "Error",
    "Geometry",
    "Inertia",
    "InputError",
    "KinematicsError",
    "LinearMixer",
    "MassData",
    "Model",
    "PARTS",
    "Params",
    "ParamsError",
    "RockerMass",
    "Scenario",
    "ServoRange",
    "ServoTrajectory",
    "SizingGrid",
    "VARIANTS",
    "WaveTerm",
    "WorkspaceOptions",
    "__version__",
    "assembly_modes",
    "assembly_resultant",
    "blade_pitch",
    "closure_residual",
    "collective_range",
    "command_feasible",
    "compare_mixers",
    "cyclic_limit",
    "cyclic_workspace",
    "dependent_motion",
    "direct_kinematics",
    "euler_from_tilt",
    "inverse_dynamics",
    "limit_command",
    "linear_mix",
    "linearize",
    "mix",
    "nr_bias",
    "nr_jacobian",
    "nr_pose_accelerations",
    "nr_pose_rates",
    "pitch_curve",
    "plate_pose",
    "reference_available",
    "rotor_bias",
    "rotor_jacobian",
    "servo_angles",
    "simulate",
    "size_servos",
    "sizing_torques",
    "slope",
    "stack_parts",
    "tilt_angles",
    "track_pose",
]
