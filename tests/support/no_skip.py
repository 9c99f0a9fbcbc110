"""SWASHPLATE_NO_SKIP=1 (scripts/test sets it; CI installs every dependency)
turns a skipped unittest test into a failure. A skip whose reason starts with
"known case:" (a documented case, docs/testing.md) stays a skip.

The command-line tests (tests/cli/*.py) call install() before unittest.main;
pytest's equivalent is in tests/python/conftest.py."""

import os
import unittest

KNOWN = "known case:"


def enabled():
    return os.environ.get("SWASHPLATE_NO_SKIP") == "1"


def allowed(reason):
    return str(reason).startswith(KNOWN)


def install():
    if not enabled():
        return
    original = unittest.TestCase.skipTest

    def skip_test(self, reason):
        if allowed(reason):
            original(self, reason)
        self.fail("skipped under SWASHPLATE_NO_SKIP=1 (every dependency is expected here): %s" % reason)

    unittest.TestCase.skipTest = skip_test


def python_has(module):
    """Whether the interpreter swash runs its plots with (SWASHPLATE_PYTHON,
    else /usr/bin/python3, the build's) can import `module`: the one reason a
    plot test may skip. Asked of the interpreter itself, never read from a
    failed swash run's message (a failure of swash must fail the test)."""
    import subprocess
    python = os.environ.get("SWASHPLATE_PYTHON") or "/usr/bin/python3"
    try:
        return subprocess.run([python, "-c", "import " + module], capture_output=True, timeout=120).returncode == 0
    except OSError:
        return False
