"""Shared fixtures of the Python tests (run with PYTHONPATH=build/python)."""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))  # bodies.py

import swashplate as sp  # noqa: E402

# SWASHPLATE_NO_SKIP=1 (scripts/test sets it; CI installs every dependency):
# a skipped test or module is a failure, unless its reason starts with
# "known case:" (a documented case, docs/testing.md).
_NO_SKIP = os.environ.get("SWASHPLATE_NO_SKIP") == "1"
_KNOWN = "known case:"


def _skip_reason(report):
    r = report.longrepr
    return str(r[2]) if isinstance(r, tuple) and len(r) == 3 else str(r)


def _unskip(report):
    why = _skip_reason(report)
    if _NO_SKIP and report.skipped and not getattr(report, "wasxfail", None) and _KNOWN not in why:
        report.outcome = "failed"
        report.longrepr = "skipped under SWASHPLATE_NO_SKIP=1 (every dependency is expected here): " + why


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _unskip(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _unskip(outcome.get_result())

#: Every mechanism template (Table 1 first); tests parametrized over them run
#: on every layout: 3 and 4 servos, 1 to 5 blades, relative and driver rings.
TEMPLATES = tuple(t["name"] for t in sp.templates())


def seed():
    """SWASHPLATE_SEED replays a sweep (as in the C++ tests)."""
    return int(os.environ.get("SWASHPLATE_SEED", "20261212"))


@pytest.fixture
def rng():
    return np.random.default_rng(seed())


def random_poses(rng, n, h=10e-3, a=0.30, b=0.30):
    """Poses over the working region (the paper's motion reaches |h| ~ 8 mm,
    |alpha| ~ 12 deg, |beta| ~ 15 deg)."""
    return np.column_stack([rng.uniform(-h, h, n), rng.uniform(-a, a, n), rng.uniform(-b, b, n)])


def reachable_poses(rng, n, model=None, **ranges):
    """n random poses whose servo angles and blade pitches exist (unreachable
    draws dropped, as test::random_pose users do in C++)."""
    out = np.zeros((0, 3))
    while len(out) < n:
        x = random_poses(rng, n, **ranges)
        _, ok = sp.servo_angles(x, model=model, errors="mask")
        _, ok2 = sp.blade_pitch(x, 0.0, model=model, errors="mask")
        out = np.vstack([out, x[ok & ok2]])
    return out[:n]


def pose_motion(rng, n, model=None, h=5e-3, a=0.15, b=0.15):
    """n reachable poses with random pose rates and accelerations."""
    x = reachable_poses(rng, n, model=model, h=h, a=a, b=b)
    return x, rng.uniform(-1, 1, (n, 3)) * [0.05, 5, 5], rng.uniform(-1, 1, (n, 3)) * [2, 200, 200]


def random_states(rng, n, model=None, spread=0.3):
    """Random states (the keyword arguments of inverse_dynamics) as in
    test_dynamics.cpp: servo angles consistent with a reachable pose (so that
    4-servo plates close), random servo rates and accelerations of the first
    servos with the last following the plate for 4 servos."""
    m = sp.Model() if model is None else model if isinstance(model, sp.Model) else sp.Model(model)
    pose, x_dot, x_ddot = pose_motion(rng, n, m, h=spread * 0.02, a=spread, b=spread)
    phi = sp.servo_angles(pose, model=m)
    J = sp.servo_jacobian(pose, model=m)
    phi_dot = np.einsum("nij,nj->ni", J, x_dot)
    phi_ddot = np.einsum("nij,nj->ni", J, x_ddot) + sp.servo_bias(pose, x_dot, model=m)
    return {"phi": phi, "phi_dot": phi_dot, "phi_ddot": phi_ddot, "azimuth": rng.uniform(0, 2 * np.pi, n),
            "azimuth_rate": rng.uniform(10, 20, n), "azimuth_accel": rng.uniform(-20, 20, n)}


def heavy_params():
    """Table 1 with every optional mass switched on (test_dynamics.cpp)."""
    p = sp.Params.table1()
    for s in p.servos:
        s.rod_mass = 4e-3
    b = p.rotor.blade
    b.link_mass = 3e-3
    b.blade_mass = 0.12
    b.blade_com = [0.0, 0.0, 0.25]
    return p


def gentle_scenario(dt=1e-3):
    """The paper's example at half its servo amplitudes: a motion every
    template follows (the full one takes a 4-servo plate out of reach)."""
    sc = sp.Scenario.paper()
    for s in sc.servos:
        for w in s.terms:
            w.amplitude *= 0.5
    sc.dt = dt
    return sc


@pytest.fixture(scope="session")
def paper_run():
    """The paper's example, both closures, and its inertia-only twin."""
    sc = sp.Scenario.paper()
    zero = sp.Scenario.paper()
    zero.moment_amplitude = 0.0
    return {
        "exact": sp.simulate(sc, "exact"),
        "paper": sp.simulate(sc, "paper"),
        "inertia": sp.simulate(zero, "exact"),
    }


def d4(f, x, h):
    """Fourth-order central difference of f at x with step h."""
    return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h)
