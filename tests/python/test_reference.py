"""The Simbody reference from Python (skipped when the build has none): the
library's exact model against an independent multibody model, on Table 1 and
on every template."""

import numpy as np
import pytest

import swashplate as sp
from conftest import TEMPLATES, gentle_scenario, random_states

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


@pytest.mark.parametrize("name", TEMPLATES[1:])
def test_reference_agrees_on_every_template(name):
    # the pose, the pitches, the shaft torque and J^T tau (the reference's
    # pose_force, the negative of ours); the torques themselves for 3 servos
    p = sp.Params.template(name)
    sc = gentle_scenario(dt=0.01)  # the reference assembles each sample from the previous one
    ref = reference.simulate(sc, params=p)
    ours = sp.simulate(sc, model=p)
    np.testing.assert_allclose(ref["pose"], ours["pose"], atol=1e-12)
    np.testing.assert_allclose(ref["theta_b"], ours["theta_b"], atol=1e-12)
    np.testing.assert_allclose(ref["phi"], ours["phi"], atol=1e-12)
    np.testing.assert_allclose(ref["pose_force"], -ours["pose_force"], rtol=0,
                               atol=1e-9 * np.abs(ours["pose_force"]).max())
    np.testing.assert_allclose(ref["tau_t"], ours["tau_t"], rtol=0, atol=1e-9 * np.abs(ours["tau_t"]).max())
    if sp.Model(p).servo_count == 3:
        np.testing.assert_allclose(ref["tau"], ours["tau"], rtol=0, atol=1e-9 * np.abs(ours["tau"]).max())
    else:
        np.testing.assert_array_equal(ref["tau"][:, 3], 0)  # servos 1-3 carry the load there
        assert np.abs(ref["binding"]).max() < 1e-13


def test_reference_agrees_at_random_states(rng):
    s = random_states(rng, 10)
    mb = rng.uniform(-0.6, 0.6, (10, 2))
    mech = reference.SimbodyMechanism()
    assert (mech.servo_count, mech.blades) == (3, 2)
    for k in range(10):
        q = np.append(s["phi"][k], s["azimuth"][k])
        qd = np.append(s["phi_dot"][k], s["azimuth_rate"][k])
        qdd = np.append(s["phi_ddot"][k], s["azimuth_accel"][k])
        r = mech.evaluate(q, qd, qdd, mb[k], guess="reference")
        ours = sp.inverse_dynamics(**{key: v[k] for key, v in s.items()}, moments=mb[k])
        np.testing.assert_allclose(r["pose"], ours["motion"]["pose"], atol=1e-12)
        np.testing.assert_allclose(r["tau"], ours["tau"], rtol=0, atol=1e-9 * np.abs(ours["tau"]).max())
        assert isinstance(r["tau_t"], float)


def test_reference_gravity_torque_and_energies():
    mech = reference.SimbodyMechanism(sp.Params.table1())
    z = np.zeros(4)
    r = mech.evaluate(z, z, z)
    np.testing.assert_allclose(r["tau"], sp.inverse_dynamics(z[:3], z[:3], z[:3], 0.0, 0.0)["tau"], atol=1e-15)
    assert mech.kinetic_energy() == 0
    coms = mech.body_coms()
    assert all(isinstance(n, str) and c.shape == (3,) for n, _, c in coms)
    assert mech.potential_energy() == pytest.approx(sum(m * 9.81 * c[1] for _, m, c in coms))
    np.testing.assert_allclose(mech.reference_servo_angles(), sp.Model().phi_ref, atol=1e-12)
    mech.reset()
    mech.set_assembly_accuracy(1e-12)


def test_reference_failure_is_a_kinematics_error():
    mech = reference.SimbodyMechanism()
    with pytest.raises(sp.KinematicsError, match="Simbody reference") as e:
        mech.evaluate([1e6, 0, 0, 0], np.zeros(4), np.zeros(4), guess="reference")  # no assembly there
    assert e.value.code == sp.Error.not_converged
    with pytest.raises(sp.InputError, match="guess must be"):
        mech.evaluate(np.zeros(4), np.zeros(4), np.zeros(4), guess="nearest")


def test_reference_bad_input_is_an_input_error():
    mech = reference.SimbodyMechanism()
    with pytest.raises(sp.InputError, match=r"^row 1: non-finite input: qd \(theta_t\)$") as e:
        mech.evaluate(np.zeros((2, 4)), [[0, 0, 0, 0], [0, 0, 0, np.inf]], np.zeros(4))
    assert e.value.code == sp.Error.non_finite_input and e.value.index == 8
    with pytest.raises(sp.InputError, match=r"non-finite input: moments \(blade 2\)$"):
        mech.evaluate(np.zeros(4), np.zeros(4), np.zeros(4), [0, np.nan])
    bad = sp.Params()
    bad.servos[1].rod = -1.0
    with pytest.raises(sp.ParamsError, match=r"servo\[2\]\.rod"):
        reference.SimbodyMechanism(bad)


def test_reference_takes_a_parameter_file(tmp_path):
    """SimbodyMechanism(path) and simulate(params=path) are the file's
    mechanism, as SimbodyMechanism(Params) (the same numbers, bit for bit)."""
    p = sp.Params.template("h4-90")
    path = tmp_path / "h4.toml"
    path.write_text(p.to_toml())
    a, b = reference.SimbodyMechanism(path), reference.SimbodyMechanism(p)
    assert a.servo_count == 4
    z = np.zeros(5)
    for k, v in a.evaluate(z, z, z).items():
        np.testing.assert_array_equal(v, b.evaluate(z, z, z)[k], err_msg=k)
    sc = sp.Scenario.paper()
    sc.t_end = 0.01
    ra, rb = reference.simulate(sc, params=str(path)), reference.simulate(sc, params=p)
    np.testing.assert_array_equal(ra["tau"], rb["tau"])
    (tmp_path / "typo.toml").write_text(p.to_toml(comments=False).replace("rod =", "rdo =", 1))
    with pytest.raises(sp.ParamsError, match=r"typo\.toml:\d+:1: servo\[1\]\.rdo: unknown key"):
        reference.SimbodyMechanism(tmp_path / "typo.toml")
