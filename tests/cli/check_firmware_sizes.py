#!/usr/bin/python3
"""The Cortex-M4F cross build (scripts/firmware-build) and the sizes the
documents give for it: docs/flight.md's table (text, data, bss of the `full`
and `mix_only` ELFs, the static library's text, swp_model's size) and README.md's sentence
("17 544 B of text with all of them and 9 604 B for the mixer alone").

Usage: check_firmware_sizes.py SOURCE_DIR BUILD_DIR
Exit status: 0 when the build succeeds (no forbidden symbol) and every
figure is the build's, 1 otherwise. The sizes are this toolchain's
(arm-none-eabi-gcc, newlib-nano, -Os, as docs/flight.md names them)."""

import os
import re
import subprocess
import sys


def spaced(n):
    """17544 -> '17 544', as the documents write bytes."""
    s = str(n)
    groups = []
    while s:
        groups.insert(0, s[-3:])
        s = s[:-3]
    return " ".join(groups)


def main():
    if len(sys.argv) != 3:
        sys.stderr.write("usage: check_firmware_sizes.py SOURCE_DIR BUILD_DIR\n")
        return 2
    source, build = sys.argv[1], sys.argv[2]
    p = subprocess.run([os.path.join(source, "scripts", "firmware-build"), build], capture_output=True, text=True)
    sys.stdout.write(p.stdout)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        return 1
    sizes = {}
    for flavour, text, data, bss in re.findall(
            r"== (\w+): arm-none-eabi-size \S+\n\s*text\s+data\s+bss\s+dec\s+hex\s+filename\n\s*(\d+)\s+(\d+)\s+(\d+)",
            p.stdout):
        sizes[flavour] = (int(text), int(data), int(bss))
    lib = re.search(r"== the library alone.*\n\s*(\d+)\s+\d+\s+\d+", p.stdout)
    failures = []
    if set(sizes) != {"full", "mix_only"} or not lib:
        failures.append("cannot read the sizes from scripts/firmware-build's output")
    else:
        flight = re.sub(r"\s+", " ", open(os.path.join(source, "docs", "flight.md")).read())
        readme = re.sub(r"\s+", " ", open(os.path.join(source, "README.md")).read())
        for flavour, (text, data, bss) in sizes.items():
            row = "| %s | %s | %s |" % (spaced(text), spaced(data), spaced(bss))
            m = re.search(r"\| `%s` \([^|]*\) (\|[^\n|]*\|[^\n|]*\|[^\n|]*\|)" % flavour, flight)
            if not m or m.group(1) != row:
                failures.append("docs/flight.md's %s row is %r, the build's %r" % (flavour, m and m.group(1), row))
        words = re.search(r"#define SWP_MODEL_WORDS (\d+)",
                          open(os.path.join(source, "bindings", "c", "swashplate.h")).read())
        model = spaced(4 * int(words.group(1)))  # float storage[SWP_MODEL_WORDS]
        for phrase in ("caller-owned storage (%s B)" % model, "The model takes %s B of the bss." % model):
            if phrase not in flight:
                failures.append("docs/flight.md does not say %r (swp_model's size)" % phrase)
        phrase = "is %s B of text." % spaced(int(lib.group(1)))
        if phrase not in flight:
            failures.append("docs/flight.md does not say the static library %r" % phrase)
        phrase = "%s B of text with all of them and %s B for the mixer alone" % (
            spaced(sizes["full"][0]), spaced(sizes["mix_only"][0]))
        if phrase not in readme:
            failures.append("README.md does not say %r" % phrase)
    for f in failures:
        print("FAIL " + f)
    print("firmware sizes: %s" % ("as documented" if not failures else "%d differences" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
