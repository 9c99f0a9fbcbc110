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
ClosureName = Literal["exact", "paper"]
DistributionName = Literal["minimum_norm", "first_three"]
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

class ParamsWarning(UserWarning):
    """A parameter file's implausible value (Params.plausibility()), warned when
    Params.from_file, Model(path) or a model= path reads the file; its text is
    what swash prints after "swash <command>: warning: "."""

# ---------------------------------------------------------------- parameters
# Vector fields read as writable (3,) views of the owner's storage and take any
# sequence of 3 numbers.

class Plate:
    height: float
    guide_azimuth: float
    mass: float
    inertia: FloatArray
    def __init__(
        self, *, height: float = 0.0, guide_azimuth: float = 0.0, mass: float = 0.0, inertia: ArrayLike = (0.0, 0.0, 0.0)
    ) -> None: ...
    def copy(self) -> Plate: ...
    def __copy__(self) -> Plate: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Plate: ...

class Servo:
    pivot: FloatArray
    axis: FloatArray
    arm: FloatArray
    ball: FloatArray
    rod: float
    travel_min: float
    travel_max: float
    mass: float
    com: FloatArray
    inertia: float
    rod_mass: float
    def __init__(
        self,
        *,
        pivot: ArrayLike = (0.0, 0.0, 0.0),
        axis: ArrayLike = (0.0, 0.0, 0.0),
        arm: ArrayLike = (0.0, 0.0, 0.0),
        ball: ArrayLike = (0.0, 0.0, 0.0),
        rod: float = 0.0,
        travel_min: float = 0.0,
        travel_max: float = 0.0,
        mass: float = 0.0,
        com: ArrayLike = (0.0, 0.0, 0.0),
        inertia: float = 0.0,
        rod_mass: float = 0.0,
    ) -> None: ...
    @property
    def azimuth(self) -> float: ...
    def copy(self) -> Servo: ...
    def __copy__(self) -> Servo: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Servo: ...

class Blade:
    feathering_axis: FloatArray
    horn: FloatArray
    ring_ball: FloatArray
    link: float
    link_mass: float
    grip_mass: float
    grip_com: FloatArray
    grip_inertia: FloatArray
    blade_mass: float
    blade_com: FloatArray
    blade_inertia: FloatArray
    def __init__(
        self,
        *,
        feathering_axis: ArrayLike = (0.0, 0.0, 0.0),
        horn: ArrayLike = (0.0, 0.0, 0.0),
        ring_ball: ArrayLike = (0.0, 0.0, 0.0),
        link: float = 0.0,
        link_mass: float = 0.0,
        grip_mass: float = 0.0,
        grip_com: ArrayLike = (0.0, 0.0, 0.0),
        grip_inertia: ArrayLike = (0.0, 0.0, 0.0),
        blade_mass: float = 0.0,
        blade_com: ArrayLike = (0.0, 0.0, 0.0),
        blade_inertia: ArrayLike = (0.0, 0.0, 0.0),
    ) -> None: ...
    def copy(self) -> Blade: ...
    def __copy__(self) -> Blade: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Blade: ...

RingYawName = Literal["relative", "driver"]

class Rotor:
    blades: int
    hub_height: float
    ring_yaw: RingYawName
    driver_azimuth: float
    #: 'ccw' or 'cw' seen from above: blade 1 extends along +u (ccw) or -u (cw).
    rotation: str
    ring_mass: float
    ring_inertia: FloatArray
    #: Blade 1's description (a live reference).
    blade: Blade
    def __init__(
        self,
        *,
        blades: int = 0,
        hub_height: float = 0.0,
        ring_yaw: RingYawName = "relative",
        driver_azimuth: float = 0.0,
        ring_mass: float = 0.0,
        ring_inertia: ArrayLike = (0.0, 0.0, 0.0),
        blade: Blade | None = None,
        rotation: str = "ccw",
    ) -> None: ...
    def copy(self) -> Rotor: ...
    def __copy__(self) -> Rotor: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Rotor: ...

class Params:
    gravity: float
    #: The plate and the rotor: live references.
    plate: Plate
    #: The 3 or 4 servos: live references (assign a sequence of 3 or 4 to replace them).
    servos: list[Servo]
    rotor: Rotor
    has_mass_data: bool
    def __init__(self) -> None: ...
    @property
    def servo_count(self) -> int: ...
    @staticmethod
    def table1() -> Params: ...
    @staticmethod
    def template(name: str) -> Params: ...
    @staticmethod
    def from_file(path: str | bytes | os.PathLike[str] | os.PathLike[bytes], *, strict: bool = False) -> Params: ...
    @staticmethod
    def from_toml(text: str, *, strict: bool = False) -> Params: ...
    def to_toml(self, comments: bool = True, header: str = "") -> str: ...
    def measured(self) -> dict[str, Any]: ...
    def validate(self) -> list[tuple[str, str]]: ...
    def plausibility(self) -> list[tuple[str, str]]: ...
    def copy(self) -> Params: ...
    def __copy__(self) -> Params: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Params: ...

class Template(TypedDict):
    name: str
    summary: str
    stack_names: str

def templates() -> list[Template]: ...

class Model:
    def __init__(self, params: Params | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None = None) -> None: ...
    @property
    def params(self) -> Params: ...
    @property
    def servo_count(self) -> int: ...
    @property
    def blades(self) -> int: ...
    @property
    def phi_ref(self) -> FloatArray: ...
    @property
    def servo_min(self) -> FloatArray: ...
    @property
    def servo_max(self) -> FloatArray: ...
    @property
    def gravity(self) -> float: ...
    @property
    def has_mass_data(self) -> bool: ...
    @property
    def closures(self) -> tuple[ClosureName, ...]: ...

#: Every model= argument: a Model, a Params (a model built for the call), the
#: path of a parameter file (read as Params.from_file reads it, for the call) or
#: None (Table 1).
ModelLike = Model | Params | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None

# ---------------------------------------------------------------- plate side
# n: the model's servo count.

@overload
def servo_angles(pose: ArrayLike, *, model: ModelLike = None, errors: Literal["raise"] = "raise") -> FloatArray: ...
@overload
def servo_angles(
    pose: ArrayLike, *, model: ModelLike = None, errors: Literal["mask"]
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def direct_kinematics(
    phi: ArrayLike,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_binding: Literal[False] = False,
    ignore_travel: bool = False,
) -> FloatArray: ...
@overload
def direct_kinematics(
    phi: ArrayLike,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_binding: Literal[True],
    ignore_travel: bool = False,
) -> tuple[FloatArray, FloatArray | float]: ...
@overload
def direct_kinematics(
    phi: ArrayLike,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
    return_binding: bool = False,
    ignore_travel: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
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
def binding(pose: ArrayLike, phi: ArrayLike, *, model: ModelLike = None) -> FloatArray | float: ...
@overload
def servo_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[False] = False,
) -> FloatArray: ...
@overload
def servo_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_condition: Literal[True],
) -> tuple[FloatArray, FloatArray | float]: ...
@overload
def servo_jacobian(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
    return_condition: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
@overload
def servo_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def servo_bias(
    pose: ArrayLike,
    x_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def pose_rates(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> tuple[FloatArray, FloatArray]: ...
@overload
def pose_accelerations(
    pose: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    phi: ArrayLike | None = None,
    *,
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[tuple[FloatArray, FloatArray], BoolArray | bool]: ...

# ---------------------------------------------------------------- the mechanism's points
# Every array over the broadcast leading shape of pose, phi and azimuth (docs/python.md).

def mechanism_points(
    pose: ArrayLike,
    phi: ArrayLike | None = None,
    azimuth: ArrayLike = 0.0,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise", "mask"] = "raise",
) -> dict[str, Any]: ...

# ---------------------------------------------------------------- rotor side
# n_b: the model's blade count.

@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def blade_pitch(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def rotor_jacobian(
    pose: ArrayLike,
    azimuth: ArrayLike,
    *,
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def plate_pose(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def mix(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
    return_pose: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
@overload
def plate_pose_harmonic(
    collective: ArrayLike,
    lateral: ArrayLike | None = None,
    longitudinal: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def plate_pose_harmonic(
    collective: ArrayLike,
    lateral: ArrayLike | None = None,
    longitudinal: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
) -> tuple[FloatArray, BoolArray | bool]: ...
@overload
def mix_harmonic(
    collective: ArrayLike,
    lateral: ArrayLike | None = None,
    longitudinal: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_pose: Literal[False] = False,
) -> FloatArray: ...
@overload
def mix_harmonic(
    collective: ArrayLike,
    lateral: ArrayLike | None = None,
    longitudinal: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
    return_pose: Literal[True],
) -> tuple[FloatArray, FloatArray]: ...
@overload
def mix_harmonic(
    collective: ArrayLike,
    lateral: ArrayLike | None = None,
    longitudinal: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    errors: Literal["mask"],
    return_pose: bool = False,
) -> tuple[Any, BoolArray | bool]: ...
def design_command(*, model: ModelLike = None) -> FloatArray: ...

# ---------------------------------------------------------------- tilt

def tilt_angles(pose: ArrayLike, *, model: ModelLike = None) -> FloatArray: ...
def pose_from_tilt(tilt: ArrayLike, *, model: ModelLike = None) -> FloatArray: ...
def slope(pose: ArrayLike, psi: ArrayLike, *, model: ModelLike = None) -> FloatArray | float: ...

# ---------------------------------------------------------------- dynamics

class Torques(TypedDict):
    tau: FloatArray  # (..., n) servo torques, N m
    tau_t: FloatArray | float  # (...) shaft torque, N m
    pose_force: FloatArray  # (..., 3) Q_x, the generalised force on the pose tau balances

class Motion(TypedDict):
    pose: FloatArray  # (..., 3) (h, alpha, beta)
    x_dot: FloatArray
    x_ddot: FloatArray
    theta_b: FloatArray  # (..., n_b)
    theta_b_dot: FloatArray
    theta_b_ddot: FloatArray
    binding: FloatArray | float  # (...) m; 4 servos: the largest rod mismatch

class DynamicsResult(TypedDict):
    tau: FloatArray
    tau_t: FloatArray | float
    pose_force: FloatArray
    simplified: Torques
    without_loads: Torques
    parts: dict[str, Torques]
    inertia: dict[str, Torques]
    gravity: dict[str, Torques]
    motion: Motion

class ScenarioSample(TypedDict):
    phi: FloatArray  # (..., n)
    phi_dot: FloatArray
    phi_ddot: FloatArray
    azimuth: FloatArray | float  # (...)
    azimuth_rate: FloatArray | float
    azimuth_accel: FloatArray | float
    moments: FloatArray  # (..., n_b)

class SimulationResult(DynamicsResult):
    t: FloatArray  # (N,)
    phi: FloatArray  # (N, n)
    phi_dot: FloatArray
    phi_ddot: FloatArray
    azimuth: FloatArray  # (N,)
    azimuth_rate: FloatArray
    azimuth_accel: FloatArray
    moments: FloatArray  # (N, n_b)
    pose: FloatArray  # (N, 3), = motion["pose"]
    theta_b: FloatArray  # (N, n_b), = motion["theta_b"]

@overload
def inverse_dynamics(
    phi: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    azimuth: ArrayLike,
    azimuth_rate: ArrayLike,
    azimuth_accel: ArrayLike = 0.0,
    moments: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
    errors: Literal["raise"] = "raise",
) -> DynamicsResult: ...
@overload
def inverse_dynamics(
    phi: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    azimuth: ArrayLike,
    azimuth_rate: ArrayLike,
    azimuth_accel: ArrayLike = 0.0,
    moments: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
    errors: Literal["mask"],
) -> tuple[DynamicsResult, BoolArray | bool]: ...
@overload
def dependent_motion(
    phi: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    azimuth: ArrayLike,
    azimuth_rate: ArrayLike,
    azimuth_accel: ArrayLike = 0.0,
    *,
    closure: ClosureName = "exact",
    model: ModelLike = None,
    seed: ArrayLike | None = None,
    series: bool = False,
    errors: Literal["raise"] = "raise",
) -> Motion: ...
@overload
def dependent_motion(
    phi: ArrayLike,
    phi_dot: ArrayLike,
    phi_ddot: ArrayLike,
    azimuth: ArrayLike,
    azimuth_rate: ArrayLike,
    azimuth_accel: ArrayLike = 0.0,
    *,
    closure: ClosureName = "exact",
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

class Scenario:
    #: The driven servos' trajectories: live references (assign a sequence of 1 to 4).
    servos: list[ServoTrajectory]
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
    def sample(self, t: ArrayLike, *, model: ModelLike = None) -> ScenarioSample: ...
    def copy(self) -> Scenario: ...
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> Scenario: ...

def simulate(
    scenario: Scenario | None = None,
    closure: ClosureName = "exact",
    *,
    model: ModelLike = None,
    commands: str | os.PathLike[str] | None = None,
    loads: bool = True,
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
    closure: ClosureName
    def __init__(
        self,
        *,
        collective_max: float = ...,
        collective_steps: int = ...,
        directions: int = ...,
        search_max: float = ...,
        scan_step: float = ...,
        tolerance: float = ...,
        closure: ClosureName = "exact",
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
    closure: ClosureName
    def __init__(
        self,
        *,
        collective_max: float = ...,
        collective_steps: int = ...,
        cyclic_max: float = ...,
        cyclic_steps: int = ...,
        directions: int = ...,
        closure: ClosureName = "exact",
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
    closure: ClosureName
    distribution: DistributionName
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
        closure: ClosureName = "exact",
        distribution: DistributionName = "minimum_norm",
        threads: int = ...,
    ) -> None: ...
    def copy(self) -> SizingGrid: ...
    def __copy__(self) -> SizingGrid: ...
    def __deepcopy__(self, memo: dict[Any, Any]) -> SizingGrid: ...

class LinearMixer:
    @property
    def closure(self) -> ClosureName: ...
    @property
    def about(self) -> FloatArray: ...
    @property
    def phi_about(self) -> FloatArray: ...
    @property
    def servo_count(self) -> int: ...
    @property
    def k(self) -> FloatArray: ...
    @property
    def flight_coefficients(self) -> FloatArray: ...
    @property
    def arm(self) -> FloatArray: ...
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
    closure: ClosureName = "exact",
    model: ModelLike = None,
    details: Literal[False] = False,
) -> BoolArray | bool: ...
@overload
def command_feasible(
    collective: ArrayLike,
    az0: ArrayLike | None = None,
    az90: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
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
    closure: ClosureName = "exact",
    model: ModelLike = None,
    iterations: int = ...,
    errors: Literal["mask"],
) -> tuple[LimitedCommand, BoolArray | bool]: ...
def linearize(*, closure: ClosureName = "exact", about: ArrayLike | None = None, model: ModelLike = None) -> LinearMixer: ...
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
    theta_b: FloatArray  # (samples, n_b)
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
    mixer: ClosureName = "exact",
    closure: ClosureName = "exact",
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

def measured_quantities(*, model: ModelLike = None) -> list[dict[str, Any]]: ...
def tolerance(
    tolerances: dict[str, float | str] | None = None,
    *,
    target: float = ...,
    samples: int = 1000,
    seed: int = 1,
    spline_teeth: int = 25,
    envelope: dict[str, float] = ...,
    model: ModelLike = None,
) -> dict[str, Any]: ...
def calibrate(
    phi: ArrayLike,
    pitch: ArrayLike,
    *,
    blade: ArrayLike | None = None,
    theta_t: ArrayLike | None = None,
    tolerances: dict[str, float | str] | None = None,
    fit: list[str] = ...,
    noise: float = ...,
    servo_noise: float = 0.0,
    gauge_offset: bool = True,
    outlier_sigma: float = 5.0,
    suggestions: int = 3,
    spline_teeth: int = 25,
    model: ModelLike = None,
) -> dict[str, Any]: ...
def stack_uncertainty(
    stack: str,
    *,
    tolerances: dict[str, float | str] | None = None,
    samples: int = 200,
    seed: int = 1,
    spline_teeth: int = 25,
    grid: dict[str, float] = ...,
    calibration: dict[str, float] = ...,
    max_iterations: int = 60,
    linear_only: bool = False,
    model: ModelLike = None,
) -> dict[str, Any]: ...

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
    loads: ArrayLike | None = None,
    servo_rate: ArrayLike | None = None,
    servo_accel: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    distribution: DistributionName = "minimum_norm",
    model: ModelLike = None,
    errors: Literal["raise"] = "raise",
) -> FloatArray: ...
@overload
def sizing_torques(
    command: ArrayLike,
    rpm: ArrayLike,
    azimuth: ArrayLike,
    loads: ArrayLike | None = None,
    servo_rate: ArrayLike | None = None,
    servo_accel: ArrayLike | None = None,
    *,
    closure: ClosureName = "exact",
    distribution: DistributionName = "minimum_norm",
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
    binding: FloatArray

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
    binding_max: float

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
