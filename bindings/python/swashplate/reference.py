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

try:
    from ._reference import SimbodyMechanism
except ImportError as e:  # the build has no Simbody reference
    raise ImportError(
        "swashplate.reference is not available: this build has no Simbody reference "
        "(CMake target swashplate_reference, needs libsimbody-dev)"
    ) from e

from ._swashplate import Params, Scenario


def simulate(scenario: Scenario | None = None, *, params: Params | None = None,
             mechanism: SimbodyMechanism | None = None) -> dict:
    """The reference along a scenario (``Scenario.paper()`` when None): the
    same samples as ``swashplate.simulate``, each assembled from the previous
    one (the first from the reference configuration). Returns the dict of
    ``SimbodyMechanism.evaluate`` plus ``t``, ``q``, ``qd``, ``qdd`` and
    ``moments``."""
    sc = Scenario.paper() if scenario is None else scenario
    if sc.check():
        raise ValueError("invalid scenario: " + sc.check())
    mech = SimbodyMechanism(params) if mechanism is None else mechanism
    t = sc.times()
    s = sc.sample(t)
    out = mech.evaluate(s["q"], s["qd"], s["qdd"], s["moments"], guess="reference")
    out.update(t=t, q=s["q"], qd=s["qd"], qdd=s["qdd"], moments=s["moments"])
    return out


__all__ = ["SimbodyMechanism", "simulate"]
