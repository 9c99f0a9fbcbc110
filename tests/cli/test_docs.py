#!/usr/bin/python3
"""The console examples of README.md and docs/*.md are what this swash prints.

Usage: test_docs.py PATH/TO/swash DOC.md|DIR...     (a DIR stands for its *.md)

Every ```console block is a terminal session: a line "$ swash ARGS" is run
by bash, with this swash first on PATH, in a scratch directory (one per
document, so that a later command may read what an earlier one wrote); the
lines after it, up to the next "$ " line or the end of the block, are its
output, stdout and stderr as the terminal shows them. They must match byte
for byte. "$ echo $?" shows the exit status of the command before it. Any
other command in a console block is an error: the examples must stay
checkable.

The numbers are this build's: another compiler or libm may differ in the last
digits (docs/cli.md, "The contract"); regenerate the blocks from the binary,
e.g. with --update, which rewrites each block's outputs in place.
"""

import glob
import os
import subprocess
import sys
import tempfile


def sessions(text):
    """Yield (line index of the command, command, expected output lines) per "$ " line of a console block."""
    lines = text.split("\n")
    in_console, k = False, 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("```"):
            in_console = line.strip() == "```console" and not in_console
            k += 1
            continue
        if in_console and line.startswith("$ "):
            out, j = [], k + 1
            while j < len(lines) and not lines[j].startswith("$ ") and not lines[j].startswith("```"):
                out.append(lines[j])
                j += 1
            yield k, line[2:], out
            k = j
            continue
        k += 1


def run(swash, command, cwd, last_status):
    """(output text, exit status) of one console command, or raise ValueError."""
    if command == "echo $?":
        return "%d\n" % last_status, 0
    if not command.startswith("swash "):
        raise ValueError("not a swash command (only `swash ...` and `echo $?` are checked)")
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(os.path.abspath(swash)) + os.pathsep + env.get("PATH", "")
    p = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, timeout=300)
    return p.stdout.decode("utf-8", "replace"), p.returncode


def check(swash, doc, update):
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    lines = text.split("\n")
    results, replacements = [], []
    with tempfile.TemporaryDirectory(prefix="swash-docs-") as cwd:
        status = 0
        for k, command, expected in sessions(text):
            where = "%s:%d: $ %s" % (doc, k + 1, command)
            try:
                got, status_now = run(swash, command, cwd, status)
            except ValueError as e:
                results.append((where, str(e)))
                continue
            if command != "echo $?":
                status = status_now
            want = "".join(line + "\n" for line in expected)
            replacements.append((k + 1, len(expected), got))
            if got != want:
                results.append((where, "documented:\n%s     swash prints:\n%s" % (indent(want), indent(got))))
            else:
                results.append((where, None))
    if update:
        for start, count, got in reversed(replacements):
            # a command that prints nothing (a redirect) keeps no line for its output
            lines[start:start + count] = got.split("\n")[:-1] if got.endswith("\n") or not got else got.split("\n")
        with open(doc, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
    return results


def indent(text):
    rows = text.split("\n")
    if rows[-1] == "":
        rows.pop()
    return "".join("       | %s%s\n" % (r[:400], "..." if len(r) > 400 else "") for r in rows) or "       | (nothing)\n"


def main():
    args = [a for a in sys.argv[1:] if a != "--update"]
    update = "--update" in sys.argv[1:]
    if len(args) < 2:
        sys.stderr.write("usage: test_docs.py PATH/TO/swash DOC.md|DIR... [--update]\n")
        return 2
    swash, docs = args[0], []
    for a in args[1:]:
        docs += sorted(glob.glob(os.path.join(a, "*.md"))) if os.path.isdir(a) else [a]
    failures, count = 0, 0
    for doc in docs:
        for where, err in check(swash, doc, update):
            count += 1
            print(("FAIL " if err else "ok   ") + where + ("\n     " + err if err else ""))
            failures += 1 if err else 0
    if count == 0:
        print("no console examples found in %s" % " ".join(docs))
        return 1
    print("%d console commands in %d documents: %d passed, %d failed%s" % (
        count, len(docs), count - failures, failures, " (blocks rewritten: --update)" if update else ""))
    return 1 if failures and not update else 0


if __name__ == "__main__":
    sys.exit(main())
