# Type stubs of swashplate._reference, the compiled binding of the Simbody
# reference (built only with the CMake target swashplate_reference).

import os
from typing import Literal, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._swashplate import Params

FloatArray = NDArray[np.float64]

class ReferenceResult(TypedDict):
    pose: FloatArray  # (..., 3) (h, alpha, beta)
    x_dot: FloatArray
    x_ddot: FloatArray
    theta_b: FloatArray  # (..., n_b)
    theta_b_dot: FloatArray
    theta_b_ddot: FloatArray
    phi: FloatArray  # (..., n) the arms as assembled (4 servos: servo 4 follows its rod)
    tau: FloatArray  # (..., n) N m, + toward increasing phi_i (4 servos: tau[..., 3] = 0)
    pose_force: FloatArray  # (..., 3) J^T tau (N, N m, N m)
    tau_t: FloatArray | float  # tau_hub + tau_ring
    tau_hub: FloatArray | float
    tau_ring: FloatArray | float
    binding: FloatArray | float  # 4 servos: servo 4's rod mismatch at the requested angle (m)
    position_error: FloatArray | float
    velocity_error: FloatArray | float
    acceleration_error: FloatArray | float

class SimbodyMechanism:
    def __init__(self, params: Params | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None = None) -> None: ...
    @property
    def servo_count(self) -> int: ...
    @property
    def blades(self) -> int: ...
    def evaluate(
        self,
        q: ArrayLike,  # (..., n + 1): phi_1..phi_n, theta_t
        qd: ArrayLike,
        qdd: ArrayLike,
        moments: ArrayLike | None = None,  # (..., n_b); None: zero
        *,
        guess: Literal["previous", "reference"] = "previous",
    ) -> ReferenceResult: ...
    def reset(self) -> None: ...
    def reference_servo_angles(self) -> list[float]: ...
    def set_pose_force(self, on: bool) -> None: ...
    def body_coms(self) -> list[tuple[str, float, FloatArray]]: ...
    def potential_energy(self) -> float: ...
    def kinetic_energy(self) -> float: ...
    def set_assembly_accuracy(self, accuracy: float) -> None: ...
