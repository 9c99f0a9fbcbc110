"""The Simbody reference model of the swashplate, from Python.

An independent multibody model of the whole mechanism built in Simbody from
bodies, joints and closures alone, for any mechanism a Params describes
(``include/swashplate/reference/simbody_model.hpp``, docs/reference_simbody.md).
It checks the library's kinematics and inverse dynamics; it is slow and not
real-time.

Importing this module raises ImportError when the build has no Simbody
reference (CMake target ``swashplate_reference``); ``swashplate.
reference_available()`` tells without raising.
"""

from __future__ import annotations

import os

try:
    from ._reference import SimbodyMechanism
except ImportError as e:  # the build has no Simbody reference
    raise ImportError(
        "swashplate.reference is not available: this build has no Simbody reference "
        "(CMake target swashplate_reference, needs libsimbody-dev)"
    ) from e

from ._swashplate import Params, Scenario


def simulate(scenario: Scenario | None = None, *,
             params: Params | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None = None,
             mechanism: SimbodyMechanism | None = None) -> dict:
    """The reference along a scenario (``Scenario.paper()`` when None) on the
    mechanism ``params`` describes (Table 1 when None, or a parameter file's
    path, read once as ``Params.from_file`` reads it; pass the same params
    with a prebuilt ``mechanism``): the same samples as ``swashplate.simulate``
    (``Scenario.sample`` on that mechanism), each assembled from the previous
    one (the first from the design pose). Returns the dict of
    ``SimbodyMechanism.evaluate`` plus ``t`` and the states ``q``, ``qd``,
    ``qdd`` (N, n + 1) = (phi_1..phi_n, theta_t) and ``moments`` (N, n_b)."""
    import numpy as np

    sc = Scenario.paper() if scenario is None else scenario
    if sc.check():
        raise ValueError("invalid scenario: " + sc.check())
    if isinstance(params, (str, bytes, os.PathLike)):
        params = Params.from_file(params)
    mech = SimbodyMechanism(params) if mechanism is None else mechanism
    t = sc.times()
    s = sc.sample(t, model=params)
    q = np.column_stack([s["phi"], s["azimuth"]])
    qd = np.column_stack([s["phi_dot"], s["azimuth_rate"]])
    qdd = np.column_stack([s["phi_ddot"], s["azimuth_accel"]])
    out = mech.evaluate(q, qd, qdd, s["moments"], guess="reference")
    out.update(t=t, q=q, qd=qd, qdd=qdd, moments=s["moments"])
    return out


__all__ = ["SimbodyMechanism", "simulate"]
