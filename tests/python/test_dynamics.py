"""Inverse dynamics through the Python API on every template: the per-part
split, the named variants of docs/model.md, statics against the potential
gradient and the power balance along a motion, with energies from bodies.py
(numpy, written again from the general description); the 4-servo torques
balance the pose force with the least norm."""

import re

import numpy as np
import pytest

import bodies
import swashplate as sp
from conftest import TEMPLATES, d4, gentle_scenario, heavy_params, random_states


def test_gravity_alone_at_the_reference():
    # docs/model.md: about 0.010 N m per actuator at phi = 0 with Table 1 data.
    r = sp.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3), 0.0, 0.0)
    assert np.all((r["tau"] > 0.0095) & (r["tau"] < 0.0105))
    assert abs(r["tau_t"]) < 1e-15
    np.testing.assert_array_equal(r["tau"], r["without_loads"]["tau"])
    assert r["tau"].shape == (3,) and r["pose_force"].shape == (3,) and r["motion"]["theta_b"].shape == (2,)


def _sum_parts(by_part):
    return sp.stack_parts(by_part).sum(axis=-2)


@pytest.mark.parametrize("name", TEMPLATES + ("heavy",))
def test_parts_sum_to_the_total(rng, name):
    P = heavy_params() if name == "heavy" else sp.Params.template(name)
    m = sp.Model(P)
    s = random_states(rng, 30, m)
    mb = rng.uniform(-0.6, 0.6, (30, m.blades))
    r = sp.inverse_dynamics(**s, moments=mb, model=m)
    n = m.servo_count
    assert r["tau"].shape == (30, n) and r["motion"]["theta_b_dot"].shape == (30, m.blades)
    assert sp.stack_parts(r["parts"]).shape == (30, len(sp.PARTS), n + 1)
    total = np.column_stack([r["tau"], r["tau_t"]])
    scale = np.abs(total).max()
    np.testing.assert_allclose(_sum_parts(r["parts"]), total, rtol=0, atol=1e-14 * scale)
    np.testing.assert_allclose(_sum_parts(r["inertia"]) + _sum_parts(r["gravity"]), total, rtol=0, atol=1e-14 * scale)
    np.testing.assert_array_equal(sp.stack_parts(r["parts"]), sp.stack_parts(r["inertia"]) + sp.stack_parts(r["gravity"]))
    pf = sum(np.asarray(r["parts"][p]["pose_force"]) for p in sp.PARTS)
    np.testing.assert_allclose(pf, r["pose_force"], rtol=0, atol=1e-13 * np.abs(r["pose_force"]).max())
    # simplified = the loads' share; without_loads = the rest.
    np.testing.assert_array_equal(r["simplified"]["tau"], r["parts"]["loads"]["tau"])
    for k in ("tau", "tau_t", "pose_force"):
        np.testing.assert_allclose(r["without_loads"][k] + r["simplified"][k], r[k], rtol=0, atol=1e-14 * scale)
    # the loads do no gravity work
    np.testing.assert_array_equal(r["gravity"]["loads"]["tau"], 0)


@pytest.mark.parametrize("name", TEMPLATES)
def test_torques_balance_the_pose_force(rng, name):
    """J^T tau = -Q_x for the total and for every body's share (for 3 servos
    that fixes tau); with 4 servos the plate does not bind."""
    m = sp.Model(sp.Params.template(name))
    s = random_states(rng, 20, m)
    r = sp.inverse_dynamics(**s, moments=rng.uniform(-0.6, 0.6, (20, m.blades)), model=m)
    J = sp.servo_jacobian(r["motion"]["pose"], s["phi"], model=m)
    for t in [r] + [r["parts"][p] for p in sp.PARTS]:
        np.testing.assert_allclose(np.einsum("nij,ni->nj", J, t["tau"]), -np.asarray(t["pose_force"]), rtol=0,
                                   atol=1e-12 * np.abs(r["pose_force"]).max())
    assert np.abs(r["motion"]["binding"]).max() < 1e-13


@pytest.mark.parametrize("name", [t for t in TEMPLATES if sp.Model(sp.Params.template(t)).servo_count == 4])
def test_four_servo_torques_are_the_least_norm(rng, name):
    """The reported tau is the least sum tau_i^2 solution of J^T tau = -Q_x:
    tau = -J (J^T J)^-1 Q_x, orthogonal to the null space of J^T."""
    m = sp.Model(sp.Params.template(name))
    s = random_states(rng, 20, m)
    r = sp.inverse_dynamics(**s, moments=rng.uniform(-0.6, 0.6, (20, m.blades)), model=m)
    J = sp.servo_jacobian(r["motion"]["pose"], s["phi"], model=m)
    least = -np.einsum("nij,nj->ni", J, np.linalg.solve(np.einsum("nji,njk->nik", J, J), r["pose_force"]))
    np.testing.assert_allclose(r["tau"], least, rtol=0, atol=1e-12 * np.abs(r["tau"]).max())


def test_blade_mass_moves_only_the_shaft_torque(rng):
    s = random_states(rng, 30)
    p = sp.Params()
    p.rotor.blade.blade_mass = 0.12
    p.rotor.blade.blade_com = [0.0, 0.0, 0.25]
    a = sp.inverse_dynamics(**s)
    b = sp.inverse_dynamics(**s, model=sp.Model(p))
    np.testing.assert_allclose(b["tau"], a["tau"], atol=1e-13)
    assert np.abs(b["tau_t"] - a["tau_t"]).max() > 1e-3


def test_without_masses_only_the_loads_remain(rng):
    p = sp.Params.template("h3-120")
    p.plate.mass = p.rotor.ring_mass = 0.0
    p.plate.inertia = p.rotor.ring_inertia = [0, 0, 0]
    b = p.rotor.blade
    b.grip_mass = b.blade_mass = b.link_mass = 0.0
    b.grip_inertia = b.blade_inertia = [0, 0, 0]
    for s in p.servos:
        s.mass = s.inertia = s.rod_mass = 0.0
    m = sp.Model(p)
    s = random_states(rng, 30, m)
    r = sp.inverse_dynamics(**s, moments=rng.uniform(-0.6, 0.6, (30, 2)), model=m)
    np.testing.assert_allclose(r["tau"], r["simplified"]["tau"], atol=1e-15)
    np.testing.assert_allclose(r["without_loads"]["tau"], 0, atol=1e-15)


def test_kinematics_only_descriptions_have_no_dynamics():
    p = sp.Params.template("h4-90")
    p.has_mass_data = False
    text = p.to_toml()
    q = sp.Params.from_toml(text)
    assert not q.has_mass_data and not re.search(r"^(\w*mass|gravity|\w*inertia|\w*com) =", text, re.M)
    m = sp.Model(q)
    assert not m.has_mass_data
    phi = sp.mix(0.05, 0.07, 0.03, model=m)  # the kinematics work
    with pytest.raises(sp.InputError, match="the dynamics need the mass data") as e:
        sp.inverse_dynamics(phi, np.zeros(4), np.zeros(4), 0.0, 0.0, model=m)
    assert e.value.code == sp.Error.no_mass_data
    sp.dependent_motion(phi, np.zeros(4), np.zeros(4), 0.0, 0.0, model=m)


@pytest.mark.parametrize("name", TEMPLATES + ("heavy",))
def test_statics_equal_the_potential_gradient(rng, name):
    # At rest without loads the pose force is -dV/dx (V with the servos and
    # blades following the pose: bodies.py), tau_t = dV/dtheta_t, and for 3
    # servos tau = dV/dphi (with the pose following the servos).
    P = heavy_params() if name == "heavy" else sp.Params.template(name)
    model = sp.Model(P)
    s = random_states(rng, 4, model)
    z = np.zeros_like(s["phi"])
    r = sp.inverse_dynamics(s["phi"], z, z, s["azimuth"], 0.0, model=model)

    def V_pose(x, az):
        return bodies.potential(P, sp.servo_angles(x, model=model), x, az, sp.blade_pitch(x, az, model=model))

    for k in range(4):
        x, az = r["motion"]["pose"][k], s["azimuth"][k]
        grad = [d4(lambda e: V_pose(x + e * np.eye(3)[j], az), 0.0, [1e-5, 1e-3, 1e-3][j]) for j in range(3)]
        scale = max(np.abs(grad).max(), 1e-12)
        np.testing.assert_allclose(r["pose_force"][k], -np.array(grad), rtol=0, atol=2e-9 * scale)
        dt = d4(lambda e: V_pose(x, az + e), 0.0, 1e-3)
        assert r["tau_t"][k] == pytest.approx(dt, abs=2e-9 * scale)
        if model.servo_count == 3:
            def V_phi(phi):
                pose = sp.track_pose(phi, x, model=model)
                return bodies.potential(P, phi, pose, az, sp.blade_pitch(pose, az, model=model))
            g = [d4(lambda e: V_phi(s["phi"][k] + e * np.eye(3)[i]), 0.0, 1e-3) for i in range(3)]
            np.testing.assert_allclose(r["tau"][k], g, rtol=0, atol=1e-11)


@pytest.mark.parametrize("name", TEMPLATES + ("heavy",))
def test_power_balance_along_a_motion(name):
    # tau . phi_dot + tau_t theta_t_dot + M_b . theta_b_dot = dE/dt, E from
    # bodies.py; for 4 servos the fourth follows the plate (no binding).
    P = heavy_params() if name == "heavy" else sp.Params.template(name)
    model = sp.Model(P)
    sc = sp.Scenario.paper() if name in ("table1", "heavy") else gentle_scenario()
    t = np.linspace(0.0, 2.0, 21)
    s = sc.sample(t, model=model)
    r = sp.inverse_dynamics(**s, model=model)
    power = (np.einsum("ni,ni->n", r["tau"], s["phi_dot"]) + r["tau_t"] * s["azimuth_rate"]
             + np.einsum("ni,ni->n", s["moments"], r["motion"]["theta_b_dot"]))

    h = 5e-4  # the difference error falls as h^4: 5.4e-9 W at 1e-3 s, 3.4e-10 W at 5e-4 s (Table 1)
    ts = t[:, None] + h * np.array([-2, -1, 1, 2])
    ss = sc.sample(ts, model=model)
    m = sp.dependent_motion(ss["phi"], ss["phi_dot"], ss["phi_ddot"], ss["azimuth"], ss["azimuth_rate"], model=model)
    E = np.zeros(ts.shape)
    for i in range(ts.shape[0]):
        for j in range(4):
            T, V = bodies.energy(P, ss["phi"][i, j], m["pose"][i, j], ss["azimuth"][i, j], m["theta_b"][i, j],
                                 ss["phi_dot"][i, j], m["x_dot"][i, j], ss["azimuth_rate"][i, j],
                                 m["theta_b_dot"][i, j])
            E[i, j] = T + V
    dEdt = (E[:, 0] - 8 * E[:, 1] + 8 * E[:, 2] - E[:, 3]) / (12 * h)
    assert np.abs(power).max() > 0.02
    # measured on Table 1: 2.4e-9 (Table 1) and 2.5e-9 (heavy) of the largest |P| (0.14, 0.17 W)
    np.testing.assert_allclose(power, dEdt, rtol=0, atol=1e-8 * np.abs(power).max())


def test_paper_closure_changes_the_torques_a_little(paper_run):
    # docs/reference_simbody.md measures up to 1.16e-2 N m between the paper
    # closure and the exact model (= the reference) along this motion.
    ex, pa = paper_run["exact"], paper_run["paper"]
    d = np.abs(pa["tau"] - ex["tau"]).max()
    assert 5e-3 < d < 2e-2, d
    assert np.abs(ex["tau"]).max() == pytest.approx(0.233, abs=0.005)


def test_paper_closure_is_refused_off_the_papers_rotor():
    m = sp.Model(sp.Params.template("h3-120"))
    assert m.closures == ("exact",) and sp.Model().closures == ("exact", "paper")
    with pytest.raises(sp.InputError, match="closure not available|paper's planar closure") as e:
        sp.inverse_dynamics(m.phi_ref, np.zeros(3), np.zeros(3), 0.0, 0.0, closure="paper", model=m)
    assert e.value.code == sp.Error.closure_unsupported


def test_inertia_only_torques_are_small(paper_run):
    # Figure 10: A_m = 0 leaves inertia and gravity, small beside the loads.
    z, ex = paper_run["inertia"], paper_run["exact"]
    np.testing.assert_array_equal(z["simplified"]["tau"], 0)
    np.testing.assert_allclose(z["tau"], ex["without_loads"]["tau"], atol=1e-15)
    assert np.abs(z["tau"]).max() < 0.1 * np.abs(ex["tau"]).max()
