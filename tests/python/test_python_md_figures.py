"""The figures docs/python.md states for Figures 7-11 (the paper's example on
Table 1), recomputed here from simulate() and the Simbody reference and
compared at the precision the text prints them (docs/testing.md, "Figures in
the documents"). The numbers are computed as the paragraphs describe them,
not through swashplate.figures (which draws them)."""

import os
import re

import numpy as np
import pytest

import swashplate as sp

DOC = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "python.md")
NMM = 1e3


def fig(v, digits=2):
    """v as the documents print it: '2.5e-12' (no '+', no leading zeros in the exponent)."""
    m, e = ("%.*e" % (digits - 1, v)).split("e")
    return "%se%d" % (m, int(e))


@pytest.fixture(scope="module")
def text():
    with open(DOC) as f:
        return re.sub(r"\s+", " ", f.read())


@pytest.fixture(scope="module")
def runs():
    reference = pytest.importorskip("swashplate.reference")
    sc = sp.Scenario.paper()
    zero = sc.copy()
    zero.moment_amplitude = 0.0
    params = sp.Params.table1()
    ex = sp.simulate(sc, "exact")
    return {
        "exact": ex,
        "paper": sp.simulate(sc, "paper"),
        "inertia": sp.simulate(sc, "exact", loads=False),
        "ref": reference.simulate(sc, params=params),
        "ref_inertia": reference.simulate(zero, params=params),
    }


def test_figure7_servo_angles_from_the_pose(text, runs):
    ex, ref = runs["exact"], runs["ref"]
    phi, scale = ex["phi"], np.abs(ex["phi"]).max(axis=0)
    own = (np.abs(sp.servo_angles(ex["pose"]) - phi) / scale).max()
    simbody = (np.abs(sp.servo_angles(ref["pose"]) - phi) / scale).max()
    assert f"mostly 1e-16 to 1e-15, at most {fig(own)}." in text
    assert f"For Simbody's pose they reach {fig(simbody)}." in text


def test_figure8_blade_pitch(text, runs):
    ex, pa, ref = runs["exact"], runs["paper"], runs["ref"]
    planar = np.degrees(np.abs(pa["theta_b"] - ex["theta_b"]).max())
    simbody = np.degrees(np.abs(ref["theta_b"] - ex["theta_b"]).max())
    assert f"The planar closure is off by up to {planar:.3f}° (b)." in text
    assert f"The exact closure and Simbody agree to {fig(simbody)}° (c)." in text


def test_figure9_servo_torques(text, runs):
    ex, pa, ref = runs["exact"], runs["paper"], runs["ref"]
    peaks = np.concatenate([np.abs(ex["tau"]).max(axis=0), np.abs(pa["tau"]).max(axis=0)]) * NMM
    assert f"The peaks are about {peaks.min():.0f}-{peaks.max():.0f} N·mm." in text
    below = (ex["tau"] - ex["simplified"]["tau"]) * NMM
    assert f"The simplified model is {below.min():.0f}-{below.max():.0f} N·mm below the complete one" in text
    simbody = np.abs(ref["tau"] - ex["tau"]).max() * NMM
    assert f"Simbody matches the complete model to {fig(simbody)} N·mm." in text


def test_figure10_inertia_and_gravity(text, runs):
    z, ref, ex = runs["inertia"], runs["ref_inertia"], runs["exact"]
    tau = z["tau"] * NMM
    full = np.abs(ex["tau"]).max() * NMM
    assert f"They stay between {tau.min():.0f} and {tau.max():.0f} N·mm, against {full:.0f} N·mm" in text
    # "against Simbody": the reference follows the same curves (measured 5.0e-14 N mm).
    assert np.abs(ref["tau"] - z["tau"]).max() * NMM < 5e-12


def test_figure11_body_shares(text, runs):
    ex = runs["exact"]
    shares = sp.stack_parts(ex["parts"]) * NMM  # (samples, parts, servos + 1)
    rms = np.sqrt(np.mean(shares[:, :, :3] ** 2, axis=0))  # (parts, servos)
    part = {p: rms[k] for k, p in enumerate(sp.PARTS)}
    # the shares add up to the torque
    assert np.abs(shares[:, :, :3].sum(axis=1) - ex["tau"] * NMM).max() < 1e-9
    assert f"The blade loads dominate (about {round(part['loads'].mean() / 10) * 10:.0f} N·mm RMS)." in text
    pr = np.concatenate([part["plate"], part["ring"]])
    assert f"the plate and the ring (about {pr.min():.0f}-{pr.max():.0f} N·mm, mostly gravity)" in text
    assert (f"then the grips (about {part['grips'].mean():.1f}), the servo arms (about {part['arms'].mean():.1f}) "
            f"and the blades' inertia (about {part['blades'].mean():.2f})") in text
    assert part["lower_rods"].max() == 0 and part["upper_rods"].max() == 0
    assert "The rods are massless in Table 1 and are listed as zero." in text
