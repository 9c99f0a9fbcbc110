#!/usr/bin/python3
"""Black-box tests of `swash id`, `swash simulate` and `swash validate` (docs/cli.md).

Usage: test_dynamics_cli.py PATH/TO/swash

Checks, on Table 1 and on 3- and 4-servo templates: the JSON/CSV contracts
(keys, header sized to the mechanism's servos and blades, one row per sample
with both ends included, %.17g numbers), that the parts sum to tau, the static
gravity torque of docs/model.md section 5.3, that the 4-servo torques are the least-norm ones
balancing the pose force (J^T tau = -pose_force, with J taken by finite
differences of `swash servo`), command histories (--commands: rows, the
mixer's servo angles, bad files named by file:line), the agreement with the
Simbody reference (validate; J^T tau for 4 servos), bad input (exit 2,
nothing on stdout, one stderr line), and that --out never leaves a truncated
file: a failed or killed run leaves the previous file intact and no
temporary behind.
"""

import math
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "support"))
import no_skip  # noqa: E402  (SWASHPLATE_NO_SKIP=1: a skip is a failure)

SWASH = None
# The library's part names (core/dynamics.hpp Part), one vocabulary for id's
# JSON, simulate's CSV columns and Python's PARTS.
PARTS = ["arms", "plate", "ring", "grips", "blades", "lower_rods", "upper_rods", "loads"]
ID_KEYS = ["closure", "tau", "tau_t", "pose_force", "parts", "parts_tau_t", "simplified", "pose", "pose_rates",
           "pose_accelerations", "theta_b", "theta_b_rates", "theta_b_accelerations"]
SHAPE = {None: (3, 2), "h3-120": (3, 2), "h3-90": (3, 5), "h4-90": (4, 4), "h4-45": (4, 2)}
# Every template: (servos, blades) (docs/params.md, "Templates").
SHAPE_ALL = {"table1": (3, 2), "h3-120": (3, 2), "h3-135": (3, 3), "h3-140": (3, 2), "h3-90": (3, 5),
             "h4-90": (4, 4), "h4-45": (4, 2)}


# `swash validate`'s agreement with Simbody (relative to each quantity's
# peak), gated at 20-60x the worst measured over the runs of this file and
# every template at --t-end 0.05 (measured beside each).
VALIDATE_GATE = {
    "phi_from_ik": 3e-12,   # worst 1.4e-13 (Table 1, the whole motion)
    "pose": 1e-11,          # worst 2.6e-13 (Table 1, 0.05 s: h's peak is small)
    "theta_b": 1e-11,       # worst 1.6e-13 (Table 1, 0.05 s)
    "tau": 3e-13,           # worst 1.0e-14 (h3-90)
    "pose_force": 3e-11,    # worst 6.8e-13 (h4-90)
    "tau_t": 1e-11,         # worst 1.9e-13 (h3-140)
}


def run(*args, timeout=300):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def mech(name):
    return [] if name is None else ["--template", name]


def numbered(name, n):
    return ["%s%d" % (name, i) for i in range(1, n + 1)]


def csv_header(n, nb):
    """simulate's columns for n servos and nb blades (docs/cli.md)."""
    h = ["t", *numbered("phi", n), "h", "alpha", "beta", *numbered("theta_b", nb), *numbered("tau", n), "tau_t",
         "theta_t", *numbered("M_b", nb), *numbered("simplified_tau", n), *numbered("no_load_tau", n)]
    for p in PARTS:
        h += numbered(p + "_tau", n) + [p + "_tau_t"]
    return h + (["binding"] if n == 4 else [])


def solve3(a, b):
    """x with a x = b, a 3 x 3 (Cramer's rule)."""
    def det(m):
        return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    d = det(a)
    out = []
    for j in range(3):
        m = [row[:] for row in a]
        for i in range(3):
            m[i][j] = b[i]
        out.append(det(m) / d)
    return out


class DynamicsCli(unittest.TestCase):
    def ok(self, *args):
        code, out, err = run(*args)
        self.assertEqual(code, 0, "swash %s: exit %d, stderr %r" % (" ".join(args), code, err))
        return out, err

    def js(self, *args):
        out, err = self.ok(*args)
        self.assertEqual(err, "")
        self.assertEqual(out.count("\n"), 1)
        return json.loads(out)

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

    def csv(self, *args, warnings=()):
        """The CSV of a successful run; stderr holds exactly the `warnings` (substrings, one line each, in order)."""
        out, err = self.ok(*args)
        lines = err.splitlines()
        self.assertEqual(len(lines), len(warnings), err)
        for line, w in zip(lines, warnings):
            self.assertTrue(line.startswith("swash %s: warning: " % args[0]) and w in line, (line, w))
        lines = out.rstrip("\n").split("\n")
        cols = lines[0].split(",")
        rows = []
        for line in lines[1:]:
            cells = line.split(",")
            self.assertEqual(len(cells), len(cols))
            for c in cells:
                self.assertEqual("%.17g" % float(c), c)
            rows.append(dict(zip(cols, map(float, cells))))
        return cols, rows

    # ------------------------------------------------------------------ id
    def id(self, q, qd, qdd, *extra, template=None):
        obj = self.js("id", "--q", q, "--qd", qd, "--qdd", qdd, *mech(template), *extra)
        n, nb = SHAPE[template]
        self.assertEqual(list(obj), ID_KEYS + (["binding"] if n == 4 else []))
        self.assertEqual(list(obj["parts"]), PARTS)
        self.assertEqual(list(obj["parts_tau_t"]), PARTS)
        self.assertEqual((len(obj["tau"]), len(obj["simplified"]), len(obj["pose_force"])), (n, n, 3))
        for p in PARTS:
            self.assertEqual(len(obj["parts"][p]), n)
        for k in ("theta_b", "theta_b_rates", "theta_b_accelerations"):
            self.assertEqual(len(obj[k]), nb)
        return obj

    def test_id_parts_sum_to_tau(self):
        for t, q, qd, qdd, m in ((None, "0.1,-0.05,0.2,0.3", "1,2,-1,15.7", "10,-5,3,0.5", "0.3,-0.2"),
                                 ("h3-90", "0.1,-0.05,0.2,0.3", "1,2,-1,15.7", "10,-5,3,0.5", "0.3,-0.2,0.1,0,0.4"),
                                 ("h4-90", "0.1,-0.05,0.2,0.1,0.3", "1,2,-1,0.5,15.7", "10,-5,3,1,0.5",
                                  "0.1,0.2,0.3,0.4")):
            obj = self.id(q, qd, qdd, "--moments", m, template=t)
            for i in range(SHAPE[t][0]):
                s = sum(obj["parts"][p][i] for p in PARTS)
                self.assertAlmostEqual(s, obj["tau"][i], delta=1e-14 * max(1, abs(obj["tau"][i])))
            self.assertAlmostEqual(sum(obj["parts_tau_t"].values()), obj["tau_t"], delta=1e-14)
            # simplified = blade loads only
            self.assertEqual(obj["simplified"], obj["parts"]["loads"])

    def test_id_parts_are_the_csv_parts(self):
        # id and simulate name the parts alike: the lower and upper rods apart, as in the CSV
        for t in (None, "h4-45"):
            n = SHAPE[t][0]
            obj = self.id(",".join(["0.1"] * n) + ",0.3", ",".join(["1"] * (n + 1)), ",".join(["0"] * (n + 1)),
                          template=t)
            self.assertEqual(list(obj["parts_tau_t"]), PARTS)
            out, _ = self.ok("simulate", "--t-end", "0", *mech(t))
            cols = out.split("\n")[0].split(",")
            self.assertEqual([c[:-len("_tau_t")] for c in cols if c.endswith("_tau_t")], PARTS)

    def test_id_static_gravity(self):
        # docs/model.md section 5.3: at rest at phi = 0 gravity alone needs about 0.010 N m per actuator.
        obj = self.id("0,0,0,0", "0,0,0,0", "0,0,0,0")
        for t in obj["tau"]:
            self.assertGreater(t, 0.0095)
            self.assertLess(t, 0.0105)
        self.assertEqual(obj["parts"]["loads"], [0, 0, 0])
        self.assertEqual(obj["theta_b"], obj["theta_b"][:1] * 2)

    def test_id_closures_differ(self):
        a = self.id("0.3,-0.2,0.25,0.7", "1,1,1,15.7", "0,0,0,0", "--moments", "0.5,0.5")
        b = self.id("0.3,-0.2,0.25,0.7", "1,1,1,15.7", "0,0,0,0", "--moments", "0.5,0.5", "--closure", "paper")
        self.assertEqual((a["closure"], b["closure"]), ("exact", "paper"))
        self.assertNotEqual(a["tau"], b["tau"])

    def test_id_four_servos_least_norm(self):
        # tau = -J (J^T J)^-1 Q_x: J^T tau = -pose_force, and tau lies in the range of J (least norm)
        for t in ("h4-90", "h4-45"):
            ik = self.js("ik", "--collective", "0.08", "--az0", "0.12", "--az90", "0.02", *mech(t))
            q = ",".join(repr(p) for p in ik["phi"]) + ",0.4"
            moments = "0.3,-0.2,0.1,0.2" if SHAPE[t][1] == 4 else "0.3,-0.2"
            obj = self.id(q, "0,0,0,0,150", "0,0,0,0,0", "--moments", moments, template=t)
            self.assertLess(obj["binding"], 1e-12)
            pose = obj["pose"]
            # J = d phi / d (h, alpha, beta), central differences of `swash servo`
            cols = []
            for j, step in enumerate((1e-6, 1e-6, 1e-6)):
                def phi_at(s):
                    x = list(pose)
                    x[j] += s
                    return self.js("servo", "--h=%r" % x[0], "--alpha=%r" % x[1], "--beta=%r" % x[2],
                                   *mech(t))["phi"]
                a, b = phi_at(step), phi_at(-step)
                cols.append([(u - v) / (2 * step) for u, v in zip(a, b)])
            J = [[cols[j][i] for j in range(3)] for i in range(4)]
            tau, qx = obj["tau"], obj["pose_force"]
            jt_tau = [sum(J[i][j] * tau[i] for i in range(4)) for j in range(3)]
            scale = max(abs(v) for v in qx)
            for j in range(3):
                self.assertLess(abs(jt_tau[j] + qx[j]), 1e-6 * scale, (t, jt_tau, qx))
            # the projection of tau onto the range of J is tau itself
            jtj = [[sum(J[i][a] * J[i][b] for i in range(4)) for b in range(3)] for a in range(3)]
            y = solve3(jtj, jt_tau)
            proj = [sum(J[i][j] * y[j] for j in range(3)) for i in range(4)]
            tscale = max(abs(v) for v in tau)
            for i in range(4):
                self.assertLess(abs(proj[i] - tau[i]), 1e-6 * tscale, (t, proj, tau))

    def test_id_bad_input(self):
        self.fails(2, "id", "--q", "0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", mentions=["--q"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,nan,0", "--qdd", "0,0,0,0", mentions=["--qd"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", mentions=["--qdd"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", "--moments", "1",
                   mentions=["--moments"])
        self.fails(3, "id", "--q", "-3,1.5,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0")
        # the counts are the mechanism's: n servos + 1, n_b moments
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", "--template", "h4-90",
                   mentions=["--q", "5"])
        self.fails(2, "id", "--q", "0,0,0,0,0", "--qd", "0,0,0,0,0", "--qdd", "0,0,0,0,0", "--template", "h4-90",
                   "--moments", "0,0", mentions=["--moments", "4"])
        self.fails(2, "id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", "--template", "h3-90",
                   "--closure", "paper", mentions=["--closure paper"])

    # ------------------------------------------------------------ simulate
    def test_simulate_csv_contract(self):
        for t in (None, "h3-90", "h4-90"):
            n, nb = SHAPE[t]
            cols, rows = self.csv("simulate", "--t-end", "0.01", "--dt", "0.001", *mech(t))
            self.assertEqual(cols, csv_header(n, nb), t)
            self.assertEqual(len(rows), 11)  # t = 0, 0.001, ..., 0.01: both ends
            for k, row in enumerate(rows):
                self.assertAlmostEqual(row["t"], 0.001 * k, delta=1e-15)
            row = rows[-1]
            # parts sum to tau in every row
            for i in range(1, n + 1):
                s = sum(row["%s_tau%d" % (p, i)] for p in PARTS)
                self.assertAlmostEqual(s, row["tau%d" % i], delta=1e-14)
            if n == 4:  # servo 4 follows the plate: no binding
                self.assertLess(max(r["binding"] for r in rows), 1e-12)

    def test_simulate_paper_example_to_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "paper.csv")
            out, err = self.ok("simulate", "--scenario", "paper", "--out", path)
            summary = json.loads(out)
            self.assertEqual(list(summary), ["out", "closure", "samples", "max_abs_tau", "max_abs_tau_t"])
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
            four = json.loads(self.ok("simulate", "--t-end", "0.1", "--template", "h4-45", "--out", path)[0])
            self.assertEqual(list(four), ["out", "closure", "samples", "max_abs_tau", "max_abs_tau_t", "max_binding"])
            self.assertEqual(len(four["max_abs_tau"]), 4)
            self.assertLess(four["max_binding"], 1e-12)

    def test_simulate_coarse_step(self):
        # A coarse step once made the tracking jump to another assembly mode
        # (dt = 0.25 s failed at t = 1 s blaming the upper rod of blade 1) and
        # printed alpha unreduced (dt = 0.58 s: 50.319 rad). Every sample
        # assembles; every angle in (-pi, pi].
        for dt, count in (("0.25", 9), ("0.58", 4)):
            cols, rows = self.csv("simulate", "--dt", dt, "--out", "-")
            self.assertEqual(len(rows), count, dt)
            angles = ["alpha", "beta"] + [c for c in cols if c.startswith("theta_b")]
            for row in rows:
                for a in angles:
                    self.assertTrue(-math.pi < row[a] <= math.pi, "dt %s t %g: %s = %r" % (dt, row["t"], a, row[a]))

    def test_simulate_user_trajectory(self):
        out, _ = self.ok("simulate", "--t-end", "0.002", "--dt", "0.001", "--phi1", "0.1,5,0", "--phi1",
                         "0.05,0,0,1.5707963267948966,0", "--phi2-offset", "0.02", "--am", "0", "--rotor-speed", "10")
        lines = out.rstrip("\n").split("\n")
        cols = lines[0].split(",")
        row = dict(zip(cols, lines[1].split(",")))  # t = 0
        self.assertAlmostEqual(float(row["phi1"]), 0.05, delta=1e-15)  # 0.05 sin(pi/2)
        self.assertAlmostEqual(float(row["phi2"]), 0.02, delta=1e-15)
        self.assertEqual(float(row["M_b1"]), 0.0)

    def test_simulate_fourth_servo(self):
        # servo 4 follows the plate unless driven; driven on its own it binds the plate
        _, follow = self.csv("simulate", "--t-end", "0.02", "--template", "h4-90")
        _, driven = self.csv("simulate", "--t-end", "0.02", "--template", "h4-90", "--phi4-offset", "0.01")
        self.assertLess(max(r["binding"] for r in follow), 1e-12)
        self.assertGreater(min(r["binding"] for r in driven), 1e-6)
        self.assertAlmostEqual(driven[0]["phi4"], 0.01, delta=1e-15)
        _, waved = self.csv("simulate", "--t-end", "0.002", "--dt", "0.001", "--template", "h4-90", "--phi4",
                            "0.02,0,0,1.5707963267948966,0")
        self.assertAlmostEqual(waved[0]["phi4"], 0.02, delta=1e-15)
        self.assertEqual(waved[0]["phi1"], follow[0]["phi1"])
        self.fails(2, "simulate", "--t-end", "0.01", "--phi4", "0.1,1,0", mentions=["--phi4", "3 servos"])
        self.fails(2, "simulate", "--t-end", "0.01", "--phi4-offset", "0.1", mentions=["--phi4-offset", "3 servos"])

    def write(self, d, name, text):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_simulate_command_history(self):
        history = ("t,collective,az0,az90\n"
                   "# a comment\n"
                   "0,0.05,0.05,0.05\n"
                   "0.01,0.06,0.08,0.04\n"
                   "\n"
                   "0.02,0.07,0.1,0.03\n"
                   "0.035,0.07,0.1,0.03\n"
                   "0.04,0.06,0.08,0.02\n")
        with tempfile.TemporaryDirectory() as d:
            path = self.write(d, "stick.csv", history)
            times = [0, 0.01, 0.02, 0.035, 0.04]
            commands = [(0.05, 0.05, 0.05), (0.06, 0.08, 0.04), (0.07, 0.1, 0.03), (0.07, 0.1, 0.03),
                        (0.06, 0.08, 0.02)]
            for t in (None, "h3-120", "h4-90"):
                n, nb = SHAPE[t]
                # The rotor speed is given; the moments are left to the scenario's law: said on stderr.
                cols, rows = self.csv("simulate", "--commands", path, "--rotor-speed", "100", *mech(t),
                                      warnings=["stick.csv: no moment columns: assumed the scenario's blade moments"])
                self.assertEqual(cols, csv_header(n, nb))
                self.assertEqual([r["t"] for r in rows], times)  # the rows' times, not evenly spaced
                for r, c in zip(rows, commands):  # the servo angles are the mixer's
                    ik = self.js("ik", "--collective=%r" % c[0], "--az0=%r" % c[1], "--az90=%r" % c[2], *mech(t))
                    for i in range(n):
                        self.assertAlmostEqual(r["phi%d" % (i + 1)], ik["phi"][i], delta=1e-12)
                    self.assertAlmostEqual(r["h"], ik["h"], delta=1e-12)
                # the rotor azimuth, reduced to (-pi, pi] like every output angle
                self.assertAlmostEqual(rows[-1]["theta_t"], math.remainder(100 * 0.04, 2 * math.pi), delta=1e-12)
                # the blade moments of the scenario law (A_m = 0.6 N m, nu = pi)
                self.assertNotEqual(rows[1]["M_b1"], 0)
            # moment columns and the rotor speed in rpm
            path = self.write(d, "log.csv", "t,collective_deg,az0_deg,az90_deg,rotor_rpm,moment1,moment2\n"
                                            "0,5,5,5,1500,0,0\n0.01,5,6,4,1500,0.1,0\n0.02,5,7,3,1500,0.2,-0.1\n"
                                            "0.03,5,7,3,1500,0,0.3\n")
            cols, rows = self.csv("simulate", "--commands", path)
            self.assertEqual([r["M_b2"] for r in rows], [0, 0, -0.1, 0.3])
            self.assertAlmostEqual(rows[-1]["theta_t"], math.remainder(1500 * 2 * math.pi / 60 * 0.03, 2 * math.pi), delta=1e-12)
            summary = json.loads(self.ok("simulate", "--commands", path, "--out", os.path.join(d, "o.csv"))[0])
            self.assertEqual(summary["samples"], 4)
            self.assertNotIn("assumed", summary)  # the file has every column
            # Harmonic columns: each row is the core's harmonic command, mixed as `ik --cyclic-lat --cyclic-lon`.
            rows_h = [(6, 2, -3), (6, 2.5, -3), (5, 3, -2), (6, 3.5, -3)]
            harmonic = self.write(d, "harmonic.csv", "t,collective_deg,cyclic_lat_deg,cyclic_lon_deg,rotor_rpm,moment1,"
                                                 "moment2\n" + "".join("%g,%g,%g,%g,1500,0,0\n" % ((0.01 * k,) + c)
                                                                      for k, c in enumerate(rows_h)))
            for t in (None, "h3-120"):
                n, nb = SHAPE[t]
                cols, rows = self.csv("simulate", "--commands", harmonic, *mech(t))
                self.assertEqual(len(rows), 4)
                for r, c in zip(rows, rows_h):
                    ik = self.js("ik", "--collective-deg=%r" % c[0], "--cyclic-lat-deg=%r" % c[1],
                                 "--cyclic-lon-deg=%r" % c[2], *mech(t))
                    self.assertEqual(ik["command"], "harmonic")
                    for i in range(n):
                        self.assertAlmostEqual(r["phi%d" % (i + 1)], ik["phi"][i], delta=1e-12)
            # Without rotor-speed and moment columns (and without the options): what was assumed is said,
            # on stderr and in the summary, not silently the paper's 150 rpm and 0.6 N m.
            out, err = self.ok("simulate", "--commands", self.write(d, "bare.csv", history), "--out",
                               os.path.join(d, "o.csv"))
            self.assertEqual(json.loads(out)["assumed"], {"rotor_speed": 5 * math.pi, "moment_amplitude": 0.6,
                                                           "moment_frequency": math.pi})
            lines = err.splitlines()
            self.assertEqual(len(lines), 2, err)
            self.assertIn("bare.csv: no rotor_speed or rotor_rpm column: assumed 15.7079632679 rad/s (150 rpm)", lines[0])
            self.assertIn("bare.csv: no moment columns: assumed the scenario's blade moments", lines[1])
            self.assertIn("A_m = 0.6 N m (--am)", lines[1])
            # bad files: exit 2 naming file:line
            for name, text, mentions in (
                    ("short.csv", "t,collective,az0,az90\n0,0,0,0\n0.01,0,0,0\n", ["short.csv", "4 rows"]),
                    ("column.csv", "t,collective,az0\n0,0,0\n", ["column.csv:1:", "az90"]),
                    ("time.csv", "t,collective,az0,az90\n0,0,0,0\n0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n",
                     ["time.csv:3:", "increase"]),
                    ("value.csv", "t,collective,az0,az90\n0,0,0,0\n0.01,0,x,0\n0.02,0,0,0\n0.03,0,0,0\n",
                     ["value.csv:3:", "'x'"]),
                    ("nan.csv", "t,collective,az0,az90\n0,0,0,0\n0.01,0,nan,0\n0.02,0,0,0\n0.03,0,0,0\n",
                     ["nan.csv:3:"]),
                    ("moments.csv", "t,collective,az0,az90,moment1\n0,0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0,0\n"
                                    "0.03,0,0,0,0\n", ["moments.csv:1:", "moment"]),
                    ("cells.csv", "t,collective,az0,az90\n0,0,0,0\n0.01,0,0\n0.02,0,0,0\n0.03,0,0,0\n",
                     ["cells.csv:3:"]),
                    ("empty.csv", "", ["empty.csv"])):
                p = self.write(d, name, text)
                self.fails(2, "simulate", "--commands", p, mentions=mentions)
            self.fails(2, "simulate", "--commands", os.path.join(d, "none.csv"), mentions=["none.csv", "cannot open"])
            self.fails(2, "simulate", "--commands", d, mentions=[d])
            self.fails(2, "simulate", "--commands", path, "--template", "h4-90", mentions=["log.csv", "moment"])
            # what a history replaces cannot be given with it
            for opt in (["--t-end", "1"], ["--dt", "0.01"], ["--t-begin", "0"], ["--scenario", "paper"],
                        ["--phi1", "0.1,1,0"], ["--phi2-offset", "0.1"], ["--phi3-offset-deg", "1"]):
                self.fails(2, "simulate", "--commands", path, *opt, mentions=["--commands", opt[0]])
            # a row the mechanism cannot reach: exit 3 naming the row and its time
            p = self.write(d, "far.csv", "t,collective,az0,az90\n0,0,0,0\n0.01,0,0,0\n0.02,1.5,0,0\n0.03,0,0,0\n")
            self.fails(3, "simulate", "--commands", p, mentions=["far.csv", "row 3", "t = 0.02 s", "mm"])

    def test_simulate_bad_input(self):
        self.fails(2, "simulate", "--dt", "-0.001", mentions=["step"])
        self.fails(2, "simulate", "--dt", "0", mentions=["step"])
        self.fails(2, "simulate", "--t-begin", "1", "--t-end", "0.5", mentions=["before"])
        self.fails(2, "simulate", "--t-end", "abc", mentions=["--t-end"])
        self.fails(2, "simulate", "--scenario", "hover", mentions=["hover"])
        self.fails(2, "simulate", "--phi1", "0.1,2", mentions=["--phi1"])
        self.fails(2, "simulate", "--closure", "fast", mentions=["--closure"])
        self.fails(2, "simulate", "--closure", "paper", "--template", "h4-45", mentions=["--closure paper"])
        self.fails(2, "simulate", "--out", "/nonexistent-dir/x.csv", mentions=["--out"])

    def test_failed_run_leaves_previous_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "keep.csv")
            with open(path, "w") as f:
                f.write("previous good result\n")
            # A trajectory that leaves the workspace after a few samples: exit 3.
            self.fails(3, "simulate", "--t-end", "1", "--phi1", "4,3,0", "--out", path, mentions=["t = "])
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
            deadline = time.time() + 60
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
        code, out, err = run("validate", *args, timeout=600)
        if code == 2 and "without the Simbody reference" in err:
            self.skipTest("built without the Simbody reference")
        self.assertEqual(code, 0, err)
        return out

    def test_validate_exact_agrees_with_reference(self):
        obj = json.loads(self.validate("--t-end", "0.5"))
        self.assertEqual(list(obj), ["closure", "mechanism", "samples", "phi_from_ik", "pose", "theta_b", "tau",
                                     "tau_t", "tau_simplified"])
        self.assertEqual((obj["closure"], obj["mechanism"], obj["samples"]), ("exact", "Table 1", 501))
        # The exact model against Simbody: to round-off (VALIDATE_GATE).
        for key in ("phi_from_ik", "pose", "theta_b", "tau"):
            for w in obj[key]:
                self.assertEqual(list(w), ["abs", "rel", "peak", "t"])
                self.assertLess(w["rel"], VALIDATE_GATE[key], (key, w))
        self.assertLess(obj["tau_t"]["rel"], VALIDATE_GATE["tau_t"])
        # The simplified model (blade loads only) is a few percent off.
        for w in obj["tau_simplified"]:
            self.assertGreater(w["rel"], 1e-3)

    def test_validate_four_servos(self):
        # 4 servos: the torques are not unique, what is compared is J^T tau, the force they put on the pose
        for t in ("h4-90", "h3-90"):
            obj = json.loads(self.validate("--t-end", "0.05", "--template", t))
            n, nb = SHAPE[t]
            self.assertEqual((obj["mechanism"], obj["samples"]), ("template " + t, 51))
            self.assertEqual((len(obj["phi_from_ik"]), len(obj["theta_b"])), (n, nb))
            forces = "pose_force" if n == 4 else "tau"
            self.assertEqual(list(obj)[6], forces)
            self.assertNotIn("tau" if n == 4 else "pose_force", obj)
            for key in ("phi_from_ik", "pose", "theta_b", forces):
                for w in obj[key]:
                    self.assertLess(w["rel"], VALIDATE_GATE[key], (t, key, w))
                    self.assertGreater(w["peak"], 0, (t, key, w))
            self.assertLess(obj["tau_t"]["rel"], VALIDATE_GATE["tau_t"])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "v.csv")
            self.validate("--t-end", "0.005", "--template", "h4-45", "--out", path)
            with open(path) as f:
                head = f.readline().rstrip("\n").split(",")
            self.assertEqual(head[-6:], ["pose_force_h_ref", "pose_force_alpha_ref", "pose_force_beta_ref",
                                         "pose_force_h", "pose_force_alpha", "pose_force_beta"])
            self.assertIn("phi4_ik", head)
            table = self.validate("--t-end", "0.005", "--template", "h4-45", "--table")
            self.assertIn("J^T tau on h", table)
            self.assertIn("template h4-45", table)

    def test_validate_every_template_agrees_to_round_off(self):
        for t in sorted(SHAPE_ALL):
            obj = json.loads(self.validate("--t-end", "0.05", "--template", t))
            n, nb = SHAPE_ALL[t]
            self.assertEqual((len(obj["phi_from_ik"]), len(obj["theta_b"])), (n, nb), t)
            for key in ("phi_from_ik", "pose", "theta_b", "pose_force" if n == 4 else "tau"):
                for w in obj[key]:
                    self.assertLess(w["rel"], VALIDATE_GATE[key], (t, key, w))
            self.assertLess(obj["tau_t"]["rel"], VALIDATE_GATE["tau_t"], t)

    def test_validate_command_history(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "stick.csv")
            with open(path, "w") as f:
                f.write("t,collective,az0,az90\n0,0.05,0.05,0.05\n0.01,0.06,0.08,0.04\n0.02,0.07,0.1,0.03\n"
                        "0.03,0.07,0.1,0.03\n0.04,0.06,0.08,0.02\n")
            obj = json.loads(self.validate("--commands", path, "--template", "h3-120"))
            self.assertEqual(obj["samples"], 5)
            for key in ("pose", "theta_b", "tau"):
                for w in obj[key]:
                    self.assertLess(w["rel"], VALIDATE_GATE[key], (key, w))
            # 4 servos: the poses agree to round-off; the servo rates come from one spline per servo, which
            # bind the plate at the rate level by O(dt^2) of the row spacing, and J^T tau shows it
            obj = json.loads(self.validate("--commands", path, "--template", "h4-90"))
            self.assertEqual((obj["samples"], len(obj["phi_from_ik"])), (5, 4))
            for w in obj["pose"]:
                self.assertLess(w["rel"], VALIDATE_GATE["pose"])
            for w in obj["pose_force"]:
                self.assertLess(w["rel"], 0.05)  # measured 7.1e-3: the splines' binding, not round-off
            self.fails(2, "validate", "--commands", path, "--t-end", "1", mentions=["--commands", "--t-end"])

    def test_validate_paper_closure_error_is_reported(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "v.csv")
            obj = json.loads(self.validate("--closure", "paper", "--out", path))
            with open(path) as f:
                rows = f.read().rstrip("\n").split("\n")
            self.assertEqual(len(rows), 2002)
        worst_pitch_deg = max(w["abs"] for w in obj["theta_b"]) * 180 / 3.141592653589793
        # docs/model.md eq. 3.8: the planar closure differs by up to about 0.36 deg along this motion.
        self.assertGreater(worst_pitch_deg, 0.3)
        self.assertLess(worst_pitch_deg, 0.4)

    def test_validate_table_for_people(self):
        out = self.validate("--t-end", "0.1", "--table")
        self.assertIn("deg", out)
        self.assertIn("N mm", out)
        lines = out.rstrip("\n").split("\n")
        # The simplified rows are not like with like: the table says what they compare, under the rows.
        self.assertTrue(lines[-2].startswith("(the simplified rows compare our simplified model"), lines[-2:])
        self.assertIn("with the reference's complete", lines[-2])
        self.assertTrue(lines[-3].startswith("servo 3 torque, simplified"), lines[-3])
        lines = lines[:-2]
        # columns aligned: every row as long as the header
        self.assertEqual(len({len(line) for line in lines[1:]}), 1, lines)
        self.fails(2, "validate", "--dt", "-1")
        self.fails(2, "validate", "--closure", "paper", "--template", "h3-120", mentions=["--closure paper"])

    def test_help(self):
        for sub, opts in (("id", ["--q", "--qd", "--qdd", "--moments", "--closure", "--template"]),
                          ("simulate", ["--scenario", "--t-end", "--dt", "--am", "--closure", "--out", "--commands",
                                        "--phi4", "--template"]),
                          ("validate", ["--t-end", "--closure", "--commands", "--table", "--template"])):
            code, out, err = run(sub, "--help")
            self.assertEqual((code, err), (0, ""))
            for o in opts:
                self.assertIn(o, out)
            self.assertNotIn("--model", out)


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_dynamics_cli.py PATH/TO/swash\n")
        return 2
    SWASH = sys.argv.pop(1)
    no_skip.install()
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
