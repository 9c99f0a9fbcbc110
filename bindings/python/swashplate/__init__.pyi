# Type stubs of the swashplate package (written by hand; tests/python/test_stubs.py
# checks them against the module). The compiled API is typed in _swashplate.pyi.

from typing import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ._swashplate import (
    CompareOptions as CompareOptions,
    Error as Error,
    Geometry as Geometry,
    Inertia as Inertia,
    InputError as InputError,
    KinematicsError as KinematicsError,
    LinearMixer as LinearMixer,
    MassData as MassData,
    Model as Model,
    PARTS as PARTS,
    Params as Params,
    ParamsError as ParamsError,
    RockerMass as RockerMass,
    Scenario as Scenario,
    ServoRange as ServoRange,
    ServoTrajectory as ServoTrajectory,
    SizingGrid as SizingGrid,
    WaveTerm as WaveTerm,
    WorkspaceOptions as WorkspaceOptions,
    __version__ as __version__,
    assembly_modes as assembly_modes,
    assembly_resultant as assembly_resultant,
    blade_pitch as blade_pitch,
    closure_residual as closure_residual,
    collective_range as collective_range,
    command_feasible as command_feasible,
    compare_mixers as compare_mixers,
    cyclic_limit as cyclic_limit,
    cyclic_workspace as cyclic_workspace,
    dependent_motion as dependent_motion,
    direct_kinematics as direct_kinematics,
    euler_from_tilt as euler_from_tilt,
    inverse_dynamics as inverse_dynamics,
    limit_command as limit_command,
    linear_mix as linear_mix,
    linearize as linearize,
    mix as mix,
    nr_bias as nr_bias,
    nr_jacobian as nr_jacobian,
    nr_pose_accelerations as nr_pose_accelerations,
    nr_pose_rates as nr_pose_rates,
    pitch_curve as pitch_curve,
    plate_pose as plate_pose,
    rotor_bias as rotor_bias,
    rotor_jacobian as rotor_jacobian,
    servo_angles as servo_angles,
    simulate as simulate,
    size_servos as size_servos,
    sizing_torques as sizing_torques,
    slope as slope,
    tilt_angles as tilt_angles,
    track_pose as track_pose,
)
from ._swashplate import (
    ArmName as ArmName,
    AssemblyModesResult as AssemblyModesResult,
    ComparisonRows as ComparisonRows,
    ConstraintAt as ConstraintAt,
    ConstraintName as ConstraintName,
    CollectiveRange as CollectiveRange,
    CyclicLimits as CyclicLimits,
    CyclicWorkspace as CyclicWorkspace,
    DirectionExtreme as DirectionExtreme,
    Feasibility as Feasibility,
    LawRows as LawRows,
    LawSummary as LawSummary,
    LimitedCommand as LimitedCommand,
    MixerComparison as MixerComparison,
    ModelLike as ModelLike,
    PitchCurve as PitchCurve,
    PlateDrop as PlateDrop,
    ServoSizing as ServoSizing,
    SizingStates as SizingStates,
    DynamicsResult as DynamicsResult,
    Motion as Motion,
    ScenarioSample as ScenarioSample,
    SimulationResult as SimulationResult,
    Torques as Torques,
    VariantName as VariantName,
)

VARIANTS: tuple[str, str]

def stack_parts(by_part: Mapping[str, Torques], parts: Sequence[str] = ...) -> NDArray[np.float64]: ...
def reference_available() -> bool: ...

__all__: list[str]
