"""Run a numbered example in C++ and in Python and check that they print the
same JSON lines: same keys, same strings and booleans, numbers within 1e-12
(absolute, or relative for numbers above 1). Used by ctest (example.*).

    python3 compare.py <C++ executable> <main.py>
"""

import json
import math
import subprocess
import sys

TOL = 1e-12


def no_constants(name):
    raise ValueError(f"not a number: {name}")  # NaN and Infinity are failures


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return [json.loads(line, parse_constant=no_constants) for line in p.stdout.splitlines() if line.strip()]


def same(a, b, where, problems):
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None:
        if a != b:
            problems.append(f"{where}: {a!r} != {b!r}")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if not math.isclose(a, b, rel_tol=TOL, abs_tol=TOL):
            problems.append(f"{where}: {a!r} != {b!r} (difference {abs(a - b):.3g})")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{i}]", problems)
    elif isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        for k in a:
            same(a[k], b[k], f"{where}.{k}", problems)
    else:
        problems.append(f"{where}: {a!r} and {b!r} differ in kind")


def main(cpp, py):
    a = run([cpp])
    b = run([sys.executable, py])
    problems = []
    if len(a) != len(b):
        problems.append(f"{len(a)} lines from C++, {len(b)} from Python")
    for n, (x, y) in enumerate(zip(a, b)):
        same(x, y, f"line {n + 1}", problems)
    for p in problems[:20]:
        print(p)
    if problems:
        print(f"{len(problems)} differences")
        return 1
    print(f"C++ and Python agree on {len(a)} lines (tolerance {TOL})")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
