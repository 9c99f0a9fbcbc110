"""The flight API from Python (docs/flight.md, docs/python.md): the limiter,
the linear law, the pitch curve, the cyclic workspace, servo sizing and the
mixer comparison, checked against relations that do not share their
formulas (the mixer and the servo travel, finite differences, numpy's FFT,
inverse_dynamics, a grid enumerated in Python), against the C++ program
tests/analysis/flight_report.cpp and against `swash` (the same library calls
through the CLI's JSON: equal to the last bit), and that the plots of
swashplate.flight_plots are drawn from the bindings alone."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import swashplate as sp
from conftest import TEMPLATES, d4

DEG = math.pi / 180
SWASH = os.environ.get("SWASHPLATE_SWASH")
FLIGHT_REPORT = os.environ.get("SWASHPLATE_FLIGHT_REPORT")
LAWS = ("exact", "linear", "linear_arm", "linear_arm_horn")


def swash(*args):
    if not SWASH or not os.path.exists(SWASH):
        pytest.skip("SWASHPLATE_SWASH does not name a built swash (ctest sets it)")
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.fixture(scope="module")
def report():
    """The numbers of tests/analysis/flight_report.cpp (direct C++ calls)."""
    if not FLIGHT_REPORT or not os.path.exists(FLIGHT_REPORT):
        pytest.skip("SWASHPLATE_FLIGHT_REPORT does not name a built flight_report (ctest sets it)")
    p = subprocess.run([FLIGHT_REPORT], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


SMALL_WS = dict(collective_steps=3, directions=12)
SMALL_CMP = dict(collective_steps=3, cyclic_steps=4, directions=6)


# ---------------------------------------------------------------- options

def test_option_defaults_are_the_librarys():
    """The defaults come from the default-constructed C++ structs: the grid
    the CLI prints with its default flags (its own copies of them)."""
    w, c = sp.WorkspaceOptions(), sp.CompareOptions()
    g = sp.SizingGrid()
    assert (w.collective_max, w.collective_steps, w.directions) == (12 * DEG, 9, 72)
    assert (w.search_max, w.scan_step, w.tolerance, w.closure) == (90 * DEG, 0.25 * DEG, 1e-10, "exact")
    assert (c.collective_max, c.collective_steps, c.cyclic_max, c.cyclic_steps, c.directions) == (
        12 * DEG, 9, 10 * DEG, 11, 24)
    assert (g.rpm_min, g.rpm_max, g.rpm_steps, g.azimuths, g.blade_moment_max, g.threads) == (1000, 2000, 3, 24, 0.6, 2)
    assert (g.closure, g.distribution) == ("exact", "minimum_norm")
    o = sp.WorkspaceOptions(directions=36, closure="paper")
    assert o.directions == 36 and o.closure == "paper" and o.collective_steps == 9
    assert "directions=36" in repr(o) and o.copy().directions == 36
    with pytest.raises(sp.InputError, match="closure must be"):
        sp.CompareOptions(closure="planar")
    with pytest.raises(sp.InputError, match="distribution must be 'minimum_norm' or 'first_three'"):
        sp.SizingGrid(distribution="equal")
    with pytest.raises(TypeError):
        sp.SizingGrid(0.1)  # keywords only


def test_option_defaults_match_the_cli():
    ws = swash("workspace", "--collective-steps", "1", "--directions", "4")["grid"]
    o = sp.WorkspaceOptions()
    assert ws["collective_max"] == o.collective_max and ws["search_max"] == o.search_max
    assert ws["scan_step"] == o.scan_step and ws["tolerance"] == o.tolerance
    sl = swash("servo-loads", "--collective-steps", "1", "--cyclic-steps", "1", "--rpm-steps", "1", "--azimuths",
               "1", "--moment-steps", "1")["grid"]
    g = sp.SizingGrid()
    for k in ("collective_max", "cyclic_max", "rpm_min", "rpm_max", "blade_moment_max", "directions", "threads"):
        assert sl[k] == getattr(g, k), k


# ---------------------------------------------------------------- limiter

def test_command_feasible_is_the_mixer_inside_the_travel(rng):
    cmds = np.column_stack([rng.uniform(-0.5, 0.5, 400), rng.uniform(-0.7, 0.7, 400), rng.uniform(-0.7, 0.7, 400)])
    d = sp.command_feasible(cmds, details=True)
    assert d["feasible"].dtype == bool and d["phi"].shape == (400, 3)
    np.testing.assert_array_equal(d["feasible"], sp.command_feasible(cmds))
    phi, ok = sp.mix(cmds, errors="mask")  # servo_travel_exceeded counts as a failure of mix
    m = sp.Model()
    strictly_inside = np.all((phi > m.servo_min) & (phi < m.servo_max), axis=1)
    np.testing.assert_array_equal(d["feasible"], ok & strictly_inside)
    assert 50 < d["feasible"].sum() < 350  # both kinds are there
    np.testing.assert_array_equal(d["constraint"][d["feasible"]], "none")
    bad = ~d["feasible"]
    assert set(d["constraint"][bad]) <= {"servo_min", "servo_max", "lower_rod", "upper_rod"}
    servo = np.isin(d["constraint"], ["servo_min", "servo_max"])
    assert np.all((d["index"][servo] >= 1) & (d["index"][servo] <= 3))
    # a single command gives Python scalars; three broadcast arrays work as one (..., 3)
    one = sp.command_feasible(0.1, 0.2, 0.1, details=True)
    assert one["feasible"] is True and one["constraint"] == "none" and one["index"] == 0
    np.testing.assert_array_equal(sp.command_feasible(cmds[:, 0], cmds[:, 1], cmds[:, 2]), d["feasible"])


def test_limit_command_returns_the_boundary(rng):
    cmds = np.column_stack([rng.uniform(-0.3, 0.3, 60), rng.uniform(-1.5, 1.5, 60), rng.uniform(-1.5, 1.5, 60)])
    r = sp.limit_command(cmds)
    assert np.all(sp.command_feasible(r["command"]))
    np.testing.assert_allclose(r["servo"], sp.mix(r["command"]), rtol=0, atol=1e-15)
    inside = sp.command_feasible(cmds)
    np.testing.assert_array_equal(r["limited"], ~inside)
    np.testing.assert_array_equal(r["command"][inside], cmds[inside])  # unchanged inside
    # a limited cyclic lies on the boundary: a little further along its ray is infeasible
    t = r["command"]
    scaled = r["limited"] & ~r["collective_clamped"] & (r["cyclic_scale"] < 1)
    assert scaled.sum() > 10
    c0 = t[:, :1]
    beyond = c0 + (t - c0) * (1 + 1e-9 / np.maximum(r["cyclic_scale"], 1e-300))[:, None]
    beyond[:, 0] = t[:, 0]
    assert not np.any(sp.command_feasible(beyond[scaled]))
    # the cyclic was scaled along its ray: its direction is kept
    cin, cout = cmds[scaled, 1:] - cmds[scaled, :1], t[scaled, 1:] - t[scaled, :1]
    np.testing.assert_allclose(cout, cin * r["cyclic_scale"][scaled, None], rtol=0, atol=1e-14)
    assert set(r["constraint"][scaled]) <= {"servo_min", "servo_max", "lower_rod", "upper_rod"}
    with pytest.raises(sp.InputError, match="iterations"):
        sp.limit_command(cmds[0], iterations=0)
    with pytest.raises(sp.InputError, match="non-finite input: az0"):
        sp.limit_command([0, np.nan, 0])


# ---------------------------------------------------------------- linear law

def test_linearize_is_the_derivative_of_the_mixer():
    about = np.array([0.05, 0.08, 0.02])
    np.testing.assert_allclose(sp.design_command(), 0, atol=1e-15)
    for at in (None, about):
        law = sp.linearize(about=at)
        c = sp.design_command() if at is None else about  # Table 1's is 0 (to 1e-16)
        np.testing.assert_allclose(law.phi_about, sp.mix(c), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(law.about, c)
        h = 1e-4
        for j in range(3):
            e = np.eye(3)[j]
            fd = d4(lambda s: sp.mix(c + s * e), 0.0, h)
            np.testing.assert_allclose(law.k[:, j], fd, rtol=0, atol=1e-9)
        f = law.flight_coefficients
        np.testing.assert_allclose(f[:, 0], law.k.sum(axis=1), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(f[:, 1:], law.k[:, 1:])
    np.testing.assert_allclose(sp.linearize().arm, 0.025, rtol=1e-15)  # Table 1's rockers
    assert sp.linearize(closure="paper").closure == "paper" and sp.linearize().servo_count == 3


def test_linear_mix_is_the_law(rng):
    law = sp.linearize()
    cmds = rng.uniform(-0.15, 0.15, (50, 3))
    np.testing.assert_allclose(sp.linear_mix(law, cmds), cmds @ law.k.T, rtol=0, atol=1e-15)
    # arm correction at neutral: phi = asin(phi_lin); with the horns: asin(k sin(c))
    np.testing.assert_allclose(sp.linear_mix(law, cmds, arm="asin"), np.arcsin(cmds @ law.k.T), rtol=0, atol=1e-15)
    np.testing.assert_allclose(sp.linear_mix(law, cmds, arm="asin_sin"), np.arcsin(np.sin(cmds) @ law.k.T),
                               rtol=0, atol=1e-15)
    # an arm ball beyond the arm
    with pytest.raises(sp.KinematicsError) as e:
        sp.linear_mix(law, [0.9, 0.9, 0.9], arm="asin")
    assert e.value.code == sp.Error.lower_rod_unreachable
    with pytest.raises(sp.InputError, match="arm must be"):
        sp.linear_mix(law, cmds, arm="sine")


# ---------------------------------------------------------------- pitch curve

def test_pitch_curve_is_blade_pitch_over_a_revolution():
    cmd = [10 * DEG, 10 * DEG + 8 * DEG * math.cos(math.pi / 6), 10 * DEG + 8 * DEG * math.sin(math.pi / 6)]
    r = sp.pitch_curve(cmd, samples=72)
    psi = 2 * np.pi * np.arange(72) / 72
    np.testing.assert_array_equal(r["azimuth"], psi)
    theta = sp.blade_pitch(sp.plate_pose(cmd), psi)
    assert r["theta_b"].shape == (72, 2)
    np.testing.assert_allclose(r["theta_b"], theta, rtol=0, atol=1e-15)
    # the Fourier series from numpy's FFT
    F = np.fft.rfft(r["theta_b"][:, 0]) / 72
    assert r["harmonics"] == 16 and r["amplitude"].shape == (17,)
    assert r["collective"] == pytest.approx(F[0].real, abs=1e-15)
    assert r["cyclic_cos"] == pytest.approx(2 * F[1].real, abs=1e-15)
    assert r["cyclic_sin"] == pytest.approx(-2 * F[1].imag, abs=1e-15)
    np.testing.assert_allclose(r["amplitude"][1:], 2 * np.abs(F[1:17]), rtol=0, atol=1e-15)
    assert r["higher_rms"] == pytest.approx(math.sqrt(np.sum(r["amplitude"][2:] ** 2) / 2), abs=1e-16)
    assert (r["min"], r["max"]) == (r["theta_b"][:, 0].min(), r["theta_b"][:, 0].max())
    # a pose directly, and the paper closure
    x = sp.plate_pose(cmd)
    np.testing.assert_array_equal(sp.pitch_curve(pose=x)["theta_b"], r["theta_b"])
    np.testing.assert_allclose(sp.pitch_curve(pose=x, closure="paper")["theta_b"],
                               sp.blade_pitch(x, psi, closure="paper"), rtol=0, atol=1e-15)
    with pytest.raises(sp.InputError, match="not both"):
        sp.pitch_curve(cmd, pose=x)
    with pytest.raises(sp.InputError, match="samples"):
        sp.pitch_curve(cmd, samples=3)


def test_pitch_curve_matches_flight_report(report):
    cmd = [10 * DEG, 10 * DEG + 8 * DEG * math.cos(math.pi / 6), 10 * DEG + 8 * DEG * math.sin(math.pi / 6)]
    r = sp.pitch_curve(cmd)
    d = report["pitch_curve"]["delivered_deg"]  # printed with 4-5 decimals
    assert r["collective"] / DEG == pytest.approx(d["collective"], abs=5e-5)
    assert r["cyclic_amplitude"] / DEG == pytest.approx(d["cyclic"], abs=5e-5)
    assert r["cyclic_phase"] / DEG == pytest.approx(d["phase"], abs=5e-5)
    assert r["amplitude"][2] / DEG == pytest.approx(d["h2"], abs=5e-6)
    assert r["higher_rms"] / DEG == pytest.approx(d["higher_rms"], abs=5e-6)


def test_pitch_curve_matches_swash():
    j = swash("pitch-curve", "--collective-deg", "10", "--cyclic-deg", "8", "--direction-deg", "30")
    cmd = [j["input"]["collective"], j["input"]["az0"], j["input"]["az90"]]
    r = sp.pitch_curve(cmd)
    for k in ("collective", "cyclic_cos", "cyclic_sin", "cyclic_amplitude", "cyclic_phase", "higher_rms", "min",
              "max"):
        assert r[k] == j["harmonics"][k], k
    np.testing.assert_array_equal(r["amplitude"], j["harmonics"]["amplitude"])
    np.testing.assert_array_equal(r["theta_b"][:, 0], [s["theta_b"][0] for s in j["samples"]])


# ---------------------------------------------------------------- workspace

def test_cyclic_limit_is_the_edge_of_the_feasible_set():
    o = sp.WorkspaceOptions()
    coll = np.array([-0.1, 0.0, 0.15])[:, None]
    psi = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    r = sp.cyclic_limit(coll, psi, o)
    assert r["max_cyclic"].shape == (3, 8) and r["constraint"].shape == (3, 8)
    a = r["max_cyclic"]
    at = np.stack([np.broadcast_to(coll, a.shape), coll + a * np.cos(psi), coll + a * np.sin(psi)], axis=-1)
    a2 = a + 1e-8  # the tolerance is 1e-10: 1e-8 further is outside
    out = np.stack([np.broadcast_to(coll, a.shape), coll + a2 * np.cos(psi), coll + a2 * np.sin(psi)], axis=-1)
    assert np.all(sp.command_feasible(at)) and not np.any(sp.command_feasible(out))
    # the constraint named is the one the feasibility test names just outside
    np.testing.assert_array_equal(r["constraint"], sp.command_feasible(out, details=True)["constraint"])
    one = sp.cyclic_limit(0.0, 0.5)
    assert one["max_cyclic"] == sp.cyclic_limit([0.0], 0.5)["max_cyclic"][0]
    assert isinstance(one["max_cyclic"], float) and isinstance(one["constraint"], str)
    assert isinstance(one["collective_feasible"], bool) and isinstance(one["index"], int)
    with pytest.raises(sp.InputError):
        sp.cyclic_limit(np.nan, 0.0)


def test_collective_range_and_workspace_are_one_scan():
    o = sp.WorkspaceOptions(**SMALL_WS)
    w = sp.cyclic_workspace(o)
    cr = sp.collective_range(o)
    assert w["collective_range"] == cr
    assert sp.command_feasible([cr["min"] * (1 - 1e-9), cr["min"] * (1 - 1e-9), cr["min"] * (1 - 1e-9)])
    assert not sp.command_feasible([cr["min"] - 1e-8] * 3) and not sp.command_feasible([cr["max"] + 1e-8] * 3)
    rows = w["rows"]
    assert rows["max_cyclic"].shape == (3, 12)
    again = sp.cyclic_limit(rows["collective"], rows["direction"], o)
    for k in rows:
        np.testing.assert_array_equal(again[k], rows[k], err_msg=k)
    zero = sp.cyclic_limit(0.0, w["zero"]["direction"], o)
    np.testing.assert_array_equal(zero["max_cyclic"], w["zero"]["max_cyclic"])
    k = int(np.argmin(w["zero"]["max_cyclic"]))
    assert w["zero_min"]["max_cyclic"] == w["zero"]["max_cyclic"][k]
    assert w["zero_min"]["constraint"] == w["zero"]["constraint"][k]
    np.testing.assert_array_equal(w["servo_travel"], np.column_stack([sp.Model().servo_min, sp.Model().servo_max]))
    assert w["options"].directions == 12


def test_workspace_matches_swash_and_flight_report(report):
    o = sp.WorkspaceOptions(**SMALL_WS)
    w = sp.cyclic_workspace(o)
    j = swash("workspace", "--collective-steps", "3", "--directions", "12")
    assert [r["max_cyclic"] for r in j["rows"]] == w["rows"]["max_cyclic"].ravel().tolist()
    assert [r["constraint"] for r in j["rows"]] == w["rows"]["constraint"].ravel().tolist()
    assert [r["index"] for r in j["rows"]] == w["rows"]["index"].ravel().tolist()
    assert j["collective_range"]["min"] == w["collective_range"]["min"]
    assert j["zero_collective"]["max"]["max_cyclic"] == w["zero_max"]["max_cyclic"]
    # the default grid against the C++ program (printed in degrees, 3 decimals)
    full = sp.cyclic_workspace()
    rw = report["workspace"]
    np.testing.assert_allclose(np.array([full["collective_range"]["min"], full["collective_range"]["max"]]) / DEG,
                               rw["collective_deg"], rtol=0, atol=5e-4)
    z = rw["zero_collective_cyclic_deg"]
    assert full["zero_min"]["max_cyclic"] / DEG == pytest.approx(z["min"], abs=5e-4)
    assert full["zero_max"]["max_cyclic"] / DEG == pytest.approx(z["max"], abs=5e-4)
    assert f"{full['zero_min']['constraint']} {full['zero_min']['index']}" == z["min_limit"]
    assert f"{full['collective_range']['at_min']['constraint']} {full['collective_range']['at_min']['index']}" \
        == rw["collective_limits"][0]


# ---------------------------------------------------------------- servo sizing

def test_sizing_torques_are_inverse_dynamics(rng):
    cmd = rng.uniform(-0.15, 0.15, (20, 3))
    rpm = rng.uniform(1000, 2000, 20)
    az = rng.uniform(0, 2 * np.pi, 20)
    loads = rng.uniform(-0.6, 0.6, (20, 2))
    rate, accel = rng.uniform(-5, 5, (20, 3)), rng.uniform(-500, 500, (20, 3))
    tau = sp.sizing_torques(cmd, rpm, az, loads, rate, accel)
    ref = sp.inverse_dynamics(sp.mix(cmd), rate, accel, az, rpm * 2 * np.pi / 60, 0.0, loads)["tau"]
    np.testing.assert_allclose(tau, ref, rtol=1e-12, atol=1e-15)
    # without loads and servo motion: the defaults are zero
    np.testing.assert_allclose(sp.sizing_torques(cmd, rpm, az),
                               sp.inverse_dynamics(sp.mix(cmd), 0 * rate, 0 * accel, az, rpm * 2 * np.pi / 60)["tau"],
                               rtol=1e-12, atol=1e-15)


def test_size_servos_is_the_worst_over_the_grid():
    """The worst torque of each servo, found again by enumerating the grid in Python."""
    g = sp.SizingGrid(collective_steps=3, cyclic_steps=2, directions=4, rpm_steps=2, azimuths=6, moment_steps=2,
                      threads=1)
    r = sp.size_servos(g)
    coll = np.linspace(-g.collective_max, g.collective_max, g.collective_steps)
    cyc = np.linspace(0, g.cyclic_max, g.cyclic_steps)
    cmds = []
    for t0 in coll:
        for a in cyc:
            for k in range(g.directions if a > 0 else 1):
                psi = 2 * np.pi * k / g.directions
                cmds.append([t0, t0 + a * np.cos(psi), t0 + a * np.sin(psi)])
    cmds = np.array(cmds)
    rpm = np.linspace(g.rpm_min, g.rpm_max, g.rpm_steps)
    az = 2 * np.pi * np.arange(g.azimuths) / g.azimuths
    m = np.linspace(-g.blade_moment_max, g.blade_moment_max, g.moment_steps)
    C, R, A, M1, M2 = np.meshgrid(np.arange(len(cmds)), rpm, az, m, m, indexing="ij")
    tau = sp.sizing_torques(cmds[C.ravel()], R.ravel(), A.ravel(), np.column_stack([M1.ravel(), M2.ravel()]))
    assert r["states"] == tau.shape[0] and r["commands"] == len(cmds) and r["failed"] == 0
    worst = np.abs(tau).max(axis=0)
    np.testing.assert_allclose(np.abs(r["torque"]), worst, rtol=1e-12)
    np.testing.assert_allclose(r["torque_kgcm"], r["torque"] / 0.0980665, rtol=1e-15)
    assert np.all(r["found"]) and r["first_failure"] is None
    # the state reported gives that torque
    s = r["state"]
    again = sp.sizing_torques(s["command"], s["rpm"], s["azimuth"], s["loads"], s["servo_rate"], s["servo_accel"])
    np.testing.assert_allclose(np.diag(again), r["torque"], rtol=1e-12)
    np.testing.assert_allclose(s["phi"], sp.mix(s["command"]), rtol=0, atol=1e-15)


def test_size_servos_matches_swash_and_flight_report(report):
    r = sp.size_servos()
    j = swash("servo-loads")
    assert [s["torque"] for s in j["servos"]] == r["torque"].tolist()
    assert j["counts"]["states"] == r["states"]
    for i, s in enumerate(report["servo_loads"]["servos"]):
        assert r["torque"][i] == pytest.approx(s["torque_Nm"], abs=5e-5)
        assert r["state"]["rpm"][i] == pytest.approx(s["rpm"], abs=0.5)
    assert r["states"] == report["servo_loads"]["states"]
    with pytest.raises(sp.InputError):
        sp.size_servos(sp.SizingGrid(rpm_steps=0))


# ---------------------------------------------------------------- mixer comparison

def test_compare_mixers_rows_are_the_laws():
    o = sp.CompareOptions(**SMALL_CMP)
    c = sp.compare_mixers(o)
    rows = c["rows"]
    assert rows["cyclic"].shape == (3, 4, 6) and rows["command"].shape == (3, 4, 6, 3)
    cmd = rows["command"].reshape(-1, 3)
    law = c["law"]
    np.testing.assert_allclose(law.k, sp.linearize().k, rtol=0, atol=0)
    np.testing.assert_allclose(rows["exact"]["phi"].reshape(-1, 3), sp.mix(cmd), rtol=0, atol=1e-15)
    for name, arm in (("linear", "none"), ("linear_arm", "asin"), ("linear_arm_horn", "asin_sin")):
        np.testing.assert_allclose(rows[name]["phi"].reshape(-1, 3), sp.linear_mix(law, cmd, arm=arm), rtol=0,
                                   atol=1e-15, err_msg=name)
        # the pose each law delivers, and the pitch read back on the exact mechanism
        pose = rows[name]["pose"].reshape(-1, 3)
        np.testing.assert_allclose(pose, sp.direct_kinematics(rows[name]["phi"].reshape(-1, 3)), rtol=0, atol=1e-14)
        b1 = sp.blade_pitch(pose[:, None, :], [0.0, np.pi / 2])[..., 0]
        np.testing.assert_allclose(rows[name]["delivered"].reshape(-1, 3)[:, 1:], b1, rtol=0, atol=1e-14)
        e = rows[name]["delivered"] - rows["command"]
        np.testing.assert_allclose(rows[name]["error"], e, rtol=0, atol=1e-15)
        np.testing.assert_allclose(rows[name]["error_max"], np.abs(e).max(axis=-1), rtol=0, atol=1e-15)
        s = c["summary"][name]
        assert s["error_max"] == rows[name]["error_max"].ravel()[s["row"]] == rows[name]["error_max"].max()
    assert np.all(rows["linear"]["status"] == 0) and np.all(rows["reachable"])
    assert c["plate_drop"]["h_linear"].shape == (4, 2)
    assert np.all(c["plate_drop"]["h_linear"][:, 0] <= c["plate_drop"]["h_linear"][:, 1])


def test_compare_mixers_matches_swash_and_flight_report(report):
    c = sp.compare_mixers(sp.CompareOptions(**SMALL_CMP))
    j = swash("compare-mixers", "--collective-steps", "3", "--cyclic-steps", "4", "--directions", "6", "--rows")
    for law in LAWS:
        assert j["summary"][law]["error_max"] == c["summary"][law]["error_max"], law
        assert j["summary"][law]["worst_row"] == c["summary"][law]["row"], law
        assert [r[law]["error_max"] for r in j["rows"]] == c["rows"][law]["error_max"].ravel().tolist()
        codes = [0 if r[law]["status"] == "ok" else sp.Error.__members__[r[law]["status"]].value for r in j["rows"]]
        assert codes == c["rows"][law]["status"].ravel().tolist()
    assert j["coefficients"]["flight"] == c["law"].flight_coefficients.tolist()
    assert [d["h_linear"] for d in j["plate_drop"]] == c["plate_drop"]["h_linear"].tolist()
    full = sp.compare_mixers()
    rc = report["compare_mixers"]
    np.testing.assert_allclose(full["law"].flight_coefficients, rc["flight_coefficients"], rtol=0, atol=5e-6)
    for law in LAWS[1:]:
        assert full["summary"][law]["error_max"] / DEG == pytest.approx(rc[law]["error_max_deg"], abs=5e-5)
        assert full["summary"][law]["rows"] == rc[law]["rows"]
        w = full["rows"]["command"].reshape(-1, 3)[full["summary"][law]["row"]] / DEG
        np.testing.assert_allclose(w, rc[law]["worst_command_deg"], rtol=0, atol=5e-3)


# ---------------------------------------------------------------- any mechanism

@pytest.mark.parametrize("name", TEMPLATES)
def test_flight_api_on_any_mechanism(rng, name):
    """The flight functions on every template: arrays of n servos and n_b
    blades, the linear law the derivative of the mixer at the design command,
    the limiter's output feasible, the pitch curve every blade's pitch."""
    m = sp.Model(sp.Params.template(name))
    n, nb = m.servo_count, m.blades
    d = sp.design_command(model=m)
    f = sp.command_feasible(d + [0.05, 0.08, 0.02], details=True, model=m)
    assert f["feasible"] and f["phi"].shape == (n,)
    np.testing.assert_array_equal(f["phi"], sp.mix(d + [0.05, 0.08, 0.02], model=m))
    r = sp.limit_command(d + [0.2, 1.2, -0.6], model=m)
    assert r["limited"] and sp.command_feasible(r["command"], model=m) and r["servo"].shape == (n,)
    law = sp.linearize(model=m)
    np.testing.assert_array_equal(law.about, d)
    np.testing.assert_allclose(law.phi_about, m.phi_ref, rtol=0, atol=1e-14)
    assert law.k.shape == (n, 3) and law.arm.shape == (n,) and law.servo_count == n
    for j in range(3):
        fd = d4(lambda e: sp.mix(d + e * np.eye(3)[j], model=m), 0.0, 1e-4)
        np.testing.assert_allclose(law.k[:, j], fd, rtol=0, atol=1e-9)
    np.testing.assert_allclose(sp.linear_mix(law, d), m.phi_ref, rtol=0, atol=1e-14)
    c = sp.pitch_curve(d + [0.1, 0.15, 0.05], samples=36, model=m)
    assert c["theta_b"].shape == (36, nb)
    np.testing.assert_allclose(c["theta_b"], sp.blade_pitch(sp.plate_pose(d + [0.1, 0.15, 0.05], model=m),
                                                            c["azimuth"], model=m), rtol=0, atol=1e-15)
    g = sp.SizingGrid(collective_steps=1, cyclic_steps=2, directions=2, rpm_steps=1, azimuths=3, moment_steps=2)
    z = sp.size_servos(g, model=m)
    assert z["torque"].shape == (n,) and z["state"]["loads"].shape == (n, nb) and z["state"]["phi"].shape == (n, n)
    s = z["state"]
    again = sp.sizing_torques(s["command"], s["rpm"], s["azimuth"], s["loads"], s["servo_rate"], s["servo_accel"],
                              model=m)
    np.testing.assert_allclose(np.diag(again), z["torque"], rtol=1e-12)
    cmp = sp.compare_mixers(sp.CompareOptions(collective_steps=1, cyclic_steps=3, directions=4), model=m)
    np.testing.assert_array_equal(cmp["law"].k, law.k)
    rows = cmp["rows"]
    assert rows["linear"]["phi"].shape == (1, 3, 4, n) and cmp["servo_travel"].shape == (n, 2)
    assert np.abs(rows["exact"]["binding"]).max() < 1e-12
    np.testing.assert_allclose(rows["linear"]["binding"],
                               sp.binding(rows["linear"]["pose"], rows["linear"]["phi"], model=m), rtol=0, atol=1e-15)
    if n == 4:  # the linear law's four angles are not a pose's: the plate binds
        assert cmp["summary"]["linear"]["binding_max"] > 1e-7
    else:
        assert cmp["summary"]["linear"]["binding_max"] < 1e-12


def test_four_servo_sizing_distributions(rng):
    """first_three: servos 1-3 carry the load alone (tau_4 = 0) and still
    balance the pose force (J^T tau = -Q_x, as the least-norm torques do)."""
    m = sp.Model(sp.Params.template("h4-45"))
    cmd = rng.uniform(-0.1, 0.1, (10, 3))
    rpm, az = rng.uniform(1000, 2000, 10), rng.uniform(0, 2 * np.pi, 10)
    loads = rng.uniform(-0.6, 0.6, (10, 2))
    a = sp.sizing_torques(cmd, rpm, az, loads, model=m)
    b = sp.sizing_torques(cmd, rpm, az, loads, distribution="first_three", model=m)
    np.testing.assert_array_equal(b[:, 3], 0)
    phi, pose = sp.mix(cmd, model=m, return_pose=True)
    J = sp.servo_jacobian(pose, phi, model=m)
    r = sp.inverse_dynamics(phi, np.zeros(4), np.zeros(4), az, rpm * 2 * np.pi / 60, 0.0, loads, model=m)
    np.testing.assert_allclose(a, r["tau"], rtol=1e-12, atol=1e-15)
    for tau in (a, b):
        np.testing.assert_allclose(np.einsum("nij,ni->nj", J, tau), -r["pose_force"], rtol=0,
                                   atol=1e-12 * np.abs(r["pose_force"]).max())
    assert np.abs(a - b).max() > 1e-3


# ---------------------------------------------------------------- plots

@pytest.fixture
def no_cli(monkeypatch):
    """Fail any attempt to run a program or to read JSON."""
    def refuse(*a, **k):
        raise AssertionError("the Python API path must not shell out or parse JSON")
    pytest.importorskip("matplotlib")
    import matplotlib.figure  # noqa: F401  (its font cache is JSON, read at import)
    import matplotlib.font_manager  # noqa: F401
    import swashplate.flight_plots as fp
    monkeypatch.setattr(subprocess, "run", refuse)
    monkeypatch.setattr(subprocess, "Popen", refuse)
    monkeypatch.setattr(json, "loads", refuse)
    monkeypatch.setattr(json, "load", refuse)
    return fp


def _drawn(fig, tmp_path, name):
    path = tmp_path / name
    fig.savefig(path, dpi=40)
    data = path.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 5000
    return fig


def test_plots_are_computed_through_the_bindings(no_cli, tmp_path):
    fp = no_cli
    p = sp.Params()
    for s in p.servos:
        s.travel_min, s.travel_max = -0.9, 0.9
    fig = _drawn(fp.workspace(options=sp.WorkspaceOptions(**SMALL_WS), model=p), tmp_path, "ws.png")
    assert len(fig.axes) == 2 and "\u00b151.57" in fig._suptitle.get_text()  # the model's travel, 0.9 rad
    fig = _drawn(fp.compare_mixers(options=sp.CompareOptions(**SMALL_CMP)), tmp_path, "cmp.png")
    assert len(fig.axes) >= 6
    fig = _drawn(fp.pitch_curve(command=[0.17, 0.3, 0.2], samples=36), tmp_path, "pc.png")
    assert len(fig.axes) == 3
    g = sp.SizingGrid(collective_steps=1, cyclic_steps=1, rpm_steps=2, azimuths=4, moment_steps=2)
    fig = _drawn(fp.servo_loads(grid=g), tmp_path, "sl.png")
    assert len(fig.axes) >= 3
    fig = _drawn(fp.servo_loads(sp.size_servos(g)), tmp_path, "sl1.png")  # a result without the breakdown
    assert "worst torque of each servo" in fig.axes[0].get_title()
    fig = _drawn(fp.workspace(sp.cyclic_workspace(sp.WorkspaceOptions(**SMALL_WS))), tmp_path, "ws2.png")


def test_plots_of_any_mechanism_name_it(no_cli, tmp_path):
    fp = no_cli
    h390 = sp.Params.template("h3-90")
    fig = _drawn(fp.pitch_curve(command=[0.1, 0.15, 0.05], samples=36, model=h390), tmp_path, "pc5.png")
    assert "template h3-90" in fig._suptitle.get_text() and "closure exact" in fig._suptitle.get_text()
    assert len([ln for ln in fig.axes[0].get_lines() if "(blade" in ln.get_label()]) == 5
    h445 = sp.Model(sp.Params.template("h4-45"))
    g = sp.SizingGrid(collective_steps=1, cyclic_steps=1, rpm_steps=1, azimuths=2, moment_steps=2)
    fig = _drawn(fp.servo_loads(grid=g, model=h445, breakdown=False), tmp_path, "sl4.png")
    assert "Servo sizing of template h4-45" in fig._suptitle.get_text()
    assert len(fig.axes[0].patches) == 4  # a bar per servo
    p = sp.Params.template("h4-45")
    p.servos[0].rod += 1e-4  # no longer the template: named by its layout
    assert fp.mechanism_text(p) == "4 servos at 45, -45, 135, -135 deg, 2 blades, driver ring"
    assert fp.mechanism_text(None) == "Table 1 (the paper's machine)"
    fig = _drawn(fp.workspace(options=sp.WorkspaceOptions(collective_steps=1, directions=8), model=p), tmp_path,
                 "ws4.png")
    assert "4 servos at 45, -45, 135, -135 deg" in fig._suptitle.get_text()
    # a parameter file's path: a template's description by its name, another by the file, as swash titles it
    (tmp_path / "t.toml").write_text(sp.Params.template("h4-45").to_toml())
    (tmp_path / "p.toml").write_text(p.to_toml())
    assert fp.mechanism_text(tmp_path / "t.toml") == "template h4-45"
    assert fp.mechanism_text(str(tmp_path / "p.toml")) == f"mechanism {tmp_path / 'p.toml'}"
    fig = _drawn(fp.pitch_curve(command=[0.1, 0.15, 0.05], samples=36, model=tmp_path / "p.toml"), tmp_path,
                 "pc6.png")
    assert f"mechanism {tmp_path / 'p.toml'}" in fig._suptitle.get_text()


def test_plots_of_the_cli_json_are_the_same_results(tmp_path):
    """swash --plot passes its JSON: it becomes the bindings' result, equal to
    what the bindings compute."""
    pytest.importorskip("matplotlib")
    import swashplate.flight_plots as fp

    j = swash("workspace", "--collective-steps", "3", "--directions", "12")
    mine = sp.cyclic_workspace(sp.WorkspaceOptions(**SMALL_WS))
    conv = fp._workspace_from_json(j)
    for k in ("max_cyclic", "direction", "constraint", "index", "collective"):
        np.testing.assert_array_equal(conv["rows"][k], mine["rows"][k], err_msg=k)
    _drawn(fp.draw("workspace", j), tmp_path, "ws.png")
    j = swash("compare-mixers", "--collective-steps", "3", "--cyclic-steps", "4", "--directions", "6", "--rows")
    conv = fp._compare_from_json(j)
    mine = sp.compare_mixers(sp.CompareOptions(**SMALL_CMP))
    for law in LAWS:
        for k in ("status", "within_travel", "error", "error_max"):
            np.testing.assert_array_equal(conv["rows"][law][k], mine["rows"][law][k], err_msg=f"{law} {k}")
    _drawn(fp.draw("compare-mixers", j), tmp_path, "cmp.png")
    j = swash("pitch-curve", "--collective-deg", "10", "--cyclic-deg", "8", "--samples", "36")
    _drawn(fp.draw("pitch-curve", j), tmp_path, "pc.png")
    j = swash("servo-loads", "--collective-steps", "1", "--cyclic-steps", "1", "--rpm-steps", "2", "--azimuths", "4",
              "--moment-steps", "2", "--breakdown")
    conv = fp._servo_loads_from_json(j)
    g = sp.SizingGrid(collective_steps=1, cyclic_steps=1, rpm_steps=2, azimuths=4, moment_steps=2)
    b = fp.servo_loads_breakdown(g)
    np.testing.assert_array_equal(conv["by_rpm"]["torque"], b["by_rpm"]["torque"])
    np.testing.assert_array_equal(conv["by_moment"]["torque"], b["by_moment"]["torque"])
    _drawn(fp.draw("servo-loads", j), tmp_path, "sl.png")
    with pytest.raises(fp.InputError, match="rows"):
        fp.draw("compare-mixers", {"command": "compare-mixers", "grid": {}, "summary": {}, "plate_drop": []})
