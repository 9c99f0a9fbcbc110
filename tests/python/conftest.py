"""Shared fixtures of the Python tests (run with PYTHONPATH=build/python)."""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))  # bodies.py

import swashplate as sp  # noqa: E402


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


def reachable_poses(rng, n, **ranges):
    """n random poses whose servo angles exist (unreachable draws dropped,
    as test::random_pose users do in C++)."""
    out = np.zeros((0, 3))
    while len(out) < n:
        x = random_poses(rng, n, **ranges)
        _, ok = sp.servo_angles(x, errors="mask")
        out = np.vstack([out, x[ok]])
    return out[:n]


def random_states(rng, n):
    """Random (q, qd, qdd) as in test_dynamics.cpp."""
    q = np.column_stack([rng.uniform(-0.3, 0.3, (n, 3)), rng.uniform(0, 2 * np.pi, n)])
    qd = np.column_stack([rng.uniform(-6, 6, (n, 3)), rng.uniform(10, 20, n)])
    qdd = np.column_stack([rng.uniform(-80, 80, (n, 3)), rng.uniform(-20, 20, n)])
    return q, qd, qdd


def heavy_params():
    """Table 1 with every optional mass switched on (test_dynamics.cpp)."""
    p = sp.Params.table1()
    p.mass.lower_rod_mass = 4e-3
    p.mass.upper_rod_mass = 3e-3
    p.mass.blade_mass = 0.12
    p.mass.blade_com_z = 0.25
    return p


@pytest.fixture(scope="session")
def paper_run():
    """The paper's example, both variants, and its inertia-only twin."""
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
