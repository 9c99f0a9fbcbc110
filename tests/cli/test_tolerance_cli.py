#!/usr/bin/python3
"""Black-box tests of swash tolerance and swash calibrate (docs/calibration.md,
docs/cli.md).

Usage: test_tolerance_cli.py PATH/TO/swash

Checks: tolerance's JSON (every quantity, SI units, the RSS from the
sensitivities, the overrides of --tol), --format table, --plot PNG;
calibrate --plan (the readings CSV) and --bench (a synthetic helicopter):
the calibrated description recovers the bench's truth within the reported
sd, is a parameter file the other commands read, and predicts held-out
readings (`swash fk --params CAL.toml`) to the gauge's noise; an outlier
row is flagged; bad input: exit 2 naming the option or FILE:LINE, nothing on
stdout, one stderr line.
"""

import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SWASH = None
DEG = math.pi / 180
SMALL = ["--collective-steps", "2", "--cyclic-steps", "2", "--directions", "4", "--azimuths", "4"]


def run(*args, timeout=300):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def ok(*args):
    code, out, err = run(*args)
    if code != 0:
        raise AssertionError("swash %s: exit %d: %s" % (" ".join(args), code, err.strip()))
    return out


def refused(test, code, out, err, want_code, mentions=()):
    test.assertEqual(code, want_code, err)
    test.assertEqual(out, "")
    test.assertEqual(err.count("\n"), 1, err)
    test.assertIn(": error: ", err)
    for m in mentions:
        test.assertIn(m, err)


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(rows))


def write_csv(path, rows):
    with open(path, "w") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


class Tolerance(unittest.TestCase):
    def test_report(self):
        r = json.loads(ok("tolerance", "--template", "h3-140", "--samples", "100", "--tol", "rod=0.05mm",
                          "--tol", "servo[2].arm_angle=0.5tooth", "--tol", "angle=1deg", *SMALL))
        self.assertEqual(r["command"], "tolerance")
        keys = [q["key"] for q in r["quantities"]]
        for k in ("servo[1].rod", "servo[3].arm_angle", "rotor.blade.link", "rotor.hub_height", "servo[2].ball_radius"):
            self.assertIn(k, keys)
        self.assertEqual(sorted(r["ranking"]), sorted(keys))
        by = {q["key"]: q for q in r["quantities"]}
        self.assertAlmostEqual(by["servo[1].rod"]["tolerance"], 5e-5, delta=1e-18)
        self.assertAlmostEqual(by["servo[2].arm_angle"]["tolerance"], 0.5 * 2 * math.pi / 25, delta=1e-15)
        self.assertAlmostEqual(by["servo[1].arm_angle"]["tolerance"], 2 * math.pi / 25, delta=1e-15)
        self.assertAlmostEqual(by["servo[1].axis_azimuth"]["tolerance"], DEG, delta=1e-15)
        # Each contribution is 2 sigma = 2 t / sqrt(3) times the largest sensitivity.
        for q in r["quantities"]:
            self.assertAlmostEqual(q["contribution"], 2 * q["tolerance"] / math.sqrt(3) * abs(q["pitch_sensitivity"]),
                                   delta=1e-12 * max(1, q["contribution"]))
        u = r["uncertainty"]
        total = math.sqrt(sum(q["contribution"] ** 2 for q in r["quantities"]))
        # max_p of the RSS is at most the RSS of every quantity's max, and at least its largest term.
        self.assertLessEqual(u["rss_2sigma"], total * (1 + 1e-12))
        self.assertGreaterEqual(u["rss_2sigma"], max(q["contribution"] for q in r["quantities"]) * (1 - 1e-12))
        self.assertGreaterEqual(u["worst_case"], u["rss"])
        self.assertEqual(u["monte_carlo"]["samples"], 100)
        self.assertEqual(r["readings_needed"]["envelope"][0], max(r["readings_needed"]["envelope"]))
        self.assertEqual(len(r["map"]), r["envelope"]["commands"])

    def test_table_and_plot(self):
        t = ok("tolerance", "--template", "table1", "--samples", "0", "--format", "table", *SMALL)
        self.assertIn("2 sigma, RSS", t)
        self.assertIn("servo[1].arm_angle", t)
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, "tol.png")
            code, out, err = run("tolerance", "--template", "table1", "--samples", "20", "--plot", png, *SMALL)
            if code == 2 and "matplotlib" in err:
                self.skipTest("no matplotlib")
            self.assertEqual(code, 0, err)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_refusals(self):
        refused(self, *run("tolerance", "--tol", "rod"), 2, ["--tol", "KEY=VALUE"])
        refused(self, *run("tolerance", "--tol", "servo[9].rod=1mm"), 2, ["servo[9].rod", "no such quantity"])
        # The earlier names are refused with the measured key that replaced them.
        refused(self, *run("tolerance", "--tol", "servo2.rod=1mm"), 2, ["servo2.rod", "did you mean 'servo[2].rod'?"])
        refused(self, *run("tolerance", "--tol", "rod=1deg"), 2, ["rod", "deg"])
        refused(self, *run("tolerance", "--tol", "rod=-1mm"), 2, ["rod"])
        refused(self, *run("tolerance", "--format", "xml"), 2, ["--format"])
        refused(self, *run("tolerance", "--samples", "-3"), 2, ["--samples"])
        refused(self, *run("tolerance", "--plot", "x.gif"), 2, ["--plot"])


class Calibrate(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.d = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.d, name)

    def test_setup_prints_the_planned_readings(self):
        # swash setup --readings N plans what calibrate --plan N plans (the same servo angles, blades and
        # azimuths), with each servo's pulse through the calibration: centre + us_per_rad x phi.
        ok("calibrate", "--template", "h3-120", "--plan", "5", "--out", self.path("p.csv"))
        rows = read_csv(self.path("p.csv"))
        r = json.loads(ok("setup", "--template", "h3-120", "--readings", "5", "--us-per-rad", "600",
                          "--center-us", "1520"))
        plan = r["readings"]["plan"]
        self.assertEqual(len(plan), len(rows))
        for row, x in zip(rows, plan):
            for i in range(3):
                self.assertAlmostEqual(x["phi"][i] / DEG, float(row["phi%d_deg" % (i + 1)]), delta=5.1e-5)  # the CSV has 4 decimals
                self.assertAlmostEqual(x["pulse"][i], 1520 + 600 * x["phi"][i], delta=1e-9)
            self.assertEqual(x["blade"], int(row["blade"]))
            self.assertAlmostEqual(x["theta_t"] / DEG, float(row["theta_t_deg"]), delta=5.1e-5)
        self.assertNotIn("readings", json.loads(ok("setup", "--template", "h3-120")))
        self.assertIn("pitch-gauge readings", ok("setup", "--template", "h3-120", "--readings", "2", "--table"))

    def test_plan_without_bench_leaves_the_pitch_to_fill_in(self):
        r = json.loads(ok("calibrate", "--template", "h4-90", "--plan", "6", "--out", self.path("r.csv"), *SMALL))
        rows = read_csv(self.path("r.csv"))
        self.assertEqual(len(rows), r["plan"])
        self.assertEqual(list(rows[0].keys()), ["phi1_deg", "phi2_deg", "phi3_deg", "phi4_deg", "blade", "theta_t_deg",
                                                "pitch_deg"])
        self.assertTrue(all(row["pitch_deg"] == "" for row in rows))
        # Unfilled, the file is refused naming its first reading's line.
        refused(self, *run("calibrate", "--template", "h4-90", "--readings", self.path("r.csv"), "--out",
                           self.path("cal.toml")), 2, ["r.csv:3:", "pitch"])
        self.assertFalse(os.path.exists(self.path("cal.toml")))

    def test_bench_recovered_within_uncertainty_and_held_out_predicted(self):
        plan = json.loads(ok("calibrate", "--template", "h3-120", "--plan", "36", "--target-deg", "0.01", "--bench",
                             "5", "--servo-step-deg", "0.1", "--out", self.path("all.csv"), *SMALL))
        truth = {t["key"]: t["delta"] for t in plan["bench"]["truth"]}
        rows = read_csv(self.path("all.csv"))
        self.assertEqual(len(rows), 36)
        write_csv(self.path("fit.csv"), rows[:28])
        r = json.loads(ok("calibrate", "--template", "h3-120", "--readings", self.path("fit.csv"), "--servo-step-deg",
                          "0.1", "--out", self.path("cal.toml"), *SMALL))
        self.assertEqual(r["outliers"], 0)
        for e in r["estimates"]:
            self.assertLess(abs(e["delta"] - truth[e["key"]]), 4.5 * e["sd"], e["key"])
        g = r["gauge_offset"]
        self.assertLess(abs(g["value"] - plan["bench"]["gauge_offset"]), 4.5 * g["sd"])
        # CAL.toml is a description every command reads; it predicts the held-out rows.
        errs = []
        for row in rows[28:]:
            phi = ",".join(row["phi%d_deg" % (i + 1)] for i in range(3))
            fk = json.loads(ok("fk", "--params", self.path("cal.toml"), "--phi-deg", phi, "--azimuth-deg",
                               row["theta_t_deg"], "--ignore-travel"))
            pred = fk["theta_b"][int(row["blade"]) - 1] + g["value"]
            errs.append(float(row["pitch_deg"]) * DEG - pred)
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        self.assertLess(rms, 0.2 * DEG, errs)
        # stack-fit and correction read what the calibration left (CAL.toml's [tolerance] table) and report
        # the blade pitch's remaining uncertainty at their servo angles; the defaults' is many times larger.
        grid = ["--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4"]
        sf = json.loads(ok("stack-fit", "--stack", "ardupilot", "--params", self.path("cal.toml"), "--samples", "100",
                           "--max-iterations", "20", *grid))
        u = sf["uncertainty"]
        self.assertIn("[tolerance] table", u["tolerances"])
        self.assertEqual(u["samples"], 100)
        self.assertEqual(u["points"], sf["best"]["rows"] * 12)
        self.assertAlmostEqual(u["bound"], sf["best"]["error_max"] + max(u["rss_2sigma"], u["mc_2sigma"]),
                               delta=1e-15)
        self.assertLess(abs(u["mc_2sigma"] / u["rss_2sigma"] - 1), 0.35)  # 100 draws: sd of the ratio ~7 %
        base = json.loads(ok("stack-fit", "--stack", "ardupilot", "--template", "h3-120", "--uncertainty",
                             "--samples", "0", "--max-iterations", "20", *grid))
        self.assertIn("default tolerances", base["uncertainty"]["tolerances"])
        self.assertLess(u["rss_2sigma"], base["uncertainty"]["rss_2sigma"] / 5)
        self.assertNotIn("uncertainty", json.loads(ok("stack-fit", "--stack", "ardupilot", "--template", "h3-120",
                                                      "--max-iterations", "20", *grid)))
        cr = json.loads(ok("correction", "--stack", "ardupilot", "--params", self.path("cal.toml"), "--samples", "0",
                           "--max-degree", "2", "--target-deg", "2", *grid))
        self.assertIn("[tolerance] table", cr["uncertainty"]["tolerances"])
        self.assertNotIn("bound", cr["uncertainty"])
        self.assertEqual(len(cr["uncertainty"]["exact_mixer_servo_2sigma"]), 3)
        t = ok("calibrate", "--template", "h3-120", "--readings", self.path("fit.csv"), "--servo-step-deg", "0.1",
               "--out", self.path("cal2.toml"), "--format", "table", *SMALL)
        self.assertIn("gauge zero offset", t)
        self.assertIn("next readings", t)

    def test_outlier_row_is_flagged(self):
        ok("calibrate", "--template", "table1", "--plan", "24", "--target-deg", "0.01", "--bench", "3",
           "--out", self.path("r.csv"), *SMALL)
        rows = read_csv(self.path("r.csv"))
        rows[4]["pitch_deg"] = "%.4f" % (float(rows[4]["pitch_deg"]) + 4)
        write_csv(self.path("bad.csv"), rows)
        r = json.loads(ok("calibrate", "--template", "table1", "--readings", self.path("bad.csv"), "--out",
                          self.path("cal.toml"), *SMALL))
        self.assertEqual(r["outliers"], 1)
        self.assertTrue(r["residuals"][4]["outlier"])
        self.assertFalse(any(x["outlier"] for k, x in enumerate(r["residuals"]) if k != 4))

    def test_refusals(self):
        def f(name, text):
            p = self.path(name)
            with open(p, "w") as fh:
                fh.write(text)
            return p
        out = self.path("cal.toml")
        cases = [
            (f("a.csv", "phi1,phi2,pitch\n0,0,0\n"), ["a.csv:1:", "phi3"]),
            (f("b.csv", "phi1,phi2,phi3,colour\n0,0,0,1\n"), ["b.csv:1:", "colour"]),
            (f("c.csv", "phi1,phi2,phi3,pitch\n0,0,x,0\n"), ["c.csv:2:", "'x'"]),
            (f("d.csv", "phi1,phi2,phi3,pitch,blade\n0,0,0,0,3\n"), ["d.csv:2:", "blade"]),
            (f("e.csv", "phi1,phi2,phi3,pitch\n0,0,0,5\n"), ["e.csv:2:", "pitch_deg"]),
            (f("g.csv", "phi1,phi2,phi3,pitch\n0,0,0\n"), ["g.csv:2:", "fields"]),
            (f("h.csv", "phi1,phi2,phi3,pitch\n"), ["no readings"]),
        ]
        for path, mentions in cases:
            refused(self, *run("calibrate", "--readings", path, "--out", out), 2, mentions)
        good = f("ok.csv", "phi1,phi2,phi3,pitch\n0,0,0,0\n")
        refused(self, *run("calibrate", "--readings", good), 2, ["--out"])
        refused(self, *run("calibrate", "--out", out), 2, ["--readings"])
        refused(self, *run("calibrate", "--readings", good, "--plan", "3", "--out", out), 2, ["--plan", "--readings"])
        refused(self, *run("calibrate", "--readings", good, "--out", out, "--fit", "servo[7].rod"), 2, ["servo[7].rod"])
        refused(self, *run("calibrate", "--readings", self.path("missing.csv"), "--out", out), 2, ["missing.csv"])
        self.assertFalse(os.path.exists(out))


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_tolerance_cli.py PATH/TO/swash\n")
        return 2
    SWASH = os.path.abspath(sys.argv.pop(1))
    return 0 if unittest.main(exit=False, verbosity=1).result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
