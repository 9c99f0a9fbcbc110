"""The hand-written stubs (_swashplate.pyi, __init__.pyi, _reference.pyi) match
the module exactly: every public function, class, attribute and parameter and
nothing it lacks; each parameter in its place and of its kind (positional or
keyword-only); a default where the module has one (an overload may drop a
keyword-only default to tell its return type apart), with the module's value
when the stub writes one, and None admitted by the annotation when the default
is None; read-only properties as properties, writable ones as attributes.

Why by hand: mypy's stubgen (Debian's python3-mypy) writes `*args, **kwargs`
for most functions of a pybind11 module and reads field docstrings as types
(docs/python.md), so its stubs would say less than these."""

import ast
import inspect
import os
import re
from dataclasses import dataclass

import pytest

import swashplate as sp
from swashplate import _swashplate

PKG = os.path.dirname(sp.__file__)


def stub(name):
    with open(os.path.join(PKG, name)) as f:
        return ast.parse(f.read())


@dataclass
class Param:
    name: str
    keyword_only: bool
    default: str | None  # source text of the default, None when there is none
    annotation: str = ""


# ---------------------------------------------------------------- runtime side

def split_top(text):
    """Split at commas outside brackets and quotes."""
    parts, depth, quote, cur = [], 0, None, ""
    for ch in text:
        if quote:
            cur += ch
            if ch == quote:
                quote = None
            continue
        if ch in "'\"":
            quote = ch
        elif ch in "([{<":
            depth += 1
        elif ch in ")]}>":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
            continue
        cur += ch
    if cur.strip():
        parts.append(cur.strip())
    return parts


def runtime_signatures(f, name=None):
    """The signatures of a pybind11 function or method (one per overload) from
    the lines pybind11 writes at the top of its docstring."""
    name = name or f.__name__
    sigs = []
    for line in (f.__doc__ or "").splitlines():
        m = re.match(rf"^(?:\d+\. )?{re.escape(name)}\((.*)\) -> ", line.strip())
        if not m:
            continue
        params, kw = [], False
        for part in split_top(m.group(1)):
            if part == "*":
                kw = True
                continue
            head, _, default = part.partition(" = ")
            pname, _, annotation = head.partition(":")
            pname = pname.strip()
            if pname == "self":
                continue
            params.append(Param(pname, kw, default or None, annotation.strip()))
        sigs.append(params)
    assert sigs, f"no signature line in the docstring of {name}"
    return sigs


# ---------------------------------------------------------------- stub side

def stub_signature(fn):
    a = fn.args
    pos = a.posonlyargs + a.args
    defaults = [None] * (len(pos) - len(a.defaults)) + list(a.defaults)
    out = [Param(x.arg, False, None if d is None else ast.unparse(d), ast.unparse(x.annotation) if x.annotation else "")
           for x, d in zip(pos, defaults) if x.arg not in ("self", "cls")]
    out += [Param(x.arg, True, None if d is None else ast.unparse(d), ast.unparse(x.annotation) if x.annotation else "")
            for x, d in zip(a.kwonlyargs, a.kw_defaults)]
    assert a.vararg is None and a.kwarg is None, f"{fn.name}: *args/**kwargs in the stub"
    return out


def is_property(fn):
    return any(getattr(d, "id", None) == "property" for d in fn.decorator_list)


def stub_members(tree):
    """{name: ("def", [FunctionDef...]) | ("class", {member: ("attr"|"prop"|"def", [nodes])},
    bases) | ("value"|"alias"|"typeddict", None)}"""
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, ("def", []))[1].append(node)
        elif isinstance(node, ast.ClassDef):
            members = {}
            for b in node.body:
                if isinstance(b, ast.FunctionDef):
                    kind = "prop" if is_property(b) else "def"
                    members.setdefault(b.name, (kind, []))[1].append(b)
                elif isinstance(b, ast.AnnAssign):
                    members[b.target.id] = ("attr", [])
            bases = [getattr(x, "id", "") for x in node.bases]
            typed = "TypedDict" in bases or any(out.get(x, ("",))[0] == "typeddict" for x in bases)
            out[node.name] = ("typeddict", None) if typed else ("class", members)
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = ("value", None)
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                out[t.id] = ("alias", None)
    return out


NONE_ALIASES = {"ModelLike"}  # stub aliases that include None

# Runtime annotations pybind11 writes for C++ scalars and containers (str for
# a std::string such as errors=, which the stubs narrow to Literal[...]): not
# compared with the stub. Every other runtime annotation (numpy.typing.ArrayLike,
# a class, "X | None", the model= union, ...) must be the stub's.
BUILTIN_ANNOTATIONS = {"str", "int", "float", "bool", "dict"}


def stub_aliases(tree):
    """{alias: its source text} of a stub's module-level `Name = ...` aliases."""
    return {n.targets[0].id: ast.unparse(n.value) for n in tree.body
            if isinstance(n, ast.Assign) and len(n.targets) == 1 and isinstance(n.targets[0], ast.Name)}


ALIASES = stub_aliases(stub("_swashplate.pyi"))


def normalised(annotation):
    """An annotation with the module prefixes dropped and the stub aliases
    expanded, so that the runtime's and the stub's text compare."""
    text = re.sub(r"\b(?:swashplate\._swashplate|swashplate|numpy\.typing)\.", "", annotation)
    for _ in range(3):
        text = re.sub(r"\b[A-Za-z_]\w*\b", lambda m: ALIASES.get(m.group(0), m.group(0)), text)
    return re.sub(r"\s+", " ", text).strip()


def check_annotation(what, runtime, stubbed):
    """help() shows a real type (no `object` unless the stub says object) and,
    where it is not a C++ scalar's, the stub's type."""
    assert runtime not in ("object", "handle") or stubbed == "object", f"{what}: `{runtime}` in the module's signature"
    if runtime in BUILTIN_ANNOTATIONS or runtime.startswith("List[") or not runtime:
        return
    assert normalised(runtime) == normalised(stubbed), f"{what}: module `{runtime}`, stub `{stubbed}`"


def check_function(where, runtime, stubs):
    """Every stub overload is one of the runtime signatures, param by param."""
    overloaded = len(stubs) > 1
    matched = set()
    for fn in stubs:
        got = stub_signature(fn)
        shapes = [[(p.name, p.keyword_only) for p in sig] for sig in runtime]
        mine = [(p.name, p.keyword_only) for p in got]
        assert mine in shapes, f"{where}: stub {mine}, module {shapes}"
        sig = runtime[shapes.index(mine)]
        matched.add(shapes.index(mine))
        for s, r in zip(got, sig):
            what = f"{where}({s.name})"
            check_annotation(what, r.annotation, s.annotation)
            if r.default is None:
                assert s.default is None, f"{what}: the module has no default"
                continue
            if s.default is None:
                assert overloaded and s.keyword_only, f"{what}: the module's default {r.default} is missing"
                continue
            if s.default != "...":
                assert ast.literal_eval(s.default) == ast.literal_eval(r.default), \
                    f"{what}: stub default {s.default}, module {r.default}"
            if r.default == "None":
                assert "None" in s.annotation or s.annotation in NONE_ALIASES, f"{what}: annotation without None"
    assert matched == set(range(len(runtime))), f"{where}: an overload of the module is not in the stub"


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def check_class(name, cls, members):
    runtime = public(cls)
    if issubclass(cls, BaseException):  # what the stub's base class declares is not repeated
        runtime = {n for n in runtime if n not in public(cls.__base__)}
    assert runtime == {m for m in members if not m.startswith("_")}, name
    for m, (kind, nodes) in members.items():
        attr = inspect.getattr_static(cls, m, None)
        if isinstance(attr, property) and not m.startswith("__"):
            want = "attr" if attr.fset is not None else "prop"
            assert kind == want, f"{name}.{m}: {'writable' if want == 'attr' else 'read-only'} in the module"
            continue
        if kind != "def" or (m.startswith("__") and m not in ("__init__", "__deepcopy__")):
            continue
        if m == "__init__" and cls.__init__ is object.__init__:
            continue
        check_function(f"{name}.{m}", runtime_signatures(getattr(cls, m), m), nodes)


def check_module(mod, tree):
    members = stub_members(tree)
    stub_only = {n for n, (kind, _) in members.items() if kind in ("typeddict", "alias")}
    assert public(mod) | {"__version__"} >= set(members) - stub_only, "in the stub, not in the module"
    missing = public(mod) - set(members)
    assert not missing, f"not in the stub: {sorted(missing)}"
    for name, (kind, info) in members.items():
        if kind == "def":
            check_function(name, runtime_signatures(getattr(mod, name)), info)
        elif kind == "class":
            check_class(name, getattr(mod, name), info)


def test_compiled_module_stub_is_complete():
    check_module(_swashplate, stub("_swashplate.pyi"))


def test_the_checks_catch_a_wrong_stub():
    """The checker itself fails on each kind of mistake."""
    good = "def servo_angles(pose: ArrayLike, *, model: ModelLike = None, errors: str = 'raise') -> X: ..."
    check_function("servo_angles", runtime_signatures(sp.servo_angles), [ast.parse(good).body[0]])
    for bad in ("def servo_angles(pose, model=None, errors='raise'): ...",          # keyword-only lost
                "def servo_angles(pose, *, errors='raise', model=None): ...",       # order
                "def servo_angles(pose, *, model: ModelLike = None, errors='mask'): ...",  # default value
                "def servo_angles(pose, *, model: Model = None, errors='raise'): ...",     # None not admitted
                "def servo_angles(pose=None, *, model: ModelLike = None, errors='raise'): ...",  # extra default
                "def servo_angles(pose, *, model: ModelLike = None): ...",          # a parameter missing
                "def servo_angles(*args, **kwargs): ...",
                "def servo_angles(pose: ArrayLike | None, *, model: ModelLike = None, errors='raise'): ...",  # type
                "def servo_angles(pose: ArrayLike, *, model: Model | None = None, errors='raise'): ...",     # type
                "def servo_angles(pose: FloatArray, *, model: ModelLike = None, errors='raise'): ..."):      # type
        with pytest.raises(AssertionError):
            check_function("servo_angles", runtime_signatures(sp.servo_angles), [ast.parse(bad).body[0]])
    # a parameter the module shows as `object` (what help() showed for every array before)
    class Untyped:
        __doc__ = "f(pose: object, *, model: object = None) -> object"
    with pytest.raises(AssertionError, match="`object` in the module's signature"):
        check_function("f", runtime_signatures(Untyped, "f"), [ast.parse("def f(pose: ArrayLike, *, model: ModelLike = None): ...").body[0]])
    assert normalised("swashplate._swashplate.Model | numpy.typing.ArrayLike | None") == "Model | ArrayLike | None"
    assert normalised("ModelLike") == normalised(
        "swashplate._swashplate.Model | swashplate._swashplate.Params | str | bytes | os.PathLike[str] | "
        "os.PathLike[bytes] | None")
    with pytest.raises(AssertionError):  # a read-only property written as an attribute
        check_class("Model", sp.Model, {**stub_members(stub("_swashplate.pyi"))["Model"][1], "blades": ("attr", [])})


def test_package_stub_is_complete():
    members = stub_members(stub("__init__.pyi"))
    tree = stub("__init__.pyi")
    imported = {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) and n.module == "_swashplate"
                for a in n.names}
    declared = imported | {n for n, (k, _) in members.items() if k in ("def", "value")} - {"__all__"}
    compiled = stub_members(stub("_swashplate.pyi"))
    stub_only = {n for n in imported if compiled.get(n, ("",))[0] in ("typeddict", "alias")}
    assert set(sp.__all__) == declared - stub_only
    assert set(sp.__all__) == public(_swashplate) - {"PARTS"} | {"PARTS", "CLOSURES", "stack_parts",
                                                                  "reference_available", "radians",
                                                                  "degrees"} | {"__version__"}
    for name in ("stack_parts", "reference_available", "radians", "degrees"):
        params = [p.name for p in stub_signature(members[name][1][0])]
        assert list(inspect.signature(getattr(sp, name)).parameters) == params


def test_namespace_is_the_api():
    """dir(swashplate) shows the API and the package's own modules, no helper
    names (no np, no annotations)."""
    import types

    leaked = {n for n in dir(sp) if not n.startswith("_") and n not in sp.__all__
              and not (isinstance(getattr(sp, n), types.ModuleType)
                       and getattr(sp, n).__name__ == f"swashplate.{n}")}
    assert not leaked, sorted(leaked)
    assert "np" not in dir(sp) and "annotations" not in dir(sp)


def test_reference_stub_is_complete():
    if not sp.reference_available():
        pytest.skip("this build has no Simbody reference")
    from swashplate import _reference

    check_module(_reference, stub("_reference.pyi"))
