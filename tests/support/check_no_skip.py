#!/usr/bin/python3
"""ctest `build.no_skip`: the GoogleTest listener of no_skip.cpp on a binary
that really skips (no_skip_probe.cpp). Under SWASHPLATE_NO_SKIP=1 a plain
GTEST_SKIP makes the binary exit with status 1 and name the skip; a skip whose
message starts with "known case:" stays a skip (status 0); without the switch
every skip is a skip.

Usage: check_no_skip.py PATH/TO/no_skip_probe
"""

import os
import subprocess
import sys


def run(probe, test, switch):
    env = dict(os.environ)
    env["SWASHPLATE_NO_SKIP"] = switch
    p = subprocess.run([probe, "--gtest_filter=" + test], capture_output=True, text=True, env=env, timeout=60)
    return p.returncode, p.stdout + p.stderr


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: check_no_skip.py PATH/TO/no_skip_probe\n")
        return 2
    probe = sys.argv[1]
    problems = []
    cases = [("Probe.PlainSkip", "1", 1, "SWASHPLATE_NO_SKIP=1: Probe.PlainSkip was skipped (the probe skips)"),
             ("Probe.KnownCase", "1", 0, None),
             ("Probe.Runs", "1", 0, None),
             ("Probe.*", "0", 0, None),
             ("Probe.PlainSkip", "0", 0, None)]
    for test, switch, want, says in cases:
        code, out = run(probe, test, switch)
        ok = code == want and (says is None or says in out)
        print("%s %s with SWASHPLATE_NO_SKIP=%s: exit %d (want %d)" % ("ok" if ok else "FAIL", test, switch, code, want))
        if not ok:
            problems.append(out)
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
