"""ctest `figures`: run `python3 -m swashplate.figures --out <tmp>` and check
that the five figures exist as non-empty PNG and SVG files (10 files)."""

import os
import subprocess
import sys
import tempfile

NAMES = ("fig07_servo_angles", "fig08_blade_pitch", "fig09_servo_torques", "fig10_inertia_gravity",
         "fig11_body_shares")


def main():
    with tempfile.TemporaryDirectory(prefix="swashplate-figures-") as out:
        run = subprocess.run([sys.executable, "-m", "swashplate.figures", "--out", out], capture_output=True,
                             text=True)
        sys.stdout.write(run.stdout)
        sys.stderr.write(run.stderr)
        if run.returncode != 0:
            print(f"figures: exit status {run.returncode}")
            return 1
        problems = []
        for name in NAMES:
            for ext, magic in (("png", b"\x89PNG\r\n\x1a\n"), ("svg", b"<svg")):
                path = os.path.join(out, f"{name}.{ext}")
                if not os.path.isfile(path):
                    problems.append(f"missing: {name}.{ext}")
                    continue
                with open(path, "rb") as f:
                    head = f.read(4096)
                size = os.path.getsize(path)
                if size < 10_000 or magic not in head[: 8 if ext == "png" else 4096]:
                    problems.append(f"not a real {ext.upper()}: {name}.{ext} ({size} bytes)")
                else:
                    print(f"ok {name}.{ext} ({size} bytes)")
        written = sorted(os.listdir(out))
        if len(written) != 10:
            problems.append(f"expected 10 files, found {len(written)}: {written}")
        for p in problems:
            print("figures: " + p)
        return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
