#!/usr/bin/python3
"""Every command line written in README.md and docs/*.md runs (exit 0).

Usage: test_doc_commands.py PATH/TO/SOURCE PATH/TO/BUILD [-v]

test_docs.py compares the ```console blocks byte for byte. This test runs the
rest of the documented command lines:
  - every line of a ```sh block (a line ending in '\\' continues on the
    next; '#' starts a comment, as in the shell);
  - every "$ COMMAND" line of a plain ``` block (an example whose output is
    shortened with "...", so it cannot be compared).
Lines of plain blocks without "$ " are synopses ("swash ik --collective[-deg] X
..."), messages and file contents: not commands. A documented command that a
reader is meant to run therefore belongs in a ```sh block (or a console block).

Each document runs in its own scratch directory, line after line, so that a
later line may read what an earlier one wrote (heli.toml). The directory looks
like the repository to the commands: build -> BUILD, every other top-level
entry of the source tree (examples, tests, scripts, include, ...) -> the
source's, docs/figures an empty directory of its
own (so that a documented figure regeneration writes there, not into the
source); BUILD/tools is first on PATH, so `swash` is this build's, and
`python3` is the interpreter running this test (the build's). Each line
runs in bash with pipefail and must exit 0 within its timeout.

A few lines cannot run inside a test, or would run the test suite itself. They
are listed in ALLOWED below, each with its treatment and reason: "check" runs
a stated replacement that proves what the line relies on, "skip" says why
nothing runs. The list is exact (whole lines, comments removed): a listed line
that no document contains any more is a failure too, so the list cannot rot.

Standard library only.
"""

import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Line (as documented, comment and surrounding spaces removed) -> (treatment, replacement or None, reason).
ALLOWED = {
    "$EDITOR heli.toml": (
        "skip", None,
        "an interactive editor; the lines after it run on the file as written by the line before"),
    "scripts/main-job": (
        "skip", None,
        "ctest cli.main_job runs this very script (SWASHPLATE_MAIN_JOB_NO_BUILD=1) into a scratch directory"),
    "scripts/test": (
        "skip", None,
        "it runs every test, this one included; CI runs it (.ci/run)"),
    "cmake -S . -B build -DPython_EXECUTABLE=/usr/bin/python3": (
        "check", "grep -q '^SWASHPLATE_PYTHON:BOOL=ON' build/CMakeCache.txt && test -d build/python/swashplate",
        "it would reconfigure the build this test runs from; checked: that build has the Python module"),
    "cmake --build build -j2 --target _swashplate": (
        "check", "cmake --build build --target help | grep -w _swashplate >/dev/null",
        "building inside a test races the build that runs it; checked: the target exists"),
    "cmake --build build -j2 --target example_01_mixer": (
        "check", "cmake --build build --target help | grep -w example_01_mixer >/dev/null",
        "building inside a test races the build that runs it; checked: the target exists"),
    "ctest --test-dir build -L python": (
        "check", "ctest --test-dir build -N -L python | grep 'Total Tests: [1-9]' >/dev/null",
        "these are the suite's own tests (ctest runs them); checked: the label selects some"),
    "ctest --test-dir build -L example": (
        "check", "ctest --test-dir build -N -L example | grep 'Total Tests: [1-9]' >/dev/null",
        "these are the suite's own tests (ctest runs them); checked: the label selects some"),
    "PYTHONPATH=build/python python3 -m pytest -q tests/python": (
        "check", "PYTHONPATH=build/python python3 -m pytest -q --collect-only tests/python",
        "ctest's python tests run pytest on these files; checked: pytest collects them without error"),
}

# What of the source tree the scratch directory does not link to: the build
# (linked to BUILD instead), the documents' outputs, and the tree's hidden files.
NOT_LINKED = ("build", "docs", "out")


def strip_comment(line):
    """The line without a trailing shell comment ('#' after a space, outside quotes) and outer spaces."""
    quote = None
    for k, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (k == 0 or line[k - 1] in " \t"):
            return line[:k].strip()
    return line.strip()


def commands(text):
    """(line number, command) of every runnable documented line of a Markdown text."""
    out = []
    lines = text.split("\n")
    fence = None  # the info string of the open block, or None outside one
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("```"):
            fence = line[3:].strip() if fence is None else None
            k += 1
            continue
        if fence in ("sh", "bash", "shell"):
            start, joined = k, line
            while joined.endswith("\\") and k + 1 < len(lines):
                k += 1
                joined = joined[:-1] + " " + lines[k].strip()
            cmd = strip_comment(joined)
            if cmd:
                out.append((start + 1, cmd))
        elif fence == "" and line.startswith("$ "):
            out.append((k + 1, strip_comment(line[2:])))
        k += 1
    return out


def scratch(source, build):
    d = tempfile.mkdtemp(prefix="swash-doc-commands-")
    os.symlink(os.path.abspath(build), os.path.join(d, "build"))
    for name in os.listdir(source):
        if name not in NOT_LINKED and not name.startswith((".", "build")):
            os.symlink(os.path.join(source, name), os.path.join(d, name))
    os.makedirs(os.path.join(d, "docs", "figures"))
    # `python3` is the interpreter the build was configured with (the one running this test).
    os.makedirs(os.path.join(d, ".bin"))
    os.symlink(sys.executable, os.path.join(d, ".bin", "python3"))
    return d


def run(command, cwd, env, timeout=600):
    try:
        p = subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=cwd, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "", ""
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")


def main():
    args = [a for a in sys.argv[1:] if a != "-v"]
    verbose = "-v" in sys.argv[1:]
    if len(args) != 2:
        sys.stderr.write("usage: test_doc_commands.py PATH/TO/SOURCE PATH/TO/BUILD [-v]\n")
        return 2
    source, build = os.path.abspath(args[0]), os.path.abspath(args[1])
    env = dict(os.environ)
    env["PATH"] = os.path.join(build, "tools") + os.pathsep + env.get("PATH", "")
    env.pop("EDITOR", None)
    docs = [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    failures, ran, checked, skipped, used = [], 0, 0, 0, set()
    for doc in docs:
        with open(doc, encoding="utf-8") as f:
            found = commands(f.read())
        if not found:
            continue
        cwd = scratch(source, build)
        try:
            for line_no, cmd in found:
                where = "%s:%d: %s" % (os.path.relpath(doc, source), line_no, cmd)
                treatment, replacement, reason = ALLOWED.get(cmd, ("run", None, ""))
                if cmd in ALLOWED:
                    used.add(cmd)
                if treatment == "skip":
                    skipped += 1
                    print("skip %s\n     (%s)" % (where, reason))
                    continue
                to_run = replacement if treatment == "check" else cmd
                env_here = dict(env, PATH=os.path.join(cwd, ".bin") + os.pathsep + env["PATH"])
                code, out, err = run(to_run, cwd, env_here)
                if treatment == "check":
                    checked += 1
                else:
                    ran += 1
                if code != 0:
                    status = "still running after the timeout (killed)" if code is None else "exit %d" % code
                    failures.append("%s\n     %s%s\n     stderr (or stdout): %s" % (
                        where, status, "" if treatment == "run" else " (checked by: %s)" % to_run,
                        (err.strip() or out.strip())[-600:] or "(empty)"))
                elif verbose:
                    print("ok   %s%s" % (where, "" if treatment == "run" else "\n     (checked by: %s)" % to_run))
        finally:
            shutil.rmtree(cwd, ignore_errors=True)
    for stale in sorted(set(ALLOWED) - used):
        failures.append("ALLOWED lists %r, which no document contains: remove it from the list" % stale)
    for f in failures:
        print("FAIL " + f)
    print("documented command lines: %d run, %d checked by a replacement, %d not run (ALLOWED); %d failed" % (
        ran, checked, skipped, len(failures)))
    if ran == 0:
        print("FAIL no documented command line found")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
