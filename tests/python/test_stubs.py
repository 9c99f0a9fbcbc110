"""The hand-written stubs (_swashplate.pyi, __init__.pyi, _reference.pyi)
name every public function, class, attribute and parameter of the module,
and nothing it lacks."""

import ast
import inspect
import os
import re

import pytest

import swashplate as sp
from swashplate import _swashplate

PKG = os.path.dirname(sp.__file__)


def stub(name):
    with open(os.path.join(PKG, name)) as f:
        return ast.parse(f.read())


def _params(fn):
    a = fn.args
    return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg != "self"]


def stub_members(tree):
    """{name: ("def", [params...]) | ("class", {member: params or None}) | ("value", None)}"""
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            prev = out.get(node.name, ("def", []))[1]
            out[node.name] = ("def", prev + [p for p in _params(node) if p not in prev])
        elif isinstance(node, ast.ClassDef):
            members = {}
            for b in node.body:
                if isinstance(b, ast.FunctionDef):
                    prev = members.get(b.name) or []
                    members[b.name] = prev + [p for p in _params(b) if p not in prev]
                elif isinstance(b, ast.AnnAssign):
                    members[b.target.id] = None
            bases = [getattr(x, "id", "") for x in node.bases]
            out[node.name] = ("typeddict" if "TypedDict" in bases or any(
                out.get(x, ("",))[0] == "typeddict" for x in bases) else "class", members)
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = ("value", None)
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                out[t.id] = ("alias", None)
    return out


def runtime_params(f):
    """Parameter names of a pybind11 function from its signature line(s)."""
    names = []
    for line in (f.__doc__ or "").splitlines():
        m = re.match(rf"^(?:\d+\. )?{f.__name__}\((.*)\) ->", line.strip())
        if not m:
            continue
        for part in re.split(r",\s*(?![^\[\(]*[\]\)])", m.group(1)):
            p = part.split(":")[0].split("=")[0].strip()
            if p and p not in ("*", "self") and p not in names:
                names.append(p)
    return names


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def check_module(mod, tree):
    members = stub_members(tree)
    stub_only = {n for n, (kind, _) in members.items() if kind in ("typeddict", "alias")}
    assert public(mod) | {"__version__"} >= set(members) - stub_only, "in the stub, not in the module"
    missing = public(mod) - set(members)
    assert not missing, f"not in the stub: {sorted(missing)}"
    for name, (kind, info) in members.items():
        if kind == "def":
            assert runtime_params(getattr(mod, name)) == info, name
        elif kind == "class":
            cls = getattr(mod, name)
            runtime = public(cls)
            if issubclass(cls, BaseException):
                runtime = {n for n in runtime if n not in public(ValueError)}
            assert runtime == {m for m in info if not m.startswith("_")}, name
            for m, params in info.items():
                if params is None or m.startswith("__") and m != "__init__":
                    continue
                attr = getattr(cls, m)
                if isinstance(attr, property) or not callable(attr):
                    continue
                if m == "__init__" and cls.__init__ is object.__init__:
                    continue
                got = runtime_params(attr) if m != "__init__" else runtime_params_init(cls)
                assert got == params, f"{name}.{m}: runtime {got}, stub {params}"


def runtime_params_init(cls):
    names = []
    for line in (cls.__init__.__doc__ or "").splitlines():
        m = re.match(r"^(?:\d+\. )?__init__\((.*)\) ->", line.strip())
        if m:
            for part in m.group(1).split(","):
                p = part.split(":")[0].split("=")[0].strip()
                if p and p not in ("self", "*") and p not in names:
                    names.append(p)
    return names


def test_compiled_module_stub_is_complete():
    check_module(_swashplate, stub("_swashplate.pyi"))


def test_package_stub_is_complete():
    members = stub_members(stub("__init__.pyi"))
    tree = stub("__init__.pyi")
    imported = {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) and n.module == "_swashplate"
                for a in n.names}
    declared = imported | {n for n, (k, _) in members.items() if k in ("def", "value")} - {"__all__"}
    stub_only = {"AssemblyModesResult", "DynamicsResult", "Motion", "ScenarioSample", "SimulationResult", "Torques",
                 "VariantName"}
    assert set(sp.__all__) == declared - stub_only
    for name in ("stack_parts", "reference_available"):
        assert list(inspect.signature(getattr(sp, name)).parameters) == members[name][1]


def test_reference_stub_is_complete():
    if not sp.reference_available():
        pytest.skip("this build has no Simbody reference")
    from swashplate import _reference

    check_module(_reference, stub("_reference.pyi"))
