#!/usr/bin/python3
"""Black-box tests of swash stack-fit, setup and correction (docs/cli.md,
docs/flight_stacks.md).

Usage: test_stack_cli.py PATH/TO/swash

Checks: the JSON reports (keys, SI units, best never worse than the
defaults), the settings in each stack's syntax (the report's `settings_text`,
--out FILE with its comment lines, --out -) parse back to the reported
values, --table, --rows and --plot (a PNG, the plotter's arrays equal to the
report's rows, whose worst is the report's), setup's turns and pulses against its own lengths and
calibration and against `swash ik` on the described mechanism, the C header
of correction (--out, --name), and bad input: exit 2 (usage) or 3 (the
stack or the mechanism cannot), nothing on stdout, one stderr line.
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
DEG = math.pi / 180
# A small grid: every stack-fit below takes well under a second.
SMALL = ["--collective-steps", "3", "--cyclic-steps", "3", "--directions", "8"]


def run(*args, timeout=300):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def ok(*args):
    code, out, err = run(*args)
    if code != 0:
        raise AssertionError("swash %s: exit %d: %s" % (" ".join(args), code, err.strip()))
    return out


def parse_settings(stack, text):
    """{name: value} of a settings text in the stack's syntax (comments skipped)."""
    values = {}
    for line in text.split("\n"):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if stack == "ardupilot":
            name, value = line.split(",")
            values[name] = float(value)
        elif stack == "px4":
            words = line.split()
            assert words[:2] == ["param", "set"], line
            values[words[2]] = float(words[3])
        else:
            words = line.split()
            if words[0] == "set":
                assert words[2] == "=", line
                values[words[1]] = words[3]
            elif words[:2] == ["mixer", "input"]:
                for field, v in zip(("min", "max", "rate"), words[3:]):
                    values["mixer.%s.%s" % (words[2], field)] = float(v)
            elif words[0] == "servo":
                for field, v in zip(("mid", "min", "max", "rneg", "rpos", "rate", "speed", "flags"), words[2:]):
                    values["servo.%s.%s" % (words[1], field)] = float(v)
            elif words == ["save"]:
                pass  # the CLI's last line
            else:
                raise AssertionError("not a Rotorflight line: %r" % line)
    return values


RF_TYPES = ["NONE", "PASSTHROUGH", "CP120", "CP135", "CP140", "FP90L", "FP90V"]


def same_settings(test, stack, text, settings):
    parsed = parse_settings(stack, text)
    test.assertEqual(len(parsed), len(settings))
    for s in settings:
        v = parsed[s["name"]]
        if s["name"] == "swash_type":
            v = float(RF_TYPES.index(v.upper()))
        elif isinstance(v, str):
            v = float(v)
        test.assertEqual(v, s["value"], s["name"])


def refused(test, code, out, err, want, mentions=()):
    test.assertEqual(code, want, err)
    test.assertEqual(out, "")
    test.assertTrue(err.endswith("\n") and err.count("\n") == 1, repr(err))
    for m in mentions:
        test.assertIn(m, err)


class StackFit(unittest.TestCase):
    def test_report_of_each_stack(self):
        for template, stack in [("h3-140", "ardupilot"), ("h3-120", "px4"), ("table1", "rotorflight")]:
            r = json.loads(ok("stack-fit", "--template", template, "--stack", stack, *SMALL))
            self.assertEqual(list(r)[:5], ["command", "stack", "mechanism", "servo_count", "blades"])
            self.assertEqual(r["command"], "stack-fit")
            self.assertEqual(r["stack"], stack)
            self.assertEqual(r["mechanism"], "template " + template)
            g = r["grid"]
            self.assertAlmostEqual(g["collective_max"], 12 * DEG, places=15)
            self.assertEqual(g["rows"], 3 * (1 + 2 * 8))
            d, b = r["defaults"], r["best"]
            for e in (d, b):
                for key in ("rows", "failed", "error_max", "error_rms", "worst_command", "collective_from_cyclic",
                            "swash_drop", "cyclic_limit", "servo_of_output", "settings"):
                    self.assertIn(key, e)
                self.assertNotIn("binding_max", e)  # 3 servos
            self.assertLessEqual(b["error_rms"], d["error_rms"])
            self.assertLessEqual(b["error_max"], d["error_max"])
            self.assertLess(b["error_max"], 2 * DEG)  # radians, not degrees
            self.assertLess(abs(b["swash_drop"]["max"]), 1e-3)  # metres
            same_settings(self, stack, r["settings_text"], b["settings"])

    def test_four_servos_binding_and_torque(self):
        r = json.loads(ok("stack-fit", "--template", "h4-90", "--stack", "ardupilot", "--rod-stiffness", "5e6", *SMALL))
        self.assertEqual(r["rod_stiffness"], 5e6)
        for e in (r["defaults"], r["best"]):
            self.assertGreater(e["binding_max"], 0)
            self.assertLess(e["binding_max"], 1e-3)
            self.assertGreater(e["binding_torque_max"], 0)
        self.assertLess(r["best"]["binding_max"], r["defaults"]["binding_max"])
        r = json.loads(ok("stack-fit", "--template", "h4-90", "--stack", "px4", *SMALL))
        self.assertIn("binding_max", r["best"])
        self.assertNotIn("binding_torque_max", r["best"])

    def test_out_file_and_stdout(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "heli.param")
            r = json.loads(ok("stack-fit", "--template", "h3-140", "--stack", "ardupilot", *SMALL, "--out", path))
            self.assertEqual(r["out"], path)
            self.assertNotIn("settings_text", r)
            with open(path) as f:
                text = f.read()
            self.assertTrue(text.startswith("# swash stack-fit: best ardupilot settings for template h3-140"))
            same_settings(self, "ardupilot", text, r["best"]["settings"])
            self.assertEqual(os.listdir(d), ["heli.param"])  # no temporary left
        text = ok("stack-fit", "--template", "h3-140", "--stack", "px4", *SMALL, "--out", "-")
        self.assertTrue(text.startswith("# swash stack-fit"))
        self.assertIn("param set CA_SP0_ANG0 ", text)
        self.assertIn("\n# checked against PX4-Autopilot ", text)
        rf = ok("stack-fit", "--template", "h3-140", "--stack", "rotorflight", *SMALL, "--out", "-")
        self.assertTrue(rf.rstrip("\n").endswith("\nsave"), rf[-40:])  # the CLI keeps nothing until saved
        self.assertIn("\n# checked against rotorflight-firmware ", rf)

    def test_qgc_file(self):
        # PX4's settings as QGroundControl loads them: tab-separated vehicle, component, name, value, type.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "heli.params")
            r = json.loads(ok("stack-fit", "--template", "h3-140", "--stack", "px4", *SMALL, "--qgc", path))
            with open(path) as f:
                lines = [l for l in f.read().split("\n") if l and not l.startswith("#")]
            self.assertEqual(len(lines), len(r["best"]["settings"]))
            for line, s in zip(lines, r["best"]["settings"]):
                vehicle, component, name, value, kind = line.split("\t")
                self.assertEqual((vehicle, component, name), ("1", "1", s["name"]))
                self.assertEqual(float(value), s["value"])
                self.assertEqual(kind, "6" if s["name"] == "CA_SP0_COUNT" else "9")
            self.assertEqual(os.listdir(d), ["heli.params"])
            refused(self, *run("stack-fit", "--stack", "ardupilot", *SMALL, "--qgc", path), 2, ["--qgc", "ArduPilot"])
            refused(self, *run("stack-fit", "--stack", "px4", *SMALL, "--qgc", "-"), 2, ["--qgc"])

    def test_table(self):
        t = ok("stack-fit", "--template", "h4-90", "--stack", "ardupilot", *SMALL, "--table", "--rod-stiffness", "1e6")
        for label in ("worst pitch error (deg)", "RMS pitch error (deg)", "binding (mm)", "binding servo torque (N mm)",
                      "H_SW_TYPE,4"):
            self.assertIn(label, t)

    def test_refusals(self):
        refused(self, *run("stack-fit", *SMALL), 2, ["--stack"])
        refused(self, *run("stack-fit", "--stack", "betaflight"), 2, ["betaflight"])
        refused(self, *run("stack-fit", "--template", "h4-90", "--stack", "rotorflight"), 3, ["4 servos"])
        refused(self, *run("stack-fit", "--stack", "px4", "--us-per-rad", "0"), 2, ["--us-per-rad"])
        refused(self, *run("stack-fit", "--stack", "px4", "--collective-steps", "0"), 2, ["--collective-steps"])
        refused(self, *run("stack-fit", "--stack", "px4", "--rod-stiffness", "-1"), 2, ["--rod-stiffness"])
        refused(self, *run("stack-fit", "--stack", "px4", "--cyclic-max-deg", "nan"), 2, ["--cyclic-max-deg"])
        with tempfile.TemporaryDirectory() as d:
            refused(self, *run("stack-fit", "--stack", "px4", "--out", d), 2, ["--out"])
        # A grid beyond the workspace: its rows are left out and counted, not an error.
        r = json.loads(ok("stack-fit", "--stack", "px4", "--collective-steps", "3", "--cyclic-steps", "2",
                          "--directions", "4", "--cyclic-max-deg", "40"))
        self.assertGreater(r["grid"]["unreachable"], 0)

    def test_rows_match_the_summary(self):
        # --rows: the library's per-row errors, of which error_max, worst_command and error_rms are the summary
        for template, stack in [("h3-140", "px4"), ("h4-90", "ardupilot")]:
            r = json.loads(ok("stack-fit", "--template", template, "--stack", stack, *SMALL, "--rows"))
            self.assertEqual(len(r["rows"]), r["grid"]["rows"])
            plain = json.loads(ok("stack-fit", "--template", template, "--stack", stack, *SMALL))
            self.assertEqual({k: v for k, v in r.items() if k != "rows"}, plain)
            for row in r["rows"]:
                i, j, k = row["index"]
                self.assertAlmostEqual(row["collective"], -12 * DEG + 12 * DEG * i, places=15)
                self.assertAlmostEqual(row["cyclic"], 5 * DEG * j, places=15)
                self.assertEqual(row["direction"], 2 * math.pi * k / 8)
                self.assertEqual(row["command"][0], row["collective"])
            for key in ("defaults", "best"):
                e = r[key]
                errors = [row[key] for row in r["rows"] if row[key] is not None]
                self.assertEqual(len(errors), e["rows"] - e["failed"])
                worst = [max(abs(c) for c in x) for x in errors]
                self.assertEqual(max(worst), e["error_max"])
                at = [row["command"] for row in r["rows"] if row[key] is not None and
                      max(abs(c) for c in row[key]) == e["error_max"]]
                self.assertIn(e["worst_command"], at)
                rms = math.sqrt(sum(c * c for x in errors for c in x) / (3 * len(errors)))
                self.assertAlmostEqual(rms, e["error_rms"], delta=1e-12 * e["error_rms"])

    def test_plot(self):
        args = ["stack-fit", "--template", "h3-140", "--stack", "px4", *SMALL]
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, "fit.png")
            if not no_skip.python_has("matplotlib"):
                self.skipTest("matplotlib is not installed for swash's python3")
            code, out, err = run(*args, "--rows", "--plot", png)
            self.assertEqual(code, 0, err)
            self.assertEqual(err, "")
            report = json.loads(out)
            self.assertEqual(report, json.loads(ok(*args, "--rows")))  # stdout is the report, --plot or not
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertGreater(os.path.getsize(png), 10000)
            self.assertEqual(os.listdir(d), ["fit.png"])  # the named file and nothing else
            # the arrays the plot draws, from the plotter given the report
            env = dict(os.environ)
            build_python = os.path.join(os.path.dirname(os.path.dirname(SWASH)), "python")
            env["PYTHONPATH"] = build_python + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
            code = ("import json, sys\n"
                    "from swashplate import flight_plots\n"
                    "a = flight_plots.stack_fit_arrays(json.load(sys.stdin))\n"
                    "print(json.dumps({k: {'error': a[k]['error'].tolist(), 'worst': a[k]['worst'].tolist(),\n"
                    "                      'map': a[k]['map'].tolist()} for k in ('defaults', 'best')}))\n")
            p = subprocess.run([sys.executable, "-c", code], input=out, capture_output=True, text=True, env=env,
                               timeout=120)
            self.assertEqual(p.returncode, 0, p.stderr)
            drawn = json.loads(p.stdout)
            for key in ("defaults", "best"):
                # NaN (a failed row) drawn as a blank: null in the report
                rows = [row[key] for row in report["rows"]]
                error = [None if any(math.isnan(c) for c in x) else x for x in drawn[key]["error"]]
                self.assertEqual(error, rows)
                worst = [None if math.isnan(w) else w for w in drawn[key]["worst"]]
                self.assertEqual(worst, [None if x is None else max(abs(c) for c in x) for x in rows])
                self.assertEqual(max(w for w in worst if w is not None), report[key]["error_max"])
                # each row's worst in its polar-map cell (zero cyclic: every direction)
                for row, w in zip(report["rows"], worst):
                    i, j, k = row["index"]
                    cells = drawn[key]["map"][i][j] if j == 0 else [drawn[key]["map"][i][j][k]]
                    for cell in cells:
                        self.assertEqual(None if math.isnan(cell) else cell, w)
            # an SVG too, beside --out and --table
            svg, param = os.path.join(d, "fit.svg"), os.path.join(d, "heli.param")
            t = ok(*args, "--plot", svg, "--out", param, "--table")
            self.assertTrue(t.startswith("swash stack-fit: px4"))
            with open(svg, "rb") as f:
                self.assertIn(b"<svg", f.read(4096))
            self.assertEqual(sorted(os.listdir(d)), ["fit.png", "fit.svg", "heli.param"])

    def test_plot_refusals(self):
        with tempfile.TemporaryDirectory() as d:
            args = ["stack-fit", "--stack", "px4", *SMALL]
            refused(self, *run(*args, "--plot", "-"), 2, ["--plot", "stdout"])
            refused(self, *run(*args, "--plot", ""), 2, ["--plot"])
            refused(self, *run(*args, "--plot", os.path.join(d, "fit.jpg")), 2, ["--plot", ".png"])
            same = os.path.join(d, "same.png")
            refused(self, *run(*args, "--plot", same, "--out", same), 2, ["--plot", "--out"])
            refused(self, *run(*args, "--plot", d), 2, ["--plot"])
            self.assertEqual(os.listdir(d), [])


class StackParams(unittest.TestCase):
    def test_table_names_every_setting(self):
        for template, stack in [("h3-140", "ardupilot"), ("h4-90", "px4"), ("h3-120", "rotorflight")]:
            r = json.loads(ok("stack-params", "--stack", stack))
            self.assertEqual((r["command"], r["stack"]), ("stack-params", stack))
            rows = r["parameters"]
            for row in rows:
                self.assertEqual(len(row["defaults"]), row["instances"])
                self.assertLessEqual(row["min"], row["max"])
                self.assertIn(row["kind"], ("real", "integer", "0/1"))
            patterns = [re.compile("^" + re.escape(row["name"]).replace("\\#", "[A-Za-z0-9]+") + "$") for row in rows]
            fit = json.loads(ok("stack-fit", "--template", template, "--stack", stack, *SMALL, "--max-iterations", "0"))
            for s in fit["best"]["settings"]:
                matched = [row for row, pat in zip(rows, patterns) if pat.match(s["name"])]
                self.assertEqual(len(matched), 1, s["name"])
                self.assertTrue(matched[0]["min"] <= s["value"] <= matched[0]["max"], s)
        table = ok("stack-params", "--stack", "px4", "--table")
        self.assertTrue(table.startswith("| name | kind | unit | range | default | member | meaning |\n|---|"))
        self.assertIn("| `CA_SP0_ANG#` (4) | real | deg | 0..360 | 0, 140, 220, 0 | `angle_deg[i]` |", table)

    def test_refusals(self):
        refused(self, *run("stack-params"), 2, ["--stack"])
        refused(self, *run("stack-params", "--stack", "betaflight"), 2, ["betaflight", "ardupilot, px4 or rotorflight"])


class Setup(unittest.TestCase):
    def test_report(self):
        r = json.loads(ok("setup", "--template", "h3-120", "--collective-deg", "4", "--az0-deg", "9", "--az90-deg", "2",
                          "--thread-pitch", "0.5", "--us-per-rad", "600", "--center-us", "1520"))
        self.assertEqual(r["command"], "setup")
        n = r["servo_count"]
        a = r["adjust"]
        self.assertAlmostEqual(a["collective"], 4 * DEG, places=15)
        self.assertAlmostEqual(a["thread_pitch"], 0.5e-3, places=18)
        for i in range(n):
            self.assertAlmostEqual(a["pushrod_turns"][i], a["pushrod_change"][i] / 0.5e-3, places=9)
        self.assertAlmostEqual(a["link_turns"], a["link_change"] / 0.5e-3, places=9)
        self.assertLess(abs(a["link_change"]), 5e-3)  # metres
        p = r["pulses"]
        self.assertAlmostEqual(p["command"]["collective"], 4 * DEG, places=15)
        self.assertAlmostEqual(p["command"]["az0"], 9 * DEG, places=15)
        for which in ("adjusted", "described"):
            for phi, us in zip(p[which]["phi"], p[which]["pulse"]):
                self.assertAlmostEqual(us, 1520 + 600 * phi, places=9)
        # The described mechanism's angles are the mixer's (swash ik).
        ik = json.loads(ok("ik", "--template", "h3-120", "--collective-deg", "4", "--az0-deg", "9", "--az90-deg", "2"))
        for x, y in zip(ik["phi"], p["described"]["phi"]):
            self.assertAlmostEqual(x, y, places=13)
        for phi, us in zip(r["neutral"]["phi_ref"], r["neutral"]["pulse"]):
            self.assertAlmostEqual(us, 1520 + 600 * phi, places=9)

    def test_harmonic_command_and_table(self):
        r = json.loads(ok("setup", "--command-collective-deg", "6", "--cyclic-lat-deg", "3", "--cyclic-lon-deg", "-2"))
        self.assertAlmostEqual(r["pulses"]["command"]["cyclic_lat"], 3 * DEG, places=15)
        self.assertAlmostEqual(r["adjust"]["collective"], 0.0, places=15)
        ik = json.loads(ok("ik", "--collective-deg", "6", "--cyclic-lat-deg", "3", "--cyclic-lon-deg", "-2"))
        for x, y in zip(ik["phi"], r["pulses"]["adjusted"]["phi"]):
            self.assertAlmostEqual(x, y, places=13)  # Table 1 needs no change: adjusted = described
        t = ok("setup", "--template", "h4-90", "--collective-deg", "3", "--thread-pitch", "0.7", "--table")
        for label in ("phi_ref (deg)", "rod change (mm)", "turns", "pitch links", "adjusted (us)", "servo 4"):
            self.assertIn(label, t)

    def test_refusals(self):
        refused(self, *run("setup", "--az0-deg", "3", "--cyclic-lat-deg", "1"), 2, ["not both"])
        refused(self, *run("setup", "--az0-deg", "3"), 2, ["--az90"])
        refused(self, *run("setup", "--thread-pitch", "0"), 2, ["--thread-pitch"])
        refused(self, *run("setup", "--us-per-rad", "-5"), 2, ["--us-per-rad"])
        refused(self, *run("setup", "--collective", "7"), 2, ["--collective"])
        refused(self, *run("setup", "--command-collective-deg", "3", "--az0-deg", "60", "--az90-deg", "0"), 3)


class Correction(unittest.TestCase):
    def test_report_and_header(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "corr.h")
            r = json.loads(ok("correction", "--stack", "px4", "--name", "heli_corr", "--out", path))
            self.assertEqual(r["out"], path)
            self.assertTrue(r["meets_target"])
            self.assertLessEqual(r["bound"], r["target"])
            self.assertAlmostEqual(r["target"], 0.05 * DEG, places=15)
            self.assertEqual(r["terms"], (r["degree"] + 1) * (r["degree"] + 2) * (r["degree"] + 3) // 6)
            with open(path) as f:
                h = f.read()
            self.assertIn("static inline void heli_corr(const float x[3], float phi[3])", h)
            self.assertIn("#define HELI_CORR_BOUND_RAD", h)
            self.assertIn("param set CA_MAX_SVO_THROW 0", h)
        r = json.loads(ok("correction", "--stack", "ardupilot", "--proof-collective-steps", "9",
                          "--proof-cyclic-steps", "5", "--proof-directions", "24"))
        self.assertIn("SWASH_CORRECTION_H", r["header"])
        self.assertEqual(r["proof_grid"]["points"], 9 * 5 * 24)
        text = ok("correction", "--stack", "ardupilot", "--proof-collective-steps", "9", "--proof-cyclic-steps", "5",
                  "--proof-directions", "24", "--out", "-")
        self.assertTrue(text.startswith("/* Correction map"))

    def test_refusals(self):
        refused(self, *run("correction", "--stack", "px4", "--name", "2bad"), 2, ["--name"])
        refused(self, *run("correction", "--stack", "px4", "--max-degree", "1"), 3, ["--max-degree"])
        refused(self, *run("correction", "--stack", "px4", "--proof-directions", "2"), 2, ["--proof-directions"])
        refused(self, *run("correction", "--template", "h4-45", "--stack", "rotorflight"), 3, ["4 servos"])
        refused(self, *run("correction", "--stack", "px4", "--cyclic-max-deg", "45"), 3)


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_stack_cli.py PATH/TO/swash\n")
        return 2
    SWASH = os.path.abspath(sys.argv.pop(1))
    no_skip.install()
    return 0 if unittest.main(exit=False, verbosity=1).result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
