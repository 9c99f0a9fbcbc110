# Type stubs of the swashplate package (written by hand; python/tests/test_stubs.py
# checks them against the module). The compiled API is typed in _swashplate.pyi.

from typing import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ._swashplate import (
    PARTS as PARTS,
    Error as Error,
    Geometry as Geometry,
    Inertia as Inertia,
    KinematicsError as KinematicsError,
    MassData as MassData,
    Model as Model,
    Params as Params,
    ParamsError as ParamsError,
    RockerMass as RockerMass,
    Scenario as Scenario,
    ServoRange as ServoRange,
    ServoTrajectory as ServoTrajectory,
    WaveTerm as WaveTerm,
    __version__ as __version__,
    assembly_modes as assembly_modes,
    assembly_resultant as assembly_resultant,
    blade_pitch as blade_pitch,
    closure_residual as closure_residual,
    dependent_motion as dependent_motion,
    direct_kinematics as direct_kinematics,
    euler_from_tilt as euler_from_tilt,
    inverse_dynamics as inverse_dynamics,
    mix as mix,
    nr_bias as nr_bias,
    nr_jacobian as nr_jacobian,
    nr_pose_accelerations as nr_pose_accelerations,
    nr_pose_rates as nr_pose_rates,
    plate_pose as plate_pose,
    rotor_bias as rotor_bias,
    rotor_jacobian as rotor_jacobian,
    servo_angles as servo_angles,
    simulate as simulate,
    slope as slope,
    tilt_angles as tilt_angles,
    track_pose as track_pose,
)
from ._swashplate import (
    AssemblyModesResult as AssemblyModesResult,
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
