"""The Simbody reference from Python (skipped when the build has none): the
library's exact model against an independent multibody model."""

import numpy as np
import pytest

import swashplate as sp
from conftest import random_states

if not sp.reference_available():
    pytest.skip("this build has no Simbody reference (swashplate_reference)", allow_module_level=True)

from swashplate import reference  # noqa: E402


def test_reference_agrees_along_the_paper_motion():
    sc = sp.Scenario.paper()
    sc.dt = 0.01
    ref = reference.simulate(sc)
    ours = sp.simulate(sc)
    np.testing.assert_array_equal(ref["t"], ours["t"])
    np.testing.assert_allclose(ref["pose"], ours["pose"], atol=1e-12)
    np.testing.assert_allclose(ref["theta_b"], ours["theta_b"], atol=1e-12)
    scale = np.abs(ours["tau"]).max()
    np.testing.assert_allclose(ref["tau"], ours["tau"], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(ref["tau_t"], ours["tau_t"], rtol=0, atol=1e-9 * np.abs(ours["tau_t"]).max())
    assert ref["position_error"].max() < 1e-12


def test_reference_agrees_at_random_states(rng):
    q, qd, qdd = random_states(rng, 10)
    mb = rng.uniform(-0.6, 0.6, (10, 2))
    mech = reference.SimbodyMechanism()
    for k in range(10):
        r = mech.evaluate(q[k], qd[k], qdd[k], mb[k], guess="reference")
        ours = sp.inverse_dynamics(q[k], qd[k], qdd[k], mb[k])
        np.testing.assert_allclose(r["pose"], ours["motion"]["pose"], atol=1e-12)
        np.testing.assert_allclose(r["tau"], ours["tau"], rtol=0, atol=1e-9 * np.abs(ours["tau"]).max())
        assert isinstance(r["tau_t"], float)


def test_reference_gravity_torque_and_energies():
    mech = reference.SimbodyMechanism(sp.Params.table1())
    r = mech.evaluate(np.zeros(4), np.zeros(4), np.zeros(4))
    np.testing.assert_allclose(r["tau"], sp.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4))["tau"],
                               atol=1e-15)
    assert mech.kinetic_energy() == 0
    coms = mech.body_coms()
    assert all(isinstance(n, str) and c.shape == (3,) for n, _, c in coms)
    assert mech.potential_energy() == pytest.approx(sum(m * 9.81 * c[1] for _, m, c in coms))
    mech.reset()
    mech.set_assembly_accuracy(1e-12)


def test_reference_failure_is_a_kinematics_error():
    mech = reference.SimbodyMechanism()
    with pytest.raises(sp.KinematicsError, match="Simbody reference: position assembly failed") as e:
        mech.evaluate([1e6, 0, 0, 0], np.zeros(4), np.zeros(4), guess="reference")  # no assembly there
    assert e.value.code == sp.Error.not_converged
    with pytest.raises(sp.InputError, match="guess must be"):
        mech.evaluate(np.zeros(4), np.zeros(4), np.zeros(4), guess="nearest")


def test_reference_bad_input_is_an_input_error():
    if not sp.reference_available():
        pytest.skip("this build has no Simbody reference")
    from swashplate import reference

    mech = reference.SimbodyMechanism()
    with pytest.raises(sp.InputError, match=r"row 1: non-finite input: qd \(theta_t\)") as e:
        mech.evaluate(np.zeros((2, 4)), [[0, 0, 0, 0], [0, 0, 0, np.inf]], np.zeros(4))
    assert e.value.code == sp.Error.non_finite_input and e.value.index == 8
    bad = sp.Params()
    bad.geometry.l_BC = -1.0
    with pytest.raises(sp.ParamsError, match="l_BC"):
        reference.SimbodyMechanism(bad)
