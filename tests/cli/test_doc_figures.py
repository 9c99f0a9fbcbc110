#!/usr/bin/python3
"""Figures of README.md and docs/ that no console block prints, compared with
what swash and the tests measure, at the precision the text prints them
(docs/testing.md, "Figures in the documents").

Usage: test_doc_figures.py PATH/TO/swash SOURCE_DIR

- README.md's "Validated against an independent multibody model" table:
  every cell from `swash validate` along the paper's example (2001 samples),
  exact and paper closures;
- README.md's correction bound ("within 0.0354° of arm angle on Table 1"):
  `swash correction` on Table 1, each stack;
- README.md's stack-fit figures ("On H3-120 the worst blade-pitch error goes
  from ..."): `swash stack-fit` on h3-120 and h3-140 with each stack (the
  default grid), the worst error of the defaults and of the fitted settings,
  and the rods' binding on h4-90 with ArduPilot;
- docs/calibration.md's "Figures" table: `swash tolerance` on every template
  (its defaults: 1000 draws, seed 1), the 2-sigma RSS and Monte-Carlo
  blade-pitch uncertainty, the readings needed and the three largest
  quantities;
- README.md's MuJoCo figure ("follows our direct kinematics to ... m"): the
  largest "pose h" of docs/drawing.md's table (which tests/io/mjcf_mujoco.cpp
  compares with MuJoCo's run).
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "support"))
import no_skip  # noqa: E402  (SWASHPLATE_NO_SKIP=1: a skip is a failure)

SWASH = None
SOURCE = None
DEG = 180 / math.pi


def run(*args, timeout=900):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def doc(name):
    """The document with every run of whitespace made one space."""
    with open(os.path.join(SOURCE, name)) as f:
        return re.sub(r"\s+", " ", f.read())


def fig(v, digits=2):
    """v as the documents print it: '2.5e-12' (no '+', no leading zeros in the exponent)."""
    m, e = ("%.*e" % (digits - 1, v)).split("e")
    return "%se%d" % (m, int(e))


class Figures(unittest.TestCase):
    validated = {}

    def validate(self, closure):
        if closure not in Figures.validated:
            code, out, err = run("validate", "--closure", closure)
            if code == 2 and "without the Simbody reference" in err:
                self.skipTest("built without the Simbody reference")
            self.assertEqual(code, 0, err)
            Figures.validated[closure] = json.loads(out)
        return Figures.validated[closure]

    def row(self, text, label):
        """The cells after `label` of README's validation table."""
        m = re.search(r"\| " + re.escape(label) + r" \|([^\n]*)\|", text)
        self.assertIsNotNone(m, "README.md has no row " + label)
        return [c.strip() for c in m.group(1).split("|")]

    def test_readme_simbody_table(self):
        with open(os.path.join(SOURCE, "README.md")) as f:
            text = f.read()
        ex, pa = self.validate("exact"), self.validate("paper")
        self.assertEqual((ex["samples"], pa["samples"]), (2001, 2001))
        self.assertIn("along the paper's example (2,001 samples)", text)

        # servo angles our IK recovers from Simbody's pose: the worst servo, degrees
        ik = [fig(max(w["abs"] for w in o["phi_from_ik"]) * DEG) + "°" for o in (ex, pa)]
        self.assertEqual(self.row(text, "servo angles recovered by our IK from Simbody's pose"), ik)

        # plate pose: h in mm, alpha and beta in degrees; the paper closure's pose is the same
        h, a, b = ex["pose"]
        pose = "%s mm, %s°, %s°" % (fig(h["abs"] * 1e3), fig(a["abs"] * DEG), fig(b["abs"] * DEG))
        self.assertEqual(pa["pose"], ex["pose"])
        self.assertEqual(self.row(text, "plate pose h, α, β"), [pose, "same"])

        # blade pitches: the worst blade (exact), each blade (paper), degrees
        pitch = fig(max(w["abs"] for w in ex["theta_b"]) * DEG) + "°"
        paper = " / ".join("%.2f°" % (w["abs"] * DEG) for w in pa["theta_b"])
        self.assertEqual(self.row(text, "blade pitches"), [pitch, paper])

        # servo torques: the peak (to 10 N mm), exact: the worst abs. and rel.; paper: the range over the servos
        peak = max(w["peak"] for w in ex["tau"]) * 1e3
        label = "servo torques (peaks ≈ %d N·mm)" % (round(peak / 10) * 10)
        worst = max(w["abs"] for w in ex["tau"]) * 1e3
        rel = max(w["rel"] for w in ex["tau"])
        exact = "≤ %s N·mm (%s relative)" % (fig(worst), fig(rel, 1))
        lo, hi = min(w["abs"] for w in pa["tau"]) * 1e3, max(w["abs"] for w in pa["tau"]) * 1e3
        rlo, rhi = min(w["rel"] for w in pa["tau"]) * 100, max(w["rel"] for w in pa["tau"]) * 100
        paper = "%.1f–%.1f N·mm (%.1f–%.1f %%)" % (lo, hi, rlo, rhi)
        self.assertEqual(self.row(text, label), [exact, paper])

        # shaft torque: the peak (to 10 N mm), exact and paper abs.
        label = "shaft torque (peak %d N·mm)" % (round(ex["tau_t"]["peak"] * 1e3 / 10) * 10)
        self.assertEqual(self.row(text, label), [fig(ex["tau_t"]["abs"] * 1e3) + " N·mm",
                                                 "%.1f N·mm" % (pa["tau_t"]["abs"] * 1e3)])

    def test_readme_correction_bound(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "corr.h")
            bounds = []
            for stack in ("ardupilot", "px4", "rotorflight"):  # the map corrects any stack's linear output alike
                code, stdout, err = run("correction", "--stack", stack, "--out", out)
                self.assertEqual(code, 0, err)
                r = json.loads(stdout)
                self.assertEqual((r["mechanism"], r["degree"]), ("Table 1", 5))
                bounds.append(r["bound"])
        bound = "%.4f" % (max(bounds) * DEG)
        self.assertIn("(degree 5, within %s° of arm angle on Table 1)" % bound, doc("README.md"))

    def test_readme_stack_fit_figures(self):
        def fit(template, stack):
            code, out, err = run("stack-fit", "--template", template, "--stack", stack)
            self.assertEqual(code, 0, err)
            r = json.loads(out)
            self.assertEqual((r["grid"]["collective_steps"], r["grid"]["cyclic_steps"], r["grid"]["directions"]),
                             (5, 6, 12))
            return r

        def worst(r):
            return "%.2f°" % (r["defaults"]["error_max"] * DEG), "%.2f°" % (r["best"]["error_max"] * DEG)

        text = doc("README.md")
        for template in ("H3-120", "H3-140"):
            ap, px, rf = (worst(fit(template.lower(), s)) for s in ("ardupilot", "px4", "rotorflight"))
            self.assertIn("On %s the worst blade-pitch error goes from %s with ArduPilot's defaults to %s with the "
                          "fitted settings (PX4 %s → %s, Rotorflight %s → %s" % ((template,) + ap + px + rf), text)
        h4 = fit("h4-90", "ardupilot")
        self.assertIn("on the 4-servo H4-90 the rods' binding drops from %.2f mm to %.2f mm" % (
            h4["defaults"]["binding_max"] * 1e3, h4["best"]["binding_max"] * 1e3), text)

    def test_calibration_tolerance_table(self):
        text = open(os.path.join(SOURCE, "docs", "calibration.md")).read()
        rows = re.findall(r"^\| (table1|h3-\d+|h4-\d+) \| ([\d.]+) \| ([\d.]+) \| (\d+) \| ([^|]+) \|$", text, re.M)
        templates = json.loads(run("params", "--list")[1])
        names = [t["name"] for t in templates["templates"]] if isinstance(templates, dict) else templates
        self.assertEqual(sorted(r[0] for r in rows), sorted(names))
        for name, rss, mc, readings, largest in rows:
            with self.subTest(template=name):
                rc, out, err = run("tolerance", "--template", name)
                self.assertEqual(rc, 0, err)
                d = json.loads(out)
                u = d["uncertainty"]
                self.assertEqual("%.2f" % (u["rss_2sigma"] * DEG), rss)
                self.assertEqual("%.2f" % (2 * u["monte_carlo"]["sigma"] * DEG), mc)
                self.assertEqual(str(d["readings_needed"]["count"]), readings)
                self.assertEqual(", ".join(d["ranking"][:3]), largest.strip())

    def test_readme_mujoco_figure(self):
        rows = re.findall(r"^\| ([^|]+?) \| (\d) \| (\S+) m \| (\S+) m \| (\S+) rad \| (\S+) rad \|$",
                          open(os.path.join(SOURCE, "docs", "drawing.md")).read(), re.M)
        self.assertGreaterEqual(len(rows), 7, "docs/drawing.md's table of the templates")
        worst = max(float(r[3]) for r in rows)
        self.assertIn("a MuJoCo model that follows our direct kinematics to %s m along the paper's motion"
                      % fig(worst, 2), doc("README.md"))


def main():
    global SWASH, SOURCE
    if len(sys.argv) < 3:
        sys.stderr.write("usage: test_doc_figures.py PATH/TO/swash SOURCE_DIR\n")
        return 2
    SWASH = os.path.abspath(sys.argv.pop(1))
    SOURCE = os.path.abspath(sys.argv.pop(1))
    no_skip.install()
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
