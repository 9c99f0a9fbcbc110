"""Inverse dynamics through the Python API: the per-part split, the named
variants of MODEL.md, statics against the potential gradient and the power
balance along the paper's motion, with energies from bodies.py (numpy, MODEL.md)."""

import numpy as np
import pytest

import bodies
import swashplate as sp
from conftest import d4, heavy_params, random_states

ZERO4 = np.zeros(4)


def test_gravity_alone_at_the_reference():
    # MODEL.md: about 0.010 N m per actuator at phi = 0 with Table 1 data.
    r = sp.inverse_dynamics(ZERO4, ZERO4, ZERO4)
    assert np.all((r["tau"] > 0.0095) & (r["tau"] < 0.0105))
    assert abs(r["tau_t"]) < 1e-15
    np.testing.assert_array_equal(r["tau"], r["without_loads"]["tau"])


def _sum_parts(by_part):
    return sp.stack_parts(by_part).sum(axis=-2)


def test_parts_sum_to_the_total(rng):
    q, qd, qdd = random_states(rng, 50)
    mb = rng.uniform(-0.6, 0.6, (50, 2))
    for P in (sp.Params(), heavy_params()):
        r = sp.inverse_dynamics(q, qd, qdd, mb, model=sp.Model(P))
        total = np.column_stack([r["tau"], r["tau_t"]])
        np.testing.assert_allclose(_sum_parts(r["parts"]), total, atol=1e-14)
        np.testing.assert_allclose(_sum_parts(r["inertia"]) + _sum_parts(r["gravity"]), total, atol=1e-14)
        np.testing.assert_array_equal(sp.stack_parts(r["parts"]),
                                      sp.stack_parts(r["inertia"]) + sp.stack_parts(r["gravity"]))
        # simplified = the loads' share; without_loads = the rest.
        np.testing.assert_array_equal(r["simplified"]["tau"], r["parts"]["loads"]["tau"])
        np.testing.assert_allclose(r["without_loads"]["tau"] + r["simplified"]["tau"], r["tau"], atol=1e-15)
        np.testing.assert_allclose(r["without_loads"]["tau_t"] + r["simplified"]["tau_t"], r["tau_t"], atol=1e-15)
        # the loads do no gravity work; massless rods contribute nothing in Table 1.
        np.testing.assert_array_equal(r["gravity"]["loads"]["tau"], 0)
    r0 = sp.inverse_dynamics(q, qd, qdd, mb)
    for part in ("lower_rods", "upper_rods"):
        np.testing.assert_array_equal(r0["parts"][part]["tau"], 0)


def test_blade_mass_moves_only_the_shaft_torque(rng):
    q, qd, qdd = random_states(rng, 30)
    p = sp.Params()
    p.mass.blade_mass = 0.12
    p.mass.blade_com_z = 0.25
    a = sp.inverse_dynamics(q, qd, qdd)
    b = sp.inverse_dynamics(q, qd, qdd, model=sp.Model(p))
    np.testing.assert_allclose(b["tau"], a["tau"], atol=1e-13)
    assert np.abs(b["tau_t"] - a["tau_t"]).max() > 1e-3


def test_without_masses_only_the_loads_remain(rng):
    p = sp.Params()
    m = p.mass
    m.rocker = [sp.RockerMass(0, 0, 0)] * 3
    m.plate_mass = m.ring_mass = m.grip_mass = 0
    m.plate_inertia = m.ring_inertia = m.grip_inertia = m.blade_inertia = sp.Inertia(0, 0, 0)
    q, qd, qdd = random_states(rng, 30)
    mb = rng.uniform(-0.6, 0.6, (30, 2))
    r = sp.inverse_dynamics(q, qd, qdd, mb, model=sp.Model(p))
    np.testing.assert_allclose(r["tau"], r["simplified"]["tau"], atol=1e-15)
    np.testing.assert_allclose(r["without_loads"]["tau"], 0, atol=1e-15)


def test_statics_equal_the_potential_gradient(rng):
    # At rest without loads, tau = dV/dphi and tau_t = dV/dtheta_t; V from the
    # bodies' CoM heights (bodies.py), the configuration from the kinematics.
    for P in (sp.Params(), heavy_params()):
        model = sp.Model(P)
        q, _, _ = random_states(rng, 8)
        r = sp.inverse_dynamics(q, np.zeros_like(q), np.zeros_like(q), model=model)

        def V(qq, seed):
            pose = sp.track_pose(qq[:3], seed, model=model)
            return bodies.potential(P, qq, pose, sp.blade_pitch(pose, qq[3], model=model))

        for n in range(len(q)):
            grad = [d4(lambda s: V(q[n] + s * np.eye(4)[i], r["motion"]["pose"][n]), 0.0, 1e-3) for i in range(4)]
            ours = np.append(r["tau"][n], r["tau_t"][n])
            np.testing.assert_allclose(ours, grad, rtol=0, atol=1e-11)


@pytest.mark.parametrize("heavy", [False, True])
def test_power_balance_along_the_paper_motion(heavy):
    # tau . phi_dot + tau_t theta_t_dot + M_b . theta_b_dot = dE/dt.
    P = heavy_params() if heavy else sp.Params()
    model = sp.Model(P)
    sc = sp.Scenario.paper()
    t = np.linspace(0.0, 2.0, 41)
    s = sc.sample(t)
    r = sp.inverse_dynamics(s["q"], s["qd"], s["qdd"], s["moments"], model=model)
    power = (np.einsum("ni,ni->n", r["tau"], s["qd"][:, :3]) + r["tau_t"] * s["qd"][:, 3]
             + np.einsum("ni,ni->n", s["moments"], r["motion"]["theta_b_dot"]))

    h = 5e-4  # the difference error falls as h^4: 5.4e-9 W at 1e-3 s, 3.4e-10 W at 5e-4 s
    ts = t[:, None] + h * np.array([-2, -1, 1, 2])
    ss = sc.sample(ts)
    seeds = sp.direct_kinematics(ss["q"][..., :3], model=model)
    m = sp.dependent_motion(ss["q"], ss["qd"], ss["qdd"], model=model, seed=seeds)
    E = np.zeros(ts.shape)
    for n in range(ts.shape[0]):
        for j in range(4):
            T, V = bodies.energy(P, ss["q"][n, j], ss["qd"][n, j], m["pose"][n, j], m["x_dot"][n, j],
                                 m["theta_b"][n, j], m["theta_b_dot"][n, j])
            E[n, j] = T + V
    dEdt = (E[:, 0] - 8 * E[:, 1] + 8 * E[:, 2] - E[:, 3]) / (12 * h)
    assert np.abs(power).max() > 0.1
    # measured: 2.4e-9 (Table 1) and 2.5e-9 (heavy) of the largest |P| (0.14, 0.17 W)
    np.testing.assert_allclose(power, dEdt, rtol=0, atol=1e-8 * np.abs(power).max())


def test_paper_closure_changes_the_torques_a_little(paper_run):
    # docs/reference_simbody.md measures up to 1.16e-2 N m between the paper
    # variant and the exact model (= the reference) along this motion.
    ex, pa = paper_run["exact"], paper_run["paper"]
    d = np.abs(pa["tau"] - ex["tau"]).max()
    assert 5e-3 < d < 2e-2, d
    assert np.abs(ex["tau"]).max() == pytest.approx(0.233, abs=0.005)


def test_inertia_only_torques_are_small(paper_run):
    # Figure 10: A_m = 0 leaves inertia and gravity, small beside the loads.
    z, ex = paper_run["inertia"], paper_run["exact"]
    np.testing.assert_array_equal(z["simplified"]["tau"], 0)
    np.testing.assert_allclose(z["tau"], ex["without_loads"]["tau"], atol=1e-15)
    assert np.abs(z["tau"]).max() < 0.1 * np.abs(ex["tau"]).max()
