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
    r, ok = sp.inverse_dynamics(np.zeros(4), [[0, 0, 0, 0], [0, 0, 0, np.inf]], np.zeros(4), errors="mask")
    np.testing.assert_array_equal(ok, [True, False])
    np.testing.assert_array_equal(r["tau"][1], 0)
    assert all(np.isfinite(v["tau"]).all() for v in r["parts"].values())


def test_non_finite_inputs_are_named():
    with pytest.raises(sp.KinematicsError, match=r"non-finite input: pose \(alpha\)") as e:
        sp.servo_angles([0, np.nan, 0])
    assert e.value.code == sp.Error.non_finite_input and e.value.index == 2
    with pytest.raises(sp.KinematicsError, match=r"row 1: non-finite input: qd \(theta_t\)"):
        sp.inverse_dynamics(np.zeros((2, 4)), [[0, 0, 0, 0], [0, 0, 0, np.inf]], np.zeros(4))
    with pytest.raises(sp.KinematicsError, match=r"moments \(M_b2\)"):
        sp.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4), [0, np.nan])
    with pytest.raises(sp.KinematicsError, match="azimuth"):
        sp.blade_pitch([0, 0, 0], np.nan)
    for f, args in ((sp.tilt_angles, ([np.nan, 0, 0],)), (sp.slope, ([0, 0, 0], np.inf)),
                    (sp.euler_from_tilt, ([0, np.nan],)), (sp.closure_residual, ([0, 0, 0], [np.nan, 0, 0])),
                    (sp.direct_kinematics, ([0, np.nan, 0],)), (sp.nr_pose_rates, ([0, 0, 0], [np.nan, 0, 0]))):
        with pytest.raises(sp.KinematicsError) as e:
            f(*args)
        assert e.value.code == sp.Error.non_finite_input, f.__name__


def test_rotating_side_failures():
    with pytest.raises(sp.KinematicsError, match=r"upper rod of blade 1 \(D1E1\) cannot reach its pitch horn: too short by 24.02 mm") as e:
        sp.blade_pitch([-0.05, 0, 0], 0.3)  # the plate 50 mm down: the horns cannot follow
    assert e.value.code == sp.Error.upper_rod_unreachable
    with pytest.raises(sp.KinematicsError, match=r"pitch command unreachable: no pose gives az0 \(theta_az0\) "
                                                 r"\(the upper rod is too long by 14.28 mm\)") as e:
        sp.plate_pose([0.5, -1.5, 0.0])
    assert e.value.code == sp.Error.command_unreachable and e.value.index == 2


def test_servo_travel_is_enforced_by_the_mixer():
    p = sp.Params()
    p.servo = [sp.ServoRange(-0.05, 0.05)] * 3
    with pytest.raises(sp.KinematicsError, match=r"servo 1 travel exceeded: [0-9.]+ rad \([0-9.]+ deg\) above its maximum") as e:
        sp.mix(0.2, 0.2, 0.2, model=sp.Model(p))
    assert e.value.code == sp.Error.servo_travel_exceeded and e.value.amount > 0


def test_simulate_failure_names_the_sample_and_time():
    sc = sp.Scenario.paper()
    for servo in sc.servo:  # all three servos swing by 3 rad: the plate rises out of the horns' reach
        servo.terms = [sp.WaveTerm(3.0, 13, 0, 12, 0)]
    with pytest.raises(sp.KinematicsError, match=r"^row [0-9]+: t = [0-9.]+ s: ") as e:
        sp.simulate(sc)
    assert e.value.row == 176 and e.value.code == sp.Error.upper_rod_unreachable
    assert "t = 0.176 s" in str(e.value)
    sc = sp.Scenario.paper()
    sc.dt = 0
    with pytest.raises(sp.KinematicsError, match="invalid scenario: the step dt must be positive") as e:
        sp.simulate(sc)
    assert e.value.code == sp.Error.invalid_argument


def test_bad_arguments_are_python_errors():
    with pytest.raises(ValueError, match="variant must be 'exact' or 'paper', got 'planar'"):
        sp.blade_pitch([0, 0, 0], 0, variant="planar")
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
    with pytest.raises(ValueError, match="at most 4 terms"):
        sp.ServoTrajectory().terms = [sp.WaveTerm()] * 5
    with pytest.raises(ValueError, match="max_iterations"):
        sp.track_pose([0, 0, 0], max_iterations=0)
    # None of these is a KinematicsError: they are mistakes, not mechanism limits.
    with pytest.raises(ValueError) as e:
        sp.blade_pitch([0, 0, 0], 0, variant="planar")
    assert not isinstance(e.value, sp.KinematicsError)


def test_exception_class_attributes():
    assert issubclass(sp.KinematicsError, ValueError)
    assert issubclass(sp.ParamsError, ValueError)
    assert sp.KinematicsError.__module__ == "swashplate"
    assert "servo_travel_exceeded" in sp.Error.__members__
