# Type stubs of the compiled extension swashplate._swashplate (written by hand:
# mypy's stubgen gives untyped *args/**kwargs for most of this module, see
# docs/python.md; tests/python/test_stubs.py checks every name, parameter,
# parameter kind and literal default against the module).
# SI units and radians. Arrays: (...) is any leading shape, broadcast between
# the inputs; a single evaluation returns floats where the result is a scalar.
# errors="mask" returns (result, ok) with failing rows left at zero.

import os
from typing import Any, ClassVar, Literal, TypedDict, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
VariantName = Literal["exact", "paper"]
ArmName = Literal["none", "asin", "asin_sin"]
ConstraintName = Literal["none", "servo_min", "servo_max", "lower_rod", "upper_rod", "other"]
StrArray = NDArray[np.str_]
IntArray = NDArray[np.int32]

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
    """The mechanism cannot do it: a failed core status of exit class
    `mechanism`. code: the Error; index: the core's 1-based rod,
    blade, rocker, servo or input number (0: none); amount: how much (the
    signed rod mismatch in m, > 0 too long; the signed servo excess in rad;
    a condition number; a residual); row: the failing row of a batch (C order),
    None for a single evaluation."""

    code: Error | None
    index: int
    amount: float
    row: int | None

class InputError(ValueError):
    """Bad input (the CLI's usage error): a non-finite number, a wrong shape, an
    unknown option value, or a failed core status of exit class `input`
    (code: the Error then, else None). Attributes as KinematicsError."""

    code: Error | None
    index: int
    amount: float
    row: int | None

class ParamsError(InputError):
    """Parameters that fail validate() (Model(params), a model= Params) or a bad
    parameter file (Params.from_file/from_toml)."""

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
    def from_file(path: str | bytes | os.PathLike[str] | os.PathLike[bytes], allow_missing: bool = False) -> Params: ...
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

#: Every model= argument: a Model, a Params (a model built for the call) or None (Table 1).
ModelLike = Model | Params | None

# ---------------------------------------------------------------- NR-SM

@overload
def servo_angles(pose: ArrayLike, *, model: ModelLike = None, errors: Literal["raise"] = "raise") -> FloatArray: ...
@overload
def servo_angles(
    pose: ArrayLike, *, model: ModelLike = None, errors: Literal["mask"]
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def direct_kinematics(phi: ArrayLike, *, model: ModelLike = None, errors: Literal["raise"] = "raise") -> FloatArray: ...
@overload
def direct_kinematics(
    phi: ArrayLike, *, model: ModelLike = None, errors: Literal["mask"]
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    max_iterations: int = 20,
    errors: Literal["raise"] = "raise",
    return_iterations: Literal[False] = False,
) -> FloatArray: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    max_iterations: int = 20,
    errors: Literal["raise"] = "raise",
    return_iterations: Literal[True],
) -> tuple[FloatArray, NDArray[np.int32]]: ...
@overload
def track_pose(
    phi: ArrayLike,
    seed: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    max_iterations: int = 20,
    errors: Literal["mask"],
    return_iterations: bool = False,
) -> tuple[Any, BoolArray | bool]: ...

class AssemblyModesResult(TypedDict):
    poses: FloatArray
    working_first: bool
    polynomial_degree: int

def assembly_modes(
    phi: ArrayLike, *, model: ModelLike = None
) -> AssemblyModesResult | list[AssemblyModesResult]: ...
def assembly_resultant(phi: ArrayLike, alpha: ArrayLike, *, model: ModelLike = None) -> FloatArray | float: ...
def closure_residual(pose: ArrayLike, phi: ArrayLike, *, model: ModelLike = None) -> FloatArray: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[False] = False,
) -> FloatArray: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[True],
) -> tuple[FloatArray, FloatArray | float]: ...
@overload
def nr_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
    return_condition: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
@overload
def nr_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def nr_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def nr_pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def nr_pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def nr_pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> tuple[FloatArray, FloatArray]: ...
@overload
def nr_pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[tuple[FloatArray, FloatArray], BoolArray | bool]: ...

# ---------------------------------------------------------------- R-SM

@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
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
    model: ModelLike = None,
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
    model: ModelLike = None,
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
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def plate_pose(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def mix(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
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
    model: ModelLike = None,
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
    model: ModelLike = None,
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
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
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
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
    errors: Literal["mask"],
) -> tuple[DynamicsResult, BoolArray | bool]: ...
@overload
def dependent_motion(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
    errors: Literal["raise"] = "raise",
) -> Motion: ...
@overload
def dependent_motion(
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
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
    scenario: Scenario | None = None, variant: VariantName = "exact", *, model: ModelLike = None
) -> SimulationResult: ...

# ---------------------------------------------------------------- flight (docs/flight.md)
# Options: keyword-only constructors whose defaults are the C++ structs' (shown as ...).

class WorkspaceOptions:
    collective_max: float
    collective_steps: int
    directions: int
    search_max: float
    scan_step: float
    tolerance: float
    variant: VariantName
    def __init__(
        self,
        *,
        collective_max: float = ...,
        collective_steps: int = ...,
        directions: int = ...,
        search_max: float = ...,
        scan_step: float = ...,
        tolerance: float = ...,
        variant: VariantName = "exact",
    ) -> None: ...
    def copy(self) -> WorkspaceOptions: ...
    def __copy__(self) -> WorkspaceOptions: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> WorkspaceOptions: ...

class CompareOptions:
    collective_max: float
    collective_steps: int
    cyclic_max: float
    cyclic_steps: int
    directions: int
    variant: VariantName
    def __init__(
        self,
        *,
        collective_max: float = ...,
        collective_steps: int = ...,
        cyclic_max: float = ...,
        cyclic_steps: int = ...,
        directions: int = ...,
        variant: VariantName = "exact",
    ) -> None: ...
    def copy(self) -> CompareOptions: ...
    def __copy__(self) -> CompareOptions: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> CompareOptions: ...

class SizingGrid:
    collective_max: float
    collective_steps: int
    cyclic_max: float
    cyclic_steps: int
    directions: int
    rpm_min: float
    rpm_max: float
    rpm_steps: int
    azimuths: int
    blade_moment_max: float
    moment_steps: int
    servo_rate_max: float
    servo_accel_max: float
    variant: VariantName
    threads: int
    def __init__(
        self,
        *,
        collective_max: float = ...,
        collective_steps: int = ...,
        cyclic_max: float = ...,
        cyclic_steps: int = ...,
        directions: int = ...,
        rpm_min: float = ...,
        rpm_max: float = ...,
        rpm_steps: int = ...,
        azimuths: int = ...,
        blade_moment_max: float = ...,
        moment_steps: int = ...,
        servo_rate_max: float = ...,
        servo_accel_max: float = ...,
        variant: VariantName = "exact",
        threads: int = ...,
    ) -> None: ...
    def copy(self) -> SizingGrid: ...
    def __copy__(self) -> SizingGrid: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> SizingGrid: ...

class LinearMixer:
    @property
    def variant(self) -> VariantName: ...
    @property
    def about(self) -> FloatArray: ...
    @property
    def phi_about(self) -> FloatArray: ...
    @property
    def k(self) -> FloatArray: ...
    @property
    def flight_coefficients(self) -> FloatArray: ...
    @property
    def L(self) -> float: ...
    def copy(self) -> LinearMixer: ...
    def __copy__(self) -> LinearMixer: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> LinearMixer: ...

class Feasibility(TypedDict):
    feasible: BoolArray | bool
    phi: FloatArray
    constraint: StrArray | ConstraintName
    index: IntArray | int

@overload
def command_feasible(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    details: Literal[False] = False,
) -> BoolArray | bool: ...
@overload
def command_feasible(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    details: Literal[True],
) -> Feasibility: ...

class LimitedCommand(TypedDict):
    command: FloatArray
    servo: FloatArray
    collective_scale: FloatArray | float
    cyclic_scale: FloatArray | float
    limited: BoolArray | bool
    collective_clamped: BoolArray | bool
    constraint: StrArray | ConstraintName
    index: IntArray | int
    collective_constraint: StrArray | ConstraintName
    collective_index: IntArray | int

@overload
def limit_command(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    iterations: int = ...,
    errors: Literal["raise"] = "raise",
) -> LimitedCommand: ...
@overload
def limit_command(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    iterations: int = ...,
    errors: Literal["mask"],
) -> tuple[LimitedCommand, BoolArray | bool]: ...
def linearize(*, variant: VariantName = "exact", about: ArrayLike | None = None, model: ModelLike = None) -> LinearMixer: ...
@overload
def linear_mix(
    law: LinearMixer,
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    arm: ArmName = "none",
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def linear_mix(
    law: LinearMixer,
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    arm: ArmName = "none",
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...

class PitchCurve(TypedDict):
    azimuth: FloatArray
    theta_b1: FloatArray
    theta_b2: FloatArray
    samples: int
    harmonics: int
    collective: float
    cyclic_cos: float
    cyclic_sin: float
    cyclic_amplitude: float
    cyclic_phase: float
    amplitude: FloatArray
    higher_rms: float
    min: float
    max: float

def pitch_curve(
    command: ArrayLike | None = None,
    *,
    pose: ArrayLike | None = None,
    samples: int = 72,
    mixer: VariantName = "exact",
    closure: VariantName = "exact",
    model: ModelLike = None,
) -> PitchCurve: ...

class ConstraintAt(TypedDict):
    constraint: ConstraintName
    index: int

class CyclicLimits(TypedDict, total=False):
    collective: FloatArray | float  # not in a workspace's 'zero' rows
    direction: FloatArray | float
    collective_feasible: BoolArray | bool
    max_cyclic: FloatArray | float
    unbounded: BoolArray | bool
    constraint: StrArray | ConstraintName
    index: IntArray | int

class CollectiveRange(TypedDict):
    min: float
    max: float
    at_min: ConstraintAt
    at_max: ConstraintAt

class DirectionExtreme(TypedDict):
    max_cyclic: float
    direction: float
    constraint: ConstraintName
    index: int

class CyclicWorkspace(TypedDict):
    options: WorkspaceOptions
    servo_travel: FloatArray
    collective_range: CollectiveRange
    rows: CyclicLimits
    zero: CyclicLimits
    zero_min: DirectionExtreme
    zero_max: DirectionExtreme

def cyclic_limit(
    collective: ArrayLike, direction: ArrayLike, options: WorkspaceOptions | None = None, *, model: ModelLike = None
) -> CyclicLimits: ...
def collective_range(options: WorkspaceOptions | None = None, *, model: ModelLike = None) -> CollectiveRange: ...
def cyclic_workspace(options: WorkspaceOptions | None = None, *, model: ModelLike = None) -> CyclicWorkspace: ...

class SizingStates(TypedDict):
    command: FloatArray
    cyclic: FloatArray
    direction: FloatArray
    rpm: FloatArray
    azimuth: FloatArray
    loads: FloatArray
    phi: FloatArray
    servo_rate: FloatArray
    servo_accel: FloatArray

class ServoSizing(TypedDict):
    grid: SizingGrid
    found: BoolArray
    torque: FloatArray
    torque_kgcm: FloatArray
    state: SizingStates
    commands: int
    unreachable_commands: int
    states: int
    failed: int
    first_failure: KinematicsError | InputError | None

def size_servos(grid: SizingGrid | None = None, *, model: ModelLike = None) -> ServoSizing: ...
@overload
def sizing_torques(
    command: ArrayLike,
    rpm: ArrayLike,
    azimuth: ArrayLike,
    loads: ArrayLike = (0.0, 0.0),
    servo_rate: ArrayLike = (0.0, 0.0, 0.0),
    servo_accel: ArrayLike = (0.0, 0.0, 0.0),
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def sizing_torques(
    command: ArrayLike,
    rpm: ArrayLike,
    azimuth: ArrayLike,
    loads: ArrayLike = (0.0, 0.0),
    servo_rate: ArrayLike = (0.0, 0.0, 0.0),
    servo_accel: ArrayLike = (0.0, 0.0, 0.0),
    *,
    variant: VariantName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...

class LawRows(TypedDict):
    status: NDArray[np.uint8]
    within_travel: BoolArray
    phi: FloatArray
    pose: FloatArray
    delivered: FloatArray
    error: FloatArray
    error_max: FloatArray

ComparisonRows = TypedDict(
    "ComparisonRows",
    {
        "command": FloatArray,
        "cyclic": FloatArray,
        "direction": FloatArray,
        "reachable": BoolArray,
        "exact": LawRows,
        "linear": LawRows,
        "linear_arm": LawRows,
        "linear_arm_horn": LawRows,
    },
)

class LawSummary(TypedDict):
    error_max: float
    row: int
    rows: int
    outside_travel: int
    collective_from_cyclic: float
    cyclic_from_collective: float

class PlateDrop(TypedDict):
    cyclic: FloatArray
    h_exact: FloatArray
    h_linear: FloatArray
    h_arm: FloatArray
    h_arm_horn: FloatArray
    samples: NDArray[np.int64]

class MixerComparison(TypedDict):
    options: CompareOptions
    law: LinearMixer
    servo_travel: FloatArray
    rows: ComparisonRows
    summary: dict[str, LawSummary]
    plate_drop: PlateDrop

def compare_mixers(options: CompareOptions | None = None, *, model: ModelLike = None) -> MixerComparison: ...
