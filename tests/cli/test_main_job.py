#!/usr/bin/python3
"""scripts/main-job, the README's first command, runs as written.

Usage: test_main_job.py PATH/TO/SOURCE PATH/TO/BUILD

Runs the script itself (SWASHPLATE_MAIN_JOB_NO_BUILD=1: no set-up, no build;
the swash of BUILD) into a scratch directory, then checks what it promises:
exit 0, every `show` line echoed and run, the three CSV files of the paper's
example (2,001 samples, t from 0 to 2 s, the torque columns), and that the
exact and paper closures differ where they must (the blade pitches) while the
no-load run differs from the loaded one in the servo torques.
"""

import csv
import os
import re
import subprocess
import sys
import tempfile


def main():
    source, build = sys.argv[1], os.path.abspath(sys.argv[2])
    script = os.path.join(source, "scripts", "main-job")
    with open(script, encoding="utf-8") as f:
        shown = [line.strip()[len("show "):] for line in f if re.match(r"^\s*show ", line)]
    if len(shown) < 5:
        raise SystemExit("FAIL: scripts/main-job has %d show lines, expected at least 5" % len(shown))
    failures = []
    with tempfile.TemporaryDirectory(prefix="swash-main-job-") as out:
        env = dict(os.environ, SWASHPLATE_MAIN_JOB_NO_BUILD="1", SWASHPLATE_BUILD_DIR=build,
                   SWASHPLATE_OUT=out)
        p = subprocess.run(["bash", script], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=600)
        stdout, stderr = p.stdout.decode(), p.stderr.decode()
        if p.returncode != 0:
            failures.append("main-job exited %d; stderr: %s" % (p.returncode, stderr.strip()[:400]))
        echoed = [line[len("$ swash "):] for line in stdout.splitlines() if line.startswith("$ swash ")]
        if len(echoed) != len(shown):
            failures.append("main-job ran %d of its %d swash commands" % (len(echoed), len(shown)))
        if stderr.strip():
            failures.append("main-job wrote to stderr: %s" % stderr.strip()[:400])
        tables = {}
        for name in ("paper_example_exact.csv", "paper_example_paper.csv", "paper_example_no_load.csv"):
            path = os.path.join(out, name)
            if not os.path.isfile(path):
                failures.append("%s was not written" % name)
                continue
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
            if len(rows) != 2001:
                failures.append("%s has %d samples, expected 2001" % (name, len(rows)))
                continue
            if float(rows[0]["t"]) != 0.0 or abs(float(rows[-1]["t"]) - 2.0) > 1e-12:
                failures.append("%s spans t = %s..%s, expected 0..2" % (name, rows[0]["t"], rows[-1]["t"]))
            for column in ("phi1", "phi2", "phi3", "h", "alpha", "beta", "theta_b1", "theta_b2",
                           "tau1", "tau2", "tau3", "tau_t"):
                if column not in rows[0]:
                    failures.append("%s has no column %s" % (name, column))
            tables[name] = rows
        if len(tables) == 3:
            exact, paper, no_load = (tables["paper_example_%s.csv" % k] for k in ("exact", "paper", "no_load"))
            # The closures share the prescribed servo motion and differ in blade pitch (up to ~0.36 deg).
            dphi = max(abs(float(a["phi1"]) - float(b["phi1"])) for a, b in zip(exact, paper))
            dpitch = max(abs(float(a["theta_b1"]) - float(b["theta_b1"])) for a, b in zip(exact, paper))
            if dphi != 0.0:
                failures.append("the two closures' servo angles differ by %g rad" % dphi)
            if not 0.004 < dpitch < 0.008:
                failures.append("the closures' blade pitches differ by %g rad, expected 0.004-0.008" % dpitch)
            # Without blade moments the servo torques change (Figure 10 against Figure 9).
            dtau = max(abs(float(a["tau1"]) - float(b["tau1"])) for a, b in zip(exact, no_load))
            if dtau < 0.01:
                failures.append("A_m = 0 changed servo 1's torque by only %g N m" % dtau)
    for f in failures:
        print("FAIL:", f)
    print("%d passed, %d failed" % (1 if not failures else 0, 1 if failures else 0))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
