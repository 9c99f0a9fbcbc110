"""Jacobians and acceleration biases of every template against finite
differences of the position-level kinematics (which the round-trip tests
check)."""

import numpy as np
import pytest

import swashplate as sp
from conftest import TEMPLATES, d4, gentle_scenario, pose_motion, reachable_poses

H = np.array([2e-6, 2.5e-4, 2.5e-4])  # steps in h (m), alpha, beta (rad)
MODELS = {name: sp.Model(sp.Params.template(name)) for name in TEMPLATES}
CLOSED = [(t, c) for t in TEMPLATES for c in MODELS[t].closures]


def second(f, h=1e-4):
    """Fourth-order second difference of f at 0."""
    return (-f(2 * h) + 16 * f(h) - 30 * f(0) + 16 * f(-h) - f(-2 * h)) / (12 * h * h)


@pytest.mark.parametrize("name", TEMPLATES)
def test_servo_jacobian_is_the_derivative_of_servo_angles(rng, name):
    m = MODELS[name]
    n = m.servo_count
    poses = reachable_poses(rng, 100, model=m, h=6e-3, a=0.2, b=0.2)
    J, cond = sp.servo_jacobian(poses, model=m, return_condition=True)
    assert J.shape == (100, n, 3) and cond.shape == (100,)
    assert np.all(cond > 1) and np.all(cond < 1e3)
    for k in range(3):
        e = np.eye(3)[k]
        fd = d4(lambda s: sp.servo_angles(poses + s * e, model=m), 0.0, H[k])
        np.testing.assert_allclose(J[:, :, k], fd, rtol=0, atol=1e-8 * np.abs(J).max())


def test_servo_jacobian_with_given_servo_angles_is_the_same(rng):
    for m in MODELS.values():
        poses = reachable_poses(rng, 50, model=m)
        phi = sp.servo_angles(poses, model=m)
        np.testing.assert_array_equal(sp.servo_jacobian(poses, phi, model=m), sp.servo_jacobian(poses, model=m))


@pytest.mark.parametrize("name", TEMPLATES)
def test_servo_bias_is_the_second_derivative_along_a_curve(rng, name):
    # x(s) = x0 + v s + a s^2 / 2: phi'' = J a + xi(x0, v).
    m = MODELS[name]
    x0, v, a = pose_motion(rng, 50, m)
    fd = second(lambda s: sp.servo_angles(x0 + v * s + a * s * s / 2, model=m))
    J = sp.servo_jacobian(x0, model=m)
    xi = sp.servo_bias(x0, v, model=m)
    pred = np.einsum("nij,nj->ni", J, a) + xi
    np.testing.assert_allclose(pred, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("name", TEMPLATES)
def test_pose_rates_and_accelerations_invert_the_servo_ones(rng, name):
    # servo rates and accelerations of a pose motion (so that 4 servos are
    # consistent) give that motion back
    m = MODELS[name]
    x, xd, xdd = pose_motion(rng, 50, m)
    J = sp.servo_jacobian(x, model=m)
    phid = np.einsum("nij,nj->ni", J, xd)
    phidd = np.einsum("nij,nj->ni", J, xdd) + sp.servo_bias(x, xd, model=m)
    np.testing.assert_allclose(sp.pose_rates(x, phid, model=m), xd, rtol=0, atol=1e-12)
    xd2, xdd2 = sp.pose_accelerations(x, phid, phidd, model=m)
    np.testing.assert_allclose(xd2, xd, rtol=0, atol=1e-12)
    np.testing.assert_allclose(xdd2, xdd, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", [t for t in TEMPLATES if MODELS[t].servo_count == 4])
def test_four_servo_pose_rates_keep_the_rods_closest_to_their_lengths(rng, name):
    # inconsistent servo rates: x_dot minimises the sum of the squared rates
    # of change of the rod lengths, d/dt closure_residual (as the pose
    # minimises the squared residuals), by differences of closure_residual
    m = MODELS[name]
    x = reachable_poses(rng, 20, model=m, h=5e-3, a=0.15, b=0.15)
    phi = sp.servo_angles(x, model=m)
    phid = rng.uniform(-6, 6, (20, 4))
    xd = sp.pose_rates(x, phid, model=m)

    def rod_rates(x_dot):
        return d4(lambda s: sp.closure_residual(x + s * x_dot, phi + s * phid, model=m), 0.0, 1e-6)

    rates = rod_rates(xd)
    assert np.abs(rates).max() > 1e-3  # the rates were inconsistent (m/s)
    G = np.stack([d4(lambda s: sp.closure_residual(x + s * e, phi, model=m), 0.0, 1e-6) for e in np.eye(3)], -1)
    normal = np.einsum("nij,ni->nj", G, rates)  # G^T r = 0 at the least-squares x_dot
    assert np.abs(normal).max() < 1e-8 * np.abs(rates).max()


@pytest.mark.parametrize("name,closure", CLOSED)
def test_rotor_jacobian_is_the_derivative_of_blade_pitch(rng, name, closure):
    m = MODELS[name]
    poses = reachable_poses(rng, 60, model=m, h=6e-3, a=0.2, b=0.2)
    psi = rng.uniform(0, 2 * np.pi, 60)
    J = sp.rotor_jacobian(poses, psi, closure=closure, model=m)
    assert J.shape == (60, m.blades, 4)
    steps = [1e-5, 1e-3, 1e-3, 1e-3]
    for k in range(4):
        e = np.eye(4)[k]
        fd = d4(lambda s: sp.blade_pitch(poses + s * e[:3], psi + s * e[3], closure=closure, model=m), 0.0, steps[k])
        np.testing.assert_allclose(J[:, :, k], fd, rtol=0, atol=1e-8 * np.abs(J[:, :, k]).max())


@pytest.mark.parametrize("name,closure", CLOSED)
def test_rotor_bias_is_the_second_derivative_along_a_curve(rng, name, closure):
    m = MODELS[name]
    x0, v, a = pose_motion(rng, 40, m)
    psi0 = rng.uniform(0, 2 * np.pi, 40)
    w = rng.uniform(-20, 20, 40)  # either sense of rotation
    wd = rng.uniform(-20, 20, 40)
    fd = second(lambda s: sp.blade_pitch(x0 + v * s + a * s * s / 2, psi0 + w * s + wd * s * s / 2, closure=closure,
                                         model=m))
    J = sp.rotor_jacobian(x0, psi0, closure=closure, model=m)
    xi = sp.rotor_bias(x0, psi0, v, w, closure=closure, model=m)
    pred = np.einsum("nij,nj->ni", J, np.column_stack([a, wd])) + xi
    np.testing.assert_allclose(pred, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("name", TEMPLATES)
def test_dependent_motion_is_consistent_with_the_jacobians(name):
    m = MODELS[name]
    sc = gentle_scenario(dt=0.1)
    r = sp.simulate(sc, model=m)
    pose, mo = r["pose"], r["motion"]
    J = sp.servo_jacobian(pose, r["phi"], model=m)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, mo["x_dot"]), r["phi_dot"], atol=1e-12)
    JR = sp.rotor_jacobian(pose, r["azimuth"], model=m)
    xt = np.column_stack([mo["x_dot"], r["azimuth_rate"]])
    np.testing.assert_allclose(np.einsum("nij,nj->ni", JR, xt), mo["theta_b_dot"], atol=1e-12)
    xtt = np.column_stack([mo["x_ddot"], r["azimuth_accel"]])
    pred = np.einsum("nij,nj->ni", JR, xtt) + sp.rotor_bias(pose, r["azimuth"], mo["x_dot"], r["azimuth_rate"],
                                                             model=m)
    np.testing.assert_allclose(pred, mo["theta_b_ddot"], atol=1e-9)
