#!/usr/bin/python3
"""The C header of `swash correction`, compiled with the C compiler (C99,
-Wall -Wextra -pedantic -Werror) and checked against the library's exact
mixer (`swash ik`) at random points of the envelope off the proof grid:
every output within the header's stated bound (docs/flight_stacks.md,
"Correction maps").

Usage: test_correction_header.py PATH/TO/swash PATH/TO/cc

The header maps the stack's linear outputs x (arm angles, stack output order)
to the exact arm angles. x for a command is the stack's linear law, which the
JSON report gives as x = M (theta_0, c_0, c_90) + x0 (checked against the
stack's own law by tests/analysis/test_correction_map.cpp).

The firmware's integer arithmetic, compiled in the driver beside the header
(docs/flight_stacks.md, "Correction maps"): the pulse the firmware writes is
ArduPilot's and PX4's cast of a float to uint16_t (truncation: rc_write,
MixingOutput::output_limit_calc_single), Rotorflight's lrintf of the pulse
in timer ticks (nearest; 1 tick = 1 us at its 1 MHz timebase, the coarsest).
Fed the float pulse where the header says it runs, its output so written
stays within the report's bound_at_placement; fed the firmware's integer
pulses instead, within bound_fed_integer_pulses.
"""

import json
import math
import os
import random
import subprocess
import sys
import tempfile

SWASH = None
CC = None

DRIVER = r"""
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include "corr.h"

/* The firmware's cast of a pulse (us) to what it writes. */
static float written(float us)
{
#if NEAREST
    return (float)lrintf(us);   /* Rotorflight: lrintf(pos * resolution), 1 tick per us */
#else
    return (float)(uint16_t)us; /* ArduPilot, PX4: the float's cast to uint16_t */
#endif
}

int main(void)
{
    float x[SWASH_CORRECTION_OUTPUTS], phi[SWASH_CORRECTION_OUTPUTS];
    float in_us[SWASH_CORRECTION_OUTPUTS], out_us[SWASH_CORRECTION_OUTPUTS];
    float int_in[SWASH_CORRECTION_OUTPUTS], int_out[SWASH_CORRECTION_OUTPUTS];
    int j;
    for (;;) {
        for (j = 0; j < SWASH_CORRECTION_OUTPUTS; ++j)
            if (scanf("%f %f", &x[j], &in_us[j]) != 2) return 0;
        swash_correction(x, phi);
        swash_correction_pulses(in_us, out_us);
        for (j = 0; j < SWASH_CORRECTION_OUTPUTS; ++j) int_in[j] = written(in_us[j]);
        swash_correction_pulses(int_in, int_out);
        for (j = 0; j < SWASH_CORRECTION_OUTPUTS; ++j)
            printf("%.9g %.9g %.9g %.9g ", phi[j], out_us[j], written(out_us[j]), written(int_out[j]));
        printf("\n");
    }
}
"""


def run(*args):
    p = subprocess.run([SWASH, *args], capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise AssertionError("swash %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p.stdout


def points(rng, T, A, count):
    """Random (theta_0, c_0, c_90): half inside the cylinder, half on its surface."""
    out = []
    for i in range(count):
        a, t0, psi = A * math.sqrt(rng.random()), rng.uniform(-T, T), rng.uniform(0, 2 * math.pi)
        if i % 2:
            if rng.random() < 0.5:
                a = A
            else:
                t0 = T if rng.random() < 0.5 else -T
        out.append((t0, a * math.cos(psi), a * math.sin(psi)))
    return out


def check_case(template, stack, work, rng, count=40):
    header = os.path.join(work, "corr.h")
    report = json.loads(run("correction", "--template", template, "--stack", stack, "--out", header))
    assert report["out"] == header and "header" not in report
    assert report["meets_target"] is True
    n = report["servo_count"]
    bound = report["bound"]
    assert 0 < bound <= report["target"], report
    M, x0 = report["input_map"]["M"], report["input_map"]["x0"]
    wiring = [int(s) - 1 for s in report["servo_of_output"]]
    cal = report["calibration"]
    T, A = report["envelope"]["collective_max"], report["envelope"]["cyclic_max"]

    with open(os.path.join(work, "driver.c"), "w") as f:
        f.write(DRIVER)
    exe = os.path.join(work, "driver")
    nearest = "1" if stack == "rotorflight" else "0"
    p = subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2", "-I", work,
                        "-DNEAREST=" + nearest, os.path.join(work, "driver.c"), "-o", exe, "-lm"],
                       capture_output=True, text=True)
    assert p.returncode == 0, "the header does not compile:\n" + p.stderr

    qs = points(rng, T, A, count)
    exact, lines = [], []
    for q in qs:
        ik = json.loads(run("ik", "--template", template, "--collective", repr(q[0]), "--az0", repr(q[0] + q[1]),
                            "--az90", repr(q[0] + q[2])))
        exact.append(ik["phi"])
        x = [sum(M[j][d] * q[d] for d in range(3)) + x0[j] for j in range(n)]
        pulse = [cal["center_us"] + x[j] * cal["us_per_rad"] for j in range(n)]
        lines.append(" ".join("%.17g %.17g" % (x[j], pulse[j]) for j in range(n)))
    p = subprocess.run([exe], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    rows = [list(map(float, r.split())) for r in p.stdout.strip().split("\n")]
    assert len(rows) == count
    integer = report["integer_pulses"]
    at_placement, fed_integer = integer["bound_at_placement"], integer["bound_fed_integer_pulses"]
    assert bound < at_placement < fed_integer, integer
    worst = worst_placed = worst_fed = 0.0
    for q, phi, row in zip(qs, exact, rows):
        for j in range(n):
            got, got_us, placed_us, fed_us = row[4 * j:4 * j + 4]
            want = phi[wiring[j]]
            err = abs(got - want)
            worst = max(worst, err)
            assert err <= bound, "%s %s output %d at %r: |%.9g - %.9g| = %.3g > bound %.3g" % (
                template, stack, j, q, got, want, err, bound)
            # The pulse variant: the same map through the calibration (float arithmetic on ~1500 us).
            want_us = cal["center_us"] + got * cal["us_per_rad"]
            assert abs(got_us - want_us) <= 1e-3, (got_us, want_us)
            # The firmware's integer pulses: what it writes, as an arm angle.
            assert placed_us == math.floor(placed_us) and fed_us == math.floor(fed_us), (placed_us, fed_us)
            placed = abs((placed_us - cal["center_us"]) / cal["us_per_rad"] - want)
            fed = abs((fed_us - cal["center_us"]) / cal["us_per_rad"] - want)
            worst_placed, worst_fed = max(worst_placed, placed), max(worst_fed, fed)
            assert placed <= at_placement, "%s %s output %d at %r: written pulse %.0f us is %.3g rad off > %.3g" % (
                template, stack, j, q, placed_us, placed, at_placement)
            assert fed <= fed_integer, "%s %s output %d at %r: fed integer pulses, %.0f us is %.3g rad off > %.3g" % (
                template, stack, j, q, fed_us, fed, fed_integer)
    print("%s %s: degree %d, %d points, worst %.3g rad <= bound %.3g rad (%.4f deg); written as the firmware does: "
          "%.3g <= %.3g rad at its placement, %.3g <= %.3g rad fed integer pulses" % (
              template, stack, report["degree"], count, worst, bound, math.degrees(bound), worst_placed, at_placement,
              worst_fed, fed_integer))
    return worst, bound


def main():
    global SWASH, CC
    if len(sys.argv) != 3:
        sys.stderr.write("usage: test_correction_header.py PATH/TO/swash PATH/TO/cc\n")
        return 2
    SWASH, CC = os.path.abspath(sys.argv[1]), sys.argv[2]
    rng = random.Random(20261215)
    cases = [("table1", "ardupilot"), ("h3-140", "px4"), ("h3-120", "rotorflight"), ("h4-90", "ardupilot")]
    failures = 0
    for template, stack in cases:
        with tempfile.TemporaryDirectory(prefix="swash-corr-") as work:
            try:
                check_case(template, stack, work, rng)
            except AssertionError as e:
                failures += 1
                print("FAIL %s %s: %s" % (template, stack, e))
    print("%d of %d cases passed" % (len(cases) - failures, len(cases)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
