"""Kinematics through the Python API on every template: IK/FK round trips,
the 4-servo least-squares pose and its binding, tracking, assembly modes,
the mixers (three-point and first-harmonic) against the blade pitches they
command, blade symmetry, tilt angles against the plate normal."""

import numpy as np
import pytest

import bodies
import swashplate as sp
from conftest import TEMPLATES, d4, random_poses, reachable_poses

MODELS = {name: sp.Model(sp.Params.template(name)) for name in TEMPLATES}
THREE = [t for t in TEMPLATES if MODELS[t].servo_count == 3]
FOUR = [t for t in TEMPLATES if MODELS[t].servo_count == 4]
# (template, closure) for every closure each rotor takes
CLOSED = [(t, c) for t in TEMPLATES for c in MODELS[t].closures]


@pytest.mark.parametrize("name", TEMPLATES)
def test_design_pose(name):
    m = MODELS[name]
    n, nb = m.servo_count, m.blades
    np.testing.assert_allclose(sp.servo_angles([0, 0, 0], model=m), m.phi_ref, rtol=0, atol=1e-15)
    assert sp.servo_angles([0, 0, 0], model=m).shape == (n,)
    np.testing.assert_allclose(sp.direct_kinematics(m.phi_ref, model=m), 0, atol=1e-15)
    design = sp.design_command(model=m)
    assert design[0] == design[1] == design[2]
    for c in m.closures:
        # a level plate: every blade has the design pitch at every azimuth
        pitch = sp.blade_pitch([0, 0, 0], np.linspace(0, 6, 7), closure=c, model=m)
        assert pitch.shape == (7, nb)
        np.testing.assert_allclose(pitch, design[0], rtol=0, atol=4e-15)
    np.testing.assert_allclose(sp.mix(design, model=m), m.phi_ref, rtol=0, atol=1e-14)
    if name == "table1":
        np.testing.assert_allclose(m.phi_ref, 0, atol=1e-15)
        np.testing.assert_allclose(design, 0, atol=1e-15)


@pytest.mark.parametrize("name", TEMPLATES)
def test_inverse_then_direct_kinematics_round_trip(rng, name):
    m = MODELS[name]
    poses = reachable_poses(rng, 300, model=m)
    phi = sp.servo_angles(poses, model=m)
    assert phi.shape == (300, m.servo_count)
    # The round trip is the kinematics' own, over reachable poses some of which need
    # a servo beyond its travel: the travel check is not what this test is about.
    back, bind = sp.direct_kinematics(phi, model=m, return_binding=True, ignore_travel=True)
    np.testing.assert_allclose(back, poses, rtol=0, atol=1e-12)
    # Every rod closes at the recovered pose (4 servos: consistent angles do not bind).
    assert np.abs(sp.closure_residual(back, phi, model=m)).max() < 1e-15
    assert bind.shape == (300,) and bind.max() < 1e-15
    np.testing.assert_array_equal(bind, sp.binding(back, phi, model=m))


@pytest.mark.parametrize("name", THREE)
def test_direct_then_inverse_kinematics_round_trip(rng, name):
    m = MODELS[name]
    phi = m.phi_ref + rng.uniform(-0.3, 0.3, (300, 3))
    pose, ok = sp.direct_kinematics(phi, model=m, errors="mask")
    assert ok.sum() > 250
    np.testing.assert_allclose(sp.servo_angles(pose[ok], model=m), phi[ok], rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", FOUR)
def test_four_servos_give_the_least_squares_pose_and_its_binding(rng, name):
    # Servo angles that no pose closes: the pose minimises sum r_i^2 (its
    # gradient, by differences of the residuals, vanishes), and the binding
    # is the largest |r_i|.
    m = MODELS[name]
    poses = reachable_poses(rng, 40, model=m, h=5e-3, a=0.15, b=0.15)
    phi = sp.servo_angles(poses, model=m) + rng.uniform(-0.02, 0.02, (40, 4))
    x, bind = sp.direct_kinematics(phi, model=m, return_binding=True)
    r = sp.closure_residual(x, phi, model=m)
    np.testing.assert_allclose(bind, np.abs(r).max(axis=1), rtol=0, atol=0)
    assert bind.min() > 1e-7 and np.median(bind) > 1e-5  # these angles really bind (tens of micrometres)
    # against 2 sum |r_i| |dr_i/dx| ~ 2 sum |r_i| (m/m, and m/rad on a 31 mm plate): the
    # gradient's size were the pose off by its own mismatch
    scale = 2 * np.abs(r).sum(axis=1)
    for j, h in enumerate((1e-6, 1e-4, 1e-4)):
        e = np.eye(3)[j]
        grad = d4(lambda s: np.sum(sp.closure_residual(x + s * e, phi, model=m) ** 2, axis=1), 0.0, h)
        assert np.all(np.abs(grad) < 1e-6 * scale), (j, (np.abs(grad) / scale).max())
    np.testing.assert_allclose(sp.track_pose(phi, x, model=m), x, rtol=0, atol=1e-12)  # Gauss-Newton stops on the step


@pytest.mark.parametrize("name", TEMPLATES)
def test_tracking_from_a_nearby_seed(rng, name):
    m = MODELS[name]
    poses = reachable_poses(rng, 200, model=m)
    phi = sp.servo_angles(poses, model=m)
    seeds = poses + rng.uniform(-1e-3, 1e-3, poses.shape) * [1e-2, 1, 1]
    x, its = sp.track_pose(phi, seeds, model=m, return_iterations=True)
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
    for k in range(0, 1001, 50):
        np.testing.assert_array_equal(sp.track_pose(phi[k], x[k - 1] if k else np.zeros(3)), x[k])


@pytest.mark.parametrize("name", TEMPLATES)
def test_assembly_modes_contain_the_working_mode(rng, name):
    m = MODELS[name]
    poses = reachable_poses(rng, 4, model=m, h=5e-3, a=0.15, b=0.15)
    for phi in sp.servo_angles(poses, model=m):
        modes = sp.assembly_modes(phi, model=m)
        assert modes["working_first"]
        assert modes["polynomial_degree"] > 0
        p = modes["poses"]
        assert p.shape[1] == 3 and len(p) >= 1
        np.testing.assert_allclose(p[0], sp.direct_kinematics(phi, model=m), atol=1e-12)
        # every mode closes every rod (with 4 servos: the fourth too)
        assert np.abs(sp.closure_residual(p, phi, model=m)).max() < 1e-12
        # The resultant of servos 1-3 vanishes at every mode's alpha (relative to its size).
        scale = np.abs(sp.assembly_resultant(phi, np.linspace(-np.pi, np.pi, 41), model=m)).max()
        assert np.abs(sp.assembly_resultant(phi, p[:, 1], model=m)).max() < 1e-8 * scale


@pytest.mark.parametrize("name,closure", CLOSED)
def test_mixer_commands_the_blade_pitches(rng, name, closure):
    m = MODELS[name]
    d = sp.design_command(model=m)
    cmds = d + np.column_stack([rng.uniform(-0.15, 0.2, 400), rng.uniform(-0.2, 0.2, 400),
                                rng.uniform(-0.2, 0.2, 400)])
    _, ok = sp.mix(cmds, closure=closure, model=m, errors="mask")
    cmds = cmds[ok]
    assert len(cmds) > 200
    pose = sp.plate_pose(cmds, closure=closure, model=m)
    # theta_az0 is blade 1's pitch at azimuth 0, theta_az90 at 90 deg.
    np.testing.assert_allclose(sp.blade_pitch(pose, 0.0, closure=closure, model=m)[:, 0], cmds[:, 1], atol=1e-12)
    np.testing.assert_allclose(sp.blade_pitch(pose, np.pi / 2, closure=closure, model=m)[:, 0], cmds[:, 2],
                               atol=1e-12)
    # mix = servo_angles(plate_pose), in one call or with the pose returned
    # (the mixer reuses the pose's sines and cosines: equal to round-off).
    phi, pose2 = sp.mix(cmds, closure=closure, model=m, return_pose=True)
    assert phi.shape == (len(cmds), m.servo_count)
    np.testing.assert_array_equal(pose2, pose)
    np.testing.assert_allclose(phi, sp.servo_angles(pose, model=m), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(sp.mix(cmds[:, 0], cmds[:, 1], cmds[:, 2], closure=closure, model=m), phi)
    # the servo travel is the mixer's
    assert np.all((phi > m.servo_min) & (phi < m.servo_max))


@pytest.mark.parametrize("name", TEMPLATES)
def test_harmonic_mixer_delivers_the_first_harmonic(rng, name):
    # blade 1's pitch over a revolution, from blade_pitch and numpy's FFT, in
    # blade 1's azimuth psi = theta_t + psi_1 (psi_1 that of s u, s = +1 ccw,
    # -1 cw): mean = collective, first harmonic s (lateral cos psi - longitudinal sin psi).
    m = MODELS[name]
    d = sp.design_command(model=m)[0]
    cmds = np.column_stack([d + rng.uniform(-0.1, 0.15, 30), rng.uniform(-0.12, 0.12, (30, 2))])
    phi, pose = sp.mix_harmonic(cmds, model=m, return_pose=True)
    np.testing.assert_array_equal(pose, sp.plate_pose_harmonic(cmds[:, 0], cmds[:, 1], cmds[:, 2], model=m))
    np.testing.assert_allclose(phi, sp.servo_angles(pose, model=m), rtol=0, atol=1e-14)
    N = 360
    theta = sp.blade_pitch(pose[:, None, :], 2 * np.pi * np.arange(N) / N, model=m)[..., 0]
    F = np.fft.rfft(theta, axis=1) / N
    sign = -1.0 if m.params.rotor.rotation == "cw" else 1.0
    u = np.asarray(m.params.rotor.blade.feathering_axis)
    G = F[:, 1] * np.exp(-1j * np.arctan2(-sign * u[2], sign * u[0]))  # the coefficient in psi
    np.testing.assert_allclose(F[:, 0].real, cmds[:, 0], rtol=0, atol=1e-13)
    np.testing.assert_allclose(2 * G.real, sign * cmds[:, 1], rtol=0, atol=1e-13)
    np.testing.assert_allclose(-2 * G.imag, -sign * cmds[:, 2], rtol=0, atol=1e-13)
    # A cyclic left out is zero (a collective alone, or a lateral alone).
    np.testing.assert_array_equal(sp.mix_harmonic(0.1, 0.02, model=m), sp.mix_harmonic(0.1, 0.02, 0.0, model=m))
    np.testing.assert_array_equal(sp.mix_harmonic(0.1, model=m), sp.mix_harmonic(0.1, 0.0, 0.0, model=m))


@pytest.mark.parametrize("name,closure", CLOSED)
def test_collective_alone_levels_the_plate(name, closure):
    m = MODELS[name]
    d = sp.design_command(model=m)[0]
    for th in d + np.array([-0.1, 0.0, 0.05, 0.15]):
        pose = sp.plate_pose(th, th, th, closure=closure, model=m)
        np.testing.assert_allclose(pose[1:], 0, atol=1e-14)
        psi = np.linspace(0, 2 * np.pi, 13)
        np.testing.assert_allclose(sp.blade_pitch(pose, psi, closure=closure, model=m), th, atol=1e-13)


@pytest.mark.parametrize("name", TEMPLATES)
def test_every_rod_and_link_closes(rng, name):
    # the servo angles and blade pitches put every pushrod and pitch link at
    # its length, the points from bodies.py (docs/model.md section 2, not the
    # library's frames)
    m = MODELS[name]
    P = m.params
    poses = reachable_poses(rng, 30, model=m, h=5e-3, a=0.15, b=0.15)
    psi = rng.uniform(0, 2 * np.pi, 30)
    phi = sp.servo_angles(poses, model=m)
    theta = sp.blade_pitch(poses, psi, model=m)
    want = [s.rod for s in P.servos] + [P.rotor.blade.link] * m.blades
    for k in range(30):
        rods = [b for b in bodies.bodies(P, phi[k], poses[k], psi[k], theta[k]) if b[0] == "rod"]
        lengths = [np.linalg.norm(b[2] - b[3]) for b in rods]
        assert len(lengths) == m.servo_count + m.blades
        np.testing.assert_allclose(sorted(lengths), sorted(want), rtol=0, atol=1e-15)


# Blade k sees what blade 1 sees 2 pi (k - 1) / n_b later when the ring turns
# with the plate (relative) or has two blades; a driver pin keeps one ring
# radial in its plane, which breaks that symmetry for n_b > 2 at second order.
SYMMETRIC = [(t, c) for t, c in CLOSED if MODELS[t].params.rotor.ring_yaw == "relative" or MODELS[t].blades <= 2]


@pytest.mark.parametrize("name,closure", SYMMETRIC)
def test_blade_k_is_blade_1_turned(rng, name, closure):
    m = MODELS[name]
    pose = reachable_poses(rng, 100, model=m, h=5e-3, a=0.15, b=0.15)
    psi = rng.uniform(0, 2 * np.pi, 100)
    a = sp.blade_pitch(pose, psi, closure=closure, model=m)
    for k in range(m.blades):
        b = sp.blade_pitch(pose, psi + 2 * np.pi * k / m.blades, closure=closure, model=m)
        np.testing.assert_allclose(a[:, k], b[:, 0], atol=1e-13)


def test_paper_closure_differs_a_little_along_the_paper_motion(paper_run):
    # docs/model.md: up to about 0.36 deg of blade pitch along the paper's motion.
    r = paper_run["exact"]
    ex = sp.blade_pitch(r["pose"], r["azimuth"])
    pa = sp.blade_pitch(r["pose"], r["azimuth"], closure="paper")
    np.testing.assert_allclose(ex, r["theta_b"], rtol=0, atol=1e-14)  # the dynamics' own pitch, to round-off
    worst = np.degrees(np.abs(pa - ex).max())
    assert 0.3 < worst < 0.4, worst


@pytest.mark.parametrize("name", [t for t in TEMPLATES if "paper" not in MODELS[t].closures])
def test_paper_closure_is_refused_off_the_papers_rotor(name):
    m = MODELS[name]
    for call in (lambda: sp.blade_pitch([0, 0, 0], 0.0, closure="paper", model=m),
                 lambda: sp.mix(0.05, 0.05, 0.05, closure="paper", model=m)):
        with pytest.raises(sp.InputError) as e:
            call()
        assert e.value.code == sp.Error.closure_unsupported and not isinstance(e.value, sp.KinematicsError)


@pytest.mark.parametrize("name", TEMPLATES)
def test_tilt_angles(rng, name):
    # the slope along radial(psi) from the plate normal n = R_NR e_y (bodies.py):
    # atan(-(n . radial) / n_y); sigma_z at psi = 0, sigma_x at 90 deg.
    m = MODELS[name]
    P = m.params
    pose = random_poses(rng, 100)
    n = np.array([bodies.plate_rotation(P, a, b) @ bodies.EY for _, a, b in pose])
    for psi in (0.0, 0.7, np.pi / 2, 2.5):
        radial = np.array([np.cos(psi), 0, -np.sin(psi)])
        np.testing.assert_allclose(sp.slope(pose, psi, model=m), np.arctan(-(n @ radial) / n[:, 1]), atol=1e-15)
    tilt = sp.tilt_angles(pose, model=m)
    np.testing.assert_allclose(tilt[:, 0], sp.slope(pose, 0.0, model=m), atol=1e-15)
    np.testing.assert_allclose(tilt[:, 1], sp.slope(pose, np.pi / 2, model=m), atol=1e-15)
    # pose_from_tilt gives a pose with the same normal
    ab = sp.pose_from_tilt(tilt, model=m)
    n2 = np.array([bodies.plate_rotation(P, a, b) @ bodies.EY for a, b in ab])
    np.testing.assert_allclose(n2, n, atol=1e-15)
    if P.plate.guide_azimuth == 0:  # the paper's eq. 17-20
        np.testing.assert_allclose(tilt[:, 0], pose[:, 1], atol=1e-15)
        np.testing.assert_allclose(ab, pose[:, 1:], atol=1e-14)


def test_paper_example_magnitudes(paper_run):
    # docs/model.md: |h| ~ 8.0 mm, |alpha| ~ 12.2 deg, |beta| ~ 14.5 deg, |theta_b| ~ 20 deg.
    pose = paper_run["exact"]["pose"]
    assert np.abs(pose[:, 0]).max() * 1e3 == pytest.approx(8.0, abs=0.05)
    assert np.degrees(np.abs(pose[:, 1]).max()) == pytest.approx(12.2, abs=0.05)
    assert np.degrees(np.abs(pose[:, 2]).max()) == pytest.approx(14.5, abs=0.05)
    assert np.degrees(np.abs(paper_run["exact"]["theta_b"]).max()) == pytest.approx(20.0, abs=0.1)
