"""Scenario: the paper's example, settable fields, sampled derivatives."""

import copy

import numpy as np
import pytest

import swashplate as sp
from conftest import d4


def test_paper_scenario_fields():
    sc = sp.Scenario.paper()
    assert (sc.t_begin, sc.t_end, sc.dt) == (0.0, 2.0, 1e-3)
    assert sc.samples() == 2001 and sc.check() == ""
    assert sc.rotor_speed == pytest.approx(5 * np.pi)  # 150 rpm
    assert sc.moment_amplitude == 0.6 and sc.moment_frequency == pytest.approx(np.pi)
    terms = [[(w.amplitude, w.w1, w.p1, w.w2, w.p2) for w in s.terms] for s in sc.servo]
    assert terms == [[(0.4, 13, 0, 12, 0)], [(0.5, 15, 0, 11, 0)], [(0.3, 7, 0, 0, 0)]]
    np.testing.assert_allclose(sc.times(), np.linspace(0, 2, 2001), atol=1e-15)
    assert sc.time(1000) == pytest.approx(1.0)


def test_paper_motion_and_loads_as_printed():
    sc = sp.Scenario.paper()
    t = np.linspace(0, 2, 77)
    s = sc.sample(t)
    np.testing.assert_allclose(s["q"][:, 0], 0.4 * np.sin(13 * t) * np.cos(12 * t), atol=1e-16)
    np.testing.assert_allclose(s["q"][:, 1], 0.5 * np.sin(15 * t) * np.cos(11 * t), atol=1e-16)
    np.testing.assert_allclose(s["q"][:, 2], 0.3 * np.sin(7 * t), atol=1e-16)
    np.testing.assert_allclose(s["q"][:, 3], 5 * np.pi * t, atol=1e-14)
    np.testing.assert_allclose(s["moments"][:, 0], 0.6 * np.sin(np.pi * t) * np.cos(np.pi * t), atol=1e-16)
    np.testing.assert_allclose(s["moments"][:, 1], 0.6 * np.sin(np.pi * t - np.pi) * np.cos(np.pi * t), atol=1e-16)


def test_sampled_rates_are_the_derivatives():
    sc = sp.Scenario.paper()
    t = np.linspace(0.1, 1.9, 19)
    s = sc.sample(t)
    np.testing.assert_allclose(s["qd"], d4(lambda x: sc.sample(x)["q"], t, 1e-4), atol=1e-8)
    np.testing.assert_allclose(s["qdd"], d4(lambda x: sc.sample(x)["qd"], t, 1e-4), atol=1e-6)


def test_fields_are_settable_and_copies_independent():
    sc = sp.Scenario.paper()
    sc.t_end, sc.dt = 0.5, 0.01
    assert sc.samples() == 51
    sc.rotor_speed = 10.0
    sc.rotor_phase = 0.2
    sc.moment_amplitude = 0.0
    sc.servo[0].offset = 0.05
    sc.servo[0].terms[0].amplitude = 0.1
    sc.servo[2].terms = [sp.WaveTerm(0.1, 3.0), sp.WaveTerm(amplitude=0.05, w1=5.0, p1=0.0, w2=2.0, p2=0.3)]
    s = sc.sample(0.3)
    assert s["q"][0] == pytest.approx(0.05 + 0.1 * np.sin(13 * 0.3) * np.cos(12 * 0.3))
    assert s["q"][2] == pytest.approx(0.1 * np.sin(0.9) + 0.05 * np.sin(1.5) * np.cos(0.6 + 0.3))
    assert s["q"][3] == pytest.approx(0.2 + 3.0)
    np.testing.assert_array_equal(s["moments"], 0)
    c = copy.deepcopy(sc)
    c.servo[0].offset = 1.0
    c.dt = 1.0
    assert sc.servo[0].offset == 0.05 and sc.dt == 0.01
    assert len(sp.Scenario().servo[0].terms) == 0  # Scenario() moves nothing
    bad = sp.Scenario()
    bad.t_end = -1
    assert bad.check() == "the end time is before the start time" and bad.samples() == 0


def test_simulate_defaults_to_the_paper_example():
    sc = sp.Scenario.paper()
    sc.t_end = 0.2
    r = sp.simulate(sc)
    assert r["t"].shape == (201,) and r["tau"].shape == (201, 3) and r["tau_t"].shape == (201,)
    assert r["q"].shape == (201, 4) and r["moments"].shape == (201, 2)
    assert set(r["parts"]) == set(sp.PARTS) == set(r["inertia"]) == set(r["gravity"])
    full = sp.simulate()
    assert full["t"].shape == (2001,)
    np.testing.assert_array_equal(full["tau"][:201], r["tau"])
