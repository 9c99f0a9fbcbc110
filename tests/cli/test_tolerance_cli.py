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
import random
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
        # The stack's defaults held fixed too: their own servo angles, their own worst error.
        d = u["defaults"]
        self.assertEqual(d["error_max"], sf["defaults"]["error_max"])
        self.assertEqual((d["points"], d["samples"]), (u["points"], u["samples"]))
        self.assertAlmostEqual(d["bound"], d["error_max"] + max(d["rss_2sigma"], d["mc_2sigma"]), delta=1e-15)
        self.assertNotEqual(d["rss_2sigma"], u["rss_2sigma"])
        self.assertGreater(d["bound"], u["bound"])  # the defaults' error is the larger by far (18 deg here)
        table = ok("stack-fit", "--stack", "ardupilot", "--params", self.path("cal.toml"), "--samples", "0",
                   "--max-iterations", "20", "--table", *grid)
        self.assertIn(" best settings:\n  2 sigma RSS %.4f deg" % (u["rss_2sigma"] / DEG), table)
        self.assertIn(" defaults:\n  2 sigma RSS %.4f deg" % (d["rss_2sigma"] / DEG), table)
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

    # An ArduPilot H3_120 settings file written by hand (linear servos off, so the law below is the
    # firmware's arithmetic in a few lines), with stack-fit's wiring comment.
    AP_SETTINGS = """# hand-written H3_120
# wiring: stack output 1->servo 1 2->servo 2 3->servo 3
H_SW_TYPE,3
H_SW_COL_DIR,0
H_SW_LIN_SVO,0
H_SW_PHANG,0
H_CYC_MAX,2500
H_COL_MIN,1250
H_COL_MAX,1750
SERVO1_TRIM,1503
SERVO1_REVERSED,0
SERVO2_TRIM,1497
SERVO2_REVERSED,0
SERVO3_TRIM,1500
SERVO3_REVERSED,0
"""

    @staticmethod
    def ardupilot_h3_120(roll, pitch, collective, trims=(1503, 1497, 1500), centre=1510.0, us_per_rad=600.0):
        """AP_MotorsHeli_Swash for H3_120 with H_SW_LIN_SVO 0, H_SW_PHANG 0, H_COL_MIN/MAX 1250/1750 inside the
        cyclic circle: each servo's factors 0.45 cos(a + 90 deg) (roll) and 0.45 cos(a) (pitch) at the servo
        angles a = -60, 60, 180 deg (clockwise from the nose), the collective scaled to 0.25 + 0.5 c, the
        pulse 1500 + 500 (2 m - 1) truncated to an integer and trimmed, then the pulse through the servo
        calibration: (pulse - centre) / us_per_rad."""
        phi = []
        for a, trim in zip((-60.0, 60.0, 180.0), trims):
            m = 0.45 * math.cos(math.radians(a + 90)) * roll + 0.45 * math.cos(math.radians(a)) * pitch
            m += collective * 0.5 + 0.25
            raw = 1500 + 500 * (2 * m - 1)
            pulse = math.trunc(raw) - 1500 + trim
            phi.append((pulse - centre) / us_per_rad)
        return phi

    def test_stack_readings_through_the_law_calibrate_back_to_the_truth(self):
        # A truth: the template's measured form with its rods and neutrals changed (the measured keys'
        # numbers, so the truth's deltas are known exactly), read by swash fk at the servo angles the
        # hand-coded ArduPilot law gives each stick command, with the gauge's noise (0.1 deg).
        measured = ok("params", "--template", "h3-120", "--measured")
        drod = [0.08e-3, -0.07e-3, 0.05e-3]
        darm = [0.6 * DEG, -0.4 * DEG, 0.3 * DEG]
        lines, k_rod, k_arm = [], 0, 0
        for line in measured.splitlines():
            if line.startswith("rod = "):
                mm = float(line.split('"')[1].split()[0])
                line = 'rod = "%.17g mm"' % (mm + drod[k_rod] * 1e3)
                k_rod += 1
            elif line.startswith("arm_angle = "):
                deg = float(line.split('"')[1].split()[0])
                line = 'arm_angle = "%.17g deg"' % (deg + darm[k_arm] / DEG)
                k_arm += 1
            lines.append(line)
        self.assertEqual((k_rod, k_arm), (3, 3))
        with open(self.path("truth.toml"), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        with open(self.path("h3_120.param"), "w") as fh:
            fh.write(self.AP_SETTINGS)
        rng = random.Random(11)
        rows, phis = [], []
        for j in range(40):
            roll, pitch = rng.uniform(-0.38, 0.38), rng.uniform(-0.38, 0.38)  # inside H_CYC_MAX's circle
            coll, blade, tt = rng.uniform(0.15, 0.85), 1 + j % 2, 30.0 * (j % 12)
            phi = self.ardupilot_h3_120(roll, pitch, coll)
            fk = json.loads(ok("fk", "--params", self.path("truth.toml"), "--phi", ",".join("%.17g" % v for v in phi),
                               "--azimuth-deg", "%g" % tt, "--ignore-travel"))
            pitch_read = fk["theta_b"][blade - 1] + rng.gauss(0, 0.1 * DEG)
            rows.append({"roll_in": "%.17g" % roll, "pitch_in": "%.17g" % pitch, "collective_in": "%.17g" % coll,
                         "blade": blade, "theta_t_deg": "%g" % tt, "pitch": "%.17g" % pitch_read})
            phis.append(phi)
        write_csv(self.path("stick.csv"), rows)
        stack = ["--stack", "ardupilot", "--settings", self.path("h3_120.param"), "--us-per-rad", "600",
                 "--center-us", "1510"]
        r = json.loads(ok("calibrate", "--template", "h3-120", "--readings", self.path("stick.csv"), *stack,
                          "--out", self.path("cal.toml"), *SMALL))
        self.assertEqual(r["stack"]["name"], "ardupilot")
        self.assertEqual(r["stack"]["servo_of_output"], [1, 2, 3])
        self.assertEqual(r["stack"]["calibration"], {"center_us": 1510, "us_per_rad": 600})
        self.assertEqual(r["stack"]["limited"], 0)
        # Each row's servo angles are the firmware's (integer pulses): the hand-coded law, to round-off.
        for x, phi in zip(r["residuals"], phis):
            for a, b in zip(x["phi"], phi):
                self.assertAlmostEqual(a, b, delta=1e-15)
        # The estimates recover the truth within their standard deviations: every estimate within 4.5 sd,
        # the neutrals (which the readings determine: their sd falls from 14.4 deg / sqrt 3 to about 0.5 deg)
        # within 3 sd, and the RMS of (estimate - truth) / sd over the determined ones and the gauge near 1.
        truth = {"servo[%d].rod" % (i + 1): drod[i] for i in range(3)}
        truth.update({"servo[%d].arm_angle" % (i + 1): darm[i] for i in range(3)})
        z = []
        for e in r["estimates"]:
            ze = (e["delta"] - truth.get(e["key"], 0.0)) / e["sd"]
            self.assertLess(abs(ze), 4.5, e["key"])
            if e["key"].endswith("arm_angle"):
                self.assertLess(e["sd"], e["prior_sd"] / 10, e["key"])
                self.assertLess(abs(ze), 3, e["key"])
            if e["determined"]:
                z.append(ze)
        z.append(r["gauge_offset"]["value"] / r["gauge_offset"]["sd"])
        rms_z = math.sqrt(sum(v * v for v in z) / len(z))
        self.assertTrue(0.2 < rms_z < 1.6, rms_z)  # 0.44 measured: the unperturbed truths sit at the priors' centre
        self.assertEqual(r["outliers"], 0)
        self.assertLess(r["rms"], 0.15 * DEG)
        # The same readings as the servo angles the stack gave: the same calibration, bit for bit.
        phi_rows = [{"phi1": "%.17g" % x["phi"][0], "phi2": "%.17g" % x["phi"][1], "phi3": "%.17g" % x["phi"][2],
                     "blade": row["blade"], "theta_t_deg": row["theta_t_deg"], "pitch": row["pitch"]}
                    for x, row in zip(r["residuals"], rows)]
        write_csv(self.path("phi.csv"), phi_rows)
        q = json.loads(ok("calibrate", "--template", "h3-120", "--readings", self.path("phi.csv"), "--out",
                          self.path("cal2.toml"), *SMALL))
        self.assertEqual([e["delta"] for e in q["estimates"]], [e["delta"] for e in r["estimates"]])
        # The wiring comment is read: outputs 1 and 2 swapped drive servos 2 and 1.
        with open(self.path("swapped.param"), "w") as fh:
            fh.write(self.AP_SETTINGS.replace("1->servo 1 2->servo 2", "1->servo 2 2->servo 1"))
        s = json.loads(ok("calibrate", "--template", "h3-120", "--readings", self.path("stick.csv"), "--stack",
                          "ardupilot", "--settings", self.path("swapped.param"), "--us-per-rad", "600", "--center-us",
                          "1510", "--out", self.path("cal3.toml"), *SMALL))
        self.assertEqual(s["stack"]["servo_of_output"], [2, 1, 3])
        for x, phi in zip(s["residuals"], phis):
            self.assertEqual(x["phi"], [phi[1], phi[0], phi[2]])

    def test_stack_bench_recovered_within_uncertainty(self):
        # calibrate --plan --stack writes the plan as each stack's inputs, and the synthetic bench reads the
        # pitch at the servo angles the stack's law gives them; calibrate --readings --stack recovers the
        # bench's truth (every quantity drawn within its tolerance, the gauge's zero, noise, a 0.1 deg step).
        zs = []
        for stack, tmpl, seed in (("ardupilot", "h3-120", 3), ("px4", "h3-140", 4), ("rotorflight", "h3-135", 5)):
            plan = json.loads(ok("calibrate", "--template", tmpl, "--stack", stack, "--plan", "30", "--target-deg",
                                 "0.01", "--bench", str(seed), "--servo-step-deg", "0.1", "--out",
                                 self.path(stack + ".csv"), *SMALL))
            self.assertEqual(plan["stack"]["name"], stack)
            truth = {t["key"]: t["delta"] for t in plan["bench"]["truth"]}
            rows = read_csv(self.path(stack + ".csv"))
            names = ["roll_in", "pitch_in", "thrust_in" if stack == "px4" else "collective_in"]
            self.assertEqual(list(rows[0].keys())[:3], names)
            for row, x in zip(rows, plan["readings"]):
                self.assertEqual([float(row[n]) for n in names], x["inputs"])
            r = json.loads(ok("calibrate", "--template", tmpl, "--stack", stack, "--readings",
                              self.path(stack + ".csv"), "--servo-step-deg", "0.1", "--out",
                              self.path(stack + ".toml"), *SMALL))
            # The readings' servo angles are the plan's: the same law on the same inputs.
            for x, y in zip(r["residuals"], plan["readings"]):
                self.assertEqual(x["phi"], y["phi"])
            self.assertEqual(r["outliers"], 0)
            # The next readings as the stack's inputs too: its interpretation of the suggested command, as the
            # plan gives it for the same command.
            by_command = {tuple(x["command"]): x["inputs"] for x in plan["readings"]}
            self.assertTrue(r["suggestions"])
            for x in r["suggestions"]:
                self.assertEqual(len(x["inputs"]), 3)
                if tuple(x["command"]) in by_command:
                    self.assertEqual(x["inputs"], by_command[tuple(x["command"])])
            self.assertTrue(any(tuple(x["command"]) in by_command for x in r["suggestions"]), stack)
            for e in r["estimates"]:
                z = (e["delta"] - truth[e["key"]]) / e["sd"]
                self.assertLess(abs(z), 4.5, (stack, e["key"]))
                if e["determined"]:
                    zs.append(z)
            g = r["gauge_offset"]
            zs.append((g["value"] - plan["bench"]["gauge_offset"]) / g["sd"])
        rms = math.sqrt(sum(z * z for z in zs) / len(zs))
        self.assertTrue(0.5 < rms < 1.5, rms)

    def test_stack_readings_with_stack_fit_best_settings(self):
        # Without --settings: stack-fit's best settings, the same as --settings of the file stack-fit --out writes.
        grid = ["--collective-steps", "3", "--cyclic-steps", "2", "--directions", "4"]
        rows = [{"roll_in": "%g" % (0.1 * (k % 3 - 1)), "pitch_in": "%g" % (0.1 * (k % 5 - 2)),
                 "thrust_in": "%g" % (0.3 + 0.05 * k), "theta_t_deg": "%d" % (40 * k), "pitch_deg": "%g" % (k - 3)}
                for k in range(8)]
        write_csv(self.path("px4.csv"), rows)
        ok("stack-fit", "--stack", "px4", "--template", "h3-135", "--out", self.path("best.txt"))
        a = json.loads(ok("calibrate", "--template", "h3-135", "--stack", "px4", "--readings", self.path("px4.csv"),
                          "--out", self.path("a.toml"), *SMALL))
        b = json.loads(ok("calibrate", "--template", "h3-135", "--stack", "px4", "--settings", self.path("best.txt"),
                          "--readings", self.path("px4.csv"), "--out", self.path("b.toml"), *SMALL))
        self.assertIn("stack-fit's best settings", a["stack"]["settings"])
        self.assertEqual([x["phi"] for x in a["residuals"]], [x["phi"] for x in b["residuals"]])
        self.assertEqual([e["delta"] for e in a["estimates"]], [e["delta"] for e in b["estimates"]])
        del grid

    def test_stack_refusals(self):
        def f(name, text):
            p = self.path(name)
            with open(p, "w") as fh:
                fh.write(text)
            return p
        out = self.path("cal.toml")
        good = f("s.csv", "roll_in,pitch_in,collective_in,pitch_deg\n0,0,0.5,1\n")
        ap = f("ok.param", self.AP_SETTINGS)
        base = ["calibrate", "--template", "h3-120", "--out", out]
        cases = [
            (["--readings", f("a.csv", "phi1,phi2,phi3,pitch\n0,0,0,0\n"), "--stack", "ardupilot"],
             ["a.csv:1:", "phi1", "roll_in"]),
            (["--readings", f("b.csv", "roll_in,pitch_in,pitch\n0,0,0\n"), "--stack", "ardupilot"],
             ["b.csv:1:", "collective_in"]),
            (["--readings", good, "--stack", "px4"], ["s.csv:1:", "collective_in", "thrust_in"]),
            (["--readings", f("c.csv", "roll_in,pitch_in,collective_in,pitch\n0,x,0.5,0\n"), "--stack", "ardupilot"],
             ["c.csv:2:", "pitch_in", "'x'"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", f("u.param", "H_SW_TYP,3\n")],
             ["--settings", "u.param", "H_SW_TYP"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", f("r.param", "H_CYC_MAX,9000\n")],
             ["--settings", "r.param", "H_CYC_MAX"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", f("m.param", "H_SW_TYPE\n")],
             ["--settings", "m.param", "line 1"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", f("n.param", "H_SW_TYPE,4\n")],
             ["--settings", "n.param", "4 servos", "has 3"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", f("e.param", "# nothing\n")],
             ["--settings", "e.param", "no ArduPilot settings"]),
            (["--readings", good, "--stack", "ardupilot", "--settings",
              f("w.param", self.AP_SETTINGS.replace("2->servo 2", "2->servo 1"))], ["w.param:2:", "wiring", "servo 1"]),
            (["--readings", good, "--stack", "ardupilot", "--settings",
              f("v.param", self.AP_SETTINGS.replace(" 3->servo 3", ""))], ["v.param:2:", "wiring", "3 outputs"]),
            (["--readings", good, "--stack", "ardupilot", "--settings", self.path("missing.param")],
             ["--settings", "missing.param"]),
            (["--readings", good, "--stack", "betaflight"], ["--stack", "betaflight"]),
            (["--readings", good, "--settings", ap], ["--settings", "--stack"]),
            (["--readings", good, "--us-per-rad", "600"], ["--us-per-rad", "--stack"]),
        ]
        for args, mentions in cases:
            refused(self, *run(*base, *args), 2, mentions)
        self.assertFalse(os.path.exists(out))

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
