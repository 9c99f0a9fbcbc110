#!/usr/bin/python3
"""The examples of README.md and docs/cli.md still hold.

Usage: test_docs.py PATH/TO/swash DOC.md...

Every ```console block line "$ swash ARGS" is run; the next line is its
documented output. A JSON output must have the same keys in the same order
and the same numbers to 1e-9 (the core's numerics may be refined, the
documented behaviour may not drift); an error line must match exactly, and so
must the exit status when an "$ echo $?" line follows.
"""

import json
import shlex
import subprocess
import sys


def same(doc, got, path=""):
    if isinstance(doc, dict):
        if not isinstance(got, dict) or list(doc) != list(got):
            return "%s: keys %r, swash gives %r" % (path, list(doc), got)
        for k in doc:
            err = same(doc[k], got[k], path + "." + k)
            if err:
                return err
        return None
    if isinstance(doc, list):
        if not isinstance(got, list) or len(doc) != len(got):
            return "%s: %r, swash gives %r" % (path, doc, got)
        for i, (a, b) in enumerate(zip(doc, got)):
            err = same(a, b, "%s[%d]" % (path, i))
            if err:
                return err
        return None
    if isinstance(doc, float) or isinstance(got, float):
        return None if abs(doc - got) <= 1e-9 else "%s: %r, swash gives %r" % (path, doc, got)
    return None if doc == got else "%s: %r, swash gives %r" % (path, doc, got)


def examples(text):
    """(args, documented output line, documented exit status or None)."""
    lines = text.splitlines()
    in_console = False
    for i, line in enumerate(lines):
        if line.startswith("```"):
            in_console = line.strip() == "```console"
            continue
        if in_console and line.startswith("$ swash "):
            status = None
            if i + 3 < len(lines) and lines[i + 2] == "$ echo $?":
                status = int(lines[i + 3])
            yield shlex.split(line[len("$ swash "):]), lines[i + 1], status


def main():
    swash, docs = sys.argv[1], sys.argv[2:]
    failures, count = [], 0
    for doc in docs:
        with open(doc, encoding="utf-8") as f:
            text = f.read()
        for args, expected, status in examples(text):
            count += 1
            p = subprocess.run([swash, *args], capture_output=True, text=True, timeout=60)
            what = "%s: swash %s" % (doc, " ".join(args))
            if expected.startswith("{"):
                err = None if p.returncode == 0 else "exit %d: %s" % (p.returncode, p.stderr.strip())
                err = err or same(json.loads(expected), json.loads(p.stdout))
            else:
                err = None if p.stderr.strip() == expected else "stderr %r, documented %r" % (p.stderr.strip(), expected)
                if not err and status is not None and p.returncode != status:
                    err = "exit %d, documented %d" % (p.returncode, status)
            print(("FAIL " if err else "ok   ") + what + ("\n     " + err if err else ""))
            if err:
                failures.append(what)
    if count == 0:
        print("no examples found in %s" % " ".join(docs))
        return 1
    print("%d passed, %d failed" % (count - len(failures), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
