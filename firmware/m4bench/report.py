#!/usr/bin/env python3
"""Parse the Cortex-M4F bench program's output (m4bench.cpp, run under QEMU
by scripts/bench-m4) into instructions per call, check it against a baseline.

  report.py LOG --flags FLAGS [--size NAME=ELF ...] [--baseline FILE]
            [--check | --update-baseline]

Instructions per call of an operation: the program ran it N1 and N2 times
over the input ring and read the board's timer around each run; with QEMU's
-icount shift=0 one timer tick is `tick_instructions` guest instructions, so
  (ticks(N2) - ticks(N1)) * tick_instructions / (N2 - N1).
The method is verified on every run with a loop of exactly 4 instructions
per iteration (the `calibration` line), which must measure 4.00.

Prints a table, then, as the LAST line of stdout, one JSON object mapping
each operation to instructions per call. Exit status: 0; 1 if the program
failed, its results disagree with the host float core, the calibration is
off, or (--check) an operation regressed by more than the baseline's
tolerance (10 %); 2 on bad arguments or unreadable files.
"""
import argparse
import json
import subprocess
import sys

# The operations reported in the JSON line (the M4 program's names), in order;
# `loop` (the measuring loop alone) is printed but not reported.
REPORTED = [
    "mix_exact", "mix_paper", "servo_angles", "track_pose", "blade_pitch",
    "inverse_dynamics", "linear_mix",
    "plate_pose", "limit", "blade_pitch_paper", "inverse_dynamics_paper", "linear_mix_asin",
    "mix_harmonic", "inverse_torques",
    "mix_exact_h3_120", "mix_harmonic_h3_120", "track_pose_h3_120", "inverse_dynamics_h3_120",
    "inverse_torques_h3_120",
    "mix_exact_h4_90", "mix_harmonic_h4_90", "track_pose_h4_90", "inverse_dynamics_h4_90",
    "inverse_torques_h4_90",
]
REGRESSION = 0.10  # --check: fail when an operation costs more than 110 % of its baseline
CALIBRATION_INSTRUCTIONS = 4.0


def fail(msg, status=1):
    print(f"m4bench: {msg}", file=sys.stderr)
    sys.exit(status)


def parse(log_path):
    try:
        lines = open(log_path, encoding="ascii", errors="replace").read().splitlines()
    except OSError as e:
        fail(f"cannot read {log_path}: {e.strerror}", 2)
    tick = None
    calibration = None
    checks, counts = {}, {}
    done = False
    for line in lines:
        f = line.split()
        if not f:
            continue
        try:
            if f[0] == "tick_instructions" and len(f) == 2:
                tick = int(f[1])
            elif f[0] == "calibration" and len(f) == 6:
                calibration = tuple(int(x) for x in f[2:])
            elif f[0] == "check" and len(f) == 4:
                checks[f[1]] = (int(f[2]), int(f[3]) * 1e-9)
            elif f[0] == "count" and len(f) == 6:
                counts[f[1]] = tuple(int(x) for x in f[2:])
            elif f[0] == "done" and len(f) == 1:
                done = True
        except ValueError:
            fail(f"unreadable line in {log_path}: {line!r}")
    if tick is None or calibration is None or not done:
        tail = "\n".join(lines[-10:])
        fail(f"the M4 program did not finish (no tick/calibration/done line); its last output:\n{tail}")
    return tick, calibration, checks, counts


def per_call(n1, t1, n2, t2, tick):
    return (t2 - t1) * tick / (n2 - n1)


def sizes(specs):
    out = []
    for spec in specs:
        name, _, elf = spec.partition("=")
        r = subprocess.run(["arm-none-eabi-size", elf], capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"arm-none-eabi-size {elf}: {r.stderr.strip()}", 2)
        text, data, bss = (int(x) for x in r.stdout.splitlines()[1].split()[:3])
        out.append((name, text, data, bss))
    return out


def flash_by_origin(map_path):
    """Bytes of code and read-only data (.text*, .rodata*) linked into an ELF,
    by where they come from, from the GNU ld map file."""
    import re
    try:
        lines = open(map_path, errors="replace").read().splitlines()
    except OSError as e:
        fail(f"cannot read {map_path}: {e.strerror}", 2)
    try:
        lines = lines[lines.index("Linker script and memory map"):]
    except ValueError:
        fail(f"{map_path}: not a GNU ld map file", 2)
    entry = re.compile(r"^ (\.\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    totals = {}
    section = None
    for line in lines:
        m = entry.match(line)
        if not m:
            section = line[1:].strip() if line.startswith(" .") and len(line.split()) == 1 else None
            continue
        name = m.group(1) or section
        section = None
        if not name or not (name.startswith(".text") or name.startswith(".rodata")):
            continue
        size, origin = int(m.group(3), 16), m.group(4)
        if "libswashplate_fw.a(" in origin:
            key = "core + C API"
        elif "libm.a(" in origin:
            key = "libm"
        elif "libc" in origin or "libgcc" in origin or "libnosys" in origin:
            key = "libc/libgcc"
        elif "libstdc++" in origin or "libsupc++" in origin:
            key = "libstdc++"
        else:
            key = "program"
        totals[key] = totals.get(key, 0) + size
    return totals


def reachable_code(elf):
    """Per operation, bytes of the functions its measuring loop can reach by
    direct calls and branches (the loop itself, time_op<...>, excluded), from
    the disassembly, as (core + C API, libm + libc): code only (libm's
    read-only tables are not counted), and no indirect calls (the core makes
    none)."""
    import bisect
    import re
    nm = subprocess.run(["arm-none-eabi-nm", "-S", "--defined-only", elf], capture_output=True, text=True)
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", elf], capture_output=True, text=True)
    if nm.returncode != 0 or dis.returncode != 0:
        fail(f"arm-none-eabi-nm/objdump {elf} failed", 2)
    funcs = {}  # start -> (size, name)
    for line in nm.stdout.splitlines():
        f = line.split()
        if len(f) == 4 and f[2] in "tTwW":
            start = int(f[0], 16) & ~1
            size = int(f[1], 16)
            if size and (start not in funcs or funcs[start][0] < size):
                funcs[start] = (size, f[3])
    starts = sorted(funcs)

    def owner(addr):
        i = bisect.bisect_right(starts, addr) - 1
        if i >= 0 and addr < starts[i] + funcs[starts[i]][0]:
            return starts[i]
        return None

    calls = {}
    current = None
    head = re.compile(r"^([0-9a-f]+) <(.+)>:$")
    branch = re.compile(r"^\s*[0-9a-f]+:\s+(?:[0-9a-f]{4} ?){1,2}\s+(?:bl|blx|b|cbz|cbnz|b[a-z]{2})(?:\.[nw])?\s+(?:r\d+, )?([0-9a-f]+) <")
    for line in dis.stdout.splitlines():
        m = head.match(line)
        if m:
            current = owner(int(m.group(1), 16))
            continue
        m = branch.match(line)
        if m and current is not None:
            target = owner(int(m.group(1), 16))
            if target is not None and target != current:
                calls.setdefault(current, set()).add(target)
    out = {}
    root_name = re.compile(r"time_op.*?op\d+([a-z_]+?)ILb0EE")
    for start, (size, name) in funcs.items():
        m = root_name.search(name)
        if not m:
            continue
        seen, todo = set(), [start]
        while todo:
            f = todo.pop()
            for g in calls.get(f, ()):
                if g not in seen and g != start:
                    seen.add(g)
                    todo.append(g)
        core = sum(funcs[g][0] for g in seen if "10swashplate" in funcs[g][1] or funcs[g][1].startswith("swp_"))
        out[m.group(1)] = (core, sum(funcs[g][0] for g in seen) - core)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--flags", required=True, help="the firmware flags the program was built with")
    ap.add_argument("--size", action="append", default=[], metavar="NAME=ELF")
    ap.add_argument("--map", action="append", default=[], metavar="NAME=MAP",
                    help="linker map: code bytes by origin (core + C API, libm, ...)")
    ap.add_argument("--code", default=None, metavar="ELF",
                    help="the bench ELF: code reachable from each operation")
    ap.add_argument("--baseline", default=None)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true")
    mode.add_argument("--update-baseline", action="store_true")
    a = ap.parse_args()
    if (a.check or a.update_baseline) and not a.baseline:
        fail("--check and --update-baseline need --baseline FILE", 2)

    tick, (cn1, ct1, cn2, ct2), checks, counts = parse(a.log)
    status = 0
    calib = per_call(cn1, ct1, cn2, ct2, tick)
    calib_ok = abs(calib - CALIBRATION_INSTRUCTIONS) <= 0.01
    print(f"m4bench: flags {a.flags!r}; method check: a {CALIBRATION_INSTRUCTIONS:.0f}-instruction loop "
          f"measures {calib:.3f} instructions per iteration ({'ok' if calib_ok else 'WRONG'})")
    if not calib_ok:
        status = 1
    for name, text, data, bss in sizes(a.size):
        print(f"m4bench: size {name}: text {text} data {data} bss {bss} (flash {text + data} bytes)")
    for spec in a.map:
        name, _, path = spec.partition("=")
        parts = ", ".join(f"{k} {v}" for k, v in sorted(flash_by_origin(path).items()))
        print(f"m4bench: code of {name} by origin (.text + .rodata, bytes): {parts}")

    code = reachable_code(a.code) if a.code else {}
    result = {}
    print(f"{'operation':24} {'instr/call':>11} {'host check':>24} {'code: core, libm+libc (bytes)':>30}")
    for name, (n1, t1, n2, t2) in counts.items():
        ipc = per_call(n1, t1, n2, t2, tick)
        mism, worst = checks.get(name, (None, None))
        if mism is None:
            verdict = "not checked"
            status = 1
        else:
            verdict = f"{mism} mismatches, {worst:.1e}" if mism else f"agrees ({worst:.1e})"
            if mism:
                status = 1
        reach = "%d, %d" % code[name] if name in code else "-"
        print(f"{name:24} {ipc:11.1f} {verdict:>24} {reach:>30}")
        if name in REPORTED:
            result[name] = round(ipc, 1)
    missing = [n for n in REPORTED if n not in result]
    if missing:
        print(f"m4bench: no count for {', '.join(missing)}", file=sys.stderr)
        status = 1
    print("m4bench: instructions per call = (ticks(N2 calls) - ticks(N1 calls)) x "
          f"{tick} / (N2 - N1), QEMU -icount shift=0; host check: worst |m4 - host| / range "
          "(tolerance 3e-5)")

    if a.update_baseline:
        if status != 0:
            fail("not writing a baseline from a failed run")
        with open(a.baseline, "w") as f:
            json.dump({"flags": a.flags, "regression_tolerance": REGRESSION,
                       "instructions_per_call": result}, f, indent=2)
            f.write("\n")
        print(f"m4bench: baseline written to {a.baseline}")
    elif a.check:
        try:
            base = json.load(open(a.baseline))
            base_ipc = base["instructions_per_call"]
        except (OSError, ValueError, KeyError) as e:
            fail(f"cannot read the baseline {a.baseline}: {e}", 2)
        if base.get("flags") != a.flags:
            print(f"m4bench: the baseline was measured with flags {base.get('flags')!r}, this run with "
                  f"{a.flags!r}")
            status = 1
        tol = float(base.get("regression_tolerance", REGRESSION))
        for name, b in base_ipc.items():
            now = result.get(name)
            if now is None:
                print(f"m4bench: check {name}: not measured (baseline {b})")
                status = 1
                continue
            ratio = now / b if b else float("inf")
            if ratio > 1 + tol:
                verdict = f"REGRESSED by {100 * (ratio - 1):.1f} % (more than {100 * tol:.0f} %)"
                status = 1
            elif ratio < 1 - tol:
                verdict = f"faster by {100 * (1 - ratio):.1f} %: update the baseline (bench/README.md)"
            else:
                verdict = "ok"
            print(f"m4bench: check {name:22} {now:10.1f} vs baseline {b:10.1f}: {verdict}")
        for name in result:
            if name not in base_ipc:
                print(f"m4bench: check {name}: not in the baseline (add it: bench/README.md)")
    print(json.dumps(result))
    sys.exit(status)


if __name__ == "__main__":
    main()
