"""Params and Model: Table 1 in the general form, the templates, in-place
edits, validate() and plausibility(), ParamsError, parameter files (TOML
round trip of every template, errors naming file:line:column: key)."""

import copy
import math
import os
import re
import subprocess
import warnings

import numpy as np
import pytest

import swashplate as sp
from conftest import TEMPLATES

C30 = math.sqrt(3) / 2


def test_table1_values_in_si():
    # docs/model.md "Table 1": every value of the general form, typed again here.
    p = sp.Params.table1()
    assert p.gravity == 9.81 and p.servo_count == 3 and p.has_mass_data
    assert (p.plate.height, p.plate.guide_azimuth, p.plate.mass) == (0.06, 0.0, pytest.approx(58.53e-3))
    np.testing.assert_allclose(p.plate.inertia, [13.403e-6, 26.591e-6, 13.403e-6], rtol=1e-15)
    r, L = 44.5e-3, 25e-3
    balls = [[r, 0, 0], [-r / 2, 0, r * C30], [-r / 2, 0, -r * C30]]
    for i, s in enumerate(p.servos):
        np.testing.assert_allclose(s.ball, balls[i], rtol=1e-15, atol=1e-18)
        np.testing.assert_allclose(s.pivot, np.array(balls[i]) + [L, 0, 0], rtol=1e-14, atol=1e-18)
        np.testing.assert_array_equal(s.axis, [0, 0, -1])
        np.testing.assert_array_equal(s.arm, [-L, 0, 0])
        assert s.rod == 0.06 and (s.travel_min, s.travel_max) == (-math.pi / 3, math.pi / 3)
        assert s.rod_mass == 0
    assert [s.mass for s in p.servos] == pytest.approx([1.776e-3, 1.702e-3, 1.702e-3])
    assert [s.com[0] for s in p.servos] == pytest.approx([-12.02e-3, -11.73e-3, -11.73e-3])
    assert p.servos[0].inertia == pytest.approx(1.776e-3 * L**2 / 12)
    assert [s.azimuth for s in p.servos] == pytest.approx([0, -2 * math.pi / 3, 2 * math.pi / 3])  # Z0 to the right
    rt = p.rotor
    assert (rt.blades, rt.hub_height, rt.ring_yaw, rt.ring_mass) == (2, 0.06, "relative", pytest.approx(52.32e-3))
    np.testing.assert_allclose(rt.ring_inertia, [9.462e-6, 19.117e-6, 9.793e-6], rtol=1e-15)
    b = rt.blade
    np.testing.assert_array_equal(b.feathering_axis, [0, 0, 1])
    np.testing.assert_array_equal(b.horn, [0.03, 0, 0])
    np.testing.assert_array_equal(b.ring_ball, [0.03, 0, 0])
    assert (b.link, b.link_mass, b.grip_mass, b.blade_mass) == (0.06, 0, pytest.approx(85.56e-3), 0)
    np.testing.assert_allclose(b.grip_com, [1.68e-3, 0, 54.74e-3], rtol=1e-15)
    np.testing.assert_allclose(b.grip_inertia, [23.282e-6, 26.780e-6, 6.316e-6], rtol=1e-15)
    np.testing.assert_allclose(b.blade_inertia, [793.943e-6, 794.929e-6, 1.048e-6], rtol=1e-15)
    assert p.validate() == [] and p.plausibility() == []
    # Params() is Table 1 too, and so is the template table1.
    assert sp.Params().to_toml() == p.to_toml() == sp.Params.template("table1").to_toml()


def test_templates_are_listed_and_built():
    t = sp.templates()
    assert [x["name"] for x in t] == list(TEMPLATES) and TEMPLATES[0] == "table1"
    assert {"h3-120", "h3-135", "h3-140", "h3-90", "h4-90", "h4-45"} <= set(TEMPLATES)
    for x in t:
        assert set(x) == {"name", "summary", "stack_names"} and x["summary"] and x["stack_names"]
        p = sp.Params.template(x["name"])
        assert p.validate() == [] and p.plausibility() == [], x["name"]
        m = sp.Model(p)
        assert m.servo_count == p.servo_count == len(p.servos) and m.blades == p.rotor.blades
        # the layout the name says: the servo azimuths (deg) in the summary's layout
        if x["name"].startswith("h4"):
            assert p.servo_count == 4
    assert "ArduPilot" in t[1]["stack_names"]
    az = sorted(round(math.degrees(s.azimuth)) for s in sp.Params.template("h4-90").servos)
    assert az == [-90, 0, 90, 180]
    with pytest.raises(sp.InputError, match="no mechanism template 'h5-72' \\(templates: table1, h3-120"):
        sp.Params.template("h5-72")


def test_nested_fields_edit_in_place():
    p = sp.Params()
    p.plate.height = 0.07
    p.servos[1].mass = 2e-3
    p.plate.inertia[1] = 3e-5  # a writable view of p's storage
    p.servos[2].travel_max = 0.5
    p.servos[0].pivot[0] += 1e-3
    p.rotor.blade.horn = (0.031, 0, 0)
    p.rotor.ring_yaw = "driver"
    assert p.plate.height == 0.07 and p.servos[1].mass == 2e-3 and p.plate.inertia[1] == 3e-5
    assert p.servos[2].travel_max == 0.5 and p.servos[0].pivot[0] == pytest.approx(0.0705, abs=1e-16)
    assert p.rotor.blade.horn[0] == 0.031 and p.rotor.ring_yaw == "driver"
    # a reference outlives a temporary owner expression
    r = sp.Params().servos[0]
    assert r.mass == pytest.approx(1.776e-3)
    v = sp.Params().rotor.blade.grip_com
    assert v[2] == pytest.approx(54.74e-3)
    with pytest.raises(sp.InputError, match="ring_yaw must be 'relative' or 'driver', got 'free'"):
        p.rotor.ring_yaw = "free"
    with pytest.raises(sp.InputError, match="horn needs 3 numbers"):
        p.rotor.blade.horn = [1, 2]


def test_servo_lists_assign_from_sequences():
    p = sp.Params()
    q = sp.Params.template("h4-90")
    p.servos = q.servos
    assert p.servo_count == 4 and p.servos[3].ball[0] == q.servos[3].ball[0]
    p.servos = p.servos[:3]
    assert p.servo_count == 3
    four = sp.Servo(pivot=(0.07, 0, 0), axis=(0, 0, -1), arm=(-0.025, 0, 0), ball=(0.045, 0, 0), rod=0.06,
                    travel_min=-1, travel_max=1)
    assert four.rod == 0.06 and four.azimuth == 0 and "Servo(pivot=[0.07, 0, 0]" in repr(four)
    p.servos = p.servos + [four]
    assert p.servo_count == 4 and p.servos[3].travel_max == 1
    for bad in ([], p.servos[:2], p.servos + [four]):
        with pytest.raises(sp.InputError, match="servos needs 3 to 4 items"):
            p.servos = bad
    assert p.servo_count == 4


def test_parts_have_keyword_constructors():
    b = sp.Blade(feathering_axis=(0, 0, 1), horn=(0.02, 0, 0.01), ring_ball=(0.02, 0, 0.01), link=0.07)
    r = sp.Rotor(blades=3, hub_height=0.07, ring_yaw="driver", driver_azimuth=0.5, blade=b)
    assert r.blades == 3 and r.ring_yaw == "driver" and r.blade.link == 0.07 and r.blade.horn[2] == 0.01
    assert sp.Rotor().blade.link == 0 and sp.Plate(height=0.05).height == 0.05
    np.testing.assert_array_equal(sp.Plate(inertia=[1, 2, 3]).inertia, [1, 2, 3])
    p = sp.Params()
    p.rotor = r
    assert p.rotor.blades == 3 and p.rotor.driver_azimuth == 0.5


def test_copies_are_independent():
    p = sp.Params()
    for q in (p.copy(), copy.copy(p), copy.deepcopy(p)):
        q.plate.height = 0.05
        q.servos[0].mass = 1.0
        q.rotor.blade.horn[0] = 0.04
        assert p.plate.height == 0.06
        assert p.servos[0].mass == pytest.approx(1.776e-3) and p.rotor.blade.horn[0] == 0.03


def test_validate_names_keys():
    p = sp.Params()
    p.servos[1].rod = 0.2  # cannot reach at the design pose
    p.plate.inertia[1] = 1.0  # breaks the triangle inequality
    p.rotor.blade.grip_mass = -1
    msgs = dict(p.validate())
    assert set(msgs) == {"servo[2].rod", "plate.inertia[1]", "rotor.blade.grip_mass"}, msgs
    assert msgs["servo[2].rod"] == "servo 2: the pushrod is too long by 110 mm to reach at the design pose"
    assert msgs["rotor.blade.grip_mass"] == "grip_mass must not be negative, got -1 kg"
    q = sp.Params()
    q.servos[0].axis = [0, 0, 2]
    assert q.validate() == [("servo[1].axis",
                             "servo 1: axis must be a unit vector: its length 2 differs from 1 by 1 (tolerance 1e-09)")]
    q = sp.Params()
    q.servos[2].travel_min = 0.1  # excludes phi_ref
    assert q.validate() == [
        ("servo[3].travel", "servo 3: travel must contain the reference angle phi_ref = 0 rad (0 deg) strictly inside")]


def test_plausibility_warns_about_units():
    p = sp.Params()
    p.plate.mass = 58.53  # grams typed as kilograms
    assert p.validate() == []
    assert p.plausibility() == [("plate.mass", "mass = 58.53 kg: heavier than 10 kg (grams typed as kilograms?)")]
    text = p.to_toml()
    assert sp.Params.from_toml(text).plate.mass == 58.53
    with pytest.raises(sp.ParamsError, match=r"plate.mass: mass = 58.53 kg: heavier than 10 kg"):
        sp.Params.from_toml(text, strict=True)


def test_model_rejects_invalid_params():
    p = sp.Params()
    p.plate.height = -1
    with pytest.raises(sp.ParamsError) as e:
        sp.Model(p)
    assert isinstance(e.value, ValueError) and isinstance(e.value, sp.InputError)
    assert ("plate.height", "height must be positive, got -1 m") in e.value.issues
    assert "plate.height" in str(e.value)


def test_model_exposes_its_constants():
    m = sp.Model()
    assert (m.servo_count, m.blades, m.gravity, m.has_mass_data, m.closures) == (3, 2, 9.81, True, ("exact", "paper"))
    np.testing.assert_allclose(m.phi_ref, 0, atol=1e-15)
    np.testing.assert_array_equal(m.servo_min, [-math.pi / 3] * 3)
    np.testing.assert_array_equal(m.servo_max, [math.pi / 3] * 3)
    h = sp.Model(sp.Params.template("h4-90"))
    assert (h.servo_count, h.blades, h.closures) == (4, 4, ("exact",)) and h.phi_ref.shape == (4,)
    # phi_ref are the servo angles at the design pose
    np.testing.assert_array_equal(h.phi_ref, sp.servo_angles([0, 0, 0], model=h))
    # The model keeps its own copy of the parameters.
    p = sp.Params()
    m2 = sp.Model(p)
    p.plate.height = 1.0
    assert m2.params.plate.height == 0.06
    assert repr(h) == "<swashplate.Model 4 servos at 90, -90, 180, 0 deg, 4 blades, relative ring>"


def test_model_argument_changes_results():
    p = sp.Params()
    for s in p.servos:
        s.arm = [-0.03, 0, 0]  # a longer arm needs smaller angles for the same pose
        s.pivot[0] = s.ball[0] + 0.03
    pose = [2e-3, 0.05, -0.04]
    a = sp.servo_angles(pose)
    b = sp.servo_angles(pose, model=sp.Model(p))
    assert np.all(np.abs(b) < np.abs(a))
    assert np.array_equal(sp.servo_angles(pose, model=sp.Model()), a)
    # a Params is as good as the Model built from it, bit for bit
    assert np.array_equal(sp.servo_angles(pose, model=p), b)
    # a str is a parameter file's path (a template's name says how to name the template)
    with pytest.raises(FileNotFoundError, match=r"no such parameter file \(for the template, give "
                                               r"Params.template\('table1'\)\): 'table1'"):
        sp.servo_angles(pose, model="table1")
    with pytest.raises(TypeError, match="swashplate.Model, a swashplate.Params, a parameter file's path "
                                        r"\(str or os.PathLike\) or None, got int"):
        sp.servo_angles(pose, model=3)


POSE, PHI, CMD = [2e-3, 0.05, -0.04], [0.05, -0.02, 0.03], [0.05, 0.06, 0.04]
STATE = ([0.05, -0.02, 0.03], [1, 1, 1], [1, 1, 1], 0.4, 15.0)
SHORT = sp.Scenario.paper()
SHORT.t_end = 0.05
# One call of every function that takes model= (positional arguments, keywords).
MODEL_CALLS = {
    "servo_angles": ((POSE,), {}),
    "direct_kinematics": ((PHI,), {}),
    "track_pose": ((PHI,), {}),
    "assembly_modes": ((PHI,), {}),
    "assembly_resultant": ((PHI, 0.01), {}),
    "closure_residual": ((POSE, PHI), {}),
    "binding": ((POSE, PHI), {}),
    "servo_jacobian": ((POSE,), {}),
    "servo_bias": ((POSE, [0.1, 0.1, 0.1]), {}),
    "pose_rates": ((POSE, [0.1, 0.1, 0.1]), {}),
    "pose_accelerations": ((POSE, [0.1, 0.1, 0.1], [1, 1, 1]), {}),
    "blade_pitch": ((POSE, 0.3), {}),
    "rotor_jacobian": ((POSE, 0.3), {}),
    "rotor_bias": ((POSE, 0.3, [0.1, 0.1, 0.1], 15.0), {}),
    "plate_pose": ((CMD,), {}),
    "mix": ((CMD,), {}),
    "plate_pose_harmonic": ((CMD,), {}),
    "mix_harmonic": ((CMD,), {}),
    "design_command": ((), {}),
    "tilt_angles": ((POSE,), {}),
    "pose_from_tilt": (([0.05, -0.04],), {}),
    "slope": ((POSE, 0.3), {}),
    "inverse_dynamics": (STATE, {}),
    "dependent_motion": (STATE, {}),
    "simulate": ((SHORT,), {}),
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
    "mechanism_points": ((POSE, None, 0.3), {}),
    "measured_quantities": ((), {}),
    "tolerance": ((), {"samples": 0, "envelope": {"collective_steps": 1, "cyclic_steps": 1, "azimuths": 2}}),
    "calibrate": (([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0]], [0.0, 0.01]), {"fit": ["servo[1].arm_angle"]}),
    "stack_uncertainty": (("ardupilot",), {"samples": 0, "max_iterations": 2,
                                           "grid": {"collective_steps": 2, "cyclic_steps": 1, "directions": 1}}),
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
    p.plate.height = 0.061
    for s in p.servos:
        s.rod = 0.061
    bad = sp.Params()
    bad.servos[1].rod = -1.0
    for name, (args, kw) in MODEL_CALLS.items():
        f = getattr(sp, name)
        np.testing.assert_equal(_plain(f(*args, **kw, model=p)), _plain(f(*args, **kw, model=sp.Model(p))),
                                err_msg=name)
        with pytest.raises(sp.ParamsError, match=r"servo\[2\]\.rod"):
            f(*args, **kw, model=bad)
    assert sp.Scenario.paper().sample(0.1, model=p)["phi"].shape == (3,)


def _files(tmp_path):
    """A valid file (p of the test above), a file with a misspelt key and the
    line of that key, and an implausible file (a 0.1 kg m^2 servo arm of 3 g)."""
    p = sp.Params()
    p.plate.height = 0.061
    for s in p.servos:
        s.rod = 0.061
    good = tmp_path / "good.toml"
    good.write_text(p.to_toml())
    text = p.to_toml(comments=False)
    typo = tmp_path / "typo.toml"
    typo.write_text(text.replace("rod = 0.061", "rdo = 0.061", 1))
    line = text.split("\n").index("rod = 0.061") + 1
    q = sp.Params.template("h3-135")
    q.servos[0].inertia = 0.1
    odd = tmp_path / "odd.toml"
    odd.write_text(q.to_toml())
    return p, good, typo, line, odd


def test_every_model_argument_takes_a_path(tmp_path):
    """Every function with a model= argument takes a parameter file's path (a
    str, a pathlib.Path, bytes) with the result of the Params the file holds,
    bit for bit; a bad file is the ParamsError Params.from_file raises, naming
    file:line:col: key; a missing file FileNotFoundError."""
    p, good, typo, line, _ = _files(tmp_path)
    assert sp.Params.from_file(good).to_toml() == p.to_toml()
    for name, (args, kw) in MODEL_CALLS.items():
        f = getattr(sp, name)
        want = _plain(f(*args, **kw, model=p))
        for path in (str(good), good, bytes(good)):
            np.testing.assert_equal(_plain(f(*args, **kw, model=path)), want, err_msg=f"{name} {path!r}")
        with pytest.raises(sp.ParamsError, match=rf"typo\.toml:{line}:1: servo\[1\]\.rdo: unknown key 'rdo'") as e:
            f(*args, **kw, model=str(typo))
        assert ("servo[1].rdo", f"{typo}:{line}:1: servo[1].rdo: unknown key 'rdo' in [[servo]] 1; "
                "did you mean 'rod'?") in e.value.issues, name
        with pytest.raises(FileNotFoundError):
            f(*args, **kw, model=tmp_path / "missing.toml")
    assert np.array_equal(sp.Scenario.paper().sample(0.1, model=good)["phi"],
                          sp.Scenario.paper().sample(0.1, model=p)["phi"])
    # Model(path): the Model of the file's Params
    m = sp.Model(good)
    assert m.params.to_toml() == p.to_toml()
    np.testing.assert_array_equal(sp.mix(CMD, model=m), sp.mix(CMD, model=p))
    with pytest.raises(sp.ParamsError, match=rf"typo\.toml:{line}:1: servo\[1\]\.rdo"):
        sp.Model(str(typo))


def test_a_model_path_warns_as_swash_does(tmp_path):
    """The plausibility findings of a file read by model=, Model(path) or
    Params.from_file are ParamsWarnings (UserWarnings) whose text is swash's
    warning line after "swash ik: warning: "; strict=True makes them a
    ParamsError; a warnings filter "error" raises the ParamsWarning."""
    *_, odd = _files(tmp_path)
    swash = os.environ.get("SWASHPLATE_SWASH")
    if not swash or not os.path.exists(swash):
        pytest.skip("SWASHPLATE_SWASH does not name a built swash (ctest sets it)")
    run = subprocess.run([swash, "ik", "--params", str(odd), "--collective", "0.1"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("swash ik: warning: ")
    cli = lines[0][len("swash ik: warning: "):]
    assert "servo[1].inertia" in cli and "times m L^2" in cli
    for read in (lambda: sp.mix(0.1, model=str(odd)), lambda: sp.Model(odd), lambda: sp.Params.from_file(odd),
                 lambda: sp.Scenario.paper().sample(0.1, model=odd)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            read()
        assert [(w.category, str(w.message)) for w in caught] == [(sp.ParamsWarning, cli)]
        assert caught[0].filename == __file__  # points at the caller's line
    assert issubclass(sp.ParamsWarning, UserWarning)
    # the values computed are the file's (a warning is not an error)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        q = sp.Params.from_file(odd)
        np.testing.assert_array_equal(sp.mix(0.1, model=odd), sp.mix(0.1, model=q))
    with pytest.raises(sp.ParamsError, match=re.escape(cli)):
        sp.Params.from_file(odd, strict=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error", sp.ParamsWarning)
        with pytest.raises(sp.ParamsWarning, match=re.escape(cli)):
            sp.mix(0.1, model=odd)
        sp.mix(0.1, model=sp.Params.template("h3-135"))  # a file without findings does not warn


def _plain(r):
    """A result as nested lists/dicts of numbers (for assert_equal)."""
    if isinstance(r, dict):
        return {k: _plain(v) for k, v in r.items()}
    if isinstance(r, (list, tuple)):
        return [_plain(v) for v in r]
    if isinstance(r, np.ndarray):
        return r.tolist()
    if isinstance(r, sp.LinearMixer):
        return _plain({"k": r.k, "about": r.about, "phi_about": r.phi_about, "arm": r.arm})
    if isinstance(r, (sp.WorkspaceOptions, sp.CompareOptions, sp.SizingGrid)):
        return repr(r)
    if isinstance(r, sp.Params):
        return r.to_toml()
    return r


# ---------------------------------------------------------------- parameter files
def _fields(p):
    """Every value of a description, for exact comparison."""
    out = {"gravity": p.gravity, "has_mass_data": p.has_mass_data}
    for part, obj in (("plate", p.plate), ("rotor", p.rotor), ("blade", p.rotor.blade)):
        for k in dir(obj):
            v = getattr(obj, k)
            if not k.startswith("_") and not callable(v) and k != "blade":
                out[f"{part}.{k}"] = np.asarray(v).tolist() if isinstance(v, np.ndarray) else v
    for i, s in enumerate(p.servos):
        for k in dir(s):
            v = getattr(s, k)
            if not k.startswith("_") and not callable(v):
                out[f"servo{i}.{k}"] = np.asarray(v).tolist() if isinstance(v, np.ndarray) else v
    return out


@pytest.mark.parametrize("name", TEMPLATES)
def test_params_toml_round_trip_of_every_template(tmp_path, name):
    p = sp.Params.template(name)
    for comments in (True, False):
        text = p.to_toml(comments, header="my helicopter\nsecond line")
        assert text.startswith("# my helicopter\n# second line\n") == comments  # the header is a comment
        q = sp.Params.from_toml(text)
        assert _fields(q) == _fields(p)  # bit for bit
        assert q.to_toml() == p.to_toml()
    path = tmp_path / f"{name}.toml"
    path.write_text(p.to_toml())
    q = sp.Params.from_file(path)
    assert _fields(q) == _fields(p)
    # the same model (bit for bit) as the template's
    np.testing.assert_array_equal(sp.mix(0.05, 0.07, 0.02, model=q), sp.mix(0.05, 0.07, 0.02, model=p))


def test_params_files_take_unit_strings():
    text = sp.Params.table1().to_toml(comments=False)
    t2 = text.replace("rod = 0.06", 'rod = "60 mm"', 1).replace("mass = 0.05853", 'mass = "58.53 g"', 1)
    t2 = t2.replace("travel = [-1.0471975511965976, 1.0471975511965976]", 'travel = ["-60 deg", "60 deg"]', 1)
    q = sp.Params.from_toml(t2)
    assert q.servos[0].rod == pytest.approx(0.06, rel=1e-15) and q.plate.mass == pytest.approx(0.05853, rel=1e-15)
    assert q.servos[0].travel_max == pytest.approx(math.pi / 3, rel=1e-15)


def test_params_file_errors_name_file_line_and_key(tmp_path):
    text = sp.Params.table1().to_toml(comments=False).replace("rod = 0.06", "rood = 0.06", 1)
    path = tmp_path / "typo.toml"
    path.write_text(text)
    line = text.split("\n").index("rood = 0.06") + 1
    with pytest.raises(sp.ParamsError, match=rf"typo\.toml:{line}:1: servo\[1\]\.rood: unknown key 'rood' in "
                                             r"\[\[servo\]\] 1; did you mean 'rod'\?") as e:
        sp.Params.from_file(str(path))
    assert any(k == "servo[1].rood" for k, _ in e.value.issues)
    with pytest.raises(sp.ParamsError, match=r"missing the \[\[servo\]\] tables"):
        sp.Params.from_toml("[plate]\nheight = 0.06\n")
    with pytest.raises(FileNotFoundError, match="missing.toml") as e:
        sp.Params.from_file(str(tmp_path / "missing.toml"))
    assert e.value.filename == str(tmp_path / "missing.toml")
    with pytest.raises(FileNotFoundError):
        sp.Params.from_file(tmp_path / "missing.toml")


def test_params_file_takes_any_path_like(tmp_path):
    p = sp.Params.table1()
    p.plate.mass = 0.061
    path = tmp_path / "heli.toml"  # a pathlib.Path
    path.write_text(p.to_toml())
    assert sp.Params.from_file(path).plate.mass == 0.061

    class Where:  # any os.PathLike
        def __fspath__(self):
            return str(path)

    assert sp.Params.from_file(Where()).plate.mass == 0.061
    assert sp.Params.from_file(bytes(path)).plate.mass == 0.061
    with pytest.raises(TypeError):
        sp.Params.from_file(3)
    assert issubclass(sp.ParamsError, sp.InputError)
