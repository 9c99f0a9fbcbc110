"""Every ```python block of docs/python.md runs (in order, one namespace)."""

import os
import re

import pytest

DOC = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "python.md")


def blocks():
    with open(DOC) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


def test_docs_have_python_blocks():
    assert len(blocks()) >= 8


def test_python_blocks_run(capsys, tmp_path, monkeypatch):
    # the blocks write files (fig.savefig("servo_loads.png")): into a scratch
    # directory, not wherever pytest was started (the source tree)
    monkeypatch.chdir(tmp_path)
    ns = {}
    for n, code in enumerate(blocks()):
        try:
            exec(compile(code, f"docs/python.md block {n + 1}", "exec"), ns)
        except Exception as e:  # pragma: no cover - the message names the block
            pytest.fail(f"docs/python.md block {n + 1} failed: {e!r}\n{code}")
