# Type stubs of the swashplate package (written by hand; tests/python/test_stubs.py
# checks them against the module). The compiled API is typed in _swashplate.pyi.

from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._swashplate import (
    Blade as Blade,
    CompareOptions as CompareOptions,
    Error as Error,
    InputError as InputError,
    KinematicsError as KinematicsError,
    LinearMixer as LinearMixer,
    Model as Model,
    PARTS as PARTS,
    Params as Params,
    ParamsError as ParamsError,
    Plate as Plate,
    Rotor as Rotor,
    Scenario as Scenario,
    Servo as Servo,
    ServoTrajectory as ServoTrajectory,
    SizingGrid as SizingGrid,
    WaveTerm as WaveTerm,
    WorkspaceOptions as WorkspaceOptions,
    __version__ as __version__,
    assembly_modes as assembly_modes,
    assembly_resultant as assembly_resultant,
    binding as binding,
    blade_pitch as blade_pitch,
    calibrate as calibrate,
    closure_residual as closure_residual,
    collective_range as collective_range,
    command_feasible as command_feasible,
    compare_mixers as compare_mixers,
    cyclic_limit as cyclic_limit,
    cyclic_workspace as cyclic_workspace,
    dependent_motion as dependent_motion,
    design_command as design_command,
    direct_kinematics as direct_kinematics,
    inverse_dynamics as inverse_dynamics,
    limit_command as limit_command,
    linear_mix as linear_mix,
    linearize as linearize,
    measured_quantities as measured_quantities,
    mechanism_points as mechanism_points,
    mix as mix,
    mix_harmonic as mix_harmonic,
    pitch_curve as pitch_curve,
    plate_pose as plate_pose,
    plate_pose_harmonic as plate_pose_harmonic,
    pose_accelerations as pose_accelerations,
    pose_from_tilt as pose_from_tilt,
    pose_rates as pose_rates,
    rotor_bias as rotor_bias,
    rotor_jacobian as rotor_jacobian,
    servo_angles as servo_angles,
    servo_bias as servo_bias,
    servo_jacobian as servo_jacobian,
    simulate as simulate,
    tolerance as tolerance,
    size_servos as size_servos,
    sizing_torques as sizing_torques,
    slope as slope,
    templates as templates,
    tilt_angles as tilt_angles,
    track_pose as track_pose,
)
from ._swashplate import (
    ArmName as ArmName,
    AssemblyModesResult as AssemblyModesResult,
    ClosureName as ClosureName,
    CollectiveRange as CollectiveRange,
    ComparisonRows as ComparisonRows,
    ConstraintAt as ConstraintAt,
    ConstraintName as ConstraintName,
    CyclicLimits as CyclicLimits,
    CyclicWorkspace as CyclicWorkspace,
    DirectionExtreme as DirectionExtreme,
    DistributionName as DistributionName,
    DynamicsResult as DynamicsResult,
    Feasibility as Feasibility,
    LawRows as LawRows,
    LawSummary as LawSummary,
    LimitedCommand as LimitedCommand,
    MixerComparison as MixerComparison,
    ModelLike as ModelLike,
    Motion as Motion,
    PitchCurve as PitchCurve,
    PlateDrop as PlateDrop,
    RingYawName as RingYawName,
    ScenarioSample as ScenarioSample,
    ServoSizing as ServoSizing,
    SimulationResult as SimulationResult,
    SizingStates as SizingStates,
    Template as Template,
    Torques as Torques,
)

CLOSURES: tuple[str, str]

def stack_parts(by_part: Mapping[str, Torques], parts: Sequence[str] = ...) -> NDArray[np.float64]: ...
def radians(degrees: ArrayLike) -> Any: ...
def degrees(radians: ArrayLike) -> Any: ...
def reference_available() -> bool: ...

__all__: list[str]
