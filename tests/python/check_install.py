"""ctest `python.install`: install the build into a scratch prefix and import
the package from there alone (no build tree on the path); the installed swash
draws a --plot with it.

    python3 check_install.py <cmake> <build dir> <site dir relative to the prefix>
"""

import os
import shutil
import subprocess
import sys
import tempfile


def main(cmake, build, site):
    prefix = tempfile.mkdtemp(prefix="swashplate-install-")
    try:
        subprocess.run([cmake, "--install", build, "--prefix", prefix], check=True, capture_output=True)
        pkg = os.path.join(prefix, site, "swashplate")
        for f in ("__init__.py", "__init__.pyi", "_swashplate.pyi", "py.typed", "figures.py", "flight_plots.py",
                  "reference.py"):
            if not os.path.isfile(os.path.join(pkg, f)):
                print(f"not installed: {f}")
                return 1
        code = (
            "import swashplate as sp, os, sys\n"
            "assert sp.__file__.startswith(sys.argv[1]), sp.__file__\n"
            "phi = sp.mix(0.1, 0.05, -0.03)\n"
            "assert abs(sp.blade_pitch(sp.plate_pose(0.1, 0.05, -0.03), 0.0)[0] - 0.05) < 1e-12\n"
            "r = sp.simulate(); assert r['tau'].shape == (2001, 3)\n"
            "print('installed package OK:', sp.__file__, 'reference:', sp.reference_available())\n"
        )
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONPATH"] = os.path.join(prefix, site)
        run = subprocess.run([sys.executable, "-c", code, prefix], env=env, cwd=prefix, capture_output=True, text=True)
        sys.stdout.write(run.stdout)
        sys.stderr.write(run.stderr)
        if run.returncode != 0:
            return run.returncode
        # The installed swash plots with the installed package (found relative to bin/, never the build's).
        swash = os.path.join(prefix, "bin", "swash")
        if os.path.isfile(swash):
            env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SWASHPLATE_PYTHONPATH")}
            png = os.path.join(prefix, "pitch.png")
            run = subprocess.run([swash, "pitch-curve", "--samples", "16", "--plot", png], env=env, cwd=prefix,
                                 capture_output=True, text=True)
            if run.returncode == 2 and "matplotlib" in run.stderr:
                print("installed swash --plot not checked: no matplotlib")
                return 0
            if run.returncode != 0 or not os.path.isfile(png) or os.path.getsize(png) < 10_000:
                print(f"installed swash --plot failed ({run.returncode}): {run.stderr.strip()}")
                return 1
            print(f"installed swash --plot OK: {png} ({os.path.getsize(png)} bytes)")
        return 0
    finally:
        shutil.rmtree(prefix, ignore_errors=True)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    sys.exit(main(*sys.argv[1:]))
