#!/usr/bin/python3
"""What this build left out of the tests, as ctest test build.left_out.

Usage: left_out.py [WHAT=WHY ...]   (tests/CMakeLists.txt and CMakeLists.txt
collect the list: MuJoCo, Simbody, the Python module, the Cortex-M4F
toolchain, swash).

Nothing left out: exit 0. Something left out: it is named on stdout and the
exit status is 77, which ctest reports as "Skipped" (visible, not silent);
with SWASHPLATE_NO_SKIP=1 (scripts/test sets it; CI installs every
dependency) the exit status is 1, a failure."""

import os
import sys


def main():
    left = [a for a in sys.argv[1:] if a]
    if not left:
        print("build.left_out: every optional test is built")
        return 0
    for a in left:
        what, _, why = a.partition("=")
        print("build.left_out: %s left out (%s)" % (what, why))
    if os.environ.get("SWASHPLATE_NO_SKIP") == "1":
        print("build.left_out: SWASHPLATE_NO_SKIP=1: a test left out is a failure")
        return 1
    return 77


if __name__ == "__main__":
    sys.exit(main())
