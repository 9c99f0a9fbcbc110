#!/usr/bin/python3
"""Black-box tests of `swash id` and `swash simulate` (docs/cli.md).

Usage: test_dynamics_cli.py PATH/TO/swash

Checks: the JSON/CSV contracts (keys, header, one row per sample with both
ends included, %.17g numbers), that the parts sum to tau, the static gravity
torque of MODEL.md, bad input (exit 2, nothing on stdout, one stderr line),
and that --out never leaves a truncated file: a failed or killed run leaves
the previous file intact and no temporary behind.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

SWASH = None
HEADER = "t,phi1,phi2,phi3,h,alpha,beta,theta_b1,theta_b2,tau1,tau2,tau3,tau_t"
# The library's part names (core/dynamics.hpp Part), one vocabulary for id's
# JSON, simulate's CSV columns and Python's PARTS.
PARTS = ["rockers", "plate", "ring", "grips", "blades", "lower_rods", "upper_rods", "loads"]


def run(*args, timeout=120):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


class DynamicsCli(unittest.TestCase):
    def ok(self, *args):
        code, out, err = run(*args)
        self.assertEqual(code, 0, "swash %s: exit %d, stderr %r" % (" ".join(args), code, err))
        return out, err

    def fails(self, code, *args, mentions=()):
        got, out, err = run(*args)
        what = "swash " + " ".join(args)
        self.assertEqual(got, code, "%s: exit %d (want %d), stderr %r" % (what, got, code, err))
        self.assertEqual(out, "", "%s wrote to stdout on failure" % what)
        self.assertTrue(err.endswith("\n") and err.count("\n") == 1, "%s: stderr %r" % (what, err))
        self.assertTrue(err.startswith("swash %s: error: " % args[0]), err)
        for w in mentions:
            self.assertIn(w, err)
        return err

    # ------------------------------------------------------------------ id
    def id(self, q, qd, qdd, *extra):
        out, err = self.ok("id", "--q", q, "--qd", qd, "--qdd", qdd, *extra)
        self.assertEqual(err, "")
        obj = json.loads(out)
        self.assertEqual(list(obj)[:4], ["model", "tau", "tau_t", "parts"])
        self.assertEqual(list(obj["parts"]), PARTS)
        return obj

    def test_id_parts_sum_to_tau(self):
        obj = self.id("0.1,-0.05,0.2,0.3", "1,2,-1,15.7", "10,-5,3,0.5", "--moments", "0.3,-0.2")
        for i in range(3):
            s = sum(obj["parts"][p][i] for p in PARTS)
            self.assertAlmostEqual(s, obj["tau"][i], delta=1e-15)
        self.assertAlmostEqual(sum(obj["parts_tau_t"].values()), obj["tau_t"], delta=1e-15)
        # simplified = blade loads only
        self.assertEqual(obj["simplified"], obj["parts"]["loads"])

    def test_id_parts_are_the_csv_parts(self):
        # id and simulate name the parts alike: the lower and upper rods apart, as in the CSV
        obj = self.id("0.1,-0.05,0.2,0.3", "1,2,-1,15.7", "10,-5,3,0.5")
        self.assertEqual(list(obj["parts_tau_t"]), PARTS)
        out, _ = self.ok("simulate", "--t-end", "0")
        cols = out.split("\n")[0].split(",")
        self.assertEqual([c[:-len("_tau_t")] for c in cols if c.endswith("_tau_t")], PARTS)

    def test_id_static_gravity(self):
        # MODEL.md: at rest at phi = 0 gravity alone needs about 0.010 N m per actuator.
        obj = self.id("0,0,0,0", "0,0,0,0", "0,0,0,0")
        for t in obj["tau"]:
            self.assertGreater(t, 0.0095)
            self.assertLess(t, 0.0105)
        self.assertEqual(obj["parts"]["loads"], [0, 0, 0])

    def test_id_models_differ(self):
        a = self.id("0.3,-0.2,0.25,0.7", "1,1,1,15.7", "0,0,0,0", "--moments", "0.5,0.5")
        b = self.id("0.3,-0.2,0.25,0.7", "1,1,1,15.7", "0,0,0,0", "--moments", "0.5,0.5", "--model", "paper")
        self.assertEqual(b["model"], "paper")
        self.assertNotEqual(a["tau"], b["tau"])

    def test_id_bad_input(self):
        self.fails(2, "id", "--q", "0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", mentions=["--q"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,nan,0", "--qdd", "0,0,0,0", mentions=["--qd"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", mentions=["--qdd"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", "--moments", "1",
                   mentions=["--moments"])
        self.fails(3, "id", "--q", "-3,1.5,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0")

    # ------------------------------------------------------------ simulate
    def test_simulate_csv_contract(self):
        out, err = self.ok("simulate", "--t-end", "0.01", "--dt", "0.001")
        lines = out.rstrip("\n").split("\n")
        self.assertTrue(lines[0].startswith(HEADER + ","), lines[0][:200])
        cols = lines[0].split(",")
        self.assertEqual(len(lines), 1 + 11)  # t = 0, 0.001, ..., 0.01: both ends
        for k, line in enumerate(lines[1:]):
            cells = line.split(",")
            self.assertEqual(len(cells), len(cols))
            self.assertAlmostEqual(float(cells[0]), 0.001 * k, delta=1e-15)
            for c in cells:
                self.assertEqual("%.17g" % float(c), c)
        row = dict(zip(cols, lines[-1].split(",")))
        # parts sum to tau in every row
        parts = ["rockers", "plate", "ring", "grips", "blades", "lower_rods", "upper_rods", "loads"]
        for i in (1, 2, 3):
            s = sum(float(row["%s_tau%d" % (p, i)]) for p in parts)
            self.assertAlmostEqual(s, float(row["tau%d" % i]), delta=1e-15)

    def test_simulate_paper_example_to_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "paper.csv")
            out, err = self.ok("simulate", "--scenario", "paper", "--out", path)
            summary = json.loads(out)
            self.assertEqual(summary["samples"], 2001)
            with open(path) as f:
                rows = f.read().rstrip("\n").split("\n")
            self.assertEqual(len(rows), 2002)
            self.assertTrue(rows[-1].startswith("2,"), rows[-1][:40])
            self.assertEqual(os.listdir(d), ["paper.csv"])  # no temporary left
            # the paper's example with A_m = 0.6 N m: torques of order 0.2 N m
            for t in summary["max_abs_tau"]:
                self.assertGreater(t, 0.1)
                self.assertLess(t, 0.5)

    def test_simulate_user_trajectory(self):
        out, _ = self.ok("simulate", "--t-end", "0.002", "--dt", "0.001", "--phi1", "0.1,5,0", "--phi1", "0.05,0,0,1.5707963267948966,0",
                         "--phi2-offset", "0.02", "--am", "0", "--rotor-speed", "10")
        lines = out.rstrip("\n").split("\n")
        cols = lines[0].split(",")
        row = dict(zip(cols, lines[1].split(",")))  # t = 0
        self.assertAlmostEqual(float(row["phi1"]), 0.05, delta=1e-15)  # 0.05 sin(pi/2)
        self.assertAlmostEqual(float(row["phi2"]), 0.02, delta=1e-15)
        self.assertEqual(float(row["M_b1"]), 0.0)

    def test_simulate_bad_input(self):
        self.fails(2, "simulate", "--dt", "-0.001", mentions=["step"])
        self.fails(2, "simulate", "--dt", "0", mentions=["step"])
        self.fails(2, "simulate", "--t-begin", "1", "--t-end", "0.5", mentions=["before"])
        self.fails(2, "simulate", "--t-end", "abc", mentions=["--t-end"])
        self.fails(2, "simulate", "--scenario", "hover", mentions=["hover"])
        self.fails(2, "simulate", "--phi1", "0.1,2", mentions=["--phi1"])
        self.fails(2, "simulate", "--model", "fast", mentions=["--model"])
        self.fails(2, "simulate", "--out", "/nonexistent-dir/x.csv", mentions=["--out"])

    def test_failed_run_leaves_previous_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "keep.csv")
            with open(path, "w") as f:
                f.write("previous good result\n")
            # A trajectory that leaves the workspace after a few samples: exit 3.
            err = self.fails(3, "simulate", "--t-end", "1", "--phi1", "4,3,0", "--out", path, mentions=["t = "])
            with open(path) as f:
                self.assertEqual(f.read(), "previous good result\n")
            self.assertEqual(os.listdir(d), ["keep.csv"])

    def test_killed_run_leaves_previous_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "keep.csv")
            with open(path, "w") as f:
                f.write("previous good result\n")
            # Long enough to be killed mid-run (about a million samples).
            p = subprocess.Popen([SWASH, "simulate", "--t-end", "100", "--dt", "0.0001", "--quiet", "--out", path],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            deadline = time.time() + 30
            # wait until the temporary exists and has data: the run is under way
            while time.time() < deadline:
                tmps = [n for n in os.listdir(d) if n != "keep.csv"]
                if tmps and os.path.getsize(os.path.join(d, tmps[0])) > 100000:
                    break
                time.sleep(0.02)
            self.assertIsNone(p.poll(), "the run ended before it could be interrupted")
            p.send_signal(signal.SIGTERM)
            p.wait(timeout=30)
            self.assertNotEqual(p.returncode, 0)
            with open(path) as f:
                self.assertEqual(f.read(), "previous good result\n")
            self.assertEqual(os.listdir(d), ["keep.csv"], "the temporary was not removed")

    # ------------------------------------------------------------ validate
    def validate(self, *args):
        code, out, err = run("validate", *args, timeout=300)
        if code == 2 and "without the Simbody reference" in err:
            self.skipTest("built without the Simbody reference")
        self.assertEqual(code, 0, err)
        return out

    def test_validate_exact_agrees_with_reference(self):
        obj = json.loads(self.validate("--t-end", "0.5"))
        self.assertEqual(obj["samples"], 501)
        # The exact model against Simbody: near machine precision (1e-9 asked).
        for key in ("phi_from_ik", "pose", "theta_b", "tau"):
            for w in obj[key]:
                self.assertLess(w["rel"], 1e-9, (key, w))
        self.assertLess(obj["tau_t"]["rel"], 1e-9)
        # The simplified model (blade loads only) is a few percent off.
        for w in obj["tau_simplified"]:
            self.assertGreater(w["rel"], 1e-3)

    def test_validate_paper_variant_error_is_reported(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "v.csv")
            obj = json.loads(self.validate("--model", "paper", "--out", path))
            with open(path) as f:
                rows = f.read().rstrip("\n").split("\n")
            self.assertEqual(len(rows), 2002)
        worst_pitch_deg = max(w["abs"] for w in obj["theta_b"]) * 180 / 3.141592653589793
        # MODEL.md: the planar closure differs by up to about 0.36 deg along this motion.
        self.assertGreater(worst_pitch_deg, 0.3)
        self.assertLess(worst_pitch_deg, 0.4)

    def test_validate_table_for_people(self):
        out = self.validate("--t-end", "0.1", "--table")
        self.assertIn("deg", out)
        self.assertIn("N mm", out)
        self.fails(2, "validate", "--dt", "-1")

    def test_help(self):
        for sub, opts in (("id", ["--q", "--qd", "--qdd", "--moments", "--model"]),
                          ("simulate", ["--scenario", "--t-end", "--dt", "--am", "--model", "--out"])):
            code, out, err = run(sub, "--help")
            self.assertEqual((code, err), (0, ""))
            for o in opts:
                self.assertIn(o, out)


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_dynamics_cli.py PATH/TO/swash\n")
        return 2
    SWASH = sys.argv.pop(1)
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
