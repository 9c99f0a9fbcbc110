"""Batches: one call over many rows equals one call per row, inputs
broadcast over their leading dimensions, odd layouts are accepted."""

import numpy as np
import pytest

import swashplate as sp
from conftest import random_states, reachable_poses

N = 40


@pytest.fixture
def data(rng):
    pose = reachable_poses(rng, N, h=5e-3, a=0.15, b=0.15)
    q, qd, qdd = random_states(rng, N)
    return {
        "pose": pose,
        "phi": sp.servo_angles(pose),
        "psi": rng.uniform(0, 2 * np.pi, N),
        "xdot": rng.uniform(-1, 1, (N, 3)) * [0.05, 5, 5],
        "w": rng.uniform(10, 20, N),
        "phid": rng.uniform(-6, 6, (N, 3)),
        "phidd": rng.uniform(-80, 80, (N, 3)),
        "cmd": np.column_stack([rng.uniform(-0.1, 0.15, N), rng.uniform(-0.1, 0.1, N), rng.uniform(-0.1, 0.1, N)]),
        "q": q, "qd": qd, "qdd": qdd,
        "mb": rng.uniform(-0.6, 0.6, (N, 2)),
    }


# (function, names of the batched arguments in `data`, keyword arguments)
CASES = [
    (sp.servo_angles, ["pose"], {}),
    (sp.direct_kinematics, ["phi"], {}),
    (sp.closure_residual, ["pose", "phi"], {}),
    (sp.nr_jacobian, ["pose"], {}),
    (sp.nr_jacobian, ["pose", "phi"], {}),
    (sp.nr_bias, ["pose", "xdot"], {}),
    (sp.nr_pose_rates, ["pose", "phid"], {}),
    (sp.blade_pitch, ["pose", "psi"], {}),
    (sp.blade_pitch, ["pose", "psi"], {"variant": "paper"}),
    (sp.rotor_jacobian, ["pose", "psi"], {"variant": "paper"}),
    (sp.rotor_bias, ["pose", "psi", "xdot", "w"], {}),
    (sp.plate_pose, ["cmd"], {"variant": "paper"}),
    (sp.mix, ["cmd"], {}),
    (sp.tilt_angles, ["pose"], {}),
    (sp.euler_from_tilt, ["psi2"], {}),
    (sp.slope, ["pose", "psi"], {}),
    (sp.assembly_resultant, ["phi", "psi"], {}),
]


@pytest.mark.parametrize("f,args,kw", CASES, ids=lambda c: getattr(c, "__name__", None))
def test_batch_equals_loop(data, f, args, kw):
    data["psi2"] = np.column_stack([data["psi"] * 0.05, -data["psi"] * 0.04])
    batch = f(*[data[a] for a in args], **kw)
    assert batch.shape[0] == N
    for k in range(N):
        one = f(*[data[a][k] for a in args], **kw)
        np.testing.assert_array_equal(batch[k], one)


def test_batch_equals_loop_for_tuples_and_dicts(data):
    xd, xdd = sp.nr_pose_accelerations(data["pose"], data["phid"], data["phidd"])
    for k in range(0, N, 7):
        a, b = sp.nr_pose_accelerations(data["pose"][k], data["phid"][k], data["phidd"][k])
        np.testing.assert_array_equal(xd[k], a)
        np.testing.assert_array_equal(xdd[k], b)
    seeds = sp.direct_kinematics(data["q"][:, :3])
    r = sp.inverse_dynamics(data["q"], data["qd"], data["qdd"], data["mb"], seed=seeds)
    m = sp.dependent_motion(data["q"], data["qd"], data["qdd"], seed=seeds)
    for k in range(0, N, 7):
        one = sp.inverse_dynamics(data["q"][k], data["qd"][k], data["qdd"][k], data["mb"][k], seed=seeds[k])
        np.testing.assert_array_equal(r["tau"][k], one["tau"])
        assert r["tau_t"][k] == one["tau_t"] and isinstance(one["tau_t"], float)
        for part in sp.PARTS:
            np.testing.assert_array_equal(r["parts"][part]["tau"][k], one["parts"][part]["tau"])
            assert r["inertia"][part]["tau_t"][k] == one["inertia"][part]["tau_t"]
        for key, v in one["motion"].items():
            np.testing.assert_array_equal(r["motion"][key][k], v)
            np.testing.assert_array_equal(m[key][k], v)


def test_assembly_modes_batch_is_a_list(data):
    modes = sp.assembly_modes(data["phi"][:3])
    assert isinstance(modes, list) and len(modes) == 3
    for k in range(3):
        np.testing.assert_array_equal(modes[k]["poses"], sp.assembly_modes(data["phi"][k])["poses"])


def test_simulate_equals_a_time_series_batch():
    sc = sp.Scenario.paper()
    sc.t_end = 0.5
    r = sp.simulate(sc)
    s = sc.sample(sc.times())
    b = sp.inverse_dynamics(s["q"], s["qd"], s["qdd"], s["moments"], series=True)  # tracked row to row
    # The same states and loads; run_scenario seeds each Newton with the pose
    # extrapolated over dt, the batch with the previous pose: equal to round-off.
    for key in ("tau", "tau_t"):
        np.testing.assert_allclose(r[key], b[key], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r["simplified"]["tau"], b["simplified"]["tau"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r["pose"], b["motion"]["pose"], rtol=0, atol=1e-14)
    np.testing.assert_array_equal(r["phi"], s["q"][:, :3])
    np.testing.assert_array_equal(r["t"], sc.times())
    assert r["pose"] is r["motion"]["pose"] and r["theta_b"] is r["motion"]["theta_b"]


# Two unrelated, reachable states (servo angles of +-0.9 rad): tracked from
# one to the other as a time series, Newton jumps to another assembly mode and
# blade 1's pitch link no longer reaches (26.88 mm short); each from the
# reference, both are fine.
UNRELATED_Q = np.array([[-0.8910553185365497, 0.7679362844562266, 0.17723379978481335, 5.932877800316785],
                        [0.7823106816520194, -0.5363160550152177, 0.34988424359421344, 4.903359916353127]])


def test_unrelated_rows_are_independent_by_default():
    q, z = UNRELATED_Q, np.zeros((2, 4))
    r = sp.inverse_dynamics(q, z, z)
    m = sp.dependent_motion(q, z, z)
    # the default is batch_inverse_dynamics's: each row from direct_kinematics
    seeds = sp.direct_kinematics(q[:, :3])
    np.testing.assert_array_equal(r["tau"], sp.inverse_dynamics(q, z, z, seed=seeds)["tau"])
    np.testing.assert_array_equal(m["pose"], seeds)  # the static pose is the direct kinematics
    for k in range(2):  # and a row does not depend on its neighbours
        np.testing.assert_array_equal(r["tau"][k], sp.inverse_dynamics(q[k], z[k], z[k])["tau"])
        np.testing.assert_array_equal(r["tau"][::-1][k], sp.inverse_dynamics(q[::-1], z, z)["tau"][k])
    np.testing.assert_allclose(sp.closure_residual(r["motion"]["pose"], q[:, :3]), 0, atol=1e-15)
    # the time series, asked for explicitly, jumps modes (what the default did before)
    with pytest.raises(sp.KinematicsError, match=r"^row 1: upper rod of blade 1 \(D1E1\) cannot reach") as e:
        sp.inverse_dynamics(q, z, z, series=True)
    assert e.value.row == 1 and e.value.code == sp.Error.upper_rod_unreachable
    with pytest.raises(sp.KinematicsError):
        sp.dependent_motion(q, z, z, series=True)
    with pytest.raises(sp.InputError, match="either seed or series"):
        sp.inverse_dynamics(q, z, z, seed=seeds, series=True)


def test_broadcasting(data):
    pose, psi = data["pose"], data["psi"]
    # one pose, many azimuths; many poses, one azimuth; an outer product
    a = sp.blade_pitch(pose[0], psi)
    assert a.shape == (N, 2)
    np.testing.assert_array_equal(a, sp.blade_pitch(np.tile(pose[0], (N, 1)), psi))
    b = sp.blade_pitch(pose, 0.3)
    np.testing.assert_array_equal(b, sp.blade_pitch(pose, np.full(N, 0.3)))
    c = sp.blade_pitch(pose[:, None, :], psi[None, :5])
    assert c.shape == (N, 5, 2)
    np.testing.assert_array_equal(c[7, 3], sp.blade_pitch(pose[7], psi[3]))
    # three separate command arrays broadcast as well
    np.testing.assert_array_equal(sp.mix(0.05, data["cmd"][:, 1], 0.0),
                                  sp.mix(np.column_stack([np.full(N, 0.05), data["cmd"][:, 1], np.zeros(N)])))
    # the default blade moments broadcast against a batch of states
    r = sp.inverse_dynamics(data["q"], data["qd"], data["qdd"], seed=sp.direct_kinematics(data["q"][:, :3]))
    np.testing.assert_array_equal(r["simplified"]["tau"], 0)


def test_shapes_and_layouts(data):
    pose = data["pose"]
    grid = pose[:24].reshape(2, 3, 4, 3)
    assert sp.servo_angles(grid).shape == (2, 3, 4, 3)
    np.testing.assert_array_equal(sp.servo_angles(grid).reshape(24, 3), sp.servo_angles(pose[:24]))
    assert sp.nr_jacobian(grid).shape == (2, 3, 4, 3, 3)
    assert sp.servo_angles(np.zeros((0, 3))).shape == (0, 3)
    assert sp.inverse_dynamics(np.zeros((0, 4)), np.zeros(4), np.zeros(4))["tau"].shape == (0, 3)
    # non-contiguous, Fortran order, float32, integers and lists
    wide = np.zeros((N, 6))
    wide[:, ::2] = pose
    np.testing.assert_array_equal(sp.servo_angles(wide[:, ::2]), sp.servo_angles(pose))
    np.testing.assert_array_equal(sp.servo_angles(np.asfortranarray(pose)), sp.servo_angles(pose))
    np.testing.assert_array_equal(sp.servo_angles(pose.astype(np.float32)),
                                  sp.servo_angles(pose.astype(np.float32).astype(float)))
    np.testing.assert_array_equal(sp.servo_angles([0, 0, 0]), sp.servo_angles(np.zeros(3, dtype=int)))
    # scalars come back as floats, arrays as float64 arrays
    assert isinstance(sp.slope([0, 0.1, 0.2], 0.5), float)
    assert sp.servo_angles(pose).dtype == np.float64
    r = sp.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4))
    assert isinstance(r["tau_t"], float) and r["tau"].shape == (3,)


def test_inputs_are_not_modified(data):
    pose = data["pose"].copy()
    sp.servo_angles(data["pose"])
    sp.track_pose(data["phi"], data["pose"])
    np.testing.assert_array_equal(pose, data["pose"])
