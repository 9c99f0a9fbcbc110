#!/usr/bin/python3
"""Output files, stdout and progress of swash (docs/cli.md, "Output files" and "Progress").

Usage: test_output.py PATH/TO/swash

Checks, for the commands that write files:
  - --out LINK writes through a symbolic link: the file it points to gets the
    result (its temporary beside it, in its directory), the link stays a link;
  - the path is checked again when the result is renamed into place: a link
    put there while the command ran is not replaced (exit 4);
  - --out - is stdout: the same bytes as without --out, and no file named '-';
  - a full disk or a file-size limit (ulimit -f, RLIMIT_FSIZE) is exit 4 with
    one line naming the file and the system's reason; the previous file is
    intact and no temporary is left (SIGXFSZ does not kill the process);
  - stdout that cannot be written (/dev/full: ENOSPC) is exit 4 too;
  - a replaced file keeps its permission bits, another hard link to it keeps
    the old contents; a new file gets 0666 less the umask;
  - --out /dev/null works (a character device is written in place), and
    --out /dev/full is exit 4;
  - a reader that stops early (| head) ends swash by SIGPIPE, silently;
  - progress goes to stderr only with --progress, whatever the run's length;
    the fits' progress (stack-fit, correction) in its documented line format,
    with stdout byte for byte the same.
Standard library only.
"""

import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "support"))
import no_skip  # noqa: E402  (SWASHPLATE_NO_SKIP=1: a skip is a failure)

SWASH = None


def run(*args, cwd=None, file_size_limit=None, stdout=subprocess.PIPE, timeout=300):
    limit = None
    if file_size_limit is not None:
        def limit():
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_size_limit, file_size_limit))
    p = subprocess.run([SWASH, *args], stdout=stdout, stderr=subprocess.PIPE, cwd=cwd, preexec_fn=limit,
                       timeout=timeout)
    out = p.stdout.decode() if p.stdout is not None else None
    return p.returncode, out, p.stderr.decode()


def temporaries(*dirs):
    return [os.path.join(d, n) for d in dirs for n in os.listdir(d) if ".tmp-" in n]


class Output(unittest.TestCase):
    def ok(self, *args, cwd=None):
        code, out, err = run(*args, cwd=cwd)
        self.assertEqual((code, err), (0, ""), "swash %s" % " ".join(args))
        return out

    def fails(self, code, *args, mentions=(), **kw):
        got, out, err = run(*args, **kw)
        what = "swash " + " ".join(args)
        self.assertEqual(got, code, "%s: exit %d, want %d; stderr %r" % (what, got, code, err))
        if out is not None:
            self.assertEqual(out, "", what)
        self.assertTrue(err.startswith("swash %s: error: " % args[0]) and err.count("\n") == 1, err)
        for m in mentions:
            self.assertIn(m, err)
        return err

    # ------------------------------------------------------------ --out LINK
    def test_out_writes_through_a_symbolic_link(self):
        with tempfile.TemporaryDirectory() as links, tempfile.TemporaryDirectory() as files:
            for cmd in (["workspace", "--collective-steps", "1", "--directions", "4"],
                        ["simulate", "--t-end", "0.01"]):
                target, link = os.path.join(files, "result"), os.path.join(links, "result.link")
                with open(target, "w") as f:
                    f.write("previous\n")
                os.symlink(target, link)
                summary = json.loads(self.ok(*cmd, "--out", link))
                self.assertEqual(summary["out"], link)
                self.assertTrue(os.path.islink(link), "the link was replaced by a file")
                self.assertEqual(os.readlink(link), target)
                with open(target) as f:
                    self.assertEqual(f.read(), self.ok(*cmd), "the link's target does not hold the result")
                self.assertEqual(temporaries(links, files), [])
                os.unlink(link)

    def test_link_put_in_place_during_the_run_is_not_replaced(self):
        with tempfile.TemporaryDirectory() as d:
            path, other = os.path.join(d, "run.csv"), os.path.join(d, "other.csv")
            with open(other, "w") as f:
                f.write("someone else's file\n")
            p = subprocess.Popen([SWASH, "simulate", "--t-end", "10", "--dt", "1e-4", "--out", path],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            deadline = time.time() + 60
            while time.time() < deadline and not temporaries(d) and p.poll() is None:
                time.sleep(0.005)
            # Stopped while its temporary exists, so the link is in place before the run can finish,
            # however loaded the machine: no race with the ~2 s run.
            p.send_signal(signal.SIGSTOP)
            try:
                self.assertIsNone(p.poll(), "the run ended before its temporary was seen")
                self.assertTrue(temporaries(d), "the run made no temporary")
                os.symlink(other, path)  # the path becomes a link while the run writes
            finally:
                p.send_signal(signal.SIGCONT)
            out, err = p.communicate(timeout=300)
            self.assertEqual(p.returncode, 4, err)
            self.assertEqual(out, b"")
            self.assertIn(b"became a symbolic link", err)
            self.assertTrue(os.path.islink(path))
            with open(other) as f:
                self.assertEqual(f.read(), "someone else's file\n")
            self.assertEqual(temporaries(d), [])

    # ------------------------------------------------------------ what a replacement keeps
    def test_replaced_file_keeps_its_mode_and_hard_links_keep_the_old_file(self):
        with tempfile.TemporaryDirectory() as d:
            path, other = os.path.join(d, "run.csv"), os.path.join(d, "hard-link.csv")
            with open(path, "w") as f:
                f.write("previous\n")
            os.chmod(path, 0o640)
            os.link(path, other)
            self.ok("simulate", "--t-end", "0.005", "--out", path)
            self.assertEqual(os.stat(path).st_mode & 0o7777, 0o640, "the replaced file's mode was not kept")
            with open(path) as f:
                self.assertTrue(f.read().startswith("t,phi1"))
            # The rename gives the name a new file: the other hard link keeps the old contents (docs/cli.md).
            with open(other) as f:
                self.assertEqual(f.read(), "previous\n")
            self.assertNotEqual(os.stat(path).st_ino, os.stat(other).st_ino)
            # A new file: 0666 less the umask.
            new = os.path.join(d, "new.csv")
            old_mask = os.umask(0o027)
            try:
                self.ok("simulate", "--t-end", "0.005", "--out", new)
            finally:
                os.umask(old_mask)
            self.assertEqual(os.stat(new).st_mode & 0o7777, 0o640)

    def test_out_dev_null_works(self):
        for cmd in (["simulate", "--t-end", "0.005"], ["workspace", "--collective-steps", "1", "--directions", "4"]):
            summary = json.loads(self.ok(*cmd, "--out", "/dev/null"))
            self.assertEqual(summary["out"], "/dev/null")
        self.assertTrue(os.path.exists("/dev/null") and not os.path.isfile("/dev/null"))
        # A device written in place reports its failures: /dev/full is always full (exit 4).
        self.fails(4, "simulate", "--t-end", "0.005", "--out", "/dev/full", mentions=["'/dev/full'", "No space left"])

    def test_a_reader_that_stops_early_ends_swash_by_sigpipe(self):
        # docs/cli.md: `swash ... | head -1` ends swash by SIGPIPE (status 141 in the shell) when the reader
        # has gone before the output is written, silently; or exit 0 when the write was done before.
        big = subprocess.run(["bash", "-c", 'set -o pipefail; "$0" simulate --t-end 5 | head -c 10 >/dev/null; '
                              'echo "${PIPESTATUS[0]}"', SWASH], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             timeout=300)
        self.assertIn(big.stdout.decode().strip(), ("141", "0"))
        self.assertEqual(big.stderr.decode(), "", "swash wrote on stderr when its reader stopped")
        # 5001 rows of ~1 kB are far more than a pipe holds: the reader is gone before the write ends.
        self.assertEqual(big.stdout.decode().strip(), "141")

    # ------------------------------------------------------------ --out -
    def test_out_dash_is_stdout(self):
        with tempfile.TemporaryDirectory() as d:
            for cmd in (["simulate", "--t-end", "0.005"],
                        ["compare-mixers", "--collective-steps", "1", "--cyclic-steps", "2", "--directions", "2"],
                        ["workspace", "--collective-steps", "1", "--directions", "4", "--format", "csv"],
                        ["pitch-curve", "--samples", "8"],
                        ["servo-loads", "--collective-steps", "1", "--cyclic-steps", "1", "--directions", "1",
                         "--rpm-steps", "1", "--azimuths", "2", "--moment-steps", "1"],
                        ["simulate", "--t-end", "0.005", "--template", "h4-90"],
                        ["pitch-curve", "--samples", "10", "--template", "h3-90", "--format", "csv"]):
                self.assertEqual(self.ok(*cmd, "--out", "-", cwd=d), self.ok(*cmd, cwd=d), cmd)
            self.assertEqual(os.listdir(d), [], "--out - made a file")

    def test_validate_out_dash_is_the_csv(self):
        code, out, err = run("validate", "--t-end", "0.002", "--out", "-")
        if code == 2 and "without the Simbody reference" in err:
            self.skipTest("built without the Simbody reference")
        self.assertEqual((code, err), (0, ""))
        lines = out.rstrip("\n").split("\n")
        self.assertTrue(lines[0].startswith("t,phi1,phi2,phi3,phi1_ik"), lines[0][:80])
        self.assertEqual(len(lines), 1 + 3)
        code, out, err = run("validate", "--t-end", "0.002", "--out", "-", "--template", "h4-90")
        self.assertEqual((code, err), (0, ""))
        lines = out.rstrip("\n").split("\n")
        self.assertTrue(lines[0].startswith("t,phi1,phi2,phi3,phi4,phi1_ik"), lines[0][:80])
        self.assertTrue(lines[0].endswith(",pose_force_beta"), lines[0][-80:])
        self.assertEqual({len(line.split(",")) for line in lines}, {len(lines[0].split(","))})

    # ------------------------------------------------------------ I/O failures: exit 4
    def test_file_size_limit_is_an_io_failure(self):
        with tempfile.TemporaryDirectory() as d:
            for cmd in (["simulate", "--t-end", "0.5"],
                        ["compare-mixers", "--rows", "--collective-steps", "3", "--cyclic-steps", "3",
                         "--directions", "4"]):
                path = os.path.join(d, "out")
                with open(path, "w") as f:
                    f.write("previous\n")
                # 8 kB: the previous file fits, the new one does not (SIGXFSZ would kill the process)
                err = self.fails(4, *cmd, "--out", path, mentions=["--out", path, "File too large"],
                                 file_size_limit=8192)
                self.assertIn("cannot write", err)
                with open(path) as f:
                    self.assertEqual(f.read(), "previous\n")
                self.assertEqual(temporaries(d), [], "a temporary was left behind")

    def test_full_stdout_is_an_io_failure(self):
        with open("/dev/full", "w") as full:
            code, _, err = run("ik", "--collective", "0.1", "--az0", "0.05", "--az90", "-0.03", stdout=full)
        self.assertEqual(code, 4, err)
        self.assertEqual(err, "swash ik: error: stdout: cannot write: No space left on device\n")

    # ------------------------------------------------------------ progress
    def test_progress_only_with_the_flag(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "long.csv")
            # 25001 samples: long enough that it used to report progress unasked
            self.ok("simulate", "--t-end", "25", "--out", path)
            code, out, err = run("simulate", "--t-end", "25", "--out", path, "--progress")
            self.assertEqual(code, 0, err)
            lines = err.splitlines()
            self.assertEqual(len(lines), 10, err)
            self.assertEqual(lines[0], "swash simulate: 2500 of 25001 samples (10%)")
            self.assertEqual(lines[-1], "swash simulate: 25000 of 25001 samples (100%)")
            self.assertEqual(json.loads(out)["samples"], 25001)
            self.ok("simulate", "--t-end", "0.01", "--quiet")
        # The sweeps: servo-loads (its states, then the breakdown's runs) and workspace (its rays).
        code, out, err = run("servo-loads", "--progress", "--breakdown", "--collective-steps", "3", "--cyclic-steps",
                             "2", "--directions", "4", "--rpm-steps", "2", "--azimuths", "4", "--moment-steps", "1")
        self.assertEqual(code, 0, err)
        lines = err.splitlines()
        states = [line for line in lines if line.endswith("%)") and " states " in line]
        self.assertTrue(1 <= len(states) <= 10, err)
        self.assertEqual(states[-1], "swash servo-loads: 120 of 120 states (100%)")
        self.assertEqual([line for line in lines if "breakdown runs" in line][-1],
                         "swash servo-loads: 7 of 7 breakdown runs (100%)")
        self.assertEqual(len(lines), len(states) + 7, err)
        code, out, err = run("workspace", "--progress", "--collective-steps", "3", "--directions", "10")
        self.assertEqual(code, 0, err)
        lines = err.splitlines()
        self.assertEqual(len(lines), 10, err)  # one per direction: 4 rays each (3 collectives and zero)
        self.assertEqual(lines[0], "swash workspace: 4 of 40 rays (10%)")
        self.assertEqual(lines[-1], "swash workspace: 40 of 40 rays (100%)")
        for cmd in (["servo-loads", "--collective-steps", "1", "--cyclic-steps", "1", "--rpm-steps", "1"],
                    ["workspace", "--collective-steps", "1", "--directions", "4"]):
            self.assertEqual(run(*cmd)[2], "", cmd)  # silent without --progress
            self.assertEqual(run(*cmd, "--progress", "--quiet")[0], 2, cmd)
        code, out, err = run("validate", "--t-end", "0.01", "--progress")
        if not (code == 2 and "without the Simbody reference" in err):
            self.assertEqual(code, 0, err)
            self.assertEqual(err.splitlines()[0], "swash validate: 1 of 11 samples (9%)")
            self.assertEqual(json.loads(out)["samples"], 11)

    def test_progress_of_the_fits(self):
        """stack-fit and correction --progress: stdout byte for byte the same
        as without it, stderr silent without it; each line in the documented
        format (docs/cli.md "Progress"); every stage starts, reports every 10th
        iteration and ends once; the best stage's end line is the report's best
        variant (name, iterations, stop reason, RMS pitch error) and the last
        line's evaluations are the report's; correction's degree lines end at
        the report's degree and bound."""
        line_re = re.compile(r"^swash (stack-fit|correction): stage (\d+) of (\d+) \((.+)\): "
                             r"(start|iteration (\d+) of at most (\d+)|done after (\d+) iterations? \(([^)]+)\)), "
                             r"RMS (\d+\.\d{4}) deg(?:, (\d+) grid evaluations)?$")
        degree_re = re.compile(r"^swash correction: degree (\d+) of at most (\d+): bound (\d+\.\d{4}) deg, "
                               r"(above the target|meets the target) ([0-9.]+) deg$")
        grid = ["--collective-steps", "3", "--cyclic-steps", "3", "--directions", "6"]
        fit = grid + ["--max-iterations", "25"]
        cases = [("stack-fit", ["--template", "h3-120", "--stack", "rotorflight"] + fit, "fit", 6, 25),
                 ("stack-fit", ["--template", "h3-135", "--stack", "ardupilot"] + fit, "fit", None, 25),
                 ("correction", ["--template", "h3-120", "--stack", "px4", "--proof-collective-steps", "3",
                                 "--proof-cyclic-steps", "3", "--proof-directions", "8", "--target-deg", "0.5"] + grid, "linear_fit", 2, 60)]
        for command, args, key, want_stages, most in cases:
            quiet = run(command, *args)
            code, out, err = run(command, *args, "--progress")
            self.assertEqual((quiet[0], quiet[2]), (0, ""), quiet[2])
            self.assertEqual(code, 0, err)
            self.assertEqual(out, quiet[1], command)  # stdout byte for byte
            report = json.loads(out)
            stages, done = {}, []
            lines = err.splitlines()
            if command == "correction":
                # after the fit, one line per degree tried: the last is the map's degree and bound
                degrees = [degree_re.match(line) for line in lines if line.startswith("swash correction: degree ")]
                self.assertTrue(degrees and all(degrees), err)
                self.assertEqual([int(m.group(1)) for m in degrees], list(range(1, report["degree"] + 1)), err)
                self.assertTrue(all(int(m.group(2)) == 8 and m.group(5) == "0.5" for m in degrees), err)
                self.assertEqual([m.group(4) for m in degrees],
                                 ["above the target"] * (len(degrees) - 1) + ["meets the target"], err)
                self.assertAlmostEqual(float(degrees[-1].group(3)), report["bound"] * 180 / math.pi, delta=6e-5)
                self.assertEqual(lines[-len(degrees):], [m.group(0) for m in degrees], err)  # after the fit's
                lines = lines[:-len(degrees)]
            for line in lines:
                m = line_re.match(line)
                self.assertIsNotNone(m, line)
                self.assertEqual(m.group(1), command, line)
                k, n = int(m.group(2)), int(m.group(3))
                stages.setdefault(k, []).append(m)
                self.assertTrue(1 <= k <= n, line)
                if m.group(6):
                    self.assertEqual(int(m.group(6)) % 10, 0, line)
                    self.assertEqual(int(m.group(7)), most, line)
                if m.group(8):
                    done.append(m)
            n = int(done[0].group(3))
            if want_stages:
                self.assertEqual(n, want_stages, err)
            self.assertEqual(sorted(stages), list(range(1, n + 1)), err)  # the stages in order, none missing
            for k, ms in stages.items():
                self.assertEqual(ms[0].group(5), "start", k)
                self.assertTrue(ms[-1].group(8), k)  # ends with its done line
                self.assertEqual(sum(1 for m in ms if m.group(8)), 1, k)
                its = [int(m.group(6)) for m in ms if m.group(6)]
                self.assertEqual(its, sorted(its), k)
                self.assertLessEqual(len(its), int(ms[-1].group(8)) // 10, k)
            self.assertEqual([int(m.group(2)) for m in done], list(range(1, n + 1)), err)
            fit = report[key] if key == "linear_fit" else report["fit"]
            if key == "fit":
                # the best variant is the stage whose end has the lowest cost; the report's numbers are its
                best = [m for m in done if m.group(4) == fit["variant"]]
                self.assertEqual(len(best), 1, (fit["variant"], err))
                self.assertEqual(int(best[0].group(8)), fit["iterations"])
                self.assertEqual(best[0].group(9), fit["stop"])
                self.assertAlmostEqual(float(best[0].group(10)), report["best"]["error_rms"] * 180 / math.pi,
                                       delta=6e-5)  # printed to 1e-4 deg
                self.assertEqual(int(done[-1].group(11)), fit["evaluations"])
            else:
                best = [m for m in done if m.group(4) == fit["variant"]]
                self.assertEqual(len(best), 1, (fit["variant"], err))
                self.assertAlmostEqual(float(best[0].group(10)), fit["error_rms"] * 180 / math.pi, delta=6e-5)
        for cmd in (["stack-fit", "--stack", "px4"], ["correction", "--stack", "px4"]):
            self.assertEqual(run(*cmd, "--progress", "--quiet")[0], 2, cmd)


def main():
    global SWASH
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_output.py PATH/TO/swash\n")
        return 2
    SWASH = os.path.abspath(sys.argv.pop(1))
    no_skip.install()
    prog = unittest.main(argv=sys.argv, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
