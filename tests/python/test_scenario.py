"""Scenario: the paper's example, settable fields, sampled derivatives, the
blade-moment law on n_b blades, undriven servos that follow the plate."""

import copy

import numpy as np
import pytest

import swashplate as sp
from conftest import d4, gentle_scenario


def test_paper_scenario_fields():
    sc = sp.Scenario.paper()
    assert (sc.t_begin, sc.t_end, sc.dt) == (0.0, 2.0, 1e-3)
    assert sc.samples() == 2001 and sc.check() == ""
    assert sc.rotor_speed == pytest.approx(5 * np.pi)  # 150 rpm
    assert sc.moment_amplitude == 0.6 and sc.moment_frequency == pytest.approx(np.pi)
    terms = [[(w.amplitude, w.w1, w.p1, w.w2, w.p2) for w in s.terms] for s in sc.servos]
    assert terms == [[(0.4, 13, 0, 12, 0)], [(0.5, 15, 0, 11, 0)], [(0.3, 7, 0, 0, 0)]]
    np.testing.assert_allclose(sc.times(), np.linspace(0, 2, 2001), atol=1e-15)
    assert sc.time(1000) == pytest.approx(1.0)
    assert "3 driven servos" in repr(sc)


def test_paper_motion_and_loads_as_printed():
    sc = sp.Scenario.paper()
    t = np.linspace(0, 2, 77)
    s = sc.sample(t)
    assert s["phi"].shape == (77, 3) and s["moments"].shape == (77, 2) and s["azimuth"].shape == (77,)
    np.testing.assert_allclose(s["phi"][:, 0], 0.4 * np.sin(13 * t) * np.cos(12 * t), atol=1e-16)
    np.testing.assert_allclose(s["phi"][:, 1], 0.5 * np.sin(15 * t) * np.cos(11 * t), atol=1e-16)
    np.testing.assert_allclose(s["phi"][:, 2], 0.3 * np.sin(7 * t), atol=1e-16)
    np.testing.assert_allclose(s["azimuth"], 5 * np.pi * t, atol=1e-14)
    np.testing.assert_array_equal(s["azimuth_rate"], 5 * np.pi)
    np.testing.assert_array_equal(s["azimuth_accel"], 0)
    np.testing.assert_allclose(s["moments"][:, 0], 0.6 * np.sin(np.pi * t) * np.cos(np.pi * t), atol=1e-16)
    np.testing.assert_allclose(s["moments"][:, 1], 0.6 * np.sin(np.pi * t - np.pi) * np.cos(np.pi * t), atol=1e-16)


def test_blade_moments_on_n_blades():
    # M_bk = A_m sin(nu t - 2 pi (k - 1) / n_b) cos(nu t)
    sc = sp.Scenario.paper()
    t = np.linspace(0, 2, 31)
    for name in ("h3-135", "h3-90", "h4-90"):
        m = sp.Model(sp.Params.template(name))
        mb = gentle_scenario().sample(t, model=m)["moments"]
        assert mb.shape == (31, m.blades)
        k = np.arange(m.blades)
        want = 0.6 * np.sin(np.pi * t[:, None] - 2 * np.pi * k / m.blades) * np.cos(np.pi * t[:, None])
        np.testing.assert_allclose(mb, want, rtol=0, atol=4e-16)
    assert sc.sample(0.3)["moments"].shape == (2,)


def test_sampled_rates_are_the_derivatives():
    sc = sp.Scenario.paper()
    t = np.linspace(0.1, 1.9, 19)
    s = sc.sample(t)
    np.testing.assert_allclose(s["phi_dot"], d4(lambda x: sc.sample(x)["phi"], t, 1e-4), atol=1e-8)
    np.testing.assert_allclose(s["phi_ddot"], d4(lambda x: sc.sample(x)["phi_dot"], t, 1e-4), atol=1e-6)


def test_an_undriven_fourth_servo_follows_the_plate():
    # the paper's three trajectories on a 4-servo plate: servo 4 takes the
    # angle, rate and acceleration of the pose servos 1-3 set (no binding)
    m = sp.Model(sp.Params.template("h4-90"))
    sc = gentle_scenario()
    assert len(sc.servos) == 3
    t = np.linspace(0.1, 1.9, 19)
    s = sc.sample(t, model=m)
    assert s["phi"].shape == (19, 4)
    three = sp.Scenario.paper().sample(t)  # the driven servos as printed (halved)
    np.testing.assert_allclose(s["phi"][:, :3], 0.5 * three["phi"], rtol=0, atol=1e-16)
    pose, bind = sp.direct_kinematics(s["phi"], model=m, return_binding=True)
    assert bind.max() < 1e-15
    np.testing.assert_allclose(s["phi_dot"], d4(lambda x: sc.sample(x, model=m)["phi"], t, 1e-4), atol=1e-8)
    np.testing.assert_allclose(s["phi_ddot"], d4(lambda x: sc.sample(x, model=m)["phi_dot"], t, 1e-4), atol=1e-6)
    # four driven servos on a 3-servo plate are a mistake
    four = sp.Scenario.paper()
    four.servos = four.servos + [sp.ServoTrajectory()]
    assert len(four.servos) == 4
    with pytest.raises(sp.InputError, match="the scenario drives 4 servos, the mechanism has 3"):
        four.sample(0.1)
    with pytest.raises(sp.InputError, match="drives 4 servos"):
        sp.simulate(four)
    assert four.sample(0.1, model=m)["phi"].shape == (4,)


def test_fields_are_settable_and_copies_independent():
    sc = sp.Scenario.paper()
    sc.t_end, sc.dt = 0.5, 0.01
    assert sc.samples() == 51
    sc.rotor_speed = 10.0
    sc.rotor_phase = 0.2
    sc.moment_amplitude = 0.0
    sc.servos[0].offset = 0.05
    sc.servos[0].terms[0].amplitude = 0.1
    sc.servos[2].terms = [sp.WaveTerm(0.1, 3.0), sp.WaveTerm(amplitude=0.05, w1=5.0, p1=0.0, w2=2.0, p2=0.3)]
    s = sc.sample(0.3)
    assert s["phi"][0] == pytest.approx(0.05 + 0.1 * np.sin(13 * 0.3) * np.cos(12 * 0.3))
    assert s["phi"][2] == pytest.approx(0.1 * np.sin(0.9) + 0.05 * np.sin(1.5) * np.cos(0.6 + 0.3))
    assert s["azimuth"] == pytest.approx(0.2 + 3.0) and isinstance(s["azimuth"], float)
    np.testing.assert_array_equal(s["moments"], 0)
    c = copy.deepcopy(sc)
    c.servos[0].offset = 1.0
    c.dt = 1.0
    assert sc.servos[0].offset == 0.05 and sc.dt == 0.01
    assert len(sp.Scenario().servos) == 3 and len(sp.Scenario().servos[0].terms) == 0  # Scenario() moves nothing
    with pytest.raises(sp.InputError, match="servos needs 1 to 4 items"):
        sc.servos = []
    bad = sp.Scenario()
    bad.t_end = -1
    assert bad.check() == "the end time is before the start time" and bad.samples() == 0


def test_simulate_defaults_to_the_paper_example():
    sc = sp.Scenario.paper()
    sc.t_end = 0.2
    r = sp.simulate(sc)
    assert r["t"].shape == (201,) and r["tau"].shape == (201, 3) and r["tau_t"].shape == (201,)
    assert r["phi"].shape == (201, 3) and r["moments"].shape == (201, 2) and r["azimuth"].shape == (201,)
    assert set(r["parts"]) == set(sp.PARTS) == set(r["inertia"]) == set(r["gravity"])
    full = sp.simulate()
    assert full["t"].shape == (2001,)
    np.testing.assert_array_equal(full["tau"][:201], r["tau"])


def test_simulate_any_mechanism():
    for name in ("h3-90", "h4-45"):
        m = sp.Model(sp.Params.template(name))
        sc = gentle_scenario(dt=0.02)
        r = sp.simulate(sc, model=m)
        assert r["tau"].shape == (101, m.servo_count) and r["theta_b"].shape == (101, m.blades)
        assert r["moments"].shape == (101, m.blades)
        np.testing.assert_array_equal(r["phi"][:, :3], sc.sample(r["t"], model=m)["phi"][:, :3])
        assert np.abs(r["motion"]["binding"]).max() < 1e-13
