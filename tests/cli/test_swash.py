#!/usr/bin/python3
"""Black-box tests of the swash command line (the contract of docs/cli.md).

Usage: test_swash.py PATH/TO/swash        (ctest passes the built binary)

Standard library only. Checks, for ik, servo, fk and params, on Table 1 and
on every template (3 or 4 servos, 1 to 8 blades):
  - stdout is one JSON object with exactly the documented keys, in order,
    with one entry per servo and per blade;
  - every number is printed as "%.17g" (17 significant digits unless exact);
  - ik -> servo: servo at ik's pose gives ik's servo angles;
  - ik -> fk: fk of ik's servo angles gives ik's pose and tilt back (1e-12),
    and blade 1's pitch at azimuth 0 and 90 deg gives back az0 and az90;
    a 4-servo plate then does not bind, and binds when servo 4 is moved alone;
  - the harmonic command (--cyclic-lat/--cyclic-lon) is the three-point one
    it stands for, and the two forms exclude each other;
  - fk --all lists the working mode (fk's pose) first (3 servos only);
  - fk refuses angles outside the servo travel (exit 3) unless --ignore-travel;
  - --template NAME is exactly --params of `params --default --template NAME`,
    --template and --params exclude each other, an unknown name is refused;
  - --closure paper on a rotor that is not the paper's is refused (exit 2);
  - params --list, --default, --check [--strict], --show; a kinematic-only
    parameter file: the kinematics work, the dynamics refuse it (exit 2);
  - every failure: nothing on stdout, exactly one line on stderr of the form
    "swash <command>: error: ...", exit 2 for usage errors, 3 for commands the
    mechanism cannot reach.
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

SWASH = None  # set from argv in main

IK_KEYS = ["closure", "command", "h", "alpha", "beta", "sigma_z", "sigma_x", "phi"]
SERVO_KEYS = ["phi"]
FK_KEYS = ["h", "alpha", "beta", "sigma_z", "sigma_x", "theta_b"]
FK4_KEYS = FK_KEYS + ["binding"]
FK_ALL_KEYS = ["working_first", "solutions"]
MODE_KEYS = ["h", "alpha", "beta"]
TEMPLATES = ["table1", "h3-120", "h3-135", "h3-140", "h3-90", "h4-90", "h4-45"]
# servo count, blade count of each template
SHAPE = {"table1": (3, 2), "h3-120": (3, 2), "h3-135": (3, 3), "h3-140": (3, 2), "h3-90": (3, 5), "h4-90": (4, 4),
         "h4-45": (4, 2)}
COMMANDS_COMMON = ("ik", "servo", "fk", "id", "simulate", "validate", "params")

# Pitch commands (rad) inside the workspace of every template: level,
# collective only, cyclic only, mixed, and the extremes of the paper's test
# motion (~20 deg pitch).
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
# The mass-data keys of a parameter file (docs/params.md): without all of them
# the description is kinematic only.
MASS_KEYS = re.compile(r"^(gravity|mass|inertia|com|arm_com|rod_mass|ring_mass|ring_inertia|link_mass|grip_mass|grip_com|"
                       r"grip_inertia|blade_mass|blade_com|blade_inertia) =")


def run(*args):
    proc = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=120)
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


def mech(name):
    """The options that select a template (none for Table 1, the default)."""
    return [] if name is None else ["--template", name]


def kinematic_only(toml):
    """A parameter file without its mass data."""
    return "\n".join(line for line in toml.split("\n") if not MASS_KEYS.match(line)) + "\n"


class SwashTest(unittest.TestCase):
    # ---------------------------------------------------------------- helpers
    def ok(self, *args, keys):
        code, out, err = run(*args)
        self.assertEqual(code, 0, "swash %s: exit %d, stderr %r" % (" ".join(args), code, err))
        self.assertEqual(err, "", "swash %s wrote to stderr on success" % " ".join(args))
        self.assertTrue(out.endswith("\n") and out.count("\n") == 1, "output is not one line: %r" % out)
        obj, tokens = parse_json(out)
        if keys is not None:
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
        cmd = args[0] if args and not args[0].startswith("-") and args[0] in COMMANDS_COMMON + (
            "compare-mixers", "workspace", "pitch-curve", "servo-loads", "figures") else None
        prefix = "swash %s: error: " % cmd if cmd else "swash: error: "
        self.assertTrue(err.startswith(prefix), "%s: stderr %r does not start with %r" % (what, err, prefix))
        self.assertGreater(len(err.strip()), len(prefix), "%s: empty message" % what)
        for word in mentions:
            self.assertIn(word, err, "%s: message %r does not mention %r" % (what, err, word))
        return err

    def ik(self, c, a0, a90, closure=None, template=None):
        args = ["ik", "--collective=%r" % c, "--az0=%r" % a0, "--az90=%r" % a90, *mech(template)]
        if closure:
            args.append("--closure=" + closure)
        r = self.ok(*args, keys=IK_KEYS)
        self.assertEqual(r["command"], "three-point")
        return r

    def fk(self, phi, *extra, template=None):
        servos = SHAPE[template or "table1"][0]
        return self.ok("fk", "--phi=" + ",".join("%r" % p for p in phi), *mech(template), *extra,
                       keys=FK4_KEYS if servos == 4 else FK_KEYS)

    def toml_file(self, d, name, text):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    # ---------------------------------------------------------------- ik
    def test_ik_keys_and_closure(self):
        for closure in (None, "exact", "paper"):
            r = self.ik(0.1, 0.05, -0.03, closure)
            self.assertEqual(r["closure"], closure or "exact")
            self.assertEqual(len(r["phi"]), 3)
        for t in TEMPLATES:
            r = self.ik(0.1, 0.05, -0.03, template=t)
            self.assertEqual(len(r["phi"]), SHAPE[t][0], t)

    def test_ik_reference_configuration(self):
        r = self.ik(0.0, 0.0, 0.0)
        for k in ("h", "alpha", "beta", "sigma_z", "sigma_x"):
            self.assertTrue(close(r[k], 0.0), "%s = %r at the reference" % (k, r[k]))
        for p in r["phi"]:
            self.assertTrue(close(p, 0.0))

    def test_ik_closures_differ_only_in_beta(self):
        e, p = self.ik(0.1, 0.05, -0.03, "exact"), self.ik(0.1, 0.05, -0.03, "paper")
        self.assertTrue(close(e["h"], p["h"], 1e-15))
        self.assertTrue(close(e["alpha"], p["alpha"], 1e-15))
        self.assertGreater(abs(e["beta"] - p["beta"]), 1e-4)

    def test_ik_then_servo_gives_the_same_servo_angles(self):
        cases = [("table1", "exact"), ("table1", "paper")] + [(t, "exact") for t in TEMPLATES[1:]]
        for template, closure in cases:
            for c in COMMANDS:
                r = self.ik(*c, closure=closure, template=template)
                s = self.ok("servo", "--h=%r" % r["h"], "--alpha=%r" % r["alpha"], "--beta=%r" % r["beta"],
                            *mech(template), keys=SERVO_KEYS)
                self.assertEqual(len(s["phi"]), SHAPE[template][0])
                for a, b in zip(r["phi"], s["phi"]):
                    self.assertTrue(close(a, b), "%s %s %r: ik phi %r, servo phi %r" % (template, closure, c, r["phi"],
                                                                                       s["phi"]))

    def test_fk_of_ik_gives_the_pose_back(self):
        cases = [("table1", "exact"), ("table1", "paper")] + [(t, "exact") for t in TEMPLATES[1:]]
        for template, closure in cases:
            servos, blades = SHAPE[template]
            for c in COMMANDS:
                r = self.ik(*c, closure=closure, template=template)
                f = self.fk(r["phi"], "--closure=" + closure, template=template)
                what = "%s %s %r" % (template, closure, c)
                for k in ("h", "alpha", "beta", "sigma_z", "sigma_x"):
                    self.assertTrue(close(f[k], r[k]), "%s: fk %s = %r, ik %r" % (what, k, f[k], r[k]))
                self.assertEqual(len(f["theta_b"]), blades, what)
                if servos == 4:  # the mixer's four angles are one pose's: the plate does not bind
                    self.assertLess(f["binding"], 1e-12, what)
                # The definition of the command: blade 1's pitch at azimuth 0 is az0 ...
                self.assertTrue(close(f["theta_b"][0], c[1], 1e-10), "%s: theta_b1(0) = %r" % (what, f))
                # ... and at azimuth 90 deg it is az90.
                f90 = self.fk(r["phi"], "--closure=" + closure, "--azimuth=" + HALF_PI, template=template)
                self.assertTrue(close(f90["theta_b"][0], c[2], 1e-10), "%s: theta_b1(90) = %r" % (what, f90))

    def test_harmonic_command_is_the_first_harmonic(self):
        # docs/model.md 4.6: blade 1's pitch over a revolution has mean theta_0 and first harmonic
        # s (lat cos psi - lon sin psi), psi = theta_t + psi_1 blade 1's azimuth (psi_1 that of s u, the
        # file's feathering axis, s = +1 ccw), in the discrete Fourier sense over 24 azimuths
        for t in ("table1", "h3-120", "h4-90"):
            h = self.ok("ik", "--collective", "0.1", "--cyclic-lat", "0.05", "--cyclic-lon", "-0.03", *mech(t),
                        keys=IK_KEYS)
            self.assertEqual((h["closure"], h["command"]), ("exact", "harmonic"))
            rotor = json.loads(run("params", "--show", "--template", t)[1])["rotor"]
            sign = -1.0 if rotor["rotation"] == "cw" else 1.0
            u = rotor["blade"]["feathering_axis"]
            psi1 = math.atan2(-sign * u[2], sign * u[0])
            pitch = []
            for k in range(24):
                pitch.append(self.fk(h["phi"], "--azimuth=%r" % (2 * math.pi * k / 24), template=t)["theta_b"][0])
            mean = sum(pitch) / 24
            a1 = sum(p * math.cos(2 * math.pi * k / 24 + psi1) for k, p in enumerate(pitch)) / 12
            b1 = sum(p * math.sin(2 * math.pi * k / 24 + psi1) for k, p in enumerate(pitch)) / 12
            for got, want in ((mean, 0.1), (a1, sign * 0.05), (b1, sign * 0.03)):
                self.assertTrue(close(got, want, 1e-12), "%s: %r, want %r" % (t, got, want))
            # the three-point command (theta_0, pitch at theta_t = 0, at 90 deg) with the same first
            # harmonic differs at second order only
            c, s_ = sign * math.cos(psi1), sign * math.sin(psi1)
            a, b = c * 0.05 - s_ * -0.03, -s_ * 0.05 - c * -0.03
            p = self.ik(0.1, 0.1 + a, 0.1 + b, template=t)
            self.assertGreater(abs(h["h"] - p["h"]), 1e-7, t)
            for a, b in zip(h["phi"], p["phi"]):
                self.assertTrue(close(a, b, 0.01), t)
        # either coefficient alone; the collective alone is a harmonic command without cyclic
        lat = self.ok("ik", "--collective", "0.1", "--cyclic-lat-deg", "2", keys=IK_KEYS)
        self.assertEqual(lat["command"], "harmonic")
        c0 = self.ok("ik", "--collective", "0.1", keys=IK_KEYS)
        self.assertEqual(c0["command"], "harmonic")
        p = self.ik(0.1, 0.1, 0.1)
        self.assertTrue(close(c0["h"], p["h"], 1e-12))
        # the two forms exclude each other, and a three-point command needs both points
        self.fails(2, "ik", "--collective", "0.1", "--az0", "0.1", "--az90", "0", "--cyclic-lat", "0.1",
                   mentions=["--az0", "--cyclic-lat", "not both"])
        self.fails(2, "ik", "--collective", "0.1", "--az90", "0.1", "--cyclic-lon-deg", "1", mentions=["not both"])
        self.fails(2, "ik", "--collective", "0.1", "--az0", "0.1", mentions=["--az0", "--az90"])
        self.fails(2, "ik", "--collective", "0.1", "--cyclic-lat", "0.1", "--cyclic-lat-deg", "1",
                   mentions=["--cyclic-lat", "--cyclic-lat-deg", "one of them"])
        self.fails(2, "ik", "--collective", "0.1", "--cyclic-lon", "2", mentions=["--cyclic-lon", "--cyclic-lon-deg"])

    # ---------------------------------------------------------------- servo, fk
    def test_servo_reference(self):
        s = self.ok("servo", "--h", "0", "--alpha", "0", "--beta", "0", keys=SERVO_KEYS)
        self.assertEqual(len(s["phi"]), 3)
        for p in s["phi"]:
            self.assertTrue(close(p, 0.0))
        s = self.ok("servo", "--h", "0", "--alpha", "0", "--beta", "0", "--template", "h4-45", keys=SERVO_KEYS)
        self.assertEqual(len(s["phi"]), 4)

    def test_fk_default_azimuth_is_zero(self):
        a = self.ok("fk", "--phi", "0.1,-0.2,0.05", keys=FK_KEYS)
        b = self.ok("fk", "--phi", "0.1,-0.2,0.05", "--azimuth", "0", keys=FK_KEYS)
        self.assertEqual(a, b)
        self.assertEqual(len(a["theta_b"]), 2)
        c = self.ok("fk", "--phi", "0.1,-0.2,0.05", "--template", "h3-90", keys=FK_KEYS)
        self.assertEqual(len(c["theta_b"]), 5)

    def test_fk_all_lists_the_working_mode_first(self):
        for template in (None, "h3-120", "h3-135"):
            for phi in ("0,0,0", "0.1,-0.2,0.05", "0.3,0.2,-0.25", "-0.4,0.1,0.3"):
                f = self.ok("fk", "--phi", phi, *mech(template), keys=FK_KEYS)
                a = self.ok("fk", "--phi", phi, "--all", *mech(template), keys=FK_ALL_KEYS)
                self.assertIs(a["working_first"], True)
                modes = a["solutions"]
                self.assertGreaterEqual(len(modes), 1, phi)
                for m in modes:
                    self.assertEqual(m.key_list, MODE_KEYS)
                for k in MODE_KEYS:
                    self.assertTrue(close(modes[0][k], f[k], 1e-9), "%s %s: first mode %r, fk %r" % (template, phi,
                                                                                                   modes[0], f))
                # The other modes are other poses, not copies of the working one.
                for m in modes[1:]:
                    self.assertGreater(max(abs(m[k] - f[k]) for k in MODE_KEYS), 1e-6, "%s: duplicate %r" % (phi, m))
        # the assembly modes are those of a 3-servo plate
        self.fails(2, "fk", "--phi", "0,0,0,0", "--all", "--template", "h4-90", mentions=["--all", "4 servos"])

    def test_fk_servo_travel(self):
        # +-60 deg on Table 1: 1.1 rad is beyond it, by 0.0528 rad
        err = self.fails(3, "fk", "--phi", "1.1,0,0", mentions=["servo 1", "travel", "--ignore-travel"])
        self.assertIn("0.052802448803402", err)
        self.fails(3, "fk", "--phi", "0,0,-1.1", "--all", mentions=["servo 3", "travel"])
        self.fails(3, "fk", "--phi-deg", "0,56,0,0", "--template", "h4-90", mentions=["servo 2", "travel"])
        f = self.ok("fk", "--phi", "1.1,0,0", "--ignore-travel", keys=FK_KEYS)
        self.assertGreater(f["alpha"], 0.2)
        a = self.ok("fk", "--phi", "1.1,0,0", "--all", "--ignore-travel", keys=FK_ALL_KEYS)
        self.assertTrue(close(a["solutions"][0]["alpha"], f["alpha"], 1e-9))
        # the travel ends themselves are inside
        self.ok("fk", "--phi", "1.0471975511965976,0,-1.0471975511965976", keys=FK_KEYS)

    def test_fk_four_servos_bind(self):
        for t in ("h4-90", "h4-45"):
            # the design pose's angles phi_ref (not exactly 0: the servos are measured to 0.1 mm)
            ref = self.ok("servo", "--h", "0", "--alpha", "0", "--beta", "0", "--template", t, keys=SERVO_KEYS)["phi"]
            zero = self.fk(ref, template=t)
            self.assertLess(zero["binding"], 1e-15, t)  # round-off (measured 0 to 2e-17 m)
            # servo 4 moved alone: no pose closes all four rods; the least-squares
            # pose is off the design pose, the largest rod mismatch is the binding
            moved = self.fk(ref[:3] + [ref[3] + 0.01], template=t)
            self.assertGreater(moved["binding"], 1e-5, t)
            self.assertLess(moved["binding"], 1e-3, t)
            self.assertGreater(abs(moved["h"]), 1e-6, t)
        self.fails(2, "fk", "--phi", "0,0,0", "--template", "h4-90", mentions=["--phi", "4"])
        self.fails(2, "fk", "--phi", "0,0,0,0", mentions=["--phi", "3"])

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
        for sub, options in (("ik", ["--collective", "--az0", "--az90", "--cyclic-lat", "--cyclic-lon", "--closure",
                                     "--params", "--template"]),
                             ("servo", ["--h", "--alpha", "--beta", "--params", "--template"]),
                             ("fk", ["--phi", "--azimuth", "--closure", "--all", "--ignore-travel", "--template"]),
                             ("params", ["--list", "--default", "--check", "--strict", "--show", "--template"])):
            code, out, err = run(sub, "--help")
            self.assertEqual((code, err), (0, ""), sub)
            for o in options:
                self.assertIn(o, out, "%s --help does not mention %s" % (sub, o))
            self.assertNotIn("--model", out, sub)
        code, out, err = run("--help")
        self.assertEqual((code, err), (0, ""))
        for sub in ("ik", "servo", "fk", "params"):
            self.assertIn(sub, out)

    def test_degree_twins_give_the_radian_results(self):
        # Every angle flag has a -deg twin; the same angle either way gives the same bytes.
        deg = math.pi / 180
        pairs = [
            (["ik", "--collective-deg", "5", "--az0-deg", "3", "--az90-deg", "-2"],
             ["ik", "--collective=%r" % (5 * deg), "--az0=%r" % (3 * deg), "--az90=%r" % (-2 * deg)]),
            (["ik", "--collective-deg", "5", "--cyclic-lat-deg", "3", "--cyclic-lon-deg", "-2", "--template", "h4-90"],
             ["ik", "--collective=%r" % (5 * deg), "--cyclic-lat=%r" % (3 * deg), "--cyclic-lon=%r" % (-2 * deg),
              "--template", "h4-90"]),
            (["servo", "--h", "0.001", "--alpha-deg", "10", "--beta-deg", "-4"],
             ["servo", "--h", "0.001", "--alpha=%r" % (10 * deg), "--beta=%r" % (-4 * deg)]),
            (["fk", "--phi-deg", "5,-10,3", "--azimuth-deg", "90"],
             ["fk", "--phi=%r,%r,%r" % (5 * deg, -10 * deg, 3 * deg), "--azimuth=%r" % (90 * deg)]),
            (["fk", "--phi-deg", "5,-10,3,2", "--template", "h4-45"],
             ["fk", "--phi=%r,%r,%r,%r" % (5 * deg, -10 * deg, 3 * deg, 2 * deg), "--template", "h4-45"]),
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
        self.fails(2, "fk", "--phi", "0,0,0,3.15", "--template", "h4-90", mentions=["--phi", "item 4 of 4"])
        # the limits themselves are angles of their kind
        self.ok("fk", "--phi", "0.1,-0.2,0.05", "--azimuth", "6.283185307179586", keys=FK_KEYS)
        self.fails(2, "ik", "--collective", "0", "--collective-deg", "0", "--az0", "0", "--az90", "0",
                   mentions=["--collective", "--collective-deg"])

    # ---------------------------------------------------------------- mechanisms
    def test_template_is_its_parameter_file(self):
        # swash params --default --template T > f.toml; swash CMD --params f.toml gives exactly
        # the output of swash CMD --template T, for every command and template
        with tempfile.TemporaryDirectory() as d:
            for t in TEMPLATES:
                code, toml, err = run("params", "--default", "--template", t)
                self.assertEqual((code, err), (0, ""), t)
                self.assertTrue(toml.startswith("# Mechanism: template %s." % t), toml[:80])
                path = self.toml_file(d, t + ".toml", toml)
                servos, blades = SHAPE[t]
                phi = ",".join(["0.05", "-0.1", "0.02", "0.03"][:servos])
                for args in (["ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03"],
                             ["ik", "--collective", "0.1", "--cyclic-lat", "0.05"],
                             ["servo", "--h", "0.002", "--alpha", "0.05", "--beta", "-0.1"],
                             ["fk", "--phi", phi, "--azimuth", "0.3"],
                             ["id", "--q", phi + ",0.3", "--qd", ",".join(["1"] * (servos + 1)),
                              "--qdd", ",".join(["2"] * (servos + 1))],
                             ["pitch-curve", "--collective-deg", "5", "--samples", "8"],
                             ["params", "--show"]):
                    a = run(*args, "--template", t)
                    b = run(*args, "--params", path)
                    self.assertEqual(a[0], 0, (t, args, a[2]))
                    if args[0] == "pitch-curve":  # names the mechanism as it was given
                        a = (a[0], a[1].replace('"template %s"' % t, '"%s"' % path), a[2])
                    self.assertEqual(a, b, "swash %s: --params of template %s changes the output" % (args, t))
            # Table 1 is the default, and the template table1
            path = os.path.join(d, "table1.toml")
            for args in (["ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03", "--closure", "paper"],
                         ["fk", "--phi", "0,0,0", "--all"],
                         ["simulate", "--t-end", "0.02"],
                         ["params", "--show"]):
                a, b, c = run(*args), run(*args, "--params", path), run(*args, "--template", "table1")
                self.assertEqual(a[0], 0, (args, a[2]))
                self.assertEqual(a, b, args)
                self.assertEqual(a, c, args)
            self.assertEqual(run("params", "--show", path), run("params", "--show"))
            self.assertEqual(run("params", "--default"), run("params", "--default", "--template", "table1"))

    def test_measured_and_vector_forms(self):
        # docs/params.md "The measured form": every template but table1 is written measured; --expand
        # prints its vector form and --measured the measured one; either file gives the template's
        # output exactly; a vector file with a tilted axis has no measured form (exit 2, naming it)
        with tempfile.TemporaryDirectory() as d:
            for t in TEMPLATES:
                default = run("params", "--default", "--template", t)[1]
                self.assertEqual("axis_orientation = " in default, t != "table1", t)
                code, vec, err = run("params", "--expand", "--template", t)
                self.assertEqual((code, err), (0, ""), t)
                self.assertNotIn("axis_orientation", vec)
                self.assertIn("pivot = [", vec)
                code, meas, err = run("params", "--measured", "--template", t)
                self.assertEqual((code, err), (0, ""), t)
                self.assertIn('axis_orientation = "', meas)
                self.assertIn('horn_side = "', meas)
                pv, pm = self.toml_file(d, t + "-v.toml", vec), self.toml_file(d, t + "-m.toml", meas)
                args = ["ik", "--collective", "0.1", "--cyclic-lat", "0.04", "--cyclic-lon", "-0.02"]
                ref = run(*args, "--template", t)
                self.assertEqual(run(*args, "--params", pv), ref, t)
                if t != "table1":  # the paper's vectors: its measured form is theirs within round-off
                    self.assertEqual(run(*args, "--params", pm), ref, t)
                    self.assertEqual(run("params", "--show", pm), run("params", "--show", pv), t)
                else:
                    a, b = json.loads(ref[1])["phi"], json.loads(run(*args, "--params", pm)[1])["phi"]
                    for x, y in zip(a, b):
                        self.assertTrue(close(x, y, 1e-14), (x, y))
                # --expand of the measured file is the vector file (but for the header's file name)
                if t != "table1":
                    self.assertEqual(run("params", "--expand", pm)[1].split("\n")[1:],
                                     run("params", "--expand", pv)[1].split("\n")[1:], t)
            # no measured form for a tilted servo axis
            tilted = run("params", "--default")[1].replace("axis = [0.0, 0.0, -1.0]",
                                                          "axis = [0.0, 0.6, -0.8]", 1)
            path = self.toml_file(d, "tilted.toml", tilted)
            self.fails(2, "params", "--measured", path, mentions=["--measured", "servo[1].axis", "not horizontal"])
            # --summary: text for people, every azimuth with its sense
            code, text, err = run("params", "--summary", "--template", "h3-140")
            self.assertEqual((code, err), (0, ""))
            for words in ("counter-clockwise from the nose seen from above", "ArduPilot", "PX4",
                          "Design collective", "Level plate height range", "Resembles the template h3-140",
                          "Rotorflight: no servo angles; swash_type CP140"):
                self.assertIn(words, text)
            # --format json: the same numbers in SI units and radians, the text's rows from them
            code, out, err = run("params", "--summary", "--format", "json", "--template", "h3-140")
            self.assertEqual((code, err), (0, ""))
            j = json.loads(out)
            self.assertEqual((j["servo_count"], j["rotation"], j["nearest_template"]), (3, "ccw", "h3-140"))
            self.assertEqual(j["rotorflight"]["swash_type"], "CP140")
            rows = [line.split() for line in text.split("\n") if re.match(r"^[1-4] ", line)]
            self.assertEqual(len(rows), 3)
            for row, sv in zip(rows, j["servos"]):
                self.assertEqual(row[1:5], ["%.2f" % math.degrees(sv["azimuth"]), "%.2f" % math.degrees(sv["ardupilot_pos"]),
                                            "%.2f" % math.degrees(sv["px4_angle"]), str(sv["rotorflight_servo"])])
            self.assertIn("Level plate height range: %+.2f mm to %+.2f mm" % (j["height_min"] * 1e3, j["height_max"] * 1e3),
                          text)
            self.fails(2, "params", "--format", "json", "--default", mentions=["--format", "--summary"])
            self.fails(2, "params", "--summary", "--format", "xml", mentions=["--format"])
            # the fuzz dictionary holds every key of both forms
            with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "fuzz",
                                   "fuzz_params_file.dict")) as f:
                words = set(re.findall(r'^"([^"]+)"', f.read(), re.M))
            for t in ("table1", "h3-120", "h4-90"):
                for form in ("--measured", "--expand"):
                    keys = set(re.findall(r"^\s*([a-z_]+)\s*=", run("params", form, "--template", t)[1], re.M))
                    self.assertEqual(keys - words, set(), (t, form))
            # the modes exclude each other
            self.fails(2, "params", "--expand", "--measured", mentions=["--expand", "--measured"])

    def test_table_outputs(self):
        # ik, fk and id --table: the JSON's numbers in mm, degrees and N mm, labelled
        j = self.ok("ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03", keys=IK_KEYS)
        code, text, err = run("ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03", "--table")
        self.assertEqual((code, err), (0, ""))
        rows = {line.split()[0] + (" " + line.split()[1] if line.startswith("phi") else ""): line.split()
                for line in text.split("\n")[1:] if line}
        self.assertAlmostEqual(float(rows["h"][1]), j["h"] * 1e3, places=4)
        self.assertEqual(rows["h"][2], "mm")
        self.assertAlmostEqual(float(rows["sigma_x"][1]), math.degrees(j["sigma_x"]), places=4)
        for i, p in enumerate(j["phi"]):
            r = rows["phi %d" % (i + 1)]
            self.assertAlmostEqual(float(r[2]), math.degrees(p), places=4)
            self.assertEqual(r[3], "deg")
        phi = ",".join(repr(p) for p in j["phi"])
        f = self.ok("fk", "--phi", phi, keys=FK_KEYS)
        code, text, err = run("fk", "--phi", phi, "--table")
        self.assertEqual((code, err), (0, ""))
        self.assertIn("theta_b 2", text)
        line = [l for l in text.split("\n") if l.startswith("theta_b 2")][0].split()
        self.assertAlmostEqual(float(line[2]), math.degrees(f["theta_b"][1]), places=4)
        q = ["--q", phi + ",0.3", "--qd", "0,0,0,157", "--qdd", "0,0,0,0", "--moments", "0.2,-0.2"]
        i = self.ok("id", *q, keys=None)
        code, text, err = run("id", *q, "--table")
        self.assertEqual((code, err), (0, ""))
        total = [l for l in text.split("\n") if l.startswith("total")][0].split()
        for k, tau in enumerate(i["tau"]):
            self.assertAlmostEqual(float(total[1 + k]), tau * 1e3, places=4)
        self.assertAlmostEqual(float(total[4]), i["tau_t"] * 1e3, places=4)
        self.assertIn("N mm", text)
        self.fails(2, "fk", "--phi", "0,0,0", "--all", "--table", mentions=["--all", "--table"])

    def test_template_and_params_exclude_each_other(self):
        with tempfile.TemporaryDirectory() as d:
            path = self.toml_file(d, "t.toml", run("params", "--default")[1])
            for cmd in (["ik", "--collective", "0"], ["servo", "--h", "0", "--alpha", "0", "--beta", "0"],
                        ["fk", "--phi", "0,0,0"], ["params", "--show"], ["workspace"]):
                self.fails(2, *cmd, "--template", "h3-120", "--params", path, mentions=["--params", "--template"])
            self.fails(2, "params", "--show", path, "--template", "h3-120", mentions=["once"])
        for cmd in (["ik", "--collective", "0"], ["id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"],
                    ["params", "--default"], ["compare-mixers"]):
            err = self.fails(2, *cmd, "--template", "h3-121", mentions=["--template", "'h3-121'"])
            for t in TEMPLATES:
                self.assertIn(t, err)
        self.fails(2, "ik", "--collective", "0", "--template", mentions=["--template"])
        self.fails(2, "ik", "--collective", "0", "--template", "H3-120", mentions=["H3-120"])

    def test_paper_closure_only_on_the_paper_rotor(self):
        self.ok("ik", "--collective", "0.1", "--closure", "paper", "--template", "table1", keys=IK_KEYS)
        for t in TEMPLATES[1:]:
            servos = SHAPE[t][0]
            phi = ",".join(["0"] * servos)
            for args in (["ik", "--collective", "0.1", "--az0", "0", "--az90", "0"], ["fk", "--phi", phi],
                         ["id", "--q", phi + ",0", "--qd", phi + ",0", "--qdd", phi + ",0"],
                         ["pitch-curve"], ["workspace"]):
                self.fails(2, *args, "--template", t, "--closure", "paper",
                           mentions=["--closure paper", "paper's rotor", "exact closure"])
        self.fails(2, "pitch-curve", "--template", "h3-90", "--mixer", "paper", mentions=["paper"])

    def test_params_list(self):
        o = self.ok("params", "--list", keys=["templates"])
        self.assertEqual([t["name"] for t in o["templates"]], TEMPLATES)
        for t in o["templates"]:
            self.assertEqual(t.key_list, ["name", "summary", "stack_names", "servo_count", "blades",
                                          "servo_azimuths"])
            self.assertEqual((t["servo_count"], t["blades"]), SHAPE[t["name"]], t["name"])
            self.assertEqual(len(t["servo_azimuths"]), t["servo_count"])
            for a in t["servo_azimuths"]:
                self.assertLessEqual(abs(a), math.pi)
        h4 = o["templates"][TEMPLATES.index("h4-90")]
        self.assertEqual([round(a / math.pi * 180) for a in h4["servo_azimuths"]], [90, -90, 180, 0])
        self.fails(2, "params", "--list", "--template", "h3-120", mentions=["--list"])
        self.fails(2, "params", "--list", "--default", mentions=["--list", "--default"])

    def test_params_check_and_strict(self):
        code, toml, _ = run("params", "--default")
        with tempfile.TemporaryDirectory() as d:
            good = self.toml_file(d, "good.toml", toml)
            ok = self.ok("params", "--check", good, keys=["ok", "mass_data", "servo_count", "blades", "warnings"])
            self.assertEqual((ok["ok"], ok["mass_data"], ok["servo_count"], ok["blades"], ok["warnings"]),
                             (True, True, 3, 2, []))
            self.assertEqual(run("params", "--check", good), run("params", "--check", "--params", good))
            self.assertEqual(run("params", "--check", good, "--strict")[:2], (0, run("params", "--check", good)[1]))
            # 58.53 kg of plate: grams typed as kilograms, possible but implausible
            heavy = self.toml_file(d, "heavy.toml", re.sub(r"^mass = 0\.05853 ", "mass = 58.53 ", toml, count=1,
                                                           flags=re.M))
            w = self.ok("params", "--check", heavy, keys=None)
            self.assertEqual(len(w["warnings"]), 1)
            self.assertEqual(w["warnings"][0].key_list, ["key", "message"])
            self.assertEqual(w["warnings"][0]["key"], "plate.mass")
            self.assertIn("10 kg", w["warnings"][0]["message"])
            self.fails(2, "params", "--check", heavy, "--strict", mentions=[heavy, "plate.mass", "10 kg",
                                                                           "without --strict"])
            self.fails(2, "params", "--check", "--params", heavy, "--strict", mentions=["plate.mass"])
            self.fails(2, "params", "--show", good, "--strict", mentions=["--strict", "--check"])
            self.fails(2, "params", "--check", mentions=["--check", "FILE"])
            # every template is plausible
            for t in TEMPLATES:
                path = self.toml_file(d, t + ".toml", run("params", "--default", "--template", t)[1])
                c = self.ok("params", "--check", "--strict", path, keys=None)
                self.assertEqual((c["servo_count"], c["blades"], c["warnings"]), SHAPE[t] + ([],), t)

    def test_params_show(self):
        o = self.ok("params", "--show", keys=["mass_data", "gravity", "plate", "servo", "rotor"])
        self.assertEqual(o["plate"].key_list, ["height", "guide_azimuth", "mass", "inertia"])
        self.assertEqual(len(o["servo"]), 3)
        self.assertEqual(o["servo"][0].key_list, ["pivot", "axis", "arm", "ball", "rod", "travel", "mass", "com",
                                                  "inertia", "rod_mass"])
        self.assertEqual(o["rotor"].key_list[-1], "blade")
        self.assertEqual(o["rotor"]["ring_yaw"], "relative")
        self.assertEqual(o["servo"][0]["rod"], 0.06)
        h4 = self.ok("params", "--show", "--template", "h4-90", keys=None)
        self.assertEqual((len(h4["servo"]), h4["rotor"]["blades"]), (4, 4))

    def test_params_change_the_mechanism(self):
        # A different mechanism gives a different answer: --params is used.
        code, toml, _ = run("params", "--default")
        with tempfile.TemporaryDirectory() as d:
            long_rod = re.sub(r"^rod = 0\.06 ", "rod = 0.061", toml, count=1, flags=re.M)
            self.assertNotEqual(long_rod, toml)
            path = self.toml_file(d, "long.toml", long_rod)
            show = self.ok("params", "--show", path, keys=None)
            self.assertEqual(show["servo"][0]["rod"], 0.061)
            a = self.ok("servo", "--h", "0.002", "--alpha", "0", "--beta", "0", keys=SERVO_KEYS)
            b = self.ok("servo", "--h", "0.002", "--alpha", "0", "--beta", "0", "--params", path, keys=SERVO_KEYS)
            self.assertNotEqual(a["phi"][0], b["phi"][0])
            self.assertEqual(a["phi"][1:], b["phi"][1:])  # only servo 1's rod changed

    def test_kinematic_only_parameter_file(self):
        code, toml, _ = run("params", "--default", "--template", "h3-120")
        with tempfile.TemporaryDirectory() as d:
            path = self.toml_file(d, "kin.toml", kinematic_only(toml))
            c = self.ok("params", "--check", path, keys=None)
            self.assertIs(c["mass_data"], False)
            show = self.ok("params", "--show", path, keys=["mass_data", "plate", "servo", "rotor"])
            self.assertNotIn("mass", show["plate"])
            # the kinematics are those of the template
            for args in (["ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03"],
                         ["servo", "--h", "0.002", "--alpha", "0.05", "--beta", "-0.1"],
                         ["fk", "--phi", "0.1,-0.05,0.1"]):
                self.assertEqual(run(*args, "--params", path), run(*args, "--template", "h3-120"), args)
            for args in (["pitch-curve", "--samples", "8"], ["workspace", "--collective-steps", "1", "--directions",
                                                            "4"]):
                code, out, err = run(*args, "--params", path)
                self.assertEqual((code, err), (0, ""), args)
            # the dynamics need the mass data: refused before they start
            for args in (["id", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"],
                         ["simulate", "--t-end", "0.01"], ["validate", "--t-end", "0.01"],
                         ["servo-loads", "--collective-steps", "1"], ["figures", "--out", os.path.join(d, "f")]):
                err = self.fails(2, *args, "--params", path, mentions=[path, "mass data", "kinematics-only"])
                self.assertNotIn("t = ", err)
            self.assertEqual(sorted(os.listdir(d)), ["kin.toml"])

    # ---------------------------------------------------------------- usage errors (exit 2)
    def test_malformed_numbers(self):
        for bad in ("abc", "", "0.1x", "1..2", "0x10", "1e", " 0.1", "0.1 ", "--", "1,2"):
            self.fails(2, "ik", "--collective=" + bad, "--az0", "0", "--az90", "0", mentions=["--collective"])
        self.fails(2, "servo", "--h", "0", "--alpha", "zero", "--beta", "0", mentions=["--alpha", "'zero'"])
        self.fails(2, "fk", "--phi", "0.1,a,0.3", mentions=["--phi", "'a'"])
        self.fails(2, "fk", "--phi", "0,0,0", "--azimuth", "north", mentions=["--azimuth"])
        self.fails(2, "ik", "--collective", "0", "--cyclic-lat", "x", mentions=["--cyclic-lat"])

    def test_non_finite_numbers(self):
        for bad in ("nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e400"):
            self.fails(2, "ik", "--collective", "0", "--az0=" + bad, "--az90", "0", mentions=["--az0"])
            self.fails(2, "servo", "--h=" + bad, "--alpha", "0", "--beta", "0", mentions=["--h"])
            self.fails(2, "fk", "--phi=0," + bad + ",0", mentions=["--phi"])

    def test_missing_options(self):
        self.fails(2, "ik", "--az0", "0", "--az90", "0", mentions=["--collective"])
        self.fails(2, "servo", "--h", "0", "--alpha", "0", mentions=["--beta"])
        self.fails(2, "fk", mentions=["--phi"])
        self.fails(2, "fk", "--phi")  # option without its value
        self.fails(2)  # no command at all
        self.fails(2, "wobble", mentions=["wobble"])
        self.fails(2, "ik", "--collective", "0", "--az0", "0", "--az90", "0", "--bogus", mentions=["--bogus"])
        self.fails(2, "ik", "--collective", "0", "--collective", "0.1", "--az0", "0", "--az90", "0")

    def test_unknown_closure(self):
        self.fails(2, "ik", "--collective", "0", "--az0", "0", "--az90", "0", "--closure", "simplified",
                   mentions=["--closure", "simplified"])
        self.fails(2, "fk", "--phi", "0,0,0", "--closure", "EXACT", mentions=["--closure"])
        # the old name of the option is gone
        self.fails(2, "ik", "--collective", "0", "--model", "exact", mentions=["--model"])

    def test_wrong_count_in_list(self):
        for bad in ("0.1,0.2", "0.1", "0.1,0.2,0.3,0.4", "0.1,0.2,0.3,", ",0.1,0.2,0.3"):
            self.fails(2, "fk", "--phi=" + bad, mentions=["--phi"])
            self.fails(2, "fk", "--phi=" + bad, "--all", mentions=["--phi"])
        self.fails(2, "fk", "--phi", "0.1,0.2", mentions=["3"])
        self.fails(2, "fk", "--phi", "0.1,0.2,0.3", "--template", "h4-45", mentions=["4"])

    def test_all_excludes_blade_options(self):
        self.fails(2, "fk", "--phi", "0,0,0", "--all", "--azimuth", "1")
        self.fails(2, "fk", "--phi", "0,0,0", "--all", "--closure", "paper")

    # ---------------------------------------------------------------- unreachable (exit 3)
    def test_unreachable_commands(self):
        # Collective 1.5 rad lifts the plate beyond what the rockers can follow.
        self.fails(3, "ik", "--collective", "1.5", "--az0", "0", "--az90", "0", mentions=["rod", "mm"])
        self.fails(3, "ik", "--collective", "1.5", "--template", "h4-90", mentions=["rod", "mm"])
        # 0.2 m above the reference: no rocker reaches.
        self.fails(3, "servo", "--h", "0.2", "--alpha", "0", "--beta", "0", mentions=["rod 1", "mm"])
        # A cyclic no upper rod can give: the message names the command input.
        self.fails(3, "ik", "--collective", "-1", "--az0", "0.8", "--az90", "0", mentions=["az0", "mm"])
        # fk: the plate assembles but the rod of blade 1 cannot reach its horn.
        self.fails(3, "fk", "--phi=-3,-3,0", "--ignore-travel", mentions=["blade 1", "mm"])
        # fk: the continuation from the reference configuration fails; the
        # message says how many assembly modes exist there, as --all lists them.
        err = self.fails(3, "fk", "--phi=-3,1.5,0", "--ignore-travel", mentions=["did not converge", "fk --all"])
        modes = self.ok("fk", "--phi=-3,1.5,0", "--ignore-travel", "--all", keys=FK_ALL_KEYS)
        self.assertIn("%d assembly mode" % len(modes["solutions"]), err)


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_swash.py PATH/TO/swash [unittest args]\n")
        return 2
    SWASH = sys.argv.pop(1)
    no_skip.install()
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
