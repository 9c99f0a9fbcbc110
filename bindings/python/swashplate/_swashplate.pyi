# Type stubs of the compiled extension swashplate._swashplate (written by hand;
# python/tests/test_stubs.py checks that every name and parameter is here).
# SI units and radians. Arrays: (...) is any leading shape, broadcast between
# the inputs; a single evaluation returns floats where the result is a scalar.
# errors="mask" returns (result, ok) with failing rows left at zero.

from typing import Any, ClassVar, Literal, TypedDict, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
VariantName = Literal["exact", "paper"]

__version__: str

#: Names of the bodies (and loads) of the per-part torque split, in order.
PARTS: tuple[str, ...]

class Error:
    none: ClassVar[Error]
    non_finite_input: ClassVar[Error]
    invalid_model: ClassVar[Error]
    lower_rod_unreachable: ClassVar[Error]
    upper_rod_unreachable: ClassVar[Error]
    command_unreachable: ClassVar[Error]
    rocker_singular: ClassVar[Error]
    plate_singular: ClassVar[Error]
    blade_singular: ClassVar[Error]
    not_converged: ClassVar[Error]
    invalid_argument: ClassVar[Error]
    degenerate: ClassVar[Error]
    servo_travel_exceeded: ClassVar[Error]
    non_finite_result: ClassVar[Error]
    command_off_branch: ClassVar[Error]
    mode_lost: ClassVar[Error]
    closure_unsupported: ClassVar[Error]
    no_mass_data: ClassVar[Error]
    __members__: ClassVar[dict[str, Error]]
    def __init__(self, value: int) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __ne__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def __index__(self) -> int: ...
    def __int__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class KinematicsError(ValueError):
    """A failed core status. code: the Error; index: the core's 1-based rod,
    blade, rocker, servo or input number (0: none); amount: how much (the
    signed rod mismatch in m, > 0 too long; the signed servo excess in rad;
    a condition number; a residual); row: the failing row of a batch (C order),
    None for a single evaluation."""

    code: Error | None
    index: int
    amount: float
    row: int | None

class ParamsError(ValueError):
    """Raised by Model(params) when params fail validate(), and by Params.from_file/from_toml."""

    issues: list[tuple[str, str]]

# ---------------------------------------------------------------- parameters

class Geometry:
    L: float
    r: float
    H: float
    l_BC: float
    H_R: float
    L_R: float
    r_R: float
    l_ED: float
    def __init__(self) -> None: ...
    def copy(self) -> Geometry: ...
    def __copy__(self) -> Geometry: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Geometry: ...

class Inertia:
    xx: float
    yy: float
    zz: float
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, xx: float, yy: float, zz: float) -> None: ...
    def copy(self) -> Inertia: ...
    def __copy__(self) -> Inertia: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Inertia: ...

class RockerMass:
    mass: float
    com: float
    inertia_z: float
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, mass: float, com: float, inertia_z: float) -> None: ...
    def copy(self) -> RockerMass: ...
    def __copy__(self) -> RockerMass: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> RockerMass: ...

class MassData:
    #: The three rockers: live references (assign a sequence of 3 to replace).
    rocker: list[RockerMass]
    plate_mass: float
    plate_inertia: Inertia
    ring_mass: float
    ring_inertia: Inertia
    grip_mass: float
    grip_com_x: float
    grip_com_z: float
    grip_inertia: Inertia
    blade_mass: float
    blade_com_z: float
    blade_inertia: Inertia
    lower_rod_mass: float
    upper_rod_mass: float
    def __init__(self) -> None: ...
    def copy(self) -> MassData: ...
    def __copy__(self) -> MassData: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> MassData: ...

class ServoRange:
    min: float
    max: float
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, min: float, max: float) -> None: ...
    def copy(self) -> ServoRange: ...
    def __copy__(self) -> ServoRange: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> ServoRange: ...

class Params:
    geometry: Geometry
    mass: MassData
    #: Travel of the three servos: live references (assign a sequence of 3).
    servo: list[ServoRange]
    gravity: float
    def __init__(self) -> None: ...
    @staticmethod
    def table1() -> Params: ...
    @staticmethod
    def from_file(path: str, allow_missing: bool = False) -> Params: ...
    @staticmethod
    def from_toml(text: str, allow_missing: bool = False) -> Params: ...
    def to_toml(self, comments: bool = True) -> str: ...
    def validate(self) -> list[tuple[str, str]]: ...
    def copy(self) -> Params: ...
    def __copy__(self) -> Params: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Params: ...

class Model:
    def __init__(self, params: Params | None = None) -> None: ...
    @property
    def params(self) -> Params: ...
    @property
    def L(self) -> float: ...
    @property
    def r(self) -> float: ...
    @property
    def H(self) -> float: ...
    @property
    def l_BC(self) -> float: ...
    @property
    def H_R(self) -> float: ...
    @property
    def L_R(self) -> float: ...
    @property
    def r_R(self) -> float: ...
    @property
    def l_ED(self) -> float: ...
    @property
    def gravity(self) -> float: ...
    @property
    def pivots(self) -> FloatArray: ...
    @property
    def plate_balls(self) -> FloatArray: ...
    @property
    def servo_min(self) -> FloatArray: ...
    @property
    def servo_max(self) -> FloatArray: ...

# ---------------------------------------------------------------- NR-SM

@overload
def servo_angles(pose: ArrayLike, *, model: Model | None = None, errors: Literal["raise"] = "raise") -> FloatArray: ...
@overload
def servo_angles(
    pose: ArrayLike, *, model: Model | None = None, errors: Literal["mask"]
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def direct_kinematics(phi: ArrayLike, *, model: Model | None = None, errors: Literal["raise"] = "raise") -> FloatArray: ...
@overload
def direct_kinematics(
    phi: ArrayLike, *, model: Model | None = None, errors: Literal["mask"]
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: Model | None = None,
    max_iterations: int = 20,
    errors: Literal["raise"] = "raise",
    return_iterations: Literal[False] = False,
) -> FloatArray: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: Model | None = None,
    max_iterations: int = 20,
    errors: Literal["raise"] = "raise",
    return_iterations: Literal[True],
) -> tuple[FloatArray, NDArray[np.int32]]: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: Model | None = None,
    max_iterations: int = 20,
    errors: Literal["mask"],
    return_iterations: bool = False,
) -> tuple[Any, BoolArray | bool]: ...

class AssemblyModesResult(TypedDict):
    poses: FloatArray
    working_first: bool
    polynomial_degree: int

def assembly_modes(
    phi: ArrayLike, *, model: Model | None = None
) -> AssemblyModesResult | list[AssemblyModesResult]: ...
def assembly_resultant(phi: ArrayLike, alpha: ArrayLike, *, model: Model | None = None) -> FloatArray | float: ...
def closure_residual(pose: ArrayLike, phi: ArrayLike, *, model: Model | None = None) -> FloatArray: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[False] = False,
) -> FloatArray: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[True],
) -> tuple[FloatArray, FloatArray | float]: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["mask"],
    return_condition: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
@overload
def nr_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def nr_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def nr_pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def nr_pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def nr_pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> tuple[FloatArray, FloatArray]: ...
@overload
def nr_pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[tuple[FloatArray, FloatArray], BoolArray | bool]: ...

# ---------------------------------------------------------------- R-SM

@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def rotor_bias(
    pose: ArrayLike,
    azimuth: ArrayLike,
    x_dot: ArrayLike,
    azimuth_rate: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def rotor_bias(
    pose: ArrayLike,
    azimuth: ArrayLike,
    x_dot: ArrayLike,
    azimuth_rate: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...

# ---------------------------------------------------------------- mixer

@overload
def plate_pose(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def plate_pose(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def mix(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
    return_pose: Literal[False] = False,
) -> FloatArray: ...
@overload
def mix(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["raise"] = "raise",
    return_pose: Literal[True],
) -> tuple[FloatArray, FloatArray]: ...
@overload
def mix(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    errors: Literal["mask"],
    return_pose: bool = False,
) -> tuple[Any, BoolArray | bool]: ...

# ---------------------------------------------------------------- tilt

def tilt_angles(pose: ArrayLike) -> FloatArray: ...
def euler_from_tilt(tilt: ArrayLike) -> FloatArray: ...
def slope(pose: ArrayLike, psi: ArrayLike) -> FloatArray | float: ...

# ---------------------------------------------------------------- dynamics

class Torques(TypedDict):
    tau: FloatArray  # (..., 3) actuator torques, N m
    tau_t: FloatArray | float  # (...) shaft torque, N m

class Motion(TypedDict):
    pose: FloatArray  # (..., 3) (h, alpha, beta)
    x_dot: FloatArray
    x_ddot: FloatArray
    theta_b: FloatArray  # (..., 2)
    theta_b_dot: FloatArray
    theta_b_ddot: FloatArray

class DynamicsResult(TypedDict):
    tau: FloatArray
    tau_t: FloatArray | float
    simplified: Torques
    without_loads: Torques
    parts: dict[str, Torques]
    inertia: dict[str, Torques]
    gravity: dict[str, Torques]
    motion: Motion

class SimulationResult(DynamicsResult):
    t: FloatArray  # (N,)
    q: FloatArray  # (N, 4)
    qd: FloatArray
    qdd: FloatArray
    moments: FloatArray  # (N, 2)
    phi: FloatArray  # (N, 3), a view of q
    pose: FloatArray  # (N, 3), = motion["pose"]
    theta_b: FloatArray  # (N, 2), = motion["theta_b"]

@overload
def inverse_dynamics(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    moments: ArrayLike = (0.0, 0.0),
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    seed: ArrayLike | None = None,
    errors: Literal["raise"] = "raise",
) -> DynamicsResult: ...
@overload
def inverse_dynamics(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    moments: ArrayLike = (0.0, 0.0),
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    seed: ArrayLike | None = None,
    errors: Literal["mask"],
) -> tuple[DynamicsResult, BoolArray | bool]: ...
@overload
def dependent_motion(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    seed: ArrayLike | None = None,
    errors: Literal["raise"] = "raise",
) -> Motion: ...
@overload
def dependent_motion(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: Model | None = None,
    seed: ArrayLike | None = None,
    errors: Literal["mask"],
) -> tuple[Motion, BoolArray | bool]: ...

# ---------------------------------------------------------------- scenario

class WaveTerm:
    amplitude: float
    w1: float
    p1: float
    w2: float
    p2: float
    def __init__(
        self, amplitude: float = 0.0, w1: float = 0.0, p1: float = 0.0, w2: float = 0.0, p2: float = 0.0
    ) -> None: ...
    def copy(self) -> WaveTerm: ...
    def __copy__(self) -> WaveTerm: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> WaveTerm: ...

class ServoTrajectory:
    offset: float
    #: Live references to the terms; assign a sequence of at most 4 to replace them.
    terms: list[WaveTerm]
    def __init__(self) -> None: ...
    def copy(self) -> ServoTrajectory: ...
    def __copy__(self) -> ServoTrajectory: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> ServoTrajectory: ...

class ScenarioSample(TypedDict):
    q: FloatArray  # (..., 4)
    qd: FloatArray
    qdd: FloatArray
    moments: FloatArray  # (..., 2)

class Scenario:
    #: The three servo trajectories: live references (assign a sequence of 3).
    servo: list[ServoTrajectory]
    rotor_speed: float
    rotor_phase: float
    moment_amplitude: float
    moment_frequency: float
    t_begin: float
    t_end: float
    dt: float
    def __init__(self) -> None: ...
    @staticmethod
    def paper() -> Scenario: ...
    def samples(self) -> int: ...
    def time(self, k: int) -> float: ...
    def times(self) -> FloatArray: ...
    def check(self) -> str: ...
    def sample(self, t: ArrayLike) -> ScenarioSample: ...
    def copy(self) -> Scenario: ...
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Scenario: ...

def simulate(
    scenario: Scenario | None = None, variant: VariantName = "exact", *, model: Model | None = None
) -> SimulationResult: ...
