# Type stubs of swashplate._reference, the compiled binding of the Simbody
# reference (built only with the CMake target swashplate_reference).

from typing import Literal, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._swashplate import Params

FloatArray = NDArray[np.float64]

class ReferenceResult(TypedDict):
    pose: FloatArray  # (..., 3) (h, alpha, beta)
    x_dot: FloatArray
    x_ddot: FloatArray
    theta_b: FloatArray  # (..., 2)
    theta_b_dot: FloatArray
    theta_b_ddot: FloatArray
    tau: FloatArray  # (..., 3) N m, + toward increasing phi_i
    tau_t: FloatArray | float  # tau_hub + tau_ring
    tau_hub: FloatArray | float
    tau_ring: FloatArray | float
    position_error: FloatArray | float
    velocity_error: FloatArray | float
    acceleration_error: FloatArray | float

class SimbodyMechanism:
    def __init__(self, params: Params | None = None) -> None: ...
    def evaluate(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        moments: ArrayLike = (0.0, 0.0),
        *,
        guess: Literal["previous", "reference"] = "previous",
    ) -> ReferenceResult: ...
    def reset(self) -> None: ...
    def body_coms(self) -> list[tuple[str, float, FloatArray]]: ...
    def potential_energy(self) -> float: ...
    def kinetic_energy(self) -> float: ...
    def set_assembly_accuracy(self, accuracy: float) -> None: ...
