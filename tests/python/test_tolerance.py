"""tolerance(), calibrate() and stack_uncertainty() of the Python package
(docs/calibration.md): shapes and consistency of the tolerance report, a
calibration of a batch of readings generated with the package's own
kinematics (mix, direct kinematics, blade pitch) on a mechanism whose rods and
neutrals are off, and a stack's uncertainty against swash stack-fit's JSON."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import swashplate as sp

DEG = math.pi / 180
SMALL = {"collective_steps": 2, "cyclic_steps": 2, "directions": 3, "azimuths": 4}


def test_tolerance_report_is_consistent():
    r = sp.tolerance({"rod": "0.05 mm", "arm_angle": "0.5 tooth"}, samples=200, envelope=SMALL,
                     model=sp.Params.template("h3-120"))
    n = len(r["keys"])
    assert r["sensitivity"].shape == (len(r["rss"]), n)
    assert r["servo_sensitivity"].shape == (len(r["commands"]), 3, n)
    # The overrides took: every rod at 0.05 mm, every neutral at half a 25T tooth.
    for k, t in zip(r["keys"], r["tolerance"]):
        if k.endswith(".rod"):
            assert t == pytest.approx(5e-5, rel=1e-15)
        if k.endswith(".arm_angle"):
            assert t == pytest.approx(0.5 * 2 * math.pi / 25, rel=1e-15)
    # The RSS at each point from the sensitivities and sigma = t / sqrt(3).
    sigma = r["tolerance"] / math.sqrt(3)
    assert np.allclose(np.sqrt((r["sensitivity"] ** 2 * sigma ** 2).sum(axis=1)), r["rss"], rtol=1e-12)
    assert r["rss_max"] == pytest.approx(r["rss"].max())
    assert r["ranking"][0] == r["keys"][int(np.argmax(r["contribution"]))]
    with pytest.raises(sp.InputError):
        sp.tolerance({"servo[9].rod": 1e-4}, samples=0, envelope=SMALL)
    with pytest.raises(sp.InputError):
        sp.tolerance({"rod": "1 deg"}, samples=0, envelope=SMALL)


def readings(model, rng, n, gauge):
    th0 = rng.uniform(-8, 8, n) * DEG
    a, psi = rng.uniform(0, 6, n) * DEG, rng.uniform(-math.pi, math.pi, n)
    phi = sp.mix(th0, th0 + a * np.cos(psi), th0 + a * np.sin(psi), model=sp.Params.template("table1"))
    azimuth = rng.choice([0, math.pi / 2, math.pi, 3 * math.pi / 2], n)
    pose = sp.direct_kinematics(phi, model=model)
    pitch = sp.blade_pitch(pose, azimuth, model=model)[:, 0] + gauge + rng.normal(0, 0.05 * DEG, n)
    return phi, azimuth, pitch


def test_calibrate_a_batch_of_readings():
    nominal = sp.Params.template("table1")
    keys = [q["key"] for q in sp.measured_quantities(model=nominal)]
    assert "servo[1].rod" in keys and "rotor.blade.link" in keys
    # The truth: servo 2's rod 0.3 mm long, servo 3's arm 2 deg off, the gauge 0.1 deg off.
    truth = sp.Params.template("table1")
    truth.servos[1].rod += 3e-4
    s = truth.servos[2]
    c, si = math.cos(2 * DEG), math.sin(2 * DEG)
    ax, arm = np.array(s.axis), np.array(s.arm)
    s.arm = list(arm * c + np.cross(ax, arm) * si + ax * ax.dot(arm) * (1 - c))
    rng = np.random.default_rng(3)
    phi, azimuth, pitch = readings(truth, rng, 40, 0.1 * DEG)
    r = sp.calibrate(phi, pitch, theta_t=azimuth, fit=["rod", "arm_angle"], noise=0.05 * DEG, model=nominal)
    # A rod's length and its arm's neutral both move the arm's ball up and down:
    # the readings see their combination only, and say so.
    for i in (1, 2, 3):
        assert any({f"servo[{i}].rod", f"servo[{i}].arm_angle"} <= set(g) for g in r["indistinguishable"]), r["indistinguishable"]
    est = dict(zip(r["keys"], zip(r["delta"], r["sd"])))
    # servo 3's 2 deg is far beyond what its rod's tolerance could explain.
    d, sd = est["servo[3].arm_angle"]
    assert abs(d - 2 * DEG) < 4 * sd + 0.2 * DEG
    assert abs(r["gauge_offset"] - 0.1 * DEG) < 4 * r["gauge_sd"]
    assert not r["outlier"].any()
    assert r["rms"] < 0.08 * DEG
    # The calibrated description predicts new readings to the noise.
    assert isinstance(r["calibrated"], sp.Params)
    phi2, az2, pitch2 = readings(truth, rng, 20, 0.1 * DEG)
    pred = sp.blade_pitch(sp.direct_kinematics(phi2, model=r["calibrated"]), az2, model=r["calibrated"])[:, 0]
    assert np.sqrt(np.mean((pitch2 - pred - r["gauge_offset"]) ** 2)) < 0.1 * DEG
    with pytest.raises(sp.InputError):
        sp.calibrate(phi[:, :2], pitch, model=nominal)


def test_stack_uncertainty_is_the_command_lines():
    """stack_uncertainty() reports what swash stack-fit --uncertainty reports, for the best settings and for
    the stack's defaults (each held fixed, the blade pitch at its own servo angles), and its RSS is the
    sensitivities' with sigma = t / sqrt(3) at every point."""
    grid = {"collective_steps": 3, "cyclic_steps": 2, "directions": 4}
    r = sp.stack_uncertainty("ardupilot", samples=50, seed=3, grid=grid, max_iterations=10,
                             model=sp.Params.template("h3-120"))
    out = subprocess.run([os.environ["SWASHPLATE_SWASH"], "stack-fit", "--stack", "ardupilot", "--template", "h3-120",
                          "--uncertainty", "--samples", "50", "--seed", "3", "--collective-steps", "3",
                          "--cyclic-steps", "2", "--directions", "4", "--max-iterations", "10"],
                         capture_output=True, text=True, check=True).stdout
    cli = json.loads(out)
    u = cli["uncertainty"]
    assert r["stack"] == "ardupilot" and r["variant"] == cli["fit"]["variant"]
    assert r["commands"].shape == (cli["grid"]["rows"], 3)
    for name, j, fit in (("best", u, cli["best"]), ("defaults", u["defaults"], cli["defaults"])):
        x = r[name]
        for k in ("points", "unreachable", "worst_case", "rss_2sigma", "samples", "failed", "mc_2sigma", "error_max",
                  "bound", "exact_mixer_servo_2sigma"):
            assert x[k] == j[k], (name, k)
        assert x["error_max"] == fit["error_max"]
        assert x["dominant"] == [d["key"] for d in j["dominant"]]
        sigma = x["tolerance"] / math.sqrt(3)
        assert np.allclose(np.sqrt((x["sensitivity"] ** 2 * sigma ** 2).sum(axis=1)), x["rss"], rtol=1e-12)
        assert 2 * x["rss"].max() == pytest.approx(x["rss_2sigma"], rel=1e-15)
        assert x["bound"] == pytest.approx(x["error_max"] + max(x["rss_2sigma"], x["mc_2sigma"]), rel=1e-15)
        assert len(x["rss"]) == x["points"] == 12 * cli["grid"]["rows"]
    # The two settings put the servos elsewhere: their uncertainties differ.
    assert r["defaults"]["rss_2sigma"] != r["best"]["rss_2sigma"]
    with pytest.raises(sp.InputError, match="stack"):
        sp.stack_uncertainty("betaflight")
    with pytest.raises(sp.InputError, match="grid"):
        sp.stack_uncertainty("ardupilot", grid={"rows": 3})
    with pytest.raises(sp.InputError, match="calibration"):
        sp.stack_uncertainty("ardupilot", calibration={"us_per_rad": 0.0})
