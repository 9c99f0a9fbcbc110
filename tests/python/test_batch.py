"""Batches: one call over many rows equals one call per row, inputs
broadcast over their leading dimensions, odd layouts are accepted; on
Table 1 and on a 4-servo, 4-blade template (servo arrays (..., n), blade
arrays (..., n_b))."""

import numpy as np
import pytest

import swashplate as sp
from conftest import random_states, reachable_poses

N = 40
MODELS = {"table1": sp.Model(), "h4-90": sp.Model(sp.Params.template("h4-90"))}


@pytest.fixture(params=list(MODELS))
def data(rng, request):
    m = MODELS[request.param]
    pose = reachable_poses(rng, N, model=m, h=5e-3, a=0.15, b=0.15)
    d = sp.design_command(model=m)
    return {
        "model": m,
        "pose": pose,
        "phi": sp.servo_angles(pose, model=m),
        "psi": rng.uniform(0, 2 * np.pi, N),
        "xdot": rng.uniform(-1, 1, (N, 3)) * [0.05, 5, 5],
        "w": rng.uniform(10, 20, N),
        "phid": rng.uniform(-6, 6, (N, m.servo_count)),
        "phidd": rng.uniform(-80, 80, (N, m.servo_count)),
        "cmd": d + np.column_stack([rng.uniform(-0.1, 0.15, N), rng.uniform(-0.1, 0.1, N), rng.uniform(-0.1, 0.1, N)]),
        "state": random_states(rng, N, m),
        "mb": rng.uniform(-0.6, 0.6, (N, m.blades)),
        "tilt": np.column_stack([rng.uniform(-0.2, 0.2, N), rng.uniform(-0.2, 0.2, N)]),
    }


# (function, names of the batched arguments in `data`, keyword arguments)
CASES = [
    (sp.servo_angles, ["pose"], {}),
    (sp.direct_kinematics, ["phi"], {}),
    (sp.closure_residual, ["pose", "phi"], {}),
    (sp.binding, ["pose", "phi"], {}),
    (sp.servo_jacobian, ["pose"], {}),
    (sp.servo_jacobian, ["pose", "phi"], {}),
    (sp.servo_bias, ["pose", "xdot"], {}),
    (sp.pose_rates, ["pose", "phid"], {}),
    (sp.blade_pitch, ["pose", "psi"], {}),
    (sp.rotor_jacobian, ["pose", "psi"], {}),
    (sp.rotor_bias, ["pose", "psi", "xdot", "w"], {}),
    (sp.plate_pose, ["cmd"], {}),
    (sp.mix, ["cmd"], {}),
    (sp.mix_harmonic, ["cmd"], {}),
    (sp.tilt_angles, ["pose"], {}),
    (sp.pose_from_tilt, ["tilt"], {}),
    (sp.slope, ["pose", "psi"], {}),
    (sp.assembly_resultant, ["phi", "psi"], {}),
]


@pytest.mark.parametrize("f,args,kw", CASES, ids=lambda c: getattr(c, "__name__", None))
def test_batch_equals_loop(data, f, args, kw):
    m = data["model"]
    batch = f(*[data[a] for a in args], **kw, model=m)
    assert batch.shape[0] == N
    for k in range(N):
        one = f(*[data[a][k] for a in args], **kw, model=m)
        np.testing.assert_array_equal(batch[k], one)


def test_paper_closure_batches(data):
    m = data["model"]
    cases = ((sp.blade_pitch, ["pose", "psi"]), (sp.rotor_jacobian, ["pose", "psi"]), (sp.plate_pose, ["cmd"]))
    if "paper" not in m.closures:  # the paper's rotor's only: the first row says so
        for f, args in cases:
            with pytest.raises(sp.InputError, match="^row 0: ") as e:
                f(*[data[a] for a in args], closure="paper", model=m)
            assert e.value.code == sp.Error.closure_unsupported
        return
    for f, args in cases:
        batch = f(*[data[a] for a in args], closure="paper", model=m)
        for k in range(0, N, 5):
            np.testing.assert_array_equal(batch[k], f(*[data[a][k] for a in args], closure="paper", model=m))


def test_batch_equals_loop_for_tuples_and_dicts(data):
    m = data["model"]
    xd, xdd = sp.pose_accelerations(data["pose"], data["phid"], data["phidd"], model=m)
    for k in range(0, N, 7):
        a, b = sp.pose_accelerations(data["pose"][k], data["phid"][k], data["phidd"][k], model=m)
        np.testing.assert_array_equal(xd[k], a)
        np.testing.assert_array_equal(xdd[k], b)
    s = data["state"]
    seeds = sp.direct_kinematics(s["phi"], model=m, ignore_travel=True)  # random states, some beyond the travel
    r = sp.inverse_dynamics(**s, moments=data["mb"], seed=seeds, model=m)
    mo = sp.dependent_motion(**s, seed=seeds, model=m)
    for k in range(0, N, 7):
        row = {key: v[k] for key, v in s.items()}
        one = sp.inverse_dynamics(**row, moments=data["mb"][k], seed=seeds[k], model=m)
        np.testing.assert_array_equal(r["tau"][k], one["tau"])
        np.testing.assert_array_equal(r["pose_force"][k], one["pose_force"])
        assert r["tau_t"][k] == one["tau_t"] and isinstance(one["tau_t"], float)
        for part in sp.PARTS:
            np.testing.assert_array_equal(r["parts"][part]["tau"][k], one["parts"][part]["tau"])
            assert r["inertia"][part]["tau_t"][k] == one["inertia"][part]["tau_t"]
        for key, v in one["motion"].items():
            np.testing.assert_array_equal(r["motion"][key][k], v)
            np.testing.assert_array_equal(mo[key][k], v)


def test_assembly_modes_batch_is_a_list(data):
    m = data["model"]
    modes = sp.assembly_modes(data["phi"][:3], model=m)
    assert isinstance(modes, list) and len(modes) == 3
    for k in range(3):
        np.testing.assert_array_equal(modes[k]["poses"], sp.assembly_modes(data["phi"][k], model=m)["poses"])


@pytest.mark.parametrize("name", ["table1", "h4-90"])
def test_simulate_equals_a_time_series_batch(name):
    m = MODELS[name]
    sc = sp.Scenario.paper()
    sc.t_end = 0.5
    if name != "table1":
        for t in sc.servos:
            t.terms[0].amplitude *= 0.5
    r = sp.simulate(sc, model=m)
    s = sc.sample(sc.times(), model=m)
    b = sp.inverse_dynamics(**s, series=True, model=m)  # tracked row to row
    # The same states and loads (the undriven fourth servo follows the plate in
    # both); run_scenario seeds each Newton with the pose extrapolated over dt,
    # the batch with the previous pose: equal to round-off (measured: 4e-14 of the largest tau_t).
    for key in ("tau", "tau_t"):
        np.testing.assert_allclose(r[key], b[key], rtol=0, atol=1e-13 * np.abs(r[key]).max())
    np.testing.assert_allclose(r["simplified"]["tau"], b["simplified"]["tau"], rtol=0,
                               atol=1e-14 * np.abs(r["tau"]).max())
    np.testing.assert_allclose(r["pose"], b["motion"]["pose"], rtol=0, atol=1e-14)
    for key in ("phi", "phi_dot", "azimuth", "moments"):
        np.testing.assert_allclose(r[key], s[key], rtol=0, atol=1e-13, err_msg=key)
    np.testing.assert_array_equal(r["t"], sc.times())
    assert r["pose"] is r["motion"]["pose"] and r["theta_b"] is r["motion"]["theta_b"]


# Two unrelated, reachable states (servo angles of +-0.9 rad): Newton from one
# to the other jumps to another assembly mode; a time series detects the
# jump and recovers the working mode by continuation.
UNRELATED = np.array([[-0.8910553185365497, 0.7679362844562266, 0.17723379978481335],
                      [0.7823106816520194, -0.5363160550152177, 0.34988424359421344]])
UNRELATED_AZIMUTH = np.array([5.932877800316785, 4.903359916353127])


def test_unrelated_rows_are_independent_by_default():
    phi, az, z = UNRELATED, UNRELATED_AZIMUTH, np.zeros((2, 3))
    r = sp.inverse_dynamics(phi, z, z, az, 0.0)
    m = sp.dependent_motion(phi, z, z, az, 0.0)
    # the default is batch_inverse_dynamics's: each row from direct_kinematics
    seeds = sp.direct_kinematics(phi)
    np.testing.assert_array_equal(r["tau"], sp.inverse_dynamics(phi, z, z, az, 0.0, seed=seeds)["tau"])
    np.testing.assert_array_equal(m["pose"], seeds)  # the static pose is the direct kinematics
    for k in range(2):  # and a row does not depend on its neighbours
        np.testing.assert_array_equal(r["tau"][k], sp.inverse_dynamics(phi[k], z[k], z[k], az[k], 0.0)["tau"])
        np.testing.assert_array_equal(r["tau"][::-1][k], sp.inverse_dynamics(phi[::-1], z, z, az[::-1], 0.0)["tau"][k])
    np.testing.assert_allclose(sp.closure_residual(r["motion"]["pose"], phi), 0, atol=1e-15)
    # Newton alone from row 0's pose lands in another assembly mode ...
    other = sp.track_pose(phi[1], seeds[0])
    assert np.abs(other - seeds[1]).max() > 1 and np.abs(sp.closure_residual(other, phi[1])).max() < 1e-15
    # ... which the time series detects and recovers
    s = sp.inverse_dynamics(phi, z, z, az, 0.0, series=True)
    np.testing.assert_allclose(s["motion"]["pose"], seeds, rtol=0, atol=1e-15)
    np.testing.assert_allclose(s["tau"], r["tau"], rtol=0, atol=1e-16)
    with pytest.raises(sp.InputError, match="either seed or series"):
        sp.inverse_dynamics(phi, z, z, az, 0.0, seed=seeds, series=True)


def test_broadcasting(data):
    m = data["model"]
    pose, psi, nb = data["pose"], data["psi"], m.blades
    # one pose, many azimuths; many poses, one azimuth; an outer product
    a = sp.blade_pitch(pose[0], psi, model=m)
    assert a.shape == (N, nb)
    np.testing.assert_array_equal(a, sp.blade_pitch(np.tile(pose[0], (N, 1)), psi, model=m))
    b = sp.blade_pitch(pose, 0.3, model=m)
    np.testing.assert_array_equal(b, sp.blade_pitch(pose, np.full(N, 0.3), model=m))
    c = sp.blade_pitch(pose[:, None, :], psi[None, :5], model=m)
    assert c.shape == (N, 5, nb)
    np.testing.assert_array_equal(c[7, 3], sp.blade_pitch(pose[7], psi[3], model=m))
    # three separate command arrays broadcast as well
    d = data["cmd"][:, 1]
    np.testing.assert_array_equal(sp.mix(0.05, d, 0.0, model=m),
                                  sp.mix(np.column_stack([np.full(N, 0.05), d, np.zeros(N)]), model=m))
    # scalar rotor states and the default blade moments broadcast against a batch of servo states
    s = data["state"]
    r = sp.inverse_dynamics(s["phi"], s["phi_dot"], s["phi_ddot"], 0.3, 15.0, model=m)
    np.testing.assert_array_equal(r["simplified"]["tau"], 0)
    one = sp.inverse_dynamics(s["phi"][4], s["phi_dot"][4], s["phi_ddot"][4], 0.3, 15.0, model=m)
    np.testing.assert_array_equal(r["tau"][4], one["tau"])


def test_shapes_and_layouts(data):
    m = data["model"]
    n = m.servo_count
    pose = data["pose"]
    grid = pose[:24].reshape(2, 3, 4, 3)
    assert sp.servo_angles(grid, model=m).shape == (2, 3, 4, n)
    np.testing.assert_array_equal(sp.servo_angles(grid, model=m).reshape(24, n), sp.servo_angles(pose[:24], model=m))
    assert sp.servo_jacobian(grid, model=m).shape == (2, 3, 4, n, 3)
    assert sp.rotor_jacobian(grid, 0.0, model=m).shape == (2, 3, 4, m.blades, 4)
    assert sp.servo_angles(np.zeros((0, 3)), model=m).shape == (0, n)
    z = np.zeros(n)
    assert sp.inverse_dynamics(np.zeros((0, n)), z, z, 0.0, 0.0, model=m)["tau"].shape == (0, n)
    # non-contiguous, Fortran order, float32, integers and lists
    wide = np.zeros((N, 6))
    wide[:, ::2] = pose
    np.testing.assert_array_equal(sp.servo_angles(wide[:, ::2], model=m), sp.servo_angles(pose, model=m))
    np.testing.assert_array_equal(sp.servo_angles(np.asfortranarray(pose), model=m), sp.servo_angles(pose, model=m))
    np.testing.assert_array_equal(sp.servo_angles(pose.astype(np.float32), model=m),
                                  sp.servo_angles(pose.astype(np.float32).astype(float), model=m))
    np.testing.assert_array_equal(sp.servo_angles([0, 0, 0], model=m), sp.servo_angles(np.zeros(3, dtype=int), model=m))
    # scalars come back as floats, arrays as float64 arrays
    assert isinstance(sp.slope([0, 0.1, 0.2], 0.5, model=m), float)
    assert sp.servo_angles(pose, model=m).dtype == np.float64
    r = sp.inverse_dynamics(m.phi_ref, z, z, 0.0, 0.0, model=m)
    assert isinstance(r["tau_t"], float) and r["tau"].shape == (n,) and isinstance(r["motion"]["binding"], float)
    # the servo width is the model's
    with pytest.raises(sp.InputError, match=rf"phi must have a last dimension of {n}, got shape \({n + 1},\)"):
        sp.direct_kinematics(np.zeros(n + 1), model=m)


def test_inputs_are_not_modified(data):
    m = data["model"]
    pose = data["pose"].copy()
    sp.servo_angles(data["pose"], model=m)
    sp.track_pose(data["phi"], data["pose"], model=m)
    np.testing.assert_array_equal(pose, data["pose"])
