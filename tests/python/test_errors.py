"""Failures become exceptions that say what, where and how much; no NaN ever."""

import numpy as np
import pytest

import swashplate as sp

FAR = [0.5, 0.0, 0.0]  # 0.5 m up: no rod reaches


def test_unreachable_pose_raises_with_code_index_and_amount():
    with pytest.raises(sp.KinematicsError) as e:
        sp.servo_angles(FAR)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.code == sp.Error.lower_rod_unreachable
    assert err.index == 1
    assert err.row is None
    # signed mismatch: > 0 too long, < 0 too short (here the rod is 0.4756 m too short)
    assert err.amount == pytest.approx(-0.4755577579518457)
    assert str(err) == "lower rod 1 (B1C1) cannot reach its rocker: too short by 475.6 mm"


def test_too_long_rod_says_so():
    with pytest.raises(sp.KinematicsError, match=r"lower rod 1 \(B1C1\) cannot reach its rocker: too long by [0-9.]+ mm") as e:
        sp.servo_angles([-0.05, 0, 0])
    assert e.value.amount > 0


def test_batch_failure_names_the_row():
    poses = np.zeros((5, 3))
    poses[3, 2] = -1.2  # beta = -69 deg swings ball 2 far from its rocker (ball 1 stays)
    with pytest.raises(sp.KinematicsError, match=r"^row 3: lower rod 2 \(B2C2\) cannot reach") as e:
        sp.servo_angles(poses)
    assert e.value.row == 3 and e.value.index == 2
    grid = np.zeros((2, 3, 3))
    grid[1, 2] = FAR
    with pytest.raises(sp.KinematicsError, match=r"^at index \(1, 2\): ") as e:
        sp.servo_angles(grid)
    assert e.value.row == 5  # flat, C order


def test_mask_mode_returns_zeros_and_ok():
    poses = np.zeros((4, 3))
    poses[1] = FAR
    phi, ok = sp.servo_angles(poses, errors="mask")
    np.testing.assert_array_equal(ok, [True, False, True, True])
    np.testing.assert_array_equal(phi[1], 0)
    assert np.isfinite(phi).all()
    # a single evaluation gives a bool
    phi1, ok1 = sp.servo_angles(FAR, errors="mask")
    assert ok1 is False and np.array_equal(phi1, [0, 0, 0])
    r, ok = sp.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3), 0.0, [0, np.inf], errors="mask")
    np.testing.assert_array_equal(ok, [True, False])
    np.testing.assert_array_equal(r["tau"][1], 0)
    assert all(np.isfinite(v["tau"]).all() for v in r["parts"].values())


def test_non_finite_inputs_are_named():
    with pytest.raises(sp.InputError, match=r"non-finite input: pose \(alpha\)") as e:
        sp.servo_angles([0, np.nan, 0])
    assert e.value.code == sp.Error.non_finite_input and e.value.index == 2
    with pytest.raises(sp.InputError, match=r"row 1: non-finite input: azimuth_rate$"):
        sp.inverse_dynamics(np.zeros((2, 3)), np.zeros(3), np.zeros(3), 0.0, [0, np.inf])
    with pytest.raises(sp.InputError, match=r"non-finite input: moments \(blade 2\)$"):
        sp.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3), 0.0, 0.0, 0.0, [0, np.nan])
    with pytest.raises(sp.InputError, match="azimuth"):
        sp.blade_pitch([0, 0, 0], np.nan)
    # the names follow the mechanism: servo 4 and blade 4 of an H4-90
    m = sp.Model(sp.Params.template("h4-90"))
    with pytest.raises(sp.InputError, match=r"non-finite input: phi_ddot \(servo 4\)$") as e:
        sp.inverse_dynamics(m.phi_ref, np.zeros(4), [0, 0, 0, np.nan], 0.0, 0.0, model=m)
    assert e.value.index == 14  # (phi_1..4, azimuth), their rates, then phi_ddot
    with pytest.raises(sp.InputError, match=r"non-finite input: moments \(blade 4\)$"):
        sp.inverse_dynamics(m.phi_ref, np.zeros(4), np.zeros(4), 0.0, 0.0, 0.0, [0, 0, 0, np.inf], model=m)
    with pytest.raises(sp.InputError, match=r"non-finite input: phi \(servo 4\)$"):
        sp.servo_jacobian([0, 0, 0], [0, 0, 0, np.nan], model=m)


# One call per public function with a NaN or inf in one of its numeric inputs.
Z3 = np.zeros(3)
NON_FINITE_CALLS = {
    "servo_angles": ([0, np.nan, 0],),
    "radians": ([0, np.nan],),
    "degrees": (np.inf,),
    "direct_kinematics": ([0, np.nan, 0],),
    "track_pose": ([0, 0, 0], [np.inf, 0, 0]),
    "assembly_modes": ([np.nan, 0, 0],),
    "assembly_resultant": ([0, 0, 0], np.nan),
    "closure_residual": ([0, 0, 0], [np.nan, 0, 0]),
    "binding": ([0, np.inf, 0], [0, 0, 0]),
    "servo_jacobian": ([0, 0, np.nan],),
    "servo_bias": ([0, 0, 0], [np.nan, 0, 0]),
    "pose_rates": ([0, 0, 0], [np.nan, 0, 0]),
    "pose_accelerations": ([0, 0, 0], [0, 0, 0], [0, np.inf, 0]),
    "blade_pitch": ([0, 0, 0], np.nan),
    "rotor_jacobian": ([0, np.nan, 0], 0.0),
    "rotor_bias": ([0, 0, 0], 0.0, [0, 0, 0], np.inf),
    "plate_pose": ([np.nan, 0, 0],),
    "mix": ([0, np.nan, 0],),
    "plate_pose_harmonic": ([0, 0, np.nan],),
    "mix_harmonic": ([np.inf, 0, 0],),
    "inverse_dynamics": (Z3, Z3, Z3, 0.0, np.inf),
    "dependent_motion": ([np.nan, 0, 0], Z3, Z3, 0.0, 0.0),
    "tilt_angles": ([np.nan, 0, 0],),
    "pose_from_tilt": ([0, np.nan],),
    "slope": ([0, 0, 0], np.inf),
    "command_feasible": ([np.nan, 0, 0],),
    "limit_command": ([0, 0, np.inf],),
    "pitch_curve": ([0, np.nan, 0],),
    "cyclic_limit": (np.nan, 0.0),
    "sizing_torques": ([0, 0, 0], 1500.0, np.nan),
    "mechanism_points": ([0, 0, 0], None, np.nan),
}


def numeric_functions():
    """Public functions that take arrays of numbers (not classes, not helpers)."""
    helpers = {"stack_parts", "reference_available", "templates", "design_command"}
    return {n for n in sp.__all__ if callable(getattr(sp, n)) and not isinstance(getattr(sp, n), type)
            and n not in helpers}


def test_non_finite_input_is_an_input_error_everywhere():
    """NaN or inf anywhere is bad input (the CLI's usage error, exit 2): an
    InputError with code non_finite_input, never a KinematicsError; every
    function is listed (a new one fails here until it is)."""
    assert set(NON_FINITE_CALLS) == numeric_functions() - set(NON_FINITE_EXTRA)
    for name, args in {**NON_FINITE_CALLS, **NON_FINITE_EXTRA}.items():
        with pytest.raises(sp.InputError) as e:
            getattr(sp, name)(*args[0], **args[1]) if name in NON_FINITE_EXTRA else getattr(sp, name)(*args)
        assert not isinstance(e.value, sp.KinematicsError), name
        assert e.value.code in (sp.Error.non_finite_input, sp.Error.invalid_argument, None), name


def _scenario(**fields):
    sc = sp.Scenario.paper()
    for k, v in fields.items():
        setattr(sc, k, v)
    return sc


def _nan_params():
    p = sp.Params.table1()
    p.rotor.blade.link = float("nan")
    return p


# Functions whose inputs are objects or options: (args, kwargs).
NON_FINITE_EXTRA = {
    "simulate": ((_scenario(rotor_speed=np.nan),), {}),
    "linearize": ((), {"about": [0, np.nan, 0]}),
    "linear_mix": ((sp.linearize(), [0, np.nan, 0]), {}),
    "collective_range": ((sp.WorkspaceOptions(scan_step=np.nan),), {}),
    "cyclic_workspace": ((sp.WorkspaceOptions(collective_max=np.inf),), {}),
    "size_servos": ((sp.SizingGrid(rpm_max=np.nan),), {}),
    "compare_mixers": ((sp.CompareOptions(cyclic_max=np.nan),), {}),
    "tolerance": ((), {"target": np.nan, "samples": 0}),
    "calibrate": (([[0.0, 0.0, np.nan]], [0.0]), {}),
    "measured_quantities": ((), {"model": _nan_params()}),
    "stack_uncertainty": (("ardupilot",), {"grid": {"cyclic_max": np.nan}}),
}


def test_rotating_side_failures():
    with pytest.raises(sp.KinematicsError, match=r"upper rod of blade 1 \(D1E1\) cannot reach its pitch horn: too short by 24.0[0-9] mm") as e:
        sp.blade_pitch([-0.05, 0, 0], 0.3)  # the plate 50 mm down: the horns cannot follow
    assert e.value.code == sp.Error.upper_rod_unreachable
    with pytest.raises(sp.KinematicsError, match=r"pitch command unreachable: no pose gives az0 \(theta_az0\) "
                                                 r"\(the upper rod is too long by 14.28 mm\)") as e:
        sp.plate_pose([0.5, -1.5, 0.0])
    assert e.value.code == sp.Error.command_unreachable and e.value.index == 2


def test_servo_travel_is_enforced_by_the_mixer():
    p = sp.Params()
    for s in p.servos:
        s.travel_min, s.travel_max = -0.05, 0.05
    # Every servo is beyond +-0.05 rad here: the one named is the one furthest beyond (as `swash ik` and
    # `swash workspace` name it), with its excess.
    free = sp.mix(0.2, 0.15, 0.25)  # Table 1's travel is +-60 deg: these are within it
    excess = free - 0.05
    worst = int(np.argmax(excess))
    assert (excess > 0).all() and worst == 2 and excess[2] > excess[0] + 0.1
    with pytest.raises(sp.KinematicsError, match=r"servo 3 travel exceeded: [0-9.]+ rad \([0-9.]+ deg\) above its maximum") as e:
        sp.mix(0.2, 0.15, 0.25, model=sp.Model(p))
    assert e.value.code == sp.Error.servo_travel_exceeded and e.value.index == worst + 1
    assert e.value.amount == pytest.approx(excess[worst], abs=1e-12)


def test_simulate_failure_names_the_sample_and_time():
    sc = sp.Scenario.paper()
    for servo in sc.servos:  # all three servos swing by 3 rad: the plate rises out of the horns' reach
        servo.terms = [sp.WaveTerm(3.0, 13, 0, 12, 0)]
    with pytest.raises(sp.KinematicsError, match=r"^row [0-9]+: t = [0-9.]+ s: ") as e:
        sp.simulate(sc)
    assert e.value.row == 176 and e.value.code == sp.Error.upper_rod_unreachable
    assert "t = 0.176 s" in str(e.value)
    sc = sp.Scenario.paper()
    sc.dt = 0
    with pytest.raises(sp.InputError, match="invalid scenario: the step dt must be positive") as e:
        sp.simulate(sc)
    assert e.value.code == sp.Error.invalid_argument and not isinstance(e.value, sp.KinematicsError)


def test_bad_arguments_are_python_errors():
    with pytest.raises(ValueError, match="closure must be 'exact' or 'paper', got 'planar'"):
        sp.blade_pitch([0, 0, 0], 0, closure="planar")
    with pytest.raises(ValueError, match="errors must be 'raise' or 'mask'"):
        sp.servo_angles([0, 0, 0], errors="nan")
    with pytest.raises(ValueError, match=r"pose must have a last dimension of 3, got shape \(4,\)"):
        sp.servo_angles([0, 0, 0, 0])
    with pytest.raises(ValueError, match="do not broadcast"):
        sp.blade_pitch(np.zeros((3, 3)), np.zeros(4))
    with pytest.raises(TypeError, match="must be an array of numbers"):
        sp.servo_angles("abc")
    with pytest.raises(TypeError, match="either one"):
        sp.mix(0.1, 0.2)
    with pytest.raises(sp.InputError, match="at most 4 terms"):
        sp.ServoTrajectory().terms = [sp.WaveTerm()] * 5
    with pytest.raises(ValueError, match="max_iterations"):
        sp.track_pose([0, 0, 0], max_iterations=0)
    # None of these is a KinematicsError: they are mistakes, not mechanism limits.
    for call in (lambda: sp.blade_pitch([0, 0, 0], 0, closure="planar"), lambda: sp.servo_angles([0, 0, 0, 0]),
                 lambda: sp.servo_angles([0, 0, 0], errors="nan"), lambda: sp.blade_pitch(np.zeros((3, 3)), np.zeros(4))):
        with pytest.raises(sp.InputError) as e:
            call()
        assert not isinstance(e.value, sp.KinematicsError) and e.value.code is None


def test_exception_class_attributes():
    assert issubclass(sp.KinematicsError, ValueError)
    assert issubclass(sp.ParamsError, ValueError)
    assert issubclass(sp.InputError, ValueError) and issubclass(sp.ParamsError, sp.InputError)
    assert not issubclass(sp.InputError, sp.KinematicsError) and not issubclass(sp.KinematicsError, sp.InputError)
    assert sp.KinematicsError.__module__ == "swashplate" and sp.InputError.__module__ == "swashplate"
    assert "servo_travel_exceeded" in sp.Error.__members__


def test_pitch_commands_beyond_the_range_table_are_refused():
    # Degrees typed as radians: 6 rad would be wrapped to -16.2 deg by the mixer;
    # refused as the command line refuses --collective 6 (the one range table).
    for f in (sp.mix, sp.mix_harmonic, sp.plate_pose, sp.plate_pose_harmonic):
        with pytest.raises(sp.InputError, match=r"^collective: 6 rad is beyond \+-90 deg \(\+-1\.5707963267948966 rad\), "
                                                r"the range of a blade pitch; did you mean degrees\? convert with "
                                                r"swashplate\.radians\(\)$") as e:
            f(6, 6, 6)
        assert e.value.row is None and e.value.amount == 6
    # The second value of a batch's third row; 400 rad read as degrees is still beyond: no question.
    cmds = np.zeros((4, 3))
    cmds[2, 2] = -400
    with pytest.raises(sp.InputError, match=r"^row 2: az90: -400 rad is beyond \+-90 deg .*a blade pitch$") as e:
        sp.mix(cmds)
    assert e.value.row == 2
    # Within the range: as before (the limit itself passes); radians() is the degree helper.
    assert np.allclose(sp.mix(sp.radians(6), sp.radians(6), sp.radians(6)), sp.mix(*np.radians([6, 6, 6])))
    assert sp.degrees(np.pi) == 180
    sp.plate_pose(0.1, 0.05, -0.03)


def test_the_mixer_and_the_limiter_name_the_same_servo_beyond_its_travel():
    # For commands beyond several servos' travel, mix() names the servo furthest beyond (its index and
    # signed excess), exactly the servo command_feasible() (the limiter, behind swash workspace) names.
    p = sp.Params()
    for s in p.servos:
        s.travel_min, s.travel_max = -0.05, 0.05
    m = sp.Model(p)
    rng = np.random.default_rng(7)
    beyond_several = 0
    for cmd in rng.uniform(-0.25, 0.25, size=(200, 3)):
        free, ok = sp.mix(cmd, errors="mask")
        if not ok:
            continue
        excess = np.maximum(free - 0.05, -0.05 - free)
        if (excess <= 0).all():
            continue
        beyond_several += (excess > 0).sum() > 1
        with pytest.raises(sp.KinematicsError) as e:
            sp.mix(cmd, model=m)
        feasible = sp.command_feasible(cmd, model=m, details=True)
        assert not feasible["feasible"]
        assert e.value.index == int(np.argmax(excess)) + 1 == feasible["index"], (cmd, excess)
        assert abs(e.value.amount) == pytest.approx(excess.max(), abs=1e-12)
    assert beyond_several > 50  # the case that matters: several servos beyond, one named


def test_direct_kinematics_checks_the_servo_travel_as_fk_does():
    # Table 1's travel is +-60 deg (1.0471975511965976 rad): servo 1 at 1.1 rad is 0.0528 rad above it,
    # the number `swash fk --phi 1.1,0,0` prints.
    m = sp.Model()
    with pytest.raises(sp.KinematicsError, match=r"servo 1 travel exceeded: 0.0528 rad \(3.03 deg\) above") as e:
        sp.direct_kinematics([1.1, 0, 0])
    assert e.value.code == sp.Error.servo_travel_exceeded and e.value.index == 1 and e.value.row is None
    assert e.value.amount == pytest.approx(1.1 - m.servo_max[0], abs=1e-15)
    # several servos beyond: the one furthest beyond (servo 2, below its minimum), as mix() names it
    with pytest.raises(sp.KinematicsError) as e:
        sp.direct_kinematics([1.1, -1.2, 1.15])
    assert e.value.index == 2 and e.value.amount == pytest.approx(-1.2 - m.servo_min[1], abs=1e-15)
    # the travel's ends themselves are within it
    sp.direct_kinematics(m.servo_max)
    sp.direct_kinematics(m.servo_min)
    # a batch names the row; errors="mask" masks only the rows beyond
    phi = np.array([[0.1, 0.2, -0.05], [1.1, 0, 0], [0, 0, 0]])
    with pytest.raises(sp.KinematicsError, match="^row 1: servo 1 travel exceeded"):
        sp.direct_kinematics(phi)
    pose, ok = sp.direct_kinematics(phi, errors="mask")
    assert ok.tolist() == [True, False, True] and (pose[1] == 0).all()
    # non-finite angles are still the core's non_finite_input, not a travel excess
    with pytest.raises(sp.InputError) as e:
        sp.direct_kinematics([np.inf, 0, 0])
    assert e.value.code == sp.Error.non_finite_input
    # ignore_travel=True computes the pose anyway: servo_angles gives the angles back there ...
    x = sp.direct_kinematics([1.1, 0, 0], ignore_travel=True)
    np.testing.assert_allclose(sp.servo_angles(x), [1.1, 0, 0], rtol=0, atol=1e-12)
    # ... but far beyond the travel the continuation can land on another servo branch, which is
    # why the default refuses: the first arm angle past which IK(DK(phi)) != phi on servo 1.
    lost = None
    for a in np.radians(np.arange(60.0, 180.0, 1.0)):
        y, good = sp.direct_kinematics([a, 0, 0], ignore_travel=True, errors="mask")
        if not good or np.abs(sp.servo_angles(y, errors="mask")[0] - [a, 0, 0]).max() > 1e-9:
            lost = np.degrees(a)
            break
    assert lost is not None and 60 < lost < 90  # measured: 72 deg (IK gives 70.7 deg back)
