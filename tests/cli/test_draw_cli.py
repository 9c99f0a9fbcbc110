#!/usr/bin/python3
"""Black-box tests of swash draw, animate and export (docs/cli.md, "Drawings,
animations and the MJCF export").

Usage: test_draw_cli.py PATH/TO/swash

Checks: the JSON summary's keys and order, SI units and radians, that the
state drawn is the library's (swash ik's pose for the same command), real
PNG/SVG/GIF files (skipped when swash's python3 has no matplotlib: then the
commands must exit 2 naming it), the MJCF model's bodies, joints,
constraints and actuators; bad input: exit 2, empty stdout, one stderr line
"swash CMD: error: ..." naming the option; states and motions the mechanism
cannot take: exit 3 with the rod named; and a failed run leaves the named
file as it was, with no temporary beside it. Standard library only.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "support"))
import no_skip  # noqa: E402  (SWASHPLATE_NO_SKIP=1: a skip is a failure)
import xml.etree.ElementTree as ET

SWASH = None
PNG = b"\x89PNG\r\n\x1a\n"


def run(*args, timeout=300, cwd=None):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


_matplotlib = None


def have_matplotlib():
    global _matplotlib
    if _matplotlib is None:
        _matplotlib = no_skip.python_has("matplotlib")
    return _matplotlib


def keys_in_order(text):
    pairs = json.loads(text, object_pairs_hook=lambda kv: kv)
    return [k for k, _ in pairs], json.loads(text)


class Base(unittest.TestCase):
    def fails(self, code, command, *args, mentions=(), cwd=None):
        c, out, err = run(command, *args, cwd=cwd)
        what = "swash %s %s" % (command, " ".join(args))
        self.assertEqual(c, code, "%s: exit %d, stderr %r" % (what, c, err))
        self.assertEqual(out, "", what + ": stdout not empty")
        lines = err.split("\n")
        self.assertEqual(len(lines), 2, "%s: stderr is not one line: %r" % (what, err))
        self.assertEqual(lines[1], "", what)
        self.assertTrue(lines[0].startswith("swash %s: error: " % command), "%s: %r" % (what, err))
        for m in mentions:
            self.assertIn(m, lines[0], what)
        return lines[0]

    def ok(self, command, *args, keys=None, cwd=None):
        c, out, err = run(command, *args, cwd=cwd)
        what = "swash %s %s" % (command, " ".join(args))
        self.assertEqual(c, 0, "%s: exit %d, stderr %r" % (what, c, err))
        self.assertTrue(out.endswith("\n") and out.count("\n") == 1, what + ": not one line")
        order, obj = keys_in_order(out)
        if keys is not None:
            self.assertEqual(order, keys, what)
        return obj, err


DRAW_KEYS = ["out", "format", "views", "closure", "h", "alpha", "beta", "phi", "azimuth", "theta_b"]
ANIMATE_KEYS = ["out", "closure", "samples", "frames", "fps", "duration"]
EXPORT_KEYS = ["out", "format", "servos", "blades", "timestep"]


class Draw(Base):
    def setUp(self):
        if not have_matplotlib():
            self.skipTest("swash's python3 has no matplotlib")

    def test_a_command_drawn(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "t1.png")
            o, _ = self.ok("draw", "--command", "0.1,0.15,0.05", "--view", "iso,top", "--out", out, keys=DRAW_KEYS)
            self.assertEqual(o["views"], ["iso", "top"])
            with open(out, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], PNG)
            self.assertGreater(len(data), 50_000)
            ik, _ = self.ok("ik", "--collective", "0.1", "--az0", "0.15", "--az90", "0.05")
            for k in ("h", "alpha", "beta", "phi"):
                self.assertEqual(o[k], ik[k], k)
            self.assertTrue(math.isclose(o["theta_b"][0], 0.15, abs_tol=1e-12))  # the command's az0
            # degrees twin: the same state
            o2, _ = self.ok("draw", "--command-deg", "%r,%r,%r" % tuple(v * 180 / math.pi for v in (0.1, 0.15, 0.05)),
                            "--out", out)
            for a, b in zip(o2["phi"], o["phi"]):
                self.assertTrue(math.isclose(a, b, abs_tol=1e-12))
            self.assertEqual(sorted(os.listdir(d)), ["t1.png"])
            # --dpi: one view is 7.5 in wide
            self.ok("draw", "--dpi", "40", "--out", out)
            with open(out, "rb") as f:
                head = f.read(24)
            self.assertEqual(int.from_bytes(head[16:20], "big"), 300)

    def test_dimensions(self):
        # --dimensions: the design pose, iso and top side by side (22 in wide at --dpi), every quantity
        # of the measured form labelled (which ones: tests/python/test_drawing.py); no state options
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "dim.png")
            o, _ = self.ok("draw", "--dimensions", "--template", "h3-140", "--dpi", "40", "--out", out, keys=DRAW_KEYS)
            ref, _ = self.ok("servo", "--h", "0", "--alpha", "0", "--beta", "0", "--template", "h3-140")
            self.assertEqual(o["phi"], ref["phi"])  # the design pose
            with open(out, "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], PNG)
            self.assertEqual(int.from_bytes(head[16:20], "big"), 22 * 40)
            for extra in (["--phi", "0,0,0"], ["--command", "0,0,0"], ["--view", "top"], ["--azimuth", "0.5"]):
                self.fails(2, "draw", "--dimensions", *extra, "--out", out, mentions=["--dimensions"])
            self.assertEqual(os.listdir(d), ["dim.png"])

    def test_phi_pose_svg_and_four_servos(self):
        with tempfile.TemporaryDirectory() as d:
            svg = os.path.join(d, "h4.svg")
            o, _ = self.ok("draw", "--template", "h4-90", "--phi", "0.1,0.1,0.1,0.1", "--azimuth-deg", "30",
                           "--out", svg, keys=DRAW_KEYS + ["binding"])
            self.assertEqual(len(o["phi"]), 4)
            self.assertEqual(len(o["theta_b"]), 4)
            self.assertTrue(math.isclose(o["azimuth"], math.pi / 6, rel_tol=1e-15))
            with open(svg) as f:
                self.assertIn("<svg", f.read(2000))
            o, _ = self.ok("draw", "--pose", "0.002,0.05,-0.03", "--view", "front,side", "--out",
                           os.path.join(d, "p.png"))
            self.assertEqual([o["h"], o["alpha"], o["beta"]], [0.002, 0.05, -0.03])
            o, _ = self.ok("draw", "--template", "h3-120", "--out", os.path.join(d, "design.png"))
            self.assertEqual([o["h"], o["alpha"], o["beta"]], [0, 0, 0])

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "x.png")
            self.fails(2, "draw", mentions=["--out"])
            self.fails(2, "draw", "--out", "-", mentions=["--out", "stdout"])
            self.fails(2, "draw", "--out", "", mentions=["--out"])
            self.fails(2, "draw", "--out", os.path.join(d, "x.jpg"), mentions=["--out", ".png"])
            self.fails(2, "draw", "--out", d + "/", mentions=["--out"])
            self.fails(2, "draw", "--out", os.path.join(d, "no", "such", "dir.png"), mentions=["--out"])
            self.fails(2, "draw", "--view", "back", "--out", out, mentions=["--view", "back"])
            self.fails(2, "draw", "--view", "", "--out", out, mentions=["--view"])
            self.fails(2, "draw", "--dpi", "5", "--out", out, mentions=["--dpi"])
            self.fails(2, "draw", "--command", "0,0,0", "--phi", "0,0,0", "--out", out, mentions=["--command", "--phi"])
            self.fails(2, "draw", "--phi", "0,0", "--out", out, mentions=["--phi"])
            self.fails(2, "draw", "--command", "a,0,0", "--out", out, mentions=["--command"])
            self.fails(2, "draw", "--command", "10,0,0", "--out", out, mentions=["--command", "degrees"])
            self.fails(2, "draw", "--pose", "0,2,0", "--out", out, mentions=["--pose"])
            self.fails(2, "draw", "--pose", "0,nan,0", "--out", out, mentions=["--pose"])
            self.fails(2, "draw", "--template", "h3-120", "--closure", "paper", "--out", out, mentions=["--closure"])
            self.fails(2, "draw", "--template", "nosuch", "--out", out, mentions=["--template"])
            self.assertEqual(os.listdir(d), [])

    def test_what_the_mechanism_cannot(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "keep.png")
            with open(out, "w") as f:
                f.write("keep")
            self.fails(3, "draw", "--command", "1.2,1.2,1.2", "--out", out, mentions=["rod"])
            self.fails(3, "draw", "--pose", "0.2,0,0", "--out", out, mentions=["lower rod 1", "too short"])
            self.fails(3, "draw", "--phi", "1.2,0,0", "--out", out, mentions=["servo 1", "travel", "--ignore-travel"])
            self.fails(3, "draw", "--phi", "3,0,0", "--ignore-travel", "--out", out, mentions=["converge"])
            self.fails(3, "draw", "--phi", "-3,-3,-3", "--ignore-travel", "--out", out, mentions=["blade 1"])
            with open(out) as f:
                self.assertEqual(f.read(), "keep")
            self.assertEqual(os.listdir(d), ["keep.png"])


class Animate(Base):
    def setUp(self):
        if not have_matplotlib():
            self.skipTest("swash's python3 has no matplotlib")

    def test_scenario(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "a.gif")
            o, err = self.ok("animate", "--t-end", "0.1", "--fps", "20", "--progress", "--out", out, keys=ANIMATE_KEYS)
            self.assertEqual((o["samples"], o["frames"], o["fps"]), (101, 3, 20))
            with open(out, "rb") as f:
                self.assertEqual(f.read(6), b"GIF89a")
            self.assertIn("swash animate: 50 of 101 samples (50%)", err)
            self.assertIn("swash animate: 3 of 3 frames (100%)", err)
            o, err = self.ok("animate", "--template", "h4-45", "--t-end", "0.05", "--view", "top", "--out", out)
            self.assertEqual(err, "")
            self.assertEqual(o["frames"], 2)

    def test_commands(self):
        with tempfile.TemporaryDirectory() as d:
            csv = os.path.join(d, "c.csv")
            with open(csv, "w") as f:
                f.write("t,collective,az0,az90\n")
                for k in range(21):
                    t = 0.01 * k
                    f.write("%r,%r,%r,%r\n" % (t, 0.05, 0.05 + 0.1 * math.sin(10 * t), 0.05))
            o, _ = self.ok("animate", "--commands", csv, "--fps", "10", "--out", os.path.join(d, "c.gif"))
            self.assertEqual((o["samples"], o["frames"]), (21, 3))

    def test_bad_input_and_the_mechanism(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "a.gif")
            self.fails(2, "animate", mentions=["--out"])
            self.fails(2, "animate", "--out", os.path.join(d, "a.png"), mentions=["--out", ".gif"])
            self.fails(2, "animate", "--fps", "0", "--out", out, mentions=["--fps"])
            self.fails(2, "animate", "--fps", "60", "--out", out, mentions=["--fps"])
            self.fails(2, "animate", "--t-end", "100", "--fps", "50", "--out", out, mentions=["--fps", "frames"])
            self.fails(2, "animate", "--scenario", "nosuch", "--out", out, mentions=["--scenario"])
            self.fails(2, "animate", "--commands", os.path.join(d, "none.csv"), "--out", out, mentions=["none.csv"])
            self.fails(2, "animate", "--commands", out, "--t-end", "1", "--out", out, mentions=["--commands"])
            self.fails(2, "animate", "--view", "iso,back", "--out", out, mentions=["--view"])
            # servo 4's rod cannot follow the paper's motion on h4-90
            self.fails(3, "animate", "--template", "h4-90", "--out", out, mentions=["t = 0.546", "lower rod 4"])
            self.assertEqual(os.listdir(d), [])


class Export(Base):
    def test_mjcf_clockwise_rotor(self):
        # rotation = "cw": the feathering axis points inward (positive pitch stays leading edge up),
        # and each grip's capsule and mass still lie on its blade's side, where the ccw twin has them
        _, text, _ = run("params", "--default", "--template", "h3-140")
        self.assertIn('rotation = "ccw"', text)
        with tempfile.TemporaryDirectory() as d:
            grips = {}
            for rotation in ("ccw", "cw"):
                path = os.path.join(d, rotation + ".toml")
                with open(path, "w") as f:
                    f.write(text.replace('rotation = "ccw"', 'rotation = "%s"' % rotation))
                c, out, err = run("export", "--params", path)
                self.assertEqual((c, err), (0, ""), rotation)
                root = ET.fromstring(out)
                for b in root.iter("body"):
                    if b.get("name") != "grip1":
                        continue
                    axis = [float(v) for v in b.find("joint").get("axis").split()]
                    capsule = [float(v) for v in b.find("geom").get("fromto").split()]
                    com = [float(v) for v in b.find("inertial").get("pos").split()]
                    grips[rotation] = (axis, [capsule[3 + i] - capsule[i] for i in range(3)], com)
            dot = lambda a, b: sum(x * y for x, y in zip(a, b))  # noqa: E731
            (axis_ccw, span_ccw, com_ccw), (axis_cw, span_cw, com_cw) = grips["ccw"], grips["cw"]
            self.assertLess(dot(axis_ccw, axis_cw), 0)  # the axis reversed
            self.assertGreater(dot(span_ccw, span_cw), 0)  # the grip on the same side
            self.assertGreater(dot(span_cw, com_cw), 0)  # with its mass
            self.assertLess(dot(axis_cw, span_cw), 0)  # along -u

    def test_mjcf(self):
        for name, n, nb, driver in (("table1", 3, 2, False), ("h3-120", 3, 2, True), ("h4-90", 4, 4, False)):
            c, out, err = run("export", "--template", name)
            self.assertEqual((c, err), (0, ""), name)
            root = ET.fromstring(out)
            self.assertEqual(root.tag, "mujoco")
            bodies = [b.get("name") for b in root.iter("body")]
            expected = ["servo%d_arm" % (i + 1) for i in range(n)] + ["pushrod%d" % (i + 1) for i in range(n)]
            expected += ["plate", "ring", "hub"] + ["grip%d" % (k + 1) for k in range(nb)]
            expected += ["link%d" % (k + 1) for k in range(nb)] + (["driver"] if driver else [])
            self.assertEqual(sorted(bodies), sorted(expected), name)
            eq = root.find("equality")
            connects = [e.get("name") for e in eq.findall("connect")]
            self.assertEqual(sorted(connects), sorted(["pushrod%d" % (i + 1) for i in range(n)] +
                                                      ["link%d" % (k + 1) for k in range(nb)] +
                                                      (["driver"] if driver else [])), name)
            joints = [e.get("name") for e in eq.findall("joint")]
            self.assertEqual(joints, ["guide"] + ([] if driver else ["ring_yaw"]), name)
            acts = [a.get("name") for a in root.find("actuator").findall("position")]
            self.assertEqual(acts, ["servo%d" % (i + 1) for i in range(n)] + ["rotor"], name)
            for b in root.iter("body"):
                m = float(b.find("inertial").get("mass"))
                self.assertGreater(m, 0, b.get("name"))
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "m.xml")
            o, _ = self.ok("export", "--format", "mjcf", "--timestep", "2e-5", "--out", path, keys=EXPORT_KEYS)
            self.assertEqual((o["servos"], o["blades"], o["timestep"]), (3, 2, 2e-5))
            opt = ET.parse(path).getroot().find("option")
            self.assertEqual(float(opt.get("timestep")), 2e-5)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            self.fails(2, "export", "--format", "urdf", mentions=["--format", "urdf"])
            self.fails(2, "export", "--timestep", "0", mentions=["--timestep"])
            self.fails(2, "export", "--timestep", "1", mentions=["--timestep"])
            self.fails(2, "export", "--timestep", "1e-4", mentions=["--timestep"])  # unstable in MuJoCo
            self.fails(2, "export", "--out", d, mentions=["--out"])
            bad = os.path.join(d, "bad.toml")
            with open(bad, "w") as f:
                f.write("gravity = 'x'\n")
            self.fails(2, "export", "--params", bad, mentions=["bad.toml"])
            self.assertEqual(os.listdir(d), ["bad.toml"])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: test_draw_cli.py PATH/TO/swash")
    SWASH = os.path.abspath(sys.argv.pop(1))
    no_skip.install()
    unittest.main(verbosity=1)
