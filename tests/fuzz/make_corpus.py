#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/).

    tests/fuzz/make_corpus.py [--build build-fuzz]

Needs the fuzz build (scripts/fuzz makes it): the mechanism templates are
read from the library itself (fuzz_params_file prints them as parameter files
with SWASHPLATE_FUZZ_PRINT_TEMPLATES=1), so no number is typed twice. Then
every seed is checked by replaying it through its target with
SWASHPLATE_FUZZ_REPORT=1 (one line per input: the model it decoded, the
main statuses): a seed meant to be a valid mechanism must be one, a file
meant to parse must parse, an error seed must fail with the error it is
written for. Seeds named regression_* are kept as they are (inputs that once
crashed a target), as are the hand-written seeds of fuzz_parse.

The binary seeds use the byte layout of fuzz_util.hpp (Bytes::real,
Bytes::unit, params_from) and of each target's read_inputs(): change them
together.
"""
import argparse
import math
import os
import re
import struct
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"

# ---------------------------------------------------------------- the schema


def read_schema():
    """Keys of core/param_keys.def in file order, with the mass-data flag of io/params_schema.cpp."""
    keys = []
    for line in (ROOT / "include/swashplate/core/param_keys.def").read_text().splitlines():
        m = re.match(r'SWASHPLATE_PARAM_KEY\((\w+), "([^"]*)", "([^"]*)", (\w+), "([^"]*)"', line)
        if m:
            keys.append(dict(id=m[1], table=m[2], name=m[3], kind=m[4], unit=m[5]))
    src = (ROOT / "src/io/params_schema.cpp").read_text()
    body = src[src.index("constexpr bool is_mass_key"):]
    body = body[: body.index("return true")]
    mass = set(re.findall(r"case ParamKey::(\w+):", body))
    for k in keys:
        k["mass"] = k["id"] in mass
        k["size"] = {"number": 1, "vector": 3, "range": 2}.get(k["kind"], 0)
    return keys


SCHEMA = read_schema()
MAX_SERVOS = 4


def numbers(slots):
    """(key, servo slot, component) of every number in file order (fuzz_util.hpp, for_each_number)."""
    for k in SCHEMA:
        if k["size"] == 0:
            continue
        for i in range(slots if k["table"] == "servo" else 1):
            for j in range(k["size"]):
                yield k, i, j


def table_of(d, k, i):
    t = k["table"]
    if t == "":
        return d
    if t == "servo":
        return d["servo"][i]
    if t == "rotor.blade":
        return d["rotor"]["blade"]
    return d[t]


def value(d, k, i, j):
    """A number of a description read by tomllib (0 for a servo slot it does not have)."""
    if k["table"] == "servo" and i >= len(d["servo"]):
        return 0.0
    t = table_of(d, k, i)
    if k["name"] not in t:
        return 0.0
    v = t[k["name"]]
    return float(v[j] if k["size"] > 1 else v)


# ---------------------------------------------------------------- the templates


def read_templates(binary):
    env = dict(os.environ, SWASHPLATE_FUZZ_PRINT_TEMPLATES="1")
    out = subprocess.run([str(binary)], env=env, check=True, capture_output=True, text=True).stdout
    templates = {}
    for part in out.split("##### template ")[1:]:
        name, text = part.split("\n", 1)
        templates[name] = text
    if "table1" not in templates or list(templates)[0] != "table1":
        sys.exit("make_corpus: the templates printed by fuzz_params_file do not start with table1")
    return templates


# ---------------------------------------------------------------- writing parameter files


def fmt(v):
    """A TOML float that reads back as the same double (repr is the shortest round trip)."""
    if isinstance(v, int):
        return str(v)
    s = repr(float(v))
    return s


LENGTH = ("mm", 1e3)
ANGLE = ("deg", 180 / math.pi)
MASS = ("g", 1e3)
INERTIA = ("g mm^2", 1e9)


def with_unit(v, unit):
    name, f = {"m": LENGTH, "rad": ANGLE, "kg": MASS, "kg m^2": INERTIA, "m/s^2": ("m/s^2", 1.0)}[unit]
    return '"%s %s"' % (repr(round(v * f, 12)), name)


def to_toml(d, mass=True, units=None, drop=(), extra=None):
    """A parameter file from a description: `mass` False leaves every mass key out,
    `units` {SI unit: True} writes those keys as strings with a unit, `drop`
    leaves out (table, name) keys, `extra` {table: [lines]} adds lines."""
    units = units or {}
    extra = extra or {}
    lines = []

    def table(name, t, servo=None):
        for k in SCHEMA:
            if k["table"] != name or k["kind"] == "tables":
                continue
            if k["mass"] and not mass:
                continue
            if (name, k["name"]) in drop or (name, k["name"], servo) in drop:
                continue
            v = t[k["name"]]
            if k["kind"] == "choice":
                s = '"%s"' % v
            elif k["kind"] == "count":
                s = str(v)
            elif k["size"] == 1:
                s = with_unit(v, k["unit"]) if units.get(k["unit"]) else fmt(v)
            else:
                items = [with_unit(x, k["unit"]) if units.get(k["unit"]) else fmt(x) for x in v]
                s = "[" + ", ".join(items) + "]"
            lines.append("%s = %s" % (k["name"], s))
        lines.extend(extra.get(name if servo is None else "%s%d" % (name, servo), []))

    table("", d)
    lines.append("")
    lines.append("[plate]")
    table("plate", d["plate"])
    for i, s in enumerate(d["servo"]):
        lines.append("")
        lines.append("[[servo]]")
        table("servo", s, i + 1)
    lines.append("")
    lines.append("[rotor]")
    table("rotor", d["rotor"])
    lines.append("")
    lines.append("[rotor.blade]")
    table("rotor.blade", d["rotor"]["blade"])
    return "\n".join(lines) + "\n"


def inline_plate(d):
    """A file whose [plate] is an inline table at the top level."""
    text = to_toml(d)
    head, rest = text.split("[plate]\n", 1)
    body, tail = rest.split("\n\n", 1)
    return head.rstrip("\n") + "\nplate = { " + ", ".join(body.split("\n")) + " }\n\n" + tail


def replace_key(text, table, name, new, servo=1):
    """`text` with the value of key `name` in `table` (the `servo`-th [[servo]]) replaced by `new`."""
    out, current, count = [], "", 0
    done = False
    for line in text.split("\n"):
        h = re.match(r"^\[\[?([\w.]+)\]\]?", line)
        if h:
            current = h[1]
            if line.startswith("[[servo]]"):
                count += 1
        elif (not done and current == table and (table != "servo" or count == servo)
              and re.match(r"^%s\s*=" % re.escape(name), line)):
            line = "%s = %s" % (name, new) if new is not None else None
            done = True
        if line is not None:
            out.append(line)
    if not done:
        raise SystemExit("make_corpus: no key %s in [%s]" % (name, table))
    return "\n".join(out)


# ---------------------------------------------------------------- binary encoding (fuzz_util.hpp)

SPECIAL = ["0", "-0", "1", "-1", "pi", "pi/2", "-pi/2", "nan", "inf", "-inf", "max", "lowest", "denorm_min",
           "min", "epsilon", "1e-300", "1e300", "2*float_max", "1e-40", "typical", "-typical"]


def real(v):
    """Bytes::real, exactly: selector 0 and the IEEE-754 bits."""
    return bytes([0]) + struct.pack("<d", float(v))


def special(name):
    """Bytes::real from the table of special values."""
    return bytes([1, SPECIAL.index(name)])


def unit(u):
    """Bytes::unit: u in [-1, 1] as a signed 16-bit integer / 32767."""
    return struct.pack("<h", max(-32767, min(32767, round(u * 32767))))


def template_byte(index):
    """fuzz_util.hpp, template_index: Table 1 below 96, template i >= 1 at 96 + i - 1."""
    return bytes([0 if index == 0 else 96 + index - 1])


def model_bytes(names, name, mode, flags=0, guide=0.0, driver=0.0, ring_driver=False, blades=None, us=None,
                desc=None, servo_count=None, blades_raw=None, ring_yaw_raw=None, mass=True):
    """The model selector and the description's bytes (fuzz_util.hpp, params_from)."""
    sel = {0: 0, 1: 5, 2: 7}[mode]
    b = bytes([sel]) + template_byte(names.index(name))
    if mode == 1:
        d = desc
        n = len(d["servo"]) - (1 if (flags & 1) and len(d["servo"]) == 4 else 0)
        b += bytes([flags]) + unit(guide / math.pi) + unit(driver / math.pi)
        b += bytes([1 if ring_driver else 0]) + bytes([0 if blades is None else 128 + (blades - 1)])
        count = sum(1 for _ in numbers(n))
        us = us or [0.0] * count
        b += b"".join(unit(u) for u in us[:count]) + b"".join(unit(0.0) for _ in range(count - len(us)))
    elif mode == 2:
        d = desc
        for k, i, j in numbers(MAX_SERVOS):
            b += real(value(d, k, i, j))
        sc = len(d["servo"]) if servo_count is None else servo_count
        nb = d["rotor"]["blades"] if blades_raw is None else blades_raw
        ry = (1 if d["rotor"]["ring_yaw"] == "driver" else 0) if ring_yaw_raw is None else ring_yaw_raw
        b += struct.pack("<b", sc) + struct.pack("<b", nb) + bytes([ry]) + bytes([1 if mass else 0])
    return b


def kinematics_inputs(x=(0.002, 0.05, -0.03), phi=(0.1, -0.05, 0.08, 0.02), seed=(0.0, 0.0, 0.0), azimuth=0.7,
                      x_dot=(0.01, 0.5, -0.4), azimuth_rate=180.0, cmd=(0.1, 0.05, -0.03),
                      harmonic=(0.1, 0.04, -0.03), level_h=0.001, dphi=(0.01, -0.02, 0.015, 0.005),
                      guess=(0.0, 0.0, 0.0), max_iterations=20, flags=0x01, raw=None):
    """fuzz_kinematics.cpp, read_inputs. `raw` {field: bytes} overrides a field's encoding."""
    raw = raw or {}
    fields = [("x", x), ("phi", phi), ("seed", seed), ("azimuth", (azimuth,)), ("x_dot", x_dot),
              ("azimuth_rate", (azimuth_rate,)), ("cmd", cmd), ("harmonic", harmonic), ("level_h", (level_h,)),
              ("dphi", dphi), ("guess", guess)]
    b = b""
    for name, vals in fields:
        b += raw[name] if name in raw else b"".join(real(v) for v in vals)
    return b + bytes([max_iterations, flags])


def dynamics_inputs(pose=(0.002, 0.05, -0.03), phi=(0.1, -0.05, 0.08, 0.02), phi_dot=(1.0, -2.0, 0.5, 0.3),
                    phi_ddot=(40.0, -20.0, 10.0, 5.0), azimuth=0.7, azimuth_rate=-180.0, azimuth_accel=3.0,
                    loads=(0.3, -0.2, 0.1, 0.05, -0.1, 0.2, 0.0, 0.1), seed_pose=(0.0, 0.0, 0.0),
                    seed_phi=(0.099, -0.049, 0.079, 0.019), guess=(0.0, 0.0, 0.0), flags=0x01, raw=None):
    """fuzz_dynamics.cpp, read_inputs."""
    raw = raw or {}
    fields = [("pose", pose), ("phi", phi), ("phi_dot", phi_dot), ("phi_ddot", phi_ddot), ("azimuth", (azimuth,)),
              ("azimuth_rate", (azimuth_rate,)), ("azimuth_accel", (azimuth_accel,)), ("loads", loads),
              ("seed_pose", seed_pose), ("seed_phi", seed_phi), ("guess", guess)]
    b = b""
    for name, vals in fields:
        b += raw[name] if name in raw else b"".join(real(v) for v in vals)
    return b + bytes([flags])


# ---------------------------------------------------------------- the seeds


def clear(target):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    for f in d.iterdir():
        if not f.name.startswith(("regression_", "known_")) and target != "fuzz_parse":
            f.unlink()
    return d


def kinematic_seeds(names, descs):
    s = {}
    for i, name in enumerate(names):
        # Every template in mode 0 with typical inputs (servo angles from the pose).
        s["template_%s" % name] = model_bytes(names, name, 0) + kinematics_inputs()
        # Perturbed, with random azimuths, a driver ring and another blade count.
        s["perturbed_%s" % name] = model_bytes(
            names, name, 1, flags=0x10, guide=0.3 * (i + 1), driver=-0.7, ring_driver=i % 2 == 0,
            blades=1 + (i * 3) % 8, desc=descs[name],
            us=[((7 * k) % 13 - 6) / 6.0 for k in range(200)]) + kinematics_inputs()
    s["assembly_modes_table1"] = model_bytes(names, "table1", 0) + kinematics_inputs(flags=0xE1)
    s["assembly_modes_h4-90"] = model_bytes(names, "h4-90", 0) + kinematics_inputs(flags=0xE1)
    s["four_servo_binding"] = model_bytes(names, "h4-45", 0) + kinematics_inputs(
        phi=(0.05, 0.06, -0.04, 0.03), flags=0x02, guess=(0.001, 0.01, 0.0))
    s["four_servo_dropped"] = model_bytes(names, "h4-90", 1, flags=0x01, desc=descs["h4-90"]) + kinematics_inputs()
    s["driver_ring_table1"] = model_bytes(names, "table1", 1, ring_driver=True, driver=1.0,
                                          desc=descs["table1"]) + kinematics_inputs()
    s["kinematic_only_h3-135"] = model_bytes(names, "h3-135", 1, flags=0x0E, desc=descs["h3-135"]) + kinematics_inputs()
    s["float_built_h3-90"] = model_bytes(names, "h3-90", 0) + kinematics_inputs(flags=0x05)
    # Arbitrary mode with a template's exact values: valid, one mutation away from every check.
    s["arbitrary_table1"] = model_bytes(names, "table1", 2, desc=descs["table1"]) + kinematics_inputs()
    s["arbitrary_h4-90"] = model_bytes(names, "h4-90", 2, desc=descs["h4-90"]) + kinematics_inputs()
    s["arbitrary_bad_counts"] = model_bytes(names, "table1", 2, desc=descs["table1"], servo_count=5,
                                            blades_raw=9, ring_yaw_raw=7) + kinematics_inputs()
    # Inputs at the edges: specials, arbitrary servo angles, huge values.
    s["specials"] = model_bytes(names, "table1", 0) + kinematics_inputs(raw={
        "x": special("nan") + special("inf") + special("-0"), "azimuth": special("max"),
        "x_dot": special("1e300") * 3, "cmd": special("pi/2") + special("-pi/2") + special("denorm_min")},
        flags=0x00)
    s["raw_servo_angles"] = model_bytes(names, "h3-140", 0) + kinematics_inputs(
        phi=(1.2, -0.9, 2.5, 0.0), seed=(0.01, 0.3, -0.2), flags=0x00, max_iterations=40)
    # Regressions of the old layout, re-encoded: huge servo angles in
    # direct_kinematics (an int overflow), the paper closure with a vertical
    # plate (collective pi/2, float), huge rates in the rotor bias.
    s["regression_dk_huge_servo_angles"] = model_bytes(names, "table1", 0) + kinematics_inputs(
        phi=(1e10, 1e300, 1.7976931348623157e308, 0.0), flags=0x00)
    s["regression_paper_vertical_plate"] = model_bytes(names, "table1", 0) + kinematics_inputs(
        cmd=(math.pi / 2, 0.0, 0.0), harmonic=(math.pi / 2, 0.0, 0.0))
    s["regression_huge_rates"] = model_bytes(names, "table1", 0) + kinematics_inputs(
        x_dot=(1e200, 1e200, 1e200), azimuth_rate=1e200, x=(0.0, 0.0, 0.0))
    return s


def dynamics_seeds(names, descs):
    s = {}
    for i, name in enumerate(names):
        s["template_%s" % name] = model_bytes(names, name, 0) + dynamics_inputs(flags=0x01 | ((i % 4) << 1))
        s["perturbed_%s" % name] = model_bytes(
            names, name, 1, guide=-0.4 * (i + 1), driver=0.9, ring_driver=i % 2 == 1, blades=1 + (i * 5) % 8,
            desc=descs[name], us=[((5 * k) % 11 - 5) / 5.0 for k in range(200)]) + dynamics_inputs(flags=0x03)
    s["tracking_seed_table1"] = model_bytes(names, "table1", 0) + dynamics_inputs(flags=0x03)
    s["tracking_seed_guess_h4-45"] = model_bytes(names, "h4-45", 0) + dynamics_inputs(
        flags=0x07, guess=(0.001, 0.02, -0.01))
    s["tracking_seed_as_read_h3-120"] = model_bytes(names, "h3-120", 0) + dynamics_inputs(
        flags=0x05, seed_pose=(0.0015, 0.04, -0.02))
    s["kinematic_only_table1"] = model_bytes(names, "table1", 1, flags=0x0E, desc=descs["table1"]) + dynamics_inputs()
    s["float_built_h4-90"] = model_bytes(names, "h4-90", 0) + dynamics_inputs(flags=0x09)
    s["arbitrary_table1"] = model_bytes(names, "table1", 2, desc=descs["table1"]) + dynamics_inputs()
    s["arbitrary_no_mass_h3-135"] = model_bytes(names, "h3-135", 2, desc=descs["h3-135"], mass=False) + \
        dynamics_inputs()
    s["rest"] = model_bytes(names, "table1", 0) + dynamics_inputs(
        phi=(0, 0, 0, 0), phi_dot=(0, 0, 0, 0), phi_ddot=(0, 0, 0, 0), azimuth=0, azimuth_rate=0, azimuth_accel=0,
        loads=(0,) * 8, flags=0x00)
    s["specials"] = model_bytes(names, "table1", 0) + dynamics_inputs(raw={
        "phi": special("nan") + special("0") + special("1e-300") + special("0"),
        "loads": special("inf") + special("max") + special("-0") * 6})
    s["regression_huge_rate"] = model_bytes(names, "table1", 0) + dynamics_inputs(
        phi_dot=(0.0, 0.0, 1e200, 0.0), flags=0x00)
    return s


def params_file_seeds(names, texts, descs):
    s = {}
    t1, h490, h3120 = descs["table1"], descs["h4-90"], descs["h3-120"]
    for name in names:
        s["template_%s.toml" % name] = (texts[name], "ok")
        s["nocomments_%s.toml" % name] = (to_toml(descs[name]), "ok")
    s["kinematic_only_table1.toml"] = (to_toml(t1, mass=False), "ok")
    s["kinematic_only_h4-90.toml"] = (to_toml(h490, mass=False), "ok")
    s["units_table1.toml"] = (to_toml(t1, units={"m": 1, "rad": 1, "kg": 1, "kg m^2": 1, "m/s^2": 1}), "ok")
    s["units_h3-120.toml"] = (to_toml(h3120, units={"m": 1, "kg": 1}), "ok")
    s["units_lengths_only_h4-90.toml"] = (to_toml(h490, mass=False, units={"m": 1, "rad": 1}), "ok")
    d = to_toml(t1)
    s["driver_ring_table1.toml"] = (replace_key(replace_key(d, "rotor", "ring_yaw", '"driver"'), "rotor",
                                                "driver_azimuth", "0.5"), "ok")
    s["three_blades_table1.toml"] = (replace_key(d, "rotor", "blades", "3"), "ok")
    s["integers.toml"] = (replace_key(d, "", "gravity", "10"), "ok")
    s["inline_plate_table1.toml"] = (inline_plate(t1), "ok")
    s["utf8_comment_table1.toml"] = (texts["table1"].replace("# ", "# caf\u00e9 \u2014 ", 1), "ok")
    # Errors, one kind each (the message the reader gives is checked).
    s["error_syntax.toml"] = (d.replace("[rotor]", "[rotor", 1), "TOML syntax error")
    s["error_nan.toml"] = (replace_key(d, "servo", "rod", "nan", 2), "finite number")
    s["error_wrong_type.toml"] = (replace_key(d, "servo", "travel", "1.0", 1), "must be an array of 2")
    s["error_unknown_unit.toml"] = (replace_key(d, "servo", "rod", '"60 furlong"', 3), "unknown unit")
    s["error_no_unit.toml"] = (replace_key(d, "plate", "height", '"60"'), "not a number with a unit")
    s["error_typo.toml"] = (d.replace("hub_height", "hub_heigth", 1), "did you mean 'hub_height'")
    s["error_misplaced.toml"] = (d.replace("gravity = 9.81\n", "", 1).replace("[plate]\n", "[plate]\ngravity = 9.81\n", 1),
                                 "top-level key")
    s["error_dotted_quoted.toml"] = (d.replace("[plate]\n", '"plate.height" = 0.06\n[plate]\n', 1), "quoted key")
    s["error_missing_key.toml"] = (replace_key(d, "servo", "rod", None, 2), "missing key 'rod'")
    s["error_missing_table.toml"] = (d.split("[rotor]")[0], "missing table [rotor]")
    s["error_partial_mass.toml"] = (replace_key(to_toml(t1, mass=False), "plate", "height", "0.06\nmass = 0.05"),
                                    "mass data is all or nothing")
    s["error_five_servos.toml"] = (to_toml(dict(h490, servo=h490["servo"] + [h490["servo"][0]])), "3 or 4")
    s["error_two_servos.toml"] = (to_toml(dict(t1, servo=t1["servo"][:2])), "3 or 4")
    s["error_blades.toml"] = (replace_key(d, "rotor", "blades", "9"), "1 to 8")
    s["error_ring_yaw.toml"] = (replace_key(d, "rotor", "ring_yaw", '"relatve"'), "\"relative\" or \"driver\"")
    s["error_unreachable.toml"] = (replace_key(d, "servo", "rod", "0.2", 1), "servo[1].rod")
    s["error_not_unit.toml"] = (replace_key(d, "servo", "axis", "[0.0, 0.0, -2.0]", 2), "servo[2].axis")
    s["error_inertia.toml"] = (replace_key(d, "plate", "inertia", "[1e-05, 1e-05, 3e-05]"), "plate.inertia")
    s["error_servo_not_tables.toml"] = (d.replace("[[servo]]", "[servo]", 1), "")
    s["error_invalid_utf8.toml"] = (d.encode().replace(b"[rotor]", b"# \xff\n[rotor]", 1), "invalid UTF-8")
    return s


def description_seeds(names, descs):
    """fuzz_params_file's description mode: byte 0, a mode byte, params_from's bytes."""
    s = {}
    for i, name in enumerate(names):
        s["description_template_%s" % name] = bytes([0, 0]) + model_bytes(names, name, 0)[1:]
        s["description_perturbed_%s" % name] = bytes([0, 1]) + model_bytes(
            names, name, 1, flags=0x10 if i % 2 else 0x0E, guide=0.2 * i, driver=-0.3, ring_driver=i % 2 == 1,
            blades=1 + i, desc=descs[name], us=[((3 * k) % 7 - 3) / 3.0 for k in range(200)])[1:]
    s["description_arbitrary_table1"] = bytes([0, 2]) + model_bytes(names, "table1", 2, desc=descs["table1"])[1:]
    return s


# ---------------------------------------------------------------- checking the seeds


def report(binary, files):
    """Each seed through its target (one at a time, leak detection off so it runs once): its report line."""
    env = dict(os.environ, SWASHPLATE_FUZZ_REPORT="1", SWASHPLATE_FUZZ_STRICT="0")  # known_* seeds count
    out = {}
    for f in files:
        r = subprocess.run([str(binary), "-detect_leaks=0", str(f)], env=env, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr[-4000:])
            sys.exit("make_corpus: %s failed on %s" % (binary.name, f))
        lines = [l for l in r.stdout.splitlines() if l.startswith(binary.name + ":")]
        if len(lines) != 1:
            sys.exit("make_corpus: %s reported %d lines for %s" % (binary.name, len(lines), f))
        out[f.name] = lines[0]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=str(ROOT / "build-fuzz"), help="the fuzz build directory (scripts/fuzz)")
    a = ap.parse_args()
    bins = Path(a.build) / "tests" / "fuzz"
    for t in ("fuzz_params_file", "fuzz_kinematics", "fuzz_dynamics"):
        if not (bins / t).exists():
            sys.exit("make_corpus: no %s; build the fuzz targets first (e.g. scripts/fuzz 1)" % (bins / t))
    texts = read_templates(bins / "fuzz_params_file")
    names = list(texts)
    descs = {n: tomllib.loads(t) for n, t in texts.items()}

    written = {}
    for target, seeds in (("fuzz_kinematics", kinematic_seeds(names, descs)),
                          ("fuzz_dynamics", dynamics_seeds(names, descs))):
        d = clear(target)
        for name, data in seeds.items():
            (d / name).write_bytes(data)
        written[target] = [d / n for n in seeds]
    d = clear("fuzz_params_file")
    files = params_file_seeds(names, texts, descs)
    for name, (text, _) in files.items():
        (d / name).write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    descriptions = description_seeds(names, descs)
    for name, data in descriptions.items():
        (d / name).write_bytes(data)

    # Check: valid models where meant, parses and errors as written; the kept
    # seeds (regression_*, known_*) still run.
    bad = []
    for target in ("fuzz_kinematics", "fuzz_dynamics"):
        for name, line in report(bins / target, sorted((CORPUS / target).iterdir())).items():
            if not name.startswith("arbitrary_bad") and " valid 1" not in line:
                bad.append("%s/%s: %s" % (target, name, line))
            if name.startswith("template_") and target == "fuzz_kinematics" and " mix none dk none" not in line:
                bad.append("%s/%s: %s" % (target, name, line))
            print("%-16s %-34s %s" % (target, name, line.split(": ", 1)[1]))
    pf = sorted(d.iterdir())
    for name, line in report(bins / "fuzz_params_file", pf).items():
        print("%-16s %-34s %s" % ("fuzz_params_file", name, line.split(": ", 1)[1][:110]))
        if name in files:
            want = files[name][1]
            got = line.split(": ", 1)[1]
            if want == "ok" and got != "ok":
                bad.append("%s: %s" % (name, got))
            if want != "ok" and (got == "ok" or want not in got):
                bad.append("%s: expected an error with '%s', got: %s" % (name, want, got))
        elif name.startswith("description_") and "valid 1" not in line:
            bad.append("%s: %s" % (name, line))
    if bad:
        sys.exit("make_corpus: seeds that are not what they claim:\n  " + "\n  ".join(bad))
    print("make_corpus: %d seeds written (%d binary, %d for fuzz_params_file), every seed under %s checked"
          % (sum(len(v) for v in written.values()) + len(files) + len(descriptions),
             sum(len(v) for v in written.values()), len(files) + len(descriptions), CORPUS.relative_to(ROOT)))


if __name__ == "__main__":
    main()
