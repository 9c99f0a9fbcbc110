"""Params and Model: Table 1 defaults, in-place edits, validate(), ParamsError."""

import copy
import re

import numpy as np
import pytest

import swashplate as sp


def test_table1_values_in_si():
    p = sp.Params.table1()
    g = p.geometry
    assert (g.L, g.r, g.H, g.l_BC, g.H_R, g.L_R, g.r_R, g.l_ED) == pytest.approx(
        (25e-3, 44.5e-3, 60e-3, 60e-3, 60e-3, 30e-3, 30e-3, 60e-3), rel=1e-15)
    m = p.mass
    assert [r.mass for r in m.rocker] == pytest.approx([1.776e-3, 1.702e-3, 1.702e-3])
    assert [r.com for r in m.rocker] == pytest.approx([12.02e-3, 11.73e-3, 11.73e-3])
    assert m.rocker[0].inertia_z == pytest.approx(1.776e-3 * 25e-3**2 / 12)
    assert m.plate_mass == pytest.approx(58.53e-3)
    assert (m.plate_inertia.xx, m.plate_inertia.yy, m.plate_inertia.zz) == pytest.approx((13.403e-6, 26.591e-6, 13.403e-6))
    assert m.ring_mass == pytest.approx(52.32e-3)
    assert m.grip_mass == pytest.approx(85.56e-3)
    assert (m.grip_com_x, m.grip_com_z) == pytest.approx((1.68e-3, 54.74e-3))
    assert m.blade_mass == 0 and m.lower_rod_mass == 0 and m.upper_rod_mass == 0
    assert m.blade_inertia.xx == pytest.approx(793.943e-6)
    assert p.gravity == 9.81
    assert [(s.min, s.max) for s in p.servo] == [(-np.pi / 3, np.pi / 3)] * 3
    assert p.validate() == []
    # Params() is Table 1 too.
    assert repr(sp.Params()) == repr(p)


def test_nested_fields_edit_in_place():
    p = sp.Params()
    p.geometry.L = 0.03
    p.mass.rocker[1].mass = 2e-3
    p.mass.plate_inertia.yy = 3e-5
    p.servo[2].max = 0.5
    assert p.geometry.L == 0.03
    assert p.mass.rocker[1].mass == 2e-3
    assert p.mass.plate_inertia.yy == 3e-5
    assert p.servo[2].max == 0.5
    # A reference outlives a temporary owner expression.
    r = sp.Params().mass.rocker[0]
    assert r.mass == pytest.approx(1.776e-3)


def test_array_fields_assign_from_sequences():
    p = sp.Params()
    p.servo = [sp.ServoRange(-0.5, 0.6)] * 3
    assert [(s.min, s.max) for s in p.servo] == [(-0.5, 0.6)] * 3
    p.mass.rocker = [sp.RockerMass(1e-3, 1e-2, 1e-8)] * 3
    assert p.mass.rocker[2].com == 1e-2
    with pytest.raises(ValueError, match="needs 3 items"):
        p.servo = [sp.ServoRange()]


def test_copies_are_independent():
    p = sp.Params()
    for q in (p.copy(), copy.copy(p), copy.deepcopy(p)):
        q.geometry.r = 0.05
        q.mass.rocker[0].mass = 1.0
        assert p.geometry.r == 44.5e-3
        assert p.mass.rocker[0].mass == pytest.approx(1.776e-3)


def test_validate_names_fields():
    p = sp.Params()
    p.geometry.l_BC = 0.07
    p.mass.plate_inertia.yy = 1.0  # breaks the triangle inequality
    p.servo[1].min = 0.1
    p.mass.grip_mass = -1
    fields = [f for f, _ in p.validate()]
    assert "geometry.l_BC" in fields
    assert "mass.plate_inertia.yy" in fields
    assert "servo2" in fields
    assert "mass.grip_mass" in fields
    for f, msg in p.validate():
        assert isinstance(f, str) and isinstance(msg, str) and msg


def test_model_rejects_invalid_params():
    p = sp.Params()
    p.geometry.H = -1
    with pytest.raises(sp.ParamsError) as e:
        sp.Model(p)
    assert isinstance(e.value, ValueError)
    assert ("geometry.H", "must be positive, got -1") in e.value.issues
    assert "geometry.H" in str(e.value)


def test_model_exposes_geometry():
    m = sp.Model()
    assert (m.L, m.r, m.H, m.l_BC, m.H_R, m.L_R, m.r_R, m.l_ED, m.gravity) == pytest.approx(
        (25e-3, 44.5e-3, 60e-3, 60e-3, 60e-3, 30e-3, 30e-3, 60e-3, 9.81))
    c30 = np.sqrt(3) / 2
    B = np.array([[0.0445, 0, 0], [-0.02225, 0, 0.0445 * c30], [-0.02225, 0, -0.0445 * c30]])
    np.testing.assert_allclose(m.plate_balls, B, rtol=1e-15, atol=1e-18)
    np.testing.assert_allclose(m.pivots, B + [0.025, 0, 0], rtol=1e-15, atol=1e-18)
    np.testing.assert_array_equal(m.servo_min, [-np.pi / 3] * 3)
    # The model keeps its own copy of the parameters.
    p = sp.Params()
    m2 = sp.Model(p)
    p.geometry.L = 1.0
    assert m2.L == 25e-3 and m2.params.geometry.L == 25e-3


def test_model_argument_changes_results():
    p = sp.Params()
    p.geometry.L = 30e-3  # a longer rocker needs smaller angles for the same pose
    pose = [2e-3, 0.05, -0.04]
    a = sp.servo_angles(pose)
    b = sp.servo_angles(pose, model=sp.Model(p))
    assert np.all(np.abs(b) < np.abs(a))
    assert np.array_equal(sp.servo_angles(pose, model=sp.Model()), a)
    # a Params is as good as the Model built from it, bit for bit
    assert np.array_equal(sp.servo_angles(pose, model=p), b)
    with pytest.raises(TypeError, match="swashplate.Model, a swashplate.Params or None"):
        sp.servo_angles(pose, model="table1")


POSE, PHI, Q = [2e-3, 0.05, -0.04], [0.05, -0.02, 0.03], [0.05, -0.02, 0.03, 0.4]
CMD = [0.05, 0.06, 0.04]
# One call of every function that takes model= (positional arguments, keywords).
MODEL_CALLS = {
    "servo_angles": ((POSE,), {}),
    "direct_kinematics": ((PHI,), {}),
    "track_pose": ((PHI,), {}),
    "assembly_modes": ((PHI,), {}),
    "assembly_resultant": ((PHI, 0.01), {}),
    "closure_residual": ((POSE, PHI), {}),
    "nr_jacobian": ((POSE,), {}),
    "nr_bias": ((POSE, [0.1, 0.1, 0.1]), {}),
    "nr_pose_rates": ((POSE, [0.1, 0.1, 0.1]), {}),
    "nr_pose_accelerations": ((POSE, [0.1, 0.1, 0.1], [1, 1, 1]), {}),
    "blade_pitch": ((POSE, 0.3), {}),
    "rotor_jacobian": ((POSE, 0.3), {}),
    "rotor_bias": ((POSE, 0.3, [0.1, 0.1, 0.1], 15.0), {}),
    "plate_pose": ((CMD,), {}),
    "mix": ((CMD,), {}),
    "inverse_dynamics": ((Q, [1, 1, 1, 15], [1, 1, 1, 0]), {}),
    "dependent_motion": ((Q, [1, 1, 1, 15], [1, 1, 1, 0]), {}),
    "simulate": ((), {}),
    "command_feasible": ((CMD,), {"details": True}),
    "limit_command": (([0.3, 1.2, 0.1],), {}),
    "linearize": ((), {}),
    "pitch_curve": ((CMD,), {}),
    "cyclic_limit": ((0.0, [0.5, 2.0]), {}),
    "collective_range": ((sp.WorkspaceOptions(scan_step=0.02),), {}),
    "cyclic_workspace": ((sp.WorkspaceOptions(collective_steps=1, directions=4, scan_step=0.02),), {}),
    "size_servos": ((sp.SizingGrid(collective_steps=1, cyclic_steps=1, rpm_steps=1, azimuths=2, moment_steps=1),),
                    {}),
    "sizing_torques": ((CMD, 1500.0, 0.3), {}),
    "compare_mixers": ((sp.CompareOptions(collective_steps=1, cyclic_steps=2, directions=2),), {}),
}


def model_functions():
    """The public functions whose signature has a model= parameter."""
    out = set()
    for name in sp.__all__:
        f = getattr(sp, name)
        if callable(f) and not isinstance(f, type) and re.search(r"\bmodel: ", (f.__doc__ or "").split("\n")[0]):
            out.add(name)
    return out


def test_every_model_argument_takes_params():
    """Every function with a model= argument (found from the signatures, so a
    new one fails here until it is listed) gives the same result for a Params
    as for the Model built from it, and raises ParamsError for bad parameters."""
    assert model_functions() == set(MODEL_CALLS)
    p = sp.Params()
    p.geometry.L = 27e-3
    bad = sp.Params()
    bad.geometry.l_BC = -1.0
    for name, (args, kw) in MODEL_CALLS.items():
        f = getattr(sp, name)
        np.testing.assert_equal(_plain(f(*args, **kw, model=p)), _plain(f(*args, **kw, model=sp.Model(p))),
                                err_msg=name)
        with pytest.raises(sp.ParamsError, match="l_BC"):
            f(*args, **kw, model=bad)


def _plain(r):
    """A result as nested lists/dicts of numbers (for assert_equal)."""
    if isinstance(r, dict):
        return {k: _plain(v) for k, v in r.items()}
    if isinstance(r, (list, tuple)):
        return [_plain(v) for v in r]
    if isinstance(r, np.ndarray):
        return r.tolist()
    if isinstance(r, sp.LinearMixer):
        return _plain({"k": r.k, "about": r.about, "phi_about": r.phi_about, "L": r.L})
    if isinstance(r, (sp.WorkspaceOptions, sp.CompareOptions, sp.SizingGrid)):
        return repr(r)
    return r


# ---------------------------------------------------------------- parameter files
def test_params_file_round_trip(tmp_path):
    p = sp.Params.table1()
    p.geometry.L = 0.027
    p.mass.plate_mass = 0.061
    path = tmp_path / "heli.toml"
    path.write_text(p.to_toml())
    q = sp.Params.from_file(str(path))
    assert q.geometry.L == 0.027 and q.mass.plate_mass == 0.061
    assert q.to_toml() == p.to_toml()
    # the same model as swash --params would build
    m = sp.Model(q)
    assert m.L == 0.027


def test_params_file_errors_name_file_line_and_key(tmp_path):
    text = sp.Params.table1().to_toml().replace("l_BC = 0.06", "l_BCC = 0.06")
    path = tmp_path / "typo.toml"
    path.write_text(text)
    with pytest.raises(sp.ParamsError, match=r"typo\.toml:[0-9]+:[0-9]+: geometry\.l_BCC: .*did you mean") as e:
        sp.Params.from_file(str(path))
    assert any(k == "geometry.l_BCC" for k, _ in e.value.issues)
    with pytest.raises(sp.ParamsError, match="geometry"):
        sp.Params.from_toml("[geometry]\nL = 0.025\n")  # missing keys, strict
    partial = sp.Params.from_toml("[geometry]\nL = 0.03\n", allow_missing=True)
    assert partial.geometry.L == 0.03 and partial.geometry.r == sp.Params.table1().geometry.r
    with pytest.raises(FileNotFoundError, match="missing.toml") as e:
        sp.Params.from_file(str(tmp_path / "missing.toml"))
    assert e.value.filename == str(tmp_path / "missing.toml")
    with pytest.raises(FileNotFoundError):
        sp.Params.from_file(tmp_path / "missing.toml")


def test_params_file_takes_any_path_like(tmp_path):
    p = sp.Params.table1()
    p.mass.plate_mass = 0.061
    path = tmp_path / "heli.toml"  # a pathlib.Path
    path.write_text(p.to_toml())
    assert sp.Params.from_file(path).mass.plate_mass == 0.061

    class Where:  # any os.PathLike
        def __fspath__(self):
            return str(path)

    assert sp.Params.from_file(Where()).mass.plate_mass == 0.061
    assert sp.Params.from_file(bytes(path)).mass.plate_mass == 0.061
    with pytest.raises(TypeError):
        sp.Params.from_file(3)
    assert issubclass(sp.ParamsError, sp.InputError)
