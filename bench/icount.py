#!/usr/bin/python3
"""Instructions per call of each real-time operation, under callgrind.

Usage: icount.py PATH/TO/swashplate_icount [--json FILE] [--ops a,b,...]
                 [--templates table1,h3-120,...]

Each operation runs N1 and N2 times in two callgrind runs; the difference of
the instruction counts divided by N2 - N1 is the cost of one call, free of the
shared set-up. Instruction counts do not depend on machine load (same binary,
inputs and environment give the same count), unlike times.

--templates measures on each named mechanism template (SWASHPLATE_BENCH_TEMPLATE,
bench/icount.cpp) instead of Table 1 alone; the JSON then maps
template -> operation -> {double, float}.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

# operation: (N1, N2) - fewer repetitions for the expensive ones
OPS = {
    "none": (1000, 5000),
    "servo_angles": (1000, 5000),
    "linear_mix": (1000, 5000),
    "linear_mix_asin": (1000, 5000),
    "mix_paper": (1000, 5000),
    "mix_exact": (1000, 5000),
    "mix_harmonic": (200, 1000),
    "blade_pitch_exact": (1000, 5000),
    "blade_pitch_paper": (1000, 5000),
    "track_pose": (1000, 5000),
    "servo_jacobian": (1000, 5000),
    "servo_bias": (1000, 5000),
    "inverse_dynamics_exact": (500, 2500),
    "inverse_dynamics_paper": (500, 2500),
    "inverse_torques": (500, 2500),
    "assembly_modes": (20, 100),
    "paper_example": (1, 3),
}


def count(exe, op, scalar, n, template=None):
    env = dict(os.environ)
    if template:
        env["SWASHPLATE_BENCH_TEMPLATE"] = template
    with tempfile.NamedTemporaryFile(suffix=".cg") as out:
        p = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out.name, exe, op, scalar, str(n)],
                           capture_output=True, text=True, env=env)
        if p.returncode != 0:
            raise SystemExit("icount %s %s %d failed: %s" % (op, scalar, n, p.stderr[-500:]))
        m = re.search(r"refs:\s*([\d,]+)", p.stderr)
        if not m:
            raise SystemExit("no instruction count in callgrind's output for %s" % op)
        return int(m.group(1).replace(",", ""))


def main():
    args = sys.argv[1:]
    if not args:
        sys.stderr.write(__doc__)
        return 2
    exe = args.pop(0)
    out_json = None
    ops = list(OPS)
    templates = None
    while args:
        a = args.pop(0)
        if a == "--json":
            out_json = args.pop(0)
        elif a == "--ops":
            ops = args.pop(0).split(",")
        elif a == "--templates":
            templates = args.pop(0).split(",")
        else:
            raise SystemExit("unknown argument " + a)
    for op in ops:
        if op not in OPS:
            raise SystemExit("unknown operation " + op)

    def measure(template):
        table = {}
        for op in ops:
            n1, n2 = OPS[op]
            row = {}
            for scalar in ("double", "float"):
                c1, c2 = count(exe, op, scalar, n1, template), count(exe, op, scalar, n2, template)
                row[scalar] = (c2 - c1) / (n2 - n1)
            table[op] = row
            prefix = "| %s " % template if template else ""
            print("%s| %s | %.0f | %.0f |" % (prefix, op, row["double"], row["float"]), flush=True)
        return table

    if templates:
        print("| template | operation | double (instr/call) | float (instr/call) |")
        print("|---|---|---:|---:|")
        result = {t: measure(t) for t in templates}
    else:
        print("| operation | double (instr/call) | float (instr/call) |")
        print("|---|---:|---:|")
        result = measure(None)
    if out_json:
        with open(out_json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
