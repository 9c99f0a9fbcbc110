#!/usr/bin/python3
"""Black-box tests of the swash command line (the contract of docs/cli.md).

Usage: test_swash.py PATH/TO/swash        (ctest passes the built binary)

Standard library only. Checks, for ik, servo and fk:
  - stdout is one JSON object with exactly the documented keys, in order;
  - every number is printed as "%.17g" (17 significant digits unless exact);
  - ik -> servo: servo at ik's pose gives ik's servo angles;
  - ik -> fk: fk of ik's servo angles gives ik's pose and tilt back (1e-12),
    and the blade pitches at azimuth 0 and 90 deg give back az0 and az90;
  - fk --all lists the working mode (fk's pose) first;
  - every failure: nothing on stdout, exactly one line on stderr of the form
    "swash <command>: error: ...", exit 2 for usage errors, 3 for commands the
    mechanism cannot reach.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SWASH = None  # set from argv in main

IK_KEYS = ["model", "h", "alpha", "beta", "sigma_z", "sigma_x", "phi"]
SERVO_KEYS = ["phi"]
FK_KEYS = ["h", "alpha", "beta", "sigma_z", "sigma_x", "theta_b"]
FK_ALL_KEYS = ["solutions"]
MODE_KEYS = ["h", "alpha", "beta"]

# Pitch commands (rad) inside the workspace: level, collective only, cyclic
# only, mixed, and the extremes of the paper's test motion (~20 deg pitch).
COMMANDS = [
    (0.0, 0.0, 0.0),
    (0.1, 0.1, 0.1),
    (0.1, 0.05, -0.03),
    (-0.08, 0.12, 0.02),
    (0.0, -0.2, 0.15),
    (0.2, 0.3, 0.1),
    (-0.2, -0.1, -0.3),
]
HALF_PI = "1.5707963267948966"


def run(*args):
    proc = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout, proc.stderr


def parse_json(text):
    """Parse with the raw text of every number kept, and key order checked."""
    tokens = []

    def keep(token):
        tokens.append(token)
        return float(token)

    obj = json.loads(text, parse_float=keep, parse_int=keep, object_pairs_hook=ordered)
    return obj, tokens


class Ordered(dict):
    """A dict that remembers its keys as they appeared (to check order)."""


def ordered(pairs):
    d = Ordered(pairs)
    d.key_list = [k for k, _ in pairs]
    if len(d.key_list) != len(d):
        raise ValueError("duplicate key in %r" % d.key_list)
    return d


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol


class SwashTest(unittest.TestCase):
    # ---------------------------------------------------------------- helpers
    def ok(self, *args, keys):
        code, out, err = run(*args)
        self.assertEqual(code, 0, "swash %s: exit %d, stderr %r" % (" ".join(args), code, err))
        self.assertEqual(err, "", "swash %s wrote to stderr on success" % " ".join(args))
        self.assertTrue(out.endswith("\n") and out.count("\n") == 1, "output is not one line: %r" % out)
        obj, tokens = parse_json(out)
        self.assertEqual(obj.key_list, keys, "keys of swash %s" % " ".join(args))
        self.check_digits(tokens, args)
        return obj

    def check_digits(self, tokens, args):
        self.assertTrue(tokens, "no numbers in the output of swash %s" % " ".join(args))
        for t in tokens:
            # "%.17g" of the parsed value must give the token back: 17
            # significant digits, trailing zeros dropped only when exact.
            self.assertEqual("%.17g" % float(t), t, "number %r in swash %s is not %%.17g" % (t, " ".join(args)))

    def fails(self, code, *args, mentions=()):
        got, out, err = run(*args)
        what = "swash " + " ".join(args)
        self.assertEqual(got, code, "%s: exit %d (want %d), stderr %r" % (what, got, code, err))
        self.assertEqual(out, "", "%s wrote to stdout on failure: %r" % (what, out))
        self.assertTrue(err.endswith("\n") and err.count("\n") == 1, "%s: stderr is not one line: %r" % (what, err))
        cmd = args[0] if args and not args[0].startswith("-") and args[0] in ("ik", "servo", "fk") else None
        prefix = "swash %s: error: " % cmd if cmd else "swash: error: "
        self.assertTrue(err.startswith(prefix), "%s: stderr %r does not start with %r" % (what, err, prefix))
        self.assertGreater(len(err.strip()), len(prefix), "%s: empty message" % what)
        for word in mentions:
            self.assertIn(word, err, "%s: message %r does not mention %r" % (what, err, word))
        return err

    def ik(self, c, a0, a90, model=None):
        args = ["ik", "--collective=%r" % c, "--az0=%r" % a0, "--az90=%r" % a90]
        if model:
            args.append("--model=" + model)
        return self.ok(*args, keys=IK_KEYS)

    # ---------------------------------------------------------------- ik
    def test_ik_keys_and_model(self):
        for model in (None, "exact", "paper"):
            r = self.ik(0.1, 0.05, -0.03, model)
            self.assertEqual(r["model"], model or "exact")
            self.assertEqual(len(r["phi"]), 3)

    def test_ik_reference_configuration(self):
        r = self.ik(0.0, 0.0, 0.0)
        for k in ("h", "alpha", "beta", "sigma_z", "sigma_x"):
            self.assertTrue(close(r[k], 0.0), "%s = %r at the reference" % (k, r[k]))
        for p in r["phi"]:
            self.assertTrue(close(p, 0.0))

    def test_ik_variants_differ_only_in_beta(self):
        e, p = self.ik(0.1, 0.05, -0.03, "exact"), self.ik(0.1, 0.05, -0.03, "paper")
        self.assertEqual(e["h"], p["h"])
        self.assertEqual(e["alpha"], p["alpha"])
        self.assertNotEqual(e["beta"], p["beta"])

    def test_ik_then_servo_gives_the_same_servo_angles(self):
        for model in ("exact", "paper"):
            for c in COMMANDS:
                r = self.ik(*c, model=model)
                s = self.ok("servo", "--h=%r" % r["h"], "--alpha=%r" % r["alpha"], "--beta=%r" % r["beta"],
                            keys=SERVO_KEYS)
                for a, b in zip(r["phi"], s["phi"]):
                    self.assertTrue(close(a, b), "%s %r: ik phi %r, servo phi %r" % (model, c, r["phi"], s["phi"]))

    def test_fk_of_ik_gives_the_pose_back(self):
        for model in ("exact", "paper"):
            for c in COMMANDS:
                r = self.ik(*c, model=model)
                phi = ",".join("%r" % p for p in r["phi"])
                f = self.ok("fk", "--phi=" + phi, "--model=" + model, keys=FK_KEYS)
                for k in ("h", "alpha", "beta", "sigma_z", "sigma_x"):
                    self.assertTrue(close(f[k], r[k]), "%s %r: fk %s = %r, ik %r" % (model, c, k, f[k], r[k]))
                # The definition of the command: blade 1's pitch at azimuth 0 is az0 ...
                self.assertTrue(close(f["theta_b"][0], c[1], 1e-10), "%s %r: theta_b1(0) = %r" % (model, c, f))
                # ... and at azimuth 90 deg it is az90; blade 2 is blade 1 half a turn on.
                f90 = self.ok("fk", "--phi=" + phi, "--model=" + model, "--azimuth=" + HALF_PI, keys=FK_KEYS)
                self.assertTrue(close(f90["theta_b"][0], c[2], 1e-10), "%s %r: theta_b1(90) = %r" % (model, c, f90))

    # ---------------------------------------------------------------- servo, fk
    def test_servo_reference(self):
        s = self.ok("servo", "--h", "0", "--alpha", "0", "--beta", "0", keys=SERVO_KEYS)
        self.assertEqual(len(s["phi"]), 3)
        for p in s["phi"]:
            self.assertTrue(close(p, 0.0))

    def test_fk_default_azimuth_is_zero(self):
        a = self.ok("fk", "--phi", "0.1,-0.2,0.05", keys=FK_KEYS)
        b = self.ok("fk", "--phi", "0.1,-0.2,0.05", "--azimuth", "0", keys=FK_KEYS)
        self.assertEqual(a, b)
        self.assertEqual(len(a["theta_b"]), 2)

    def test_fk_all_lists_the_working_mode_first(self):
        for phi in ("0,0,0", "0.1,-0.2,0.05", "0.3,0.2,-0.25", "-0.4,0.1,0.3"):
            f = self.ok("fk", "--phi", phi, keys=FK_KEYS)
            a = self.ok("fk", "--phi", phi, "--all", keys=FK_ALL_KEYS)
            modes = a["solutions"]
            self.assertGreaterEqual(len(modes), 1, phi)
            for m in modes:
                self.assertEqual(m.key_list, MODE_KEYS)
            for k in MODE_KEYS:
                self.assertTrue(close(modes[0][k], f[k], 1e-9), "%s: first mode %r, fk %r" % (phi, modes[0], f))
            # The other modes are other poses, not copies of the working one.
            for m in modes[1:]:
                self.assertGreater(max(abs(m[k] - f[k]) for k in MODE_KEYS), 1e-6, "%s: duplicate %r" % (phi, m))

    def test_negative_values_as_separate_tokens(self):
        # "--az0 -0.05" must read -0.05 as the value, not as an option.
        a = self.ok("ik", "--collective", "-0.1", "--az0", "-0.05", "--az90", "-.02", keys=IK_KEYS)
        b = self.ik(-0.1, -0.05, -0.02)
        self.assertEqual(a, b)
        f = self.ok("fk", "--phi", "-0.1,-0.2,-0.05", "--azimuth", "-1", keys=FK_KEYS)
        g = self.ok("fk", "--phi=-0.1,-0.2,-0.05", "--azimuth=-1", keys=FK_KEYS)
        self.assertEqual(f, g)
        self.ok("fk", "--phi", "+0.1,0,0", keys=FK_KEYS)  # an explicit '+' is a number too

    def test_help(self):
        for sub, options in (("ik", ["--collective", "--az0", "--az90", "--model"]),
                             ("servo", ["--h", "--alpha", "--beta"]),
                             ("fk", ["--phi", "--azimuth", "--model", "--all"])):
            code, out, err = run(sub, "--help")
            self.assertEqual((code, err), (0, ""), sub)
            for o in options:
                self.assertIn(o, out, "%s --help does not mention %s" % (sub, o))
        code, out, err = run("--help")
        self.assertEqual((code, err), (0, ""))
        for sub in ("ik", "servo", "fk"):
            self.assertIn(sub, out)

    def test_degree_twins_give_the_radian_results(self):
        # Every angle flag has a -deg twin; the same angle either way gives the same bytes.
        deg = math.pi / 180
        pairs = [
            (["ik", "--collective-deg", "5", "--az0-deg", "3", "--az90-deg", "-2"],
             ["ik", "--collective=%r" % (5 * deg), "--az0=%r" % (3 * deg), "--az90=%r" % (-2 * deg)]),
            (["servo", "--h", "0.001", "--alpha-deg", "10", "--beta-deg", "-4"],
             ["servo", "--h", "0.001", "--alpha=%r" % (10 * deg), "--beta=%r" % (-4 * deg)]),
            (["fk", "--phi-deg", "5,-10,3", "--azimuth-deg", "90"],
             ["fk", "--phi=%r,%r,%r" % (5 * deg, -10 * deg, 3 * deg), "--azimuth=%r" % (90 * deg)]),
            (["id", "--q-deg", "5,-10,3,30", "--qd", "0,0,0,1", "--qdd", "0,0,0,0"],
             ["id", "--q=%r,%r,%r,%r" % (5 * deg, -10 * deg, 3 * deg, 30 * deg), "--qd", "0,0,0,1", "--qdd",
              "0,0,0,0"]),
            (["simulate", "--t-end", "0.003", "--rotor-phase-deg", "30", "--phi2-offset-deg", "2"],
             ["simulate", "--t-end", "0.003", "--rotor-phase=%r" % (30 * deg), "--phi2-offset=%r" % (2 * deg)]),
        ]
        for d, r in pairs:
            a, b = run(*d), run(*r)
            self.assertEqual(a[0], 0, (d, a[2]))
            self.assertEqual(a, b, "swash %s differs from swash %s" % (" ".join(d), " ".join(r)))

    def test_angles_beyond_their_range_are_refused(self):
        # 6 rad of pitch wraps to -16 deg: degrees typed as radians, refused with the twin named
        self.fails(2, "ik", "--collective", "6", "--az0", "6", "--az90", "6",
                   mentions=["--collective", "did you mean degrees? use --collective-deg"])
        self.fails(2, "servo", "--h", "0", "--alpha", "0", "--beta", "1.58", mentions=["--beta", "--beta-deg"])
        self.fails(2, "fk", "--phi", "0,0,3.15", mentions=["--phi", "item 3 of 3", "--phi-deg"])
        # the limits themselves are angles of their kind
        self.ok("fk", "--phi", "0.1,-0.2,0.05", "--azimuth", "6.283185307179586", keys=FK_KEYS)
        self.fails(2, "ik", "--collective", "0", "--collective-deg", "0", "--az0", "0", "--az90", "0",
                   mentions=["--collective", "--collective-deg"])

    # ---------------------------------------------------------------- parameter files
    def test_params_default_round_trip(self):
        # swash params --default > f.toml; swash CMD --params f.toml ... gives
        # exactly the output of the built-in Table 1, for every command.
        code, template, err = run("params", "--default")
        self.assertEqual((code, err), (0, ""))
        self.assertTrue(template.startswith("# Mechanism parameters"), template[:80])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "f.toml")
            with open(path, "w") as f:
                f.write(template)
            for args in (["ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03"],
                         ["ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03", "--model", "paper"],
                         ["servo", "--h", "0.002", "--alpha", "0.05", "--beta", "-0.1"],
                         ["fk", "--phi", "0.1,-0.2,0.05", "--azimuth", "0.3"],
                         ["fk", "--phi", "0,0,0", "--all"],
                         ["id", "--q", "0.1,-0.05,0.2,0.3", "--qd", "1,2,-1,15.7", "--qdd", "10,-5,3,0.5"],
                         ["simulate", "--t-end", "0.02"],
                         ["params", "--show"]):
                a = run(*args)
                b = run(*args, "--params", path)
                self.assertEqual(a[0], 0, (args, a[2]))
                self.assertEqual(a, b, "swash %s: --params of the default template changes the output" % args)
            self.assertEqual(run("params", "--check", path), (0, '{"ok":true}\n', ""))
            self.assertEqual(run("params", "--check", "--params", path), (0, '{"ok":true}\n', ""))
            self.assertEqual(run("params", "--show", path), run("params", "--show"))

    def test_params_change_the_mechanism(self):
        # A different mechanism gives a different answer: --params is used.
        code, template, _ = run("params", "--default")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "long.toml")
            with open(path, "w") as f:
                f.write(template.replace("L = 0.025 ", "L = 0.03  ", 1))
            show = json.loads(run("params", "--show", path)[1])
            self.assertEqual(show["geometry"]["L"], 0.03)
            self.assertEqual(list(show), ["gravity", "geometry", "mass", "servo1", "servo2", "servo3"])
            a = self.ok("servo", "--h", "0.002", "--alpha", "0", "--beta", "0", keys=SERVO_KEYS)
            b = self.ok("servo", "--h", "0.002", "--alpha", "0", "--beta", "0", "--params", path, keys=SERVO_KEYS)
            for x, y in zip(a["phi"], b["phi"]):
                self.assertLess(y, x)  # a longer rocker needs a smaller angle for the same lift

    # ---------------------------------------------------------------- usage errors (exit 2)
    def test_malformed_numbers(self):
        for bad in ("abc", "", "0.1x", "1..2", "0x10", "1e", " 0.1", "0.1 ", "--", "1,2"):
            self.fails(2, "ik", "--collective=" + bad, "--az0", "0", "--az90", "0", mentions=["--collective"])
        self.fails(2, "servo", "--h", "0", "--alpha", "zero", "--beta", "0", mentions=["--alpha", "'zero'"])
        self.fails(2, "fk", "--phi", "0.1,a,0.3", mentions=["--phi", "'a'"])
        self.fails(2, "fk", "--phi", "0,0,0", "--azimuth", "north", mentions=["--azimuth"])

    def test_non_finite_numbers(self):
        for bad in ("nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e400"):
            self.fails(2, "ik", "--collective", "0", "--az0=" + bad, "--az90", "0", mentions=["--az0"])
            self.fails(2, "servo", "--h=" + bad, "--alpha", "0", "--beta", "0", mentions=["--h"])
            self.fails(2, "fk", "--phi=0," + bad + ",0", mentions=["--phi"])

    def test_missing_options(self):
        self.fails(2, "ik", "--collective", "0", "--az0", "0", mentions=["--az90"])
        self.fails(2, "ik", "--az0", "0", "--az90", "0", mentions=["--collective"])
        self.fails(2, "servo", "--h", "0", "--alpha", "0", mentions=["--beta"])
        self.fails(2, "fk", mentions=["--phi"])
        self.fails(2, "fk", "--phi")  # option without its value
        self.fails(2)  # no command at all
        self.fails(2, "wobble", mentions=["wobble"])
        self.fails(2, "ik", "--collective", "0", "--az0", "0", "--az90", "0", "--bogus", mentions=["--bogus"])
        self.fails(2, "ik", "--collective", "0", "--collective", "0.1", "--az0", "0", "--az90", "0")

    def test_unknown_model(self):
        self.fails(2, "ik", "--collective", "0", "--az0", "0", "--az90", "0", "--model", "simplified",
                   mentions=["--model", "simplified"])
        self.fails(2, "fk", "--phi", "0,0,0", "--model", "EXACT", mentions=["--model"])

    def test_wrong_count_in_list(self):
        for bad in ("0.1,0.2", "0.1", "0.1,0.2,0.3,0.4", "0.1,0.2,0.3,", ",0.1,0.2,0.3"):
            self.fails(2, "fk", "--phi=" + bad, mentions=["--phi"])
            self.fails(2, "fk", "--phi=" + bad, "--all", mentions=["--phi"])
        self.fails(2, "fk", "--phi", "0.1,0.2", mentions=["3"])

    def test_all_excludes_blade_options(self):
        self.fails(2, "fk", "--phi", "0,0,0", "--all", "--azimuth", "1")
        self.fails(2, "fk", "--phi", "0,0,0", "--all", "--model", "paper")

    # ---------------------------------------------------------------- unreachable (exit 3)
    def test_unreachable_commands(self):
        # Collective 1.5 rad lifts the plate beyond what the rockers can follow.
        self.fails(3, "ik", "--collective", "1.5", "--az0", "0", "--az90", "0", mentions=["rod", "mm"])
        # 0.2 m above the reference: no rocker reaches.
        self.fails(3, "servo", "--h", "0.2", "--alpha", "0", "--beta", "0", mentions=["rod 1", "mm"])
        # A cyclic no upper rod can give: the message names the command input.
        self.fails(3, "ik", "--collective", "-1", "--az0", "0.8", "--az90", "0", mentions=["az0", "mm"])
        # fk: the plate assembles but the rod of blade 1 cannot reach its horn.
        self.fails(3, "fk", "--phi=-3,-3,0", mentions=["blade 1", "mm"])
        # fk: the continuation from the reference configuration fails.
        self.fails(3, "fk", "--phi=-3,1.5,0")


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_swash.py PATH/TO/swash [unittest args]\n")
        return 2
    SWASH = sys.argv.pop(1)
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
