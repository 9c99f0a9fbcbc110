"""Every status code of the core's one table (include/swashplate/core/errors.def)
round-trips by name and value through each edge: the Python enum
swashplate.Error and the exceptions it becomes, the C API (the SWP_* values of
bindings/c/swashplate.h and swp_status_string, from a tiny C program built
from the table), and the command line's ids (docs/cli.md's table and what
swash prints). Everything is driven from errors.def, so a code added there
and missing at any edge fails here."""

import os
import re
import subprocess

import pytest

import swashplate as sp

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
ERRORS_DEF = os.path.join(ROOT, "include", "swashplate", "core", "errors.def")
C_HEADER = os.path.join(ROOT, "bindings", "c", "swashplate.h")
CLI_DOC = os.path.join(ROOT, "docs", "cli.md")


def c_string(s):
    return bytes(s, "utf-8").decode("unicode_escape")


def table():
    """[(id, C_ID, value, exit_class, name, meaning)] in the order of errors.def."""
    with open(ERRORS_DEF, encoding="utf-8") as f:
        text = re.sub(r"/\*.*?\*/", "", f.read(), flags=re.S)
    rows = re.findall(r'SWASHPLATE_ERROR\(\s*(\w+),\s*(\w+),\s*(\d+),\s*(\w+),\s*"((?:[^"\\]|\\.)*)",\s*'
                      r'"((?:[^"\\]|\\.)*)"\s*\)', text, flags=re.S)
    # every entry was parsed: as many rows as SWASHPLATE_ERROR( calls
    assert len(rows) == text.count("SWASHPLATE_ERROR(") and len(rows) >= 16
    return [(i, c, int(v), cls, c_string(n), c_string(m)) for i, c, v, cls, n, m in rows]


TABLE = table()


def test_the_table_is_dense_and_classed():
    assert [r[2] for r in TABLE] == list(range(len(TABLE)))
    assert {r[3] for r in TABLE} == {"input", "mechanism"}
    assert TABLE[0][:3] == ("none", "OK", 0)


def test_python_enum_is_the_table():
    """Name, value and meaning of every code, and no other member
    (command_off_branch was once missing here)."""
    members = {name: int(e.value) for name, e in sp.Error.__members__.items()}
    assert members == {r[0]: r[2] for r in TABLE}
    entries = sp.Error.__entries  # pybind11's {name: (value, doc)}
    for ident, _, value, _, _, meaning in TABLE:
        e = sp.Error(value)
        assert e.name == ident and int(e) == value and sp.Error.__members__[ident] == e
        assert entries[ident][1] == meaning, ident
    assert "command_off_branch" in sp.Error.__members__ and "mode_lost" in sp.Error.__members__


def test_every_failure_code_becomes_the_exception_of_its_class():
    """A failed Status of each code raises InputError (exit class input: the
    caller's mistake) or KinematicsError (mechanism), carrying the code."""
    for ident, _, value, cls, name, _ in TABLE[1:]:
        e = sp._swashplate._status_exception(sp.Error(value), 2, 1e-3)
        want, other = (sp.InputError, sp.KinematicsError) if cls == "input" else (sp.KinematicsError, sp.InputError)
        assert isinstance(e, want) and not isinstance(e, other), ident
        assert e.code == sp.Error.__members__[ident] and e.index == 2 and e.amount == 1e-3
        assert str(e) and "unknown" not in str(e), ident


def c_defines():
    with open(C_HEADER, encoding="utf-8") as f:
        return {m.group(1): int(m.group(2)) for m in re.finditer(r"^#define (SWP_\w+) (-?\d+)", f.read(), re.M)}


def test_c_header_codes_are_the_table():
    d = c_defines()
    codes = {k: v for k, v in d.items() if k == "SWP_OK" or k.startswith("SWP_E_")}
    assert codes == {"SWP_" + r[1]: r[2] for r in TABLE}
    assert d["SWP_STATUS_COUNT"] == len(TABLE)


def test_c_status_strings_round_trip(tmp_path):
    """A C program made from the table: every SWP_<C_ID> must exist (else it
    does not compile) and swp_status_string must give the table's name."""
    cc, cxx = os.environ.get("SWASHPLATE_C_COMPILER"), os.environ.get("SWASHPLATE_CXX_COMPILER")
    libs = [p for p in os.environ.get("SWASHPLATE_C_LIBS", "").split(":") if p]
    if not (cc and cxx and libs) or not all(os.path.exists(p) for p in libs):
        pytest.skip("the C API libraries are not built (ctest sets SWASHPLATE_C_LIBS)")
    lines = ['#include <stdio.h>', '#include "swashplate.h"', "int main(void) {"]
    for ident, c_id, value, _, _, _ in TABLE:
        lines.append(f'  printf("%d\\t%s\\n", SWP_{c_id}, swp_status_string(SWP_{c_id}));')
    lines += ['  printf("%d\\t%s\\n", SWP_STATUS_COUNT, swp_status_string(SWP_STATUS_COUNT));',
              '  printf("%d\\t%s\\n", -1, swp_status_string(-1));', "  return 0;", "}"]
    src = tmp_path / "codes.c"
    src.write_text("\n".join(lines) + "\n")
    obj, exe = tmp_path / "codes.o", tmp_path / "codes"
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-I", os.path.dirname(C_HEADER), "-c", str(src), "-o",
                    str(obj)], check=True, capture_output=True)
    subprocess.run([cxx, str(obj), *libs, "-o", str(exe)], check=True, capture_output=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines()
    got = [tuple(x.split("\t", 1)) for x in out]
    assert got[:-2] == [(str(r[2]), r[4]) for r in TABLE]
    assert got[-2:] == [(str(len(TABLE)), "unknown status"), ("-1", "unknown status")]


def cli_doc_ids():
    """The rows of docs/cli.md's status-id table: {id: (value, exit)}."""
    with open(CLI_DOC, encoding="utf-8") as f:
        text = f.read()
    start = text.index("**Status ids.**")
    block = text[start:text.index("\n\n", text.index("| id | value | exit | name |", start))]
    rows = re.findall(r"^\| `(\w+)` \| (\d+) \| (\d+) \| (.*) \|$", block, re.M)
    return {i: (int(v), int(x), n) for i, v, x, n in rows}


def cli_id(ident, value):
    return "ok" if value == 0 else ident


def test_cli_doc_lists_every_id_with_its_exit_status():
    exit_of = {"input": 2, "mechanism": 3}
    want = {cli_id(i, v): (v, 0 if v == 0 else exit_of[cls], name) for i, _, v, cls, name, _ in TABLE}
    assert cli_doc_ids() == want


def test_cli_prints_the_table_ids():
    """swash's machine output names statuses by the table's ids: a grid where
    some rows of the linear laws fail (past the rockers) and others succeed."""
    swash = os.environ.get("SWASHPLATE_SWASH")
    if not swash or not os.path.exists(swash):
        pytest.skip("SWASHPLATE_SWASH does not name a built swash (ctest sets it)")
    p = subprocess.run([swash, "compare-mixers", "--collective-max-deg", "40", "--collective-steps", "3",
                        "--cyclic-max-deg", "60", "--cyclic-steps", "3", "--directions", "4", "--format", "csv"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    col = lines[0].split(",").index("status")
    seen = {line.split(",")[col] for line in lines[1:]}
    ids = {cli_id(r[0], r[2]) for r in TABLE}
    assert "ok" in seen and len(seen) >= 2 and seen <= ids, seen
    # a failure exits with its code's class: mechanism 3, input 2
    p = subprocess.run([swash, "ik", "--collective", "0.5", "--az0", "-1.5", "--az90", "0"], capture_output=True,
                       text=True)
    assert p.returncode == 3 and "pitch command unreachable" in p.stderr
