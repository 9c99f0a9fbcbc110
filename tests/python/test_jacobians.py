"""Jacobians and acceleration biases against finite differences of the
position-level kinematics (which the round-trip tests check)."""

import numpy as np
import pytest

import swashplate as sp
from conftest import d4, reachable_poses

H = np.array([1e-5, 1e-3, 1e-3])  # steps in h (m), alpha, beta (rad)


def test_nr_jacobian_is_the_derivative_of_servo_angles(rng):
    poses = reachable_poses(rng, 100, h=6e-3, a=0.2, b=0.2)
    J, cond = sp.nr_jacobian(poses, return_condition=True)
    assert J.shape == (100, 3, 3) and cond.shape == (100,)
    assert np.all(cond > 1) and np.all(cond < 1e3)
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1
        fd = d4(lambda s: sp.servo_angles(poses + s * e), 0.0, H[k])
        np.testing.assert_allclose(J[:, :, k], fd, rtol=0, atol=1e-8 * np.abs(J).max())


def test_nr_jacobian_with_given_servo_angles_is_the_same(rng):
    poses = reachable_poses(rng, 50)
    phi = sp.servo_angles(poses)
    np.testing.assert_array_equal(sp.nr_jacobian(poses, phi), sp.nr_jacobian(poses))


def test_nr_bias_is_the_second_derivative_along_a_curve(rng):
    # x(s) = x0 + v s + a s^2 / 2: phi'' = J a + xi(x0, v).
    x0 = reachable_poses(rng, 50, h=5e-3, a=0.15, b=0.15)
    v = rng.uniform(-1, 1, (50, 3)) * [0.05, 5, 5]
    a = rng.uniform(-1, 1, (50, 3)) * [2, 200, 200]
    phi = lambda s: sp.servo_angles(x0 + v * s + a * s * s / 2)  # noqa: E731
    h = 1e-4
    fd = (-phi(2 * h) + 16 * phi(h) - 30 * phi(0) + 16 * phi(-h) - phi(-2 * h)) / (12 * h * h)
    J = sp.nr_jacobian(x0)
    xi = sp.nr_bias(x0, v)
    pred = np.einsum("nij,nj->ni", J, a) + xi
    np.testing.assert_allclose(pred, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


def test_pose_rates_and_accelerations_invert_the_servo_ones(rng):
    x = reachable_poses(rng, 50, h=5e-3, a=0.15, b=0.15)
    phid = rng.uniform(-6, 6, (50, 3))
    phidd = rng.uniform(-80, 80, (50, 3))
    xd = sp.nr_pose_rates(x, phid)
    J = sp.nr_jacobian(x)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, xd), phid, atol=1e-12)
    xd2, xdd = sp.nr_pose_accelerations(x, phid, phidd)
    np.testing.assert_allclose(xd2, xd, atol=1e-14)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, xdd) + sp.nr_bias(x, xd), phidd, atol=1e-10)


@pytest.mark.parametrize("variant", sp.VARIANTS)
def test_rotor_jacobian_is_the_derivative_of_blade_pitch(rng, variant):
    poses = reachable_poses(rng, 60, h=6e-3, a=0.2, b=0.2)
    psi = rng.uniform(0, 2 * np.pi, 60)
    J = sp.rotor_jacobian(poses, psi, variant=variant)
    assert J.shape == (60, 2, 4)
    steps = [1e-5, 1e-3, 1e-3, 1e-3]
    for k in range(4):
        e = np.zeros(4)
        e[k] = 1
        fd = d4(lambda s: sp.blade_pitch(poses + s * e[:3], psi + s * e[3], variant=variant), 0.0, steps[k])
        np.testing.assert_allclose(J[:, :, k], fd, rtol=0, atol=1e-8 * np.abs(J[:, :, k]).max())


@pytest.mark.parametrize("variant", sp.VARIANTS)
def test_rotor_bias_is_the_second_derivative_along_a_curve(rng, variant):
    x0 = reachable_poses(rng, 40, h=5e-3, a=0.15, b=0.15)
    v = rng.uniform(-1, 1, (40, 3)) * [0.05, 5, 5]
    a = rng.uniform(-1, 1, (40, 3)) * [2, 200, 200]
    psi0 = rng.uniform(0, 2 * np.pi, 40)
    w = rng.uniform(10, 20, 40)
    wd = rng.uniform(-20, 20, 40)

    def pitch(s):
        return sp.blade_pitch(x0 + v * s + a * s * s / 2, psi0 + w * s + wd * s * s / 2, variant=variant)

    h = 1e-4
    fd = (-pitch(2 * h) + 16 * pitch(h) - 30 * pitch(0) + 16 * pitch(-h) - pitch(-2 * h)) / (12 * h * h)
    J = sp.rotor_jacobian(x0, psi0, variant=variant)
    xi = sp.rotor_bias(x0, psi0, v, w, variant=variant)
    pred = np.einsum("nij,nj->ni", J, np.column_stack([a, wd])) + xi
    np.testing.assert_allclose(pred, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


def test_dependent_motion_is_consistent_with_the_jacobians(paper_run):
    r = paper_run["exact"]
    k = slice(0, None, 100)
    pose, q, qd, qdd = r["pose"][k], r["q"][k], r["qd"][k], r["qdd"][k]
    m = r["motion"]
    J = sp.nr_jacobian(pose)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, m["x_dot"][k]), qd[:, :3], atol=1e-12)
    JR = sp.rotor_jacobian(pose, q[:, 3])
    xt = np.column_stack([m["x_dot"][k], qd[:, 3]])
    np.testing.assert_allclose(np.einsum("nij,nj->ni", JR, xt), m["theta_b_dot"][k], atol=1e-12)
    xtt = np.column_stack([m["x_ddot"][k], qdd[:, 3]])
    pred = np.einsum("nij,nj->ni", JR, xtt) + sp.rotor_bias(pose, q[:, 3], m["x_dot"][k], qd[:, 3])
    np.testing.assert_allclose(pred, m["theta_b_ddot"][k], atol=1e-9)
