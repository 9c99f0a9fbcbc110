#!/usr/bin/python3
"""Black-box tests of the flight-controller commands of swash (docs/flight.md,
docs/cli.md): compare-mixers, workspace, pitch-curve, servo-loads, and of
swash figures.

Usage: test_flight_cli.py PATH/TO/swash [PATH/TO/flight_report]

Checks: the JSON keys and their order, SI units and radians, the CSV header
and row counts, that the numbers are the library's (the ones
build/tests/flight_report prints, and docs/flight.md's "Measured"), --out
(atomic, JSON summary on stdout), --plot (a real PNG/SVG from
python3 -m swashplate.flight_plots; skipped when matplotlib is missing),
bad input (exit 2, nothing on stdout, one stderr line naming the flag), the
mechanism's refusals (exit 3), and that swash figures writes the 10 files.
"""

import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "support"))
import no_skip  # noqa: E402  (SWASHPLATE_NO_SKIP=1: a skip is a failure)

SWASH = None
FLIGHT_REPORT = None
DEG = math.pi / 180
PNG = b"\x89PNG\r\n\x1a\n"
LAWS = ["exact", "linear", "linear_arm", "linear_arm_horn"]
# The keys every flight command's JSON starts with (pitch-curve has "mixer" before "closure").
HEAD = ["command", "closure", "mechanism", "servo_count", "blades"]


def run(*args, timeout=120, env=None):
    e = None
    if env is not None:
        e = dict(os.environ)
        e.update(env)
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout, env=e)
    return p.returncode, p.stdout, p.stderr


_matplotlib = None


def have_matplotlib():
    """Whether swash can plot here: its interpreter (the build's) has matplotlib."""
    global _matplotlib
    if _matplotlib is None:
        _matplotlib = no_skip.python_has("matplotlib")
    return _matplotlib


def build_python_env():
    """(environment with the build tree's swashplate package first on PYTHONPATH, that directory)."""
    env = dict(os.environ)
    build_python = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(SWASH))), "python")
    env["PYTHONPATH"] = build_python + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env, build_python


_report = None


def report():
    """The JSON of build/tests/flight_report (the library's own numbers), or None."""
    global _report
    if _report is None and FLIGHT_REPORT:
        _report = json.loads(subprocess.run([FLIGHT_REPORT], capture_output=True, text=True, check=True,
                                            timeout=300).stdout)
    return _report


class FlightCli(unittest.TestCase):
    def ok(self, *args, env=None):
        code, out, err = run(*args, env=env)
        self.assertEqual(code, 0, "swash %s: exit %d, stderr %r" % (" ".join(args), code, err))
        self.assertEqual(err, "", "swash %s wrote to stderr on success" % " ".join(args))
        self.assertTrue(out.endswith("\n"))
        return out

    def js(self, *args, env=None):
        out = self.ok(*args, env=env)
        self.assertEqual(out.count("\n"), 1, "JSON output is one line")
        return json.loads(out)

    def rows_csv(self, *args):
        out = self.ok(*args, "--format", "csv")
        return list(csv.reader(io.StringIO(out)))

    def fails(self, code, *args, mentions=(), env=None):
        got, out, err = run(*args, env=env)
        what = "swash " + " ".join(args)
        self.assertEqual(got, code, "%s: exit %d (want %d), stderr %r" % (what, got, code, err))
        self.assertEqual(out, "", "%s wrote to stdout on failure" % what)
        self.assertTrue(err.endswith("\n") and err.count("\n") == 1, "%s: stderr %r" % (what, err))
        self.assertTrue(err.startswith("swash %s: error: " % args[0]), err)
        for w in mentions:
            self.assertIn(w, err)
        return err

    def assertDeg(self, rad, deg, tol):
        self.assertLess(abs(rad / DEG - deg), tol, "%.6f deg, expected %.6f +- %g" % (rad / DEG, deg, tol))

    # ---------------------------------------------------------- compare-mixers
    def test_compare_mixers_default(self):
        o = self.js("compare-mixers")
        self.assertEqual(list(o), HEAD + ["grid", "servo_travel", "coefficients", "summary", "plate_drop"])
        self.assertEqual((o["command"], o["closure"], o["mechanism"], o["servo_count"], o["blades"]),
                         ("compare-mixers", "exact", "Table 1", 3, 2))
        self.assertEqual(o["grid"], {"collective_max": 12 * 0.017453292519943295, "collective_steps": 9,
                                     "cyclic_max": 10 * 0.017453292519943295, "cyclic_steps": 11, "directions": 24})
        self.assertEqual(list(o["summary"]), LAWS)
        s = o["summary"]
        for law in LAWS:
            self.assertEqual(list(s[law]), ["error_max", "worst_row", "worst_command", "worst_cyclic",
                                            "worst_direction", "rows", "outside_travel", "collective_from_cyclic",
                                            "cyclic_from_collective"])
            self.assertEqual((s[law]["rows"], s[law]["outside_travel"]), (2376, 0))
        self.assertLess(s["exact"]["error_max"], 1e-12)
        # docs/flight.md "Measured": 0.903 deg without, 0.985 deg with the arm correction, 0.355 with both
        self.assertDeg(s["linear"]["error_max"], 0.903, 5e-4)
        self.assertDeg(s["linear_arm"]["error_max"], 0.985, 5e-4)
        self.assertDeg(s["linear_arm_horn"]["error_max"], 0.355, 5e-4)
        for got, want in zip(s["linear"]["worst_command"], (12, 22, 12)):
            self.assertDeg(got, want, 1e-9)
        for got, want in zip(s["linear_arm"]["worst_command"], (-12, -22, -12)):
            self.assertDeg(got, want, 1e-9)
        self.assertDeg(s["linear"]["collective_from_cyclic"], 0.445, 5e-4)
        self.assertDeg(s["linear"]["cyclic_from_collective"], 0.523, 5e-4)
        # the law's coefficients at neutral: the lever ratios
        f = o["coefficients"]["flight"]
        for i in range(3):
            self.assertAlmostEqual(f[i][0], 1.2, delta=1e-12)
        self.assertAlmostEqual(f[0][1], 1.78, delta=1e-12)
        self.assertAlmostEqual(f[1][2], -f[2][2], delta=1e-12)
        p = o["coefficients"]["paper"]
        for i in range(3):  # k_coll = k_c + k_0 + k_90
            self.assertAlmostEqual(sum(p[i]), f[i][0], delta=1e-12)
        # plate drop: 11 cyclic values, h in metres, exact keeps h
        d = o["plate_drop"]
        self.assertEqual(len(d), 11)
        self.assertEqual(list(d[-1]), ["cyclic", "h_exact", "h_linear", "h_arm", "h_arm_horn", "samples"])
        self.assertAlmostEqual(d[-1]["cyclic"], 10 * DEG, delta=1e-15)
        self.assertLess(abs(d[-1]["h_exact"]), 1e-15)
        self.assertAlmostEqual(d[-1]["h_linear"][0] * 1e3, -0.041, delta=5e-4)
        self.assertAlmostEqual(d[-1]["h_linear"][1] * 1e3, 0.027, delta=5e-4)
        r = report()
        if r:
            rc = r["compare_mixers"]
            for law in LAWS[1:]:
                self.assertAlmostEqual(s[law]["error_max"] / DEG, rc[law]["error_max_deg"], delta=5e-5)
                self.assertAlmostEqual(s[law]["cyclic_from_collective"] / DEG, rc[law]["cyclic_from_collective_deg"],
                                       delta=5e-5)
            self.assertAlmostEqual(d[-1]["h_arm"][0] * 1e3, rc["plate_drop_at_full_cyclic_mm"]["linear_arm"][0],
                                   delta=5e-5)

    def test_compare_mixers_rows_and_csv(self):
        grid = ("--collective-max-deg", "10", "--collective-steps", "3", "--cyclic-max-deg", "8",
                "--cyclic-steps", "3", "--directions", "4")
        o = self.js("compare-mixers", *grid, "--rows")
        self.assertEqual(list(o)[-1], "rows")
        rows = o["rows"]
        self.assertEqual(len(rows), 3 * 3 * 4)
        self.assertEqual(list(rows[0]), ["collective", "az0", "az90", "cyclic", "direction", "reachable", *LAWS])
        self.assertEqual(list(rows[0]["linear"]), ["status", "within_travel", "phi", "pose", "delivered", "error",
                                                   "error_max"])
        # grid order: collective-major, then cyclic, then direction; cmd = (t0, t0 + a cos psi, t0 + a sin psi)
        r = rows[(2 * 3 + 1) * 4 + 1]
        self.assertAlmostEqual(r["collective"], 10 * DEG, delta=1e-15)
        self.assertAlmostEqual(r["cyclic"], 4 * DEG, delta=1e-15)
        self.assertAlmostEqual(r["direction"], math.pi / 2, delta=1e-15)
        self.assertAlmostEqual(r["az90"], r["collective"] + r["cyclic"], delta=1e-15)
        for law in LAWS:
            s = o["summary"][law]
            w = rows[s["worst_row"]]
            self.assertEqual(w[law]["error_max"], s["error_max"])
            self.assertEqual([w["collective"], w["az0"], w["az90"]], s["worst_command"])
            for row in rows:
                lr = row[law]
                self.assertEqual(lr["status"], "ok")
                self.assertAlmostEqual(lr["error_max"], max(abs(e) for e in lr["error"]), delta=0)
                self.assertLessEqual(lr["error_max"], s["error_max"])
        # the same table as CSV: one line per row and law
        table = self.rows_csv("compare-mixers", *grid)
        self.assertEqual(table[0], ("collective,az0,az90,cyclic,direction,reachable,law,status,within_travel,"
                                    "phi1,phi2,phi3,h,alpha,beta,delivered_collective,delivered_az0,delivered_az90,"
                                    "error_collective,error_az0,error_az90,error_max").split(","))
        self.assertEqual(len(table), 1 + 4 * len(rows))
        self.assertEqual([t[6] for t in table[1:5]], LAWS)
        for n, line in enumerate(table[1:]):
            row, law = rows[n // 4], LAWS[n % 4]
            self.assertEqual(float(line[0]), row["collective"])
            self.assertEqual(float(line[-1]), row[law]["error_max"])
            self.assertEqual(float(line[12]), row[law]["pose"][0])
            self.assertEqual(line[5], "true")

    def test_compare_mixers_paper_closure(self):
        o = self.js("compare-mixers", "--closure", "paper", "--collective-steps", "3", "--cyclic-steps", "3")
        self.assertEqual(o["closure"], "paper")
        # the paper's planar closure errs on the exact mechanism even for its own mixer (between the axes:
        # at directions 0, 90, 180, 270 deg it is exact)
        self.assertGreater(o["summary"]["exact"]["error_max"] / DEG, 0.1)
        self.assertLess(o["summary"]["exact"]["error_max"] / DEG, 0.36)
        axes = self.js("compare-mixers", "--closure", "paper", "--collective-steps", "3", "--cyclic-steps", "3",
                       "--directions", "4")
        self.assertLess(axes["summary"]["exact"]["error_max"], 1e-12)

    # ---------------------------------------------------------- workspace
    def test_workspace_default(self):
        o = self.js("workspace")
        self.assertEqual(list(o), HEAD + ["grid", "servo_travel", "collective_range", "zero_collective", "rows"])
        self.assertEqual(o["servo_travel"], [[-60 * 0.017453292519943295, 60 * 0.017453292519943295]] * 3)
        z = o["zero_collective"]
        self.assertEqual(list(z), ["min", "max", "rows"])
        self.assertEqual(list(z["min"]), ["max_cyclic", "direction", "constraint", "index"])
        # docs/flight.md: 25.60 deg (direction 0, servo 1 at max) to 36.70 deg (160 deg, servo 1 at min)
        self.assertDeg(z["min"]["max_cyclic"], 25.604, 5e-4)
        self.assertDeg(z["max"]["max_cyclic"], 36.700, 5e-4)
        self.assertEqual((z["min"]["direction"], z["min"]["constraint"], z["min"]["index"]), (0, "servo_max", 1))
        self.assertDeg(z["max"]["direction"], 160, 1e-9)
        self.assertEqual((z["max"]["constraint"], z["max"]["index"]), ("servo_min", 1))
        self.assertEqual(len(z["rows"]), 72)
        self.assertEqual(list(z["rows"][0]), ["direction", "max_cyclic", "unbounded", "constraint", "index"])
        self.assertEqual(min(r["max_cyclic"] for r in z["rows"]), z["min"]["max_cyclic"])
        cr = o["collective_range"]
        self.assertDeg(cr["min"], -53.931, 5e-4)
        self.assertDeg(cr["max"], 41.456, 5e-4)
        # A pure collective turns Table 1's three identical servos alike: they
        # reach their limit together, and rounding names one of them.
        self.assertEqual(cr["at_min"]["constraint"], "servo_min")
        self.assertIn(cr["at_min"]["index"], (1, 2, 3))
        self.assertEqual(cr["at_max"]["constraint"], "servo_max")
        self.assertIn(cr["at_max"]["index"], (1, 2, 3))
        rows = o["rows"]
        self.assertEqual(len(rows), 9 * 72)
        self.assertEqual(list(rows[0]), ["collective", "direction", "collective_feasible", "max_cyclic", "unbounded",
                                         "constraint", "index"])
        # the servo travel binds everywhere on Table 1
        self.assertTrue(all(r["constraint"] in ("servo_min", "servo_max") and r["collective_feasible"]
                            and not r["unbounded"] for r in rows))
        self.assertDeg(min(r["max_cyclic"] for r in rows), 18.762, 5e-4)
        self.assertDeg(max(r["max_cyclic"] for r in rows), 44.553, 5e-4)
        # the grid row at collective 0 (index 4 of 9) is the zero row
        for k in range(72):
            self.assertEqual(rows[4 * 72 + k]["max_cyclic"], z["rows"][k]["max_cyclic"])
        r = report()
        if r:
            w = r["workspace"]
            for d, limit in w["zero_collective_by_direction_deg"]:
                self.assertAlmostEqual(z["rows"][int(round(d / 5))]["max_cyclic"] / DEG, limit, delta=5e-4)

    def test_workspace_csv_and_tolerance(self):
        args = ("workspace", "--collective-steps", "3", "--directions", "8", "--tolerance", "1e-6")
        table = self.rows_csv(*args)
        self.assertEqual(table[0], ["table", "collective", "direction", "collective_feasible", "max_cyclic",
                                    "unbounded", "constraint", "index"])
        self.assertEqual(len(table), 1 + 3 * 8 + 8)
        self.assertEqual([t[0] for t in table[1:]], ["grid"] * 24 + ["zero"] * 8)
        o = self.js(*args)
        fine = self.js("workspace", "--collective-steps", "3", "--directions", "8")
        for a, b, line in zip(o["rows"], fine["rows"], table[1:]):
            self.assertEqual(float(line[4]), a["max_cyclic"])
            self.assertLess(abs(a["max_cyclic"] - b["max_cyclic"]), 1e-6)
        # a search range below the limit: unbounded rows
        o = self.js("workspace", "--collective-steps", "1", "--directions", "4", "--search-max-deg", "10")
        self.assertTrue(all(r["unbounded"] and r["constraint"] == "none" for r in o["rows"]))
        self.assertDeg(o["rows"][0]["max_cyclic"], 10, 1e-12)

    # ---------------------------------------------------------- pitch-curve
    def test_pitch_curve_example(self):
        o = self.js("pitch-curve", "--collective-deg", "10", "--cyclic-deg", "8", "--direction-deg", "30")
        self.assertEqual(list(o), ["command", "mixer", "closure", "mechanism", "servo_count", "blades", "input",
                                   "pose", "servos", "harmonics", "error", "samples"])
        self.assertEqual(list(o["harmonics"]), ["samples", "harmonics", "collective", "cyclic_cos", "cyclic_sin",
                                                "cyclic_amplitude", "cyclic_phase", "amplitude", "higher_rms", "min",
                                                "max"])
        h = o["harmonics"]
        # docs/flight.md: delivered collective 10.044 deg, cyclic 7.935 deg at 30.149 deg
        self.assertDeg(h["collective"], 10.044, 5e-4)
        self.assertDeg(h["cyclic_amplitude"], 7.935, 5e-4)
        self.assertDeg(h["cyclic_phase"], 30.149, 5e-4)
        self.assertDeg(h["amplitude"][2], 0.0445, 5e-4)
        self.assertEqual(len(h["amplitude"]), 17)
        self.assertEqual(h["samples"], 72)
        i = o["input"]
        self.assertDeg(i["cyclic"], 8, 1e-12)
        self.assertDeg(i["direction"], 30, 1e-12)
        self.assertAlmostEqual(o["error"]["collective"], h["collective"] - i["collective"], delta=1e-17)
        s = o["samples"]
        self.assertEqual(len(s), 72)
        self.assertEqual(list(s[0]), ["azimuth", "theta_b"])
        self.assertEqual(len(s[0]["theta_b"]), 2)
        # blade 1 at 0 and 90 deg has the commanded az0 and az90; blade 2 is blade 1 half a turn later
        self.assertAlmostEqual(s[0]["theta_b"][0], i["az0"], delta=1e-12)
        self.assertAlmostEqual(s[18]["theta_b"][0], i["az90"], delta=1e-12)
        self.assertAlmostEqual(s[18]["azimuth"], math.pi / 2, delta=1e-15)
        for k in range(72):
            self.assertAlmostEqual(s[k]["theta_b"][1], s[(k + 36) % 72]["theta_b"][0], delta=1e-12)
        self.assertEqual(o["servos"]["within_travel"], True)
        self.assertEqual(o["servos"]["constraint"], "none")
        # the servo angles are the mixer's (swash ik)
        ik = self.js("ik", "--collective", repr(i["collective"]), "--az0", repr(i["az0"]), "--az90", repr(i["az90"]))
        for a, b in zip(o["servos"]["phi"], ik["phi"]):
            self.assertAlmostEqual(a, b, delta=1e-12)
        r = report()
        if r:
            dd = r["pitch_curve"]["delivered_deg"]
            self.assertAlmostEqual(h["collective"] / DEG, dd["collective"], delta=5e-5)
            self.assertAlmostEqual(h["higher_rms"] / DEG, dd["higher_rms"], delta=5e-6)

    def test_pitch_curve_inputs(self):
        deg = self.js("pitch-curve", "--collective-deg", "5", "--az0-deg", "9", "--az90-deg", "2", "--samples", "16")
        rad = self.js("pitch-curve", "--collective", repr(5 * DEG), "--az0", repr(9 * DEG), "--az90", repr(2 * DEG),
                      "--samples", "16")
        self.assertEqual(deg["samples"], rad["samples"])
        c = deg["input"]
        polar = self.js("pitch-curve", "--collective-deg", "5", "--cyclic", repr(math.hypot(4 * DEG, 3 * DEG)),
                        "--direction", repr(math.atan2(-3, 4)), "--samples", "16")
        for a, b in zip(polar["samples"], deg["samples"]):
            self.assertAlmostEqual(a["theta_b"][0], b["theta_b"][0], delta=1e-14)
        self.assertAlmostEqual(c["cyclic"], 5 * DEG, delta=1e-15)
        self.assertEqual(self.js("pitch-curve")["input"], {"collective": 0, "az0": 0, "az90": 0, "cyclic": 0,
                                                           "direction": 0})
        paper = self.js("pitch-curve", "--collective-deg", "5", "--az0-deg", "9", "--az90-deg", "2", "--samples",
                        "16", "--closure", "paper")
        self.assertEqual((paper["mixer"], paper["closure"]), ("exact", "paper"))
        self.assertNotEqual(paper["samples"], deg["samples"])
        table = self.rows_csv("pitch-curve", "--collective-deg", "5", "--samples", "16")
        self.assertEqual(table[0], ["azimuth", "theta_b1", "theta_b2"])
        self.assertEqual(len(table), 17)

    def test_pitch_curve_limits(self):
        # beyond the servo travel (+-60 deg): drawn, and said so
        o = self.js("pitch-curve", "--collective-deg", "42", "--samples", "8")
        self.assertEqual((o["servos"]["within_travel"], o["servos"]["constraint"], o["servos"]["index"]),
                         (False, "servo_max", 1))
        # the rods cannot assemble it: like swash ik, exit 3
        self.fails(3, "pitch-curve", "--collective", "1.5", mentions=["cannot reach its rocker", "rod 1"])

    # ---------------------------------------------------------- servo-loads
    def test_servo_loads_default_grid(self):
        t = time.monotonic()
        o = self.js("servo-loads")
        elapsed = time.monotonic() - t
        self.assertLess(elapsed, 20)
        self.assertEqual(list(o), HEAD + ["grid", "counts", "first_failure", "servos"])
        self.assertEqual(o["grid"]["distribution"], "minimum_norm")
        self.assertEqual(o["counts"], {"commands": 85, "unreachable_commands": 0, "states": 55080, "failed": 0})
        self.assertIsNone(o["first_failure"])
        self.assertEqual(o["grid"]["rpm_steps"], 3)
        self.assertEqual(o["grid"]["blade_moment_max"], 0.6)
        sv = o["servos"]
        self.assertEqual([s["servo"] for s in sv], [1, 2, 3])
        self.assertEqual(list(sv[0]), ["servo", "found", "torque", "torque_kgcm", "state"])
        self.assertEqual(list(sv[0]["state"]), ["command", "cyclic", "direction", "rpm", "azimuth", "loads", "phi",
                                                "servo_rate", "servo_accel"])
        # docs/flight.md: servo 1 0.508 N m = 5.18 kg cm at 12 deg, 10 deg toward 180, 2000 rpm, azimuth 0
        self.assertAlmostEqual(abs(sv[0]["torque"]), 0.5077, delta=5e-5)
        self.assertAlmostEqual(abs(sv[0]["torque_kgcm"]), 5.177, delta=5e-4)
        for s in sv:
            self.assertTrue(s["found"])
            self.assertAlmostEqual(s["torque_kgcm"], s["torque"] / 0.0980665, delta=1e-12)
            self.assertGreater(abs(s["torque"]), 0.50)
        st = sv[0]["state"]
        self.assertDeg(st["command"][0], 12, 1e-9)
        self.assertDeg(st["direction"], 180, 1e-9)
        self.assertEqual((st["rpm"], st["azimuth"], st["loads"]), (2000, 0, [-0.6, 0.6]))
        r = report()
        if r:
            for s, w in zip(sv, r["servo_loads"]["servos"]):
                self.assertAlmostEqual(s["torque"], w["torque_Nm"], delta=5e-5)
                self.assertAlmostEqual(s["state"]["azimuth"] / DEG, w["azimuth_deg"], delta=0.5)
                self.assertAlmostEqual(s["state"]["direction"] / DEG, w["direction_deg"], delta=0.5)

    def test_servo_loads_breakdown_and_csv(self):
        grid = ("--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4", "--azimuths", "8",
                "--rpm-steps", "2")
        o = self.js("servo-loads", *grid, "--breakdown")
        self.assertEqual(list(o)[-2:], ["by_rpm", "by_moment"])
        self.assertEqual(o["counts"]["commands"], 3 * (1 + 4))
        self.assertEqual(o["counts"]["states"], 15 * 2 * 8 * 9)
        self.assertEqual([b["rpm"] for b in o["by_rpm"]], [1000, 2000])
        for b, m in zip(o["by_moment"], [0, 0.15, 0.3, 0.45, 0.6], strict=True):
            self.assertAlmostEqual(b["blade_moment_max"], m, delta=1e-15)
        for i in range(3):
            worst = abs(o["servos"][i]["torque"])
            self.assertEqual(max(abs(b["torque"][i]) for b in o["by_rpm"]), worst)
            self.assertEqual(abs(o["by_moment"][-1]["torque"][i]), worst)
            self.assertLess(abs(o["by_moment"][0]["torque"][i]), 0.2 * worst)  # the loads dominate
        plain = self.js("servo-loads", *grid)
        self.assertNotIn("by_rpm", plain)
        self.assertEqual(plain["servos"], o["servos"])
        table = self.rows_csv("servo-loads", *grid)
        self.assertEqual(table[0][:4], ["servo", "found", "torque", "torque_kgcm"])
        self.assertEqual(len(table[0]), 22)
        self.assertEqual(len(table), 4)
        self.assertEqual([float(t[2]) for t in table[1:]], [s["torque"] for s in o["servos"]])
        # rates and accelerations raise the worst case
        dyn = self.js("servo-loads", *grid, "--servo-rate", "10", "--servo-accel", "1000")
        self.assertEqual(dyn["counts"]["states"], 27 * o["counts"]["states"])
        for a, b in zip(dyn["servos"], o["servos"]):
            self.assertGreater(abs(a["torque"]), abs(b["torque"]))
        self.assertEqual(self.js("servo-loads", *grid, "--threads", "1")["servos"], o["servos"])

    # ---------------------------------------------------------- any mechanism
    def test_flight_commands_on_any_mechanism(self):
        """Every flight command on 3- and 4-servo templates: the head names the mechanism, every array has
        one entry per servo and per blade, the CSV columns are sized alike."""
        for t, n, nb in (("h3-120", 3, 2), ("h3-90", 3, 5), ("h4-90", 4, 4)):
            m = ("--template", t)
            head = {"closure": "exact", "mechanism": "template " + t, "servo_count": n, "blades": nb}
            # compare-mixers
            grid = ("--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4")
            o = self.js("compare-mixers", *grid, "--rows", *m)
            self.assertEqual(list(o)[:5], HEAD)
            self.assertEqual({k: o[k] for k in HEAD[1:]}, head)
            self.assertEqual(len(o["servo_travel"]), n)
            for law in ("paper", "flight"):
                self.assertEqual([len(r) for r in o["coefficients"][law]], [3] * n)
            summary_keys = ["error_max", "worst_row", "worst_command", "worst_cyclic", "worst_direction", "rows",
                            "outside_travel", "collective_from_cyclic", "cyclic_from_collective"]
            for law in LAWS:
                self.assertEqual(list(o["summary"][law]), summary_keys + (["binding_max"] if n == 4 else []), t)
                row = o["rows"][0][law]
                self.assertEqual(list(row), ["status", "within_travel", "phi", "pose", "delivered", "error",
                                             "error_max"] + (["binding"] if n == 4 else []))
                self.assertEqual(len(row["phi"]), n)
            self.assertLess(o["summary"]["exact"]["error_max"], 1e-12, t)
            if n == 4:  # the linear law's four angles are no pose's: the plate binds; the exact mixer's do not
                self.assertGreater(o["summary"]["linear"]["binding_max"], 1e-7)
                self.assertLess(o["summary"]["exact"]["binding_max"], 1e-12)
            table = self.rows_csv("compare-mixers", *grid, *m)
            self.assertEqual(table[0][9:9 + n], ["phi%d" % (i + 1) for i in range(n)])
            self.assertEqual(table[0][-1], "binding" if n == 4 else "error_max")
            self.assertEqual(len(table), 1 + 4 * 3 * 2 * 4)
            # workspace
            w = self.js("workspace", "--collective-steps", "1", "--directions", "8", *m)
            self.assertEqual({k: w[k] for k in HEAD[1:]}, head)
            self.assertEqual(len(w["servo_travel"]), n)
            for r in w["rows"]:
                if r["constraint"] in ("servo_min", "servo_max"):
                    self.assertIn(r["index"], range(1, n + 1))
            # pitch-curve: every blade is nearly blade 1 a 1/n_b turn later (exactly with a relative ring, as
            # Table 1's; a driver ring keeps only the driver's radial in the shaft plane, so its yaw wobbles
            # with the tilt and the blades differ at second order)
            samples = 4 * nb
            c = self.js("pitch-curve", "--collective-deg", "6", "--az0-deg", "9", "--az90-deg", "4", "--samples",
                        str(samples), *m)
            self.assertEqual(list(c)[:6], ["command", "mixer", "closure", "mechanism", "servo_count", "blades"])
            self.assertEqual((c["mechanism"], c["servo_count"], c["blades"]), ("template " + t, n, nb))
            self.assertEqual(len(c["servos"]["phi"]), n)
            th = [x["theta_b"] for x in c["samples"]]
            self.assertEqual({len(x) for x in th}, {nb})
            self.assertAlmostEqual(th[0][0], 9 * DEG, delta=1e-12)
            self.assertAlmostEqual(th[samples // 4][0], 4 * DEG, delta=1e-12)
            for k in range(samples):
                for b in range(1, nb):
                    self.assertAlmostEqual(th[k][b], th[(k + b * samples // nb) % samples][0], delta=1e-3)
            table = self.rows_csv("pitch-curve", "--samples", str(samples), *m)
            self.assertEqual(table[0], ["azimuth"] + ["theta_b%d" % (b + 1) for b in range(nb)])
            # servo-loads
            g = ("--collective-steps", "1", "--cyclic-steps", "2", "--directions", "2", "--rpm-steps", "1",
                 "--azimuths", "3", "--moment-steps", "2")
            sl = self.js("servo-loads", *g, *m)
            self.assertEqual({k: sl[k] for k in HEAD[1:]}, head)
            self.assertEqual([x["servo"] for x in sl["servos"]], list(range(1, n + 1)))
            st = sl["servos"][0]["state"]
            self.assertEqual((len(st["loads"]), len(st["phi"]), len(st["servo_rate"])), (nb, n, n))
            table = self.rows_csv("servo-loads", *g, *m)
            self.assertEqual(len(table[0]), 11 + nb + 3 * n)
            self.assertEqual(len(table), 1 + n)
            if n == 4:
                f3 = self.js("servo-loads", *g, *m, "--distribution", "first_three")
                self.assertEqual(f3["grid"]["distribution"], "first_three")
                self.assertEqual(f3["servos"][3]["torque"], 0)  # servos 1-3 carry the load alone
                self.assertGreater(abs(f3["servos"][0]["torque"]), abs(sl["servos"][0]["torque"]))
        # a parameter file is named by its path
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "heli.toml")
            with open(path, "w") as f:
                f.write(self.ok("params", "--default", "--template", "h4-45"))
            self.assertEqual(self.js("workspace", "--collective-steps", "1", "--directions", "4", "--params",
                                     path)["mechanism"], path)

    def test_plots_of_any_mechanism(self):
        if not have_matplotlib():
            self.skipTest("matplotlib is not available to swash's python3")
        with tempfile.TemporaryDirectory() as d:
            for kind, args in (("pitch-curve", ("--collective-deg", "8", "--cyclic-deg", "5", "--template", "h3-90")),
                               ("servo-loads", ("--collective-steps", "1", "--cyclic-steps", "2", "--directions", "2",
                                                "--rpm-steps", "2", "--azimuths", "3", "--template", "h4-90")),
                               ("workspace", ("--collective-steps", "2", "--directions", "8", "--template", "h4-45")),
                               ("compare-mixers", ("--collective-steps", "2", "--cyclic-steps", "2", "--directions",
                                                   "4", "--template", "h3-120"))):
                png = os.path.join(d, kind + ".png")
                self.assertEqual(json.loads(self.ok(kind, *args, "--plot", png)), self.js(kind, *args))
                self.check_image(png)

    # ---------------------------------------------------------- --out
    def test_out_is_atomic_with_summary(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ws.csv")
            s = self.js("workspace", "--collective-steps", "3", "--directions", "8", "--format", "csv", "--out", path)
            self.assertEqual(list(s), ["command", "out", "format", "summary"])
            self.assertEqual((s["command"], s["out"], s["format"]), ("workspace", path, "csv"))
            self.assertEqual(list(s["summary"]), ["collective_range", "zero_collective", "rows"])
            with open(path) as f:
                text = f.read()
            self.assertEqual(text, self.ok("workspace", "--collective-steps", "3", "--directions", "8", "--format",
                                           "csv"))
            self.assertEqual(len(text.splitlines()), 1 + 24 + 8)
            path = os.path.join(d, "cm.json")
            s = self.js("compare-mixers", "--rows", "--collective-steps", "3", "--cyclic-steps", "2",
                        "--directions", "4", "--out", path)
            self.assertEqual(list(s["summary"]), ["rows", "exact_error_max", "linear_error_max",
                                                  "linear_arm_error_max", "linear_arm_horn_error_max"])
            with open(path) as f:
                o = json.load(f)
            self.assertEqual(len(o["rows"]), 24)
            self.assertEqual(o["summary"]["linear"]["error_max"], s["summary"]["linear_error_max"])
            # a failed run leaves the previous file intact and no temporary behind
            self.fails(3, "pitch-curve", "--collective", "1.5", "--out", path)
            self.fails(2, "pitch-curve", "--samples", "2", "--out", path)
            with open(path) as f:
                self.assertEqual(json.load(f), o)
            self.assertEqual(sorted(os.listdir(d)), ["cm.json", "ws.csv"])
            self.fails(2, "workspace", "--out", os.path.join(d, "no", "such", "dir.json"), mentions=["--out"])

    # ---------------------------------------------------------- --plot
    def check_image(self, path, kind="png"):
        with open(path, "rb") as f:
            head = f.read(4096)
        size = os.path.getsize(path)
        self.assertGreater(size, 10000, path)
        if kind == "png":
            self.assertEqual(head[:8], PNG)
        else:
            self.assertIn(b"<svg", head)

    def test_plots(self):
        if not have_matplotlib():
            self.skipTest("matplotlib is not available to swash's python3")
        small = {
            "compare-mixers": ("--collective-steps", "3", "--cyclic-steps", "3", "--directions", "4"),
            "workspace": ("--collective-steps", "3", "--directions", "12"),
            "pitch-curve": ("--collective-deg", "10", "--cyclic-deg", "8", "--direction-deg", "30"),
            "servo-loads": ("--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4", "--azimuths", "8"),
        }
        with tempfile.TemporaryDirectory() as d:
            for kind, args in small.items():
                png = os.path.join(d, kind + ".png")
                out = self.ok(kind, *args, "--plot", png)
                # stdout is the command's usual JSON (no rows, no breakdown unless asked)
                self.assertEqual(json.loads(out), self.js(kind, *args))
                self.check_image(png)
            svg = os.path.join(d, "ws.svg")
            self.ok("workspace", "--collective-steps", "2", "--directions", "6", "--plot", svg)
            self.check_image(svg, "svg")
            # with --out and CSV: both files, the summary names them
            csvp, png = os.path.join(d, "pc.csv"), os.path.join(d, "pc.png")
            s = self.js("pitch-curve", "--samples", "24", "--format", "csv", "--out", csvp, "--plot", png)
            self.assertEqual((s["out"], s["format"], s["plot"]), (csvp, "csv", png))
            self.check_image(png)
            with open(csvp) as f:
                self.assertEqual(len(f.read().splitlines()), 25)
            self.assertEqual(sorted(f for f in os.listdir(d) if ".tmp-" in f), [])

    def test_plot_without_matplotlib(self):
        # a matplotlib that cannot be imported, ahead of the real one on PYTHONPATH (swash keeps the user's
        # PYTHONPATH after the package's directory)
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "matplotlib"))
            with open(os.path.join(d, "matplotlib", "__init__.py"), "w") as f:
                f.write("raise ImportError('No module named matplotlib (hidden by the test)')\n")
            env = {"PYTHONPATH": d}
            png = os.path.join(d, "w.png")
            self.fails(2, "workspace", "--directions", "8", "--plot", png, env=env, mentions=["--plot", "matplotlib"])
            self.fails(2, "figures", "--out", os.path.join(d, "figs"), env=env, mentions=["matplotlib"])
            self.assertFalse(os.path.exists(png))
            # the failed figures leave no (empty) output directory behind
            self.assertEqual(sorted(os.listdir(d)), ["matplotlib"])
            # no interpreter, no package
            self.fails(2, "workspace", "--directions", "8", "--plot", png,
                       env={"SWASHPLATE_PYTHON": os.path.join(d, "no-python3")}, mentions=["Python interpreter"])
            self.fails(2, "workspace", "--directions", "8", "--plot", png,
                       env={"SWASHPLATE_PYTHONPATH": os.path.join(d, "figs")}, mentions=["swashplate"])

    def test_flight_plots_module_needs_rows(self):
        if not have_matplotlib():
            self.skipTest("matplotlib is not available")
        # the plotter run by hand on the JSON of a plain run: it says what is missing
        env, _ = build_python_env()
        with tempfile.TemporaryDirectory() as d:
            src = os.path.join(d, "cm.json")
            with open(src, "w") as f:
                f.write(self.ok("compare-mixers", "--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4"))
            p = subprocess.run(["/usr/bin/python3", "-m", "swashplate.flight_plots", "compare-mixers", src,
                                os.path.join(d, "cm.png")], capture_output=True, text=True, env=env, timeout=120)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("--rows", p.stderr)
            p = subprocess.run(["/usr/bin/python3", "-m", "swashplate.flight_plots", "workspace", src,
                                os.path.join(d, "cm.png")], capture_output=True, text=True, env=env, timeout=120)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("not of swash workspace", p.stderr)

    # ---------------------------------------------------------- figures
    def test_figures(self):
        if not have_matplotlib():
            self.skipTest("matplotlib is not available to swash's python3")
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "new", "figs")
            o = self.js("figures", "--out", out)
            self.assertEqual(list(o), ["out", "files", "reference"])
            self.assertEqual(o["out"], out)
            names = ["fig07_servo_angles", "fig08_blade_pitch", "fig09_servo_torques", "fig10_inertia_gravity",
                     "fig11_body_shares"]
            self.assertEqual(sorted(o["files"]), sorted(os.path.join(out, n + e) for n in names
                                                        for e in (".png", ".svg")))
            self.assertEqual(len(os.listdir(out)), 10)
            for f in o["files"]:
                self.check_image(f, f[-3:])
            self.assertIsInstance(o["reference"], bool)

    def test_figures_of_a_parameter_file(self):
        # --params is listed in swash figures --help, so it works: the figures of that mechanism
        if not have_matplotlib():
            self.skipTest("matplotlib is not available to swash's python3")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "long.toml")
            with open(path, "w") as f:
                f.write(re.sub(r"^rod = 0\.06 ", "rod = 0.061", self.ok("params", "--default"), count=1, flags=re.M))
            out = os.path.join(d, "figs")
            o = self.js("figures", "--params", path, "--out", out, "--formats", "svg", "--dt", "0.01",
                        "--no-reference")
            self.assertEqual(len(o["files"]), 5)
            self.assertFalse(o["reference"])
            for f in o["files"]:
                self.check_image(f, "svg")
            self.assertIn("--params", self.ok("figures", "--help"))

    def test_figures_of_a_mechanism_that_cannot_follow_the_motion(self):
        # H4-90's fourth rod cannot follow the paper's motion at t = 0.546 s: exit 3 with the library's
        # message (not exit 1, "internal error"), and no empty output directory is left behind.
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "new", "figs")
            self.fails(3, "figures", "--template", "h4-90", "--out", out, "--no-reference",
                       mentions=["at t = 0.546 s (sample 546)", "lower rod 4 (B4C4) cannot reach its rocker"])
            self.assertEqual(os.listdir(d), [], "an output directory was left behind")
            self.fails(2, "figures", "--commands", os.path.join(d, "h.csv"), "--t-end", "1", "--out", out,
                       mentions=["--commands", "--t-end"])

    def test_figures_of_any_motion(self):
        # --t-end and --am change the example (H4-90 follows it up to 0.5 s); --commands runs a command history.
        if not have_matplotlib():
            self.skipTest("matplotlib is not available to swash's python3")
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "short")
            o = self.js("figures", "--template", "h4-90", "--t-end", "0.5", "--am", "0.3", "--out", out,
                        "--formats", "svg", "--no-reference")
            self.assertEqual(len(o["files"]), 5)
            with open(os.path.join(out, "fig09_servo_torques.svg")) as f:
                svg = f.read()
            self.assertIn("300 N mm", svg)  # A_m in the subtitle
            hist = os.path.join(d, "hist.csv")
            with open(hist, "w") as f:
                f.write("t,collective_deg,az0_deg,az90_deg,rotor_rpm\n")
                for k in range(41):
                    t = 0.01 * k
                    f.write("%g,%g,%g,%g,1500\n" % (t, 6 + 2 * math.sin(3 * t), 6 + 4 * math.sin(5 * t),
                                                    6 - 3 * math.cos(4 * t)))
            out = os.path.join(d, "hist")
            code, stdout, err = run("figures", "--template", "h3-120", "--commands", hist, "--out", out,
                                    "--formats", "svg")
            self.assertEqual(code, 0, err)
            o = json.loads(stdout)
            self.assertFalse(o["reference"])  # the reference runs scenarios only
            # Only the moments were left to the scenario: said on stderr after the result.
            self.assertEqual(err.count("\n"), 1, err)
            self.assertTrue(err.startswith("swash figures: warning: %s: no moment columns" % hist), err)
            with open(os.path.join(out, "fig07_servo_angles.svg")) as f:
                self.assertIn("hist.csv", f.read())

    def test_figure_titles_name_what_was_computed(self):
        # figures.compute() with another scenario and mechanism: the titles say so, not "paper example ... Table 1"
        if not have_matplotlib():
            self.skipTest("matplotlib is not available")
        env, _ = build_python_env()
        script = "\n".join([
            "import swashplate as sp, swashplate.figures as f",
            "p = sp.Params.table1(); p.servos[0].rod = 0.061",
            "sc = sp.Scenario.paper(); sc.t_end = 0.05; sc.moment_amplitude = 0.3",
            "sc.servos[2].terms = [sp.WaveTerm(0.2, 5, 0, 0, 0)]",
            "mine = f.compute(sc, model=sp.Model(p), reference=False)",
            "paper = f.compute(sp.Scenario.paper(), reference=False)",
            "for d in (mine, paper):",
            "    print('|'.join(make(d)._suptitle.get_text() for make in f.FIGURES).replace('\\n', ' '))",
            "print(f.compute(sc, model=sp.Model(p), reference=False, mechanism='mechanism heli.toml')['mechanism'])",
        ])
        p = subprocess.run(["/usr/bin/python3", "-c", script], capture_output=True, text=True, env=env, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        mine, paper, named = p.stdout.strip().split("\n")
        for title in mine.split("|"):
            self.assertNotIn("paper example", title)
            self.assertNotIn("Table 1", title)
            self.assertIn("3 servos at 0, -120, 120 deg", title)
            self.assertIn(r"$\varphi_3 = 0.2\,\sin 5t$", title)
            self.assertIn("$A_m$ = 300 N mm", title)
        for title in paper.split("|"):
            self.assertIn("paper example", title)
            self.assertIn("Table 1 data", title)
            self.assertIn("exact", title)  # the closure of the curves
        self.assertEqual(named, "mechanism heli.toml")

    # ---------------------------------------------------------- bad input
    def test_bad_input(self):
        cases = [
            (("compare-mixers", "--collective-steps", "0"), "--collective-steps"),
            (("compare-mixers", "--cyclic-steps", "-3"), "--cyclic-steps"),
            (("compare-mixers", "--directions", "2.5"), "--directions"),
            (("compare-mixers", "--cyclic-max-deg", "-1"), "--cyclic-max-deg"),
            (("compare-mixers", "--collective-max-deg", "abc"), "--collective-max-deg"),
            (("compare-mixers", "--collective-max-deg", "nan"), "--collective-max-deg"),
            (("compare-mixers", "--collective-steps", "1000", "--cyclic-steps", "1000", "--directions", "100"),
             "grid rows"),
            (("compare-mixers", "--format", "xml"), "--format"),
            (("compare-mixers", "--closure", "planar"), "--closure"),
            (("compare-mixers", "--model", "exact"), "--model"),
            (("compare-mixers", "--template", "h4-90", "--closure", "paper"), "--closure paper"),
            (("servo-loads", "--distribution", "even"), "--distribution"),
            (("workspace", "--scan-step-deg", "0"), "--scan-step-deg"),
            (("workspace", "--scan-step-deg", "1e-9"), "--scan-step-deg"),
            (("workspace", "--search-max-deg", "-5"), "--search-max-deg"),
            (("workspace", "--tolerance", "0"), "--tolerance"),
            (("workspace", "--tolerance", "1e-300"), "--tolerance"),
            (("workspace", "--directions", "0"), "--directions"),
            (("workspace", "--collective-max-deg", "-12"), "--collective-max-deg"),
            (("workspace", "--plot", "w.jpg"), "--plot"),
            (("pitch-curve", "--samples", "0"), "--samples"),
            (("pitch-curve", "--samples", "3"), "--samples"),
            (("pitch-curve", "--az0-deg", "3"), "--az90"),
            (("pitch-curve", "--az0-deg", "3", "--az90-deg", "1", "--cyclic-deg", "2"), "--cyclic"),
            (("pitch-curve", "--collective", "0.1", "--collective-deg", "5"), "--collective-deg"),
            (("pitch-curve", "--cyclic-deg", "-2"), "--cyclic"),
            (("pitch-curve", "--az0", "0x10", "--az90", "0"), "--az0"),
            (("pitch-curve", "--mixer", "linear"), "--mixer"),
            (("pitch-curve", "--closure", ""), "--closure"),
            (("servo-loads", "--rpm-min", "-1"), "--rpm-min"),
            (("servo-loads", "--rpm-max", "500"), "--rpm-max"),
            (("servo-loads", "--rpm-steps", "0"), "--rpm-steps"),
            (("servo-loads", "--azimuths", "0"), "--azimuths"),
            (("servo-loads", "--blade-moment", "-0.6"), "--blade-moment"),
            (("servo-loads", "--moment-steps", "0"), "--moment-steps"),
            (("servo-loads", "--servo-rate", "-1"), "--servo-rate"),
            (("servo-loads", "--servo-accel", "inf"), "--servo-accel"),
            (("servo-loads", "--threads", "0"), "--threads"),
            (("servo-loads", "--azimuths", "100000", "--collective-steps", "1000"), "states"),
            (("servo-loads", "--out", ""), "--out"),
            (("figures", "--formats", "gif"), "--formats"),
            (("figures", "--dt", "0"), "--dt"),
            (("figures", "--out", ""), "--out"),
        ]
        for args, flag in cases:
            with self.subTest(args=args):
                self.fails(2, *args, mentions=[flag])

    def test_help(self):
        for sub, opts in (("compare-mixers", ["--collective-max-deg", "--cyclic-steps", "--directions", "--rows",
                                              "--format", "--out", "--plot", "--closure", "--template"]),
                          ("workspace", ["--search-max-deg", "--scan-step-deg", "--tolerance", "--plot"]),
                          ("pitch-curve", ["--collective-deg", "--az0-deg", "--cyclic-deg", "--direction-deg",
                                           "--samples", "--mixer", "--closure"]),
                          ("servo-loads", ["--rpm-min", "--blade-moment", "--servo-rate", "--threads",
                                           "--breakdown", "--distribution"]),
                          ("figures", ["--out", "--formats", "--no-reference"])):
            code, out, err = run(sub, "--help")
            self.assertEqual((code, err), (0, ""))
            for o in opts:
                self.assertIn(o, out)


def main():
    global SWASH, FLIGHT_REPORT
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_flight_cli.py PATH/TO/swash [PATH/TO/flight_report]\n")
        return 2
    SWASH = sys.argv.pop(1)
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        FLIGHT_REPORT = sys.argv.pop(1)
    no_skip.install()
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
