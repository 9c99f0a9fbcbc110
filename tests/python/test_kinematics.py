"""Kinematics through the Python API: IK/FK round trips, tracking, assembly
modes, the mixer against the blade pitches it commands, tilt angles."""

import numpy as np
import pytest

import swashplate as sp
from conftest import random_poses, reachable_poses


def test_reference_configuration():
    np.testing.assert_allclose(sp.servo_angles([0, 0, 0]), 0, atol=1e-15)
    np.testing.assert_allclose(sp.direct_kinematics([0, 0, 0]), 0, atol=1e-15)
    for v in sp.VARIANTS:
        np.testing.assert_allclose(sp.blade_pitch([0, 0, 0], np.linspace(0, 6, 7), variant=v), 0, atol=1e-15)


def test_inverse_then_direct_kinematics_round_trip(rng):
    poses = reachable_poses(rng, 500)
    phi = sp.servo_angles(poses)
    back = sp.direct_kinematics(phi)
    np.testing.assert_allclose(back, poses, rtol=0, atol=1e-12)
    # Every rod closes at the recovered pose.
    assert np.abs(sp.closure_residual(back, phi)).max() < 1e-15


def test_direct_then_inverse_kinematics_round_trip(rng):
    phi = rng.uniform(-0.4, 0.4, (500, 3))
    pose = sp.direct_kinematics(phi)
    np.testing.assert_allclose(sp.servo_angles(pose), phi, rtol=0, atol=1e-12)


def test_tracking_from_a_nearby_seed(rng):
    poses = reachable_poses(rng, 200)
    phi = sp.servo_angles(poses)
    seeds = poses + rng.uniform(-1e-3, 1e-3, poses.shape) * [1e-2, 1, 1]
    x, its = sp.track_pose(phi, seeds, return_iterations=True)
    np.testing.assert_allclose(x, poses, atol=1e-12)
    assert its.max() <= 6 and its.dtype.kind == "i"


def test_tracking_a_time_series_chains_rows():
    # seed=None: every row starts from the previous row's pose.
    t = np.linspace(0, 1, 1001)
    phi = np.column_stack([0.4 * np.sin(13 * t) * np.cos(12 * t), 0.5 * np.sin(15 * t) * np.cos(11 * t),
                           0.3 * np.sin(7 * t)])
    x = sp.track_pose(phi)
    np.testing.assert_allclose(x, sp.direct_kinematics(phi), atol=1e-12)
    # The same, one call per row with the previous pose as the seed.
    prev = np.zeros(3)
    for k in range(0, 1001, 50):
        prev = sp.track_pose(phi[k], x[k - 1] if k else np.zeros(3))
        np.testing.assert_array_equal(prev, x[k])


def test_assembly_modes_contain_the_working_mode(rng):
    for phi in rng.uniform(-0.3, 0.3, (5, 3)):
        modes = sp.assembly_modes(phi)
        assert modes["working_first"]
        assert modes["polynomial_degree"] > 0
        poses = modes["poses"]
        assert poses.shape[1] == 3 and len(poses) >= 1
        np.testing.assert_allclose(poses[0], sp.direct_kinematics(phi), atol=1e-12)
        assert np.abs(sp.closure_residual(poses, phi)).max() < 1e-12
        # The resultant vanishes at every mode's alpha (relative to its size).
        scale = np.abs(sp.assembly_resultant(phi, np.linspace(-np.pi, np.pi, 41))).max()
        assert np.abs(sp.assembly_resultant(phi, poses[:, 1])).max() < 1e-8 * scale


@pytest.mark.parametrize("variant", sp.VARIANTS)
def test_mixer_commands_the_blade_pitches(rng, variant):
    cmds = np.column_stack([rng.uniform(-0.15, 0.2, 400), rng.uniform(-0.2, 0.2, 400), rng.uniform(-0.2, 0.2, 400)])
    _, ok = sp.mix(cmds, variant=variant, errors="mask")
    cmds = cmds[ok]
    assert len(cmds) > 300
    pose = sp.plate_pose(cmds, variant=variant)
    # theta_az0 is blade 1's pitch at azimuth 0, theta_az90 at 90 deg.
    np.testing.assert_allclose(sp.blade_pitch(pose, 0.0, variant=variant)[:, 0], cmds[:, 1], atol=1e-12)
    np.testing.assert_allclose(sp.blade_pitch(pose, np.pi / 2, variant=variant)[:, 0], cmds[:, 2], atol=1e-12)
    # mix = servo_angles(plate_pose), in one call or with the pose returned
    # (the mixer reuses the pose's sines and cosines: equal to round-off).
    phi, pose2 = sp.mix(cmds, variant=variant, return_pose=True)
    np.testing.assert_array_equal(pose2, pose)
    np.testing.assert_allclose(phi, sp.servo_angles(pose), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(sp.mix(cmds[:, 0], cmds[:, 1], cmds[:, 2], variant=variant), phi)


def test_collective_alone_levels_the_plate():
    for th in (-0.1, 0.0, 0.05, 0.2):
        pose = sp.plate_pose(th, th, th)
        np.testing.assert_allclose(pose[1:], 0, atol=1e-14)
        psi = np.linspace(0, 2 * np.pi, 13)
        for v in sp.VARIANTS:
            np.testing.assert_allclose(sp.blade_pitch(pose, psi, variant=v), th, atol=1e-13)


def test_blade_2_is_blade_1_half_a_turn_later(rng):
    pose = random_poses(rng, 100)
    psi = rng.uniform(0, 2 * np.pi, 100)
    for v in sp.VARIANTS:
        a = sp.blade_pitch(pose, psi, variant=v)
        b = sp.blade_pitch(pose, psi + np.pi, variant=v)
        np.testing.assert_allclose(a[:, 1], b[:, 0], atol=1e-13)


def test_paper_closure_differs_a_little_along_the_paper_motion(paper_run):
    # MODEL.md: up to about 0.36 deg of blade pitch along the paper's motion.
    r = paper_run["exact"]
    theta_t = r["q"][:, 3]
    ex = sp.blade_pitch(r["pose"], theta_t)
    pa = sp.blade_pitch(r["pose"], theta_t, variant="paper")
    np.testing.assert_allclose(ex, r["theta_b"], rtol=0, atol=1e-14)  # the dynamics' own pitch, to round-off
    worst = np.degrees(np.abs(pa - ex).max())
    assert 0.3 < worst < 0.4, worst


def test_tilt_angles(rng):
    pose = random_poses(rng, 200)
    tilt = sp.tilt_angles(pose)
    np.testing.assert_allclose(tilt[:, 0], pose[:, 1], atol=1e-15)  # sigma_Z = alpha
    np.testing.assert_allclose(tilt[:, 1], sp.slope(pose, np.pi / 2), atol=1e-15)  # sigma_X = phi_t(90 deg)
    np.testing.assert_allclose(sp.slope(pose, 0.0), pose[:, 1], atol=1e-15)
    np.testing.assert_allclose(sp.euler_from_tilt(tilt), pose[:, 1:], atol=1e-14)
    # eq. 17 written out.
    h, a, b = pose.T
    psi = 0.7
    ref = np.arctan((np.cos(psi) * np.cos(b) * np.sin(a) + np.sin(psi) * np.sin(b)) / (np.cos(b) * np.cos(a)))
    np.testing.assert_allclose(sp.slope(pose, psi), ref, atol=1e-15)


def test_paper_example_magnitudes(paper_run):
    # MODEL.md: |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, |theta_b| ~ 20 deg.
    pose = paper_run["exact"]["pose"]
    assert np.abs(pose[:, 0]).max() * 1e3 == pytest.approx(8.0, abs=0.05)
    assert np.degrees(np.abs(pose[:, 1]).max()) == pytest.approx(12.2, abs=0.05)
    assert np.degrees(np.abs(pose[:, 2]).max()) == pytest.approx(14.5, abs=0.05)
    assert np.degrees(np.abs(paper_run["exact"]["theta_b"]).max()) == pytest.approx(20.0, abs=0.1)
