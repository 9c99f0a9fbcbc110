#!/usr/bin/python3
"""Bad input for every swash subcommand, table-driven (docs/cli.md, "Robustness").

Usage: test_bad_input.py PATH/TO/swash [-v]

Every case runs swash once and checks:
  - the exit status: 2 (usage: the request is not valid) or 3 (the mechanism
    cannot do it), never a signal (a crash, a sanitizer abort) nor 0/1;
  - stdout is empty (no partial result);
  - stderr is exactly one line, "swash <command>: error: <message>", and the
    message contains every expected mention (the option, the file:line, the
    key, which rod or loop and by how much).
Cases per command: malformed, missing, non-finite and out-of-range numbers;
angles beyond their range (degrees typed as radians) and both twins of an
angle; commands the mechanism cannot reach; singular states; scenario
arguments that make no sense; bad parameter files (--params) of every kind,
FIFOs and devices included (refused at once, never waited on);
contradictory options; unwritable --out; an --out beyond the file-size limit
(exit 4, the I/O status).
A command that swash lists but this table does not know (one added later) is
still checked for the common options: --params in its --help and every bad
parameter file refused the same way when it needs no other option.

Prints the number of cases per command and in total, then "N passed, M failed".
Standard library only.
"""

import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile

SWASH = None
VERBOSE = False

# A valid invocation of each command (its required options), to which one bad
# thing at a time is done. simulate/validate are kept short.
VALID = {
    "ik": ["--collective", "0.1", "--az0", "0.05", "--az90", "-0.03"],
    "servo": ["--h", "0.002", "--alpha", "0.05", "--beta", "-0.1"],
    "fk": ["--phi", "0.1,-0.2,0.05"],
    "id": ["--q", "0.1,-0.05,0.2,0.3", "--qd", "1,2,-1,15.7", "--qdd", "10,-5,3,0.5"],
    "simulate": ["--t-end", "0.005"],
    "validate": ["--t-end", "0.005"],
    "params": ["--show"],
}

MALFORMED = ["abc", "", "0.1x", "1..2", "0x10", "1e", " 0.1", "0.1 ", "1,5", "+-1", "--", "0.1\n", "\x1b[31m1"]
NON_FINITE = ["nan", "-nan", "NaN", "inf", "-inf", "infinity"]
BEYOND_DOUBLE = ["1e999", "-1e400", "1e-400"]
LIST_ITEMS_BAD = ["a", "nan", "1e999", ""]

# The mass-data keys of a parameter file (docs/params.md): without all of them
# the description is kinematic only.
MASS_KEYS = re.compile(r"^(gravity|mass|inertia|com|rod_mass|ring_mass|ring_inertia|link_mass|grip_mass|grip_com|"
                       r"grip_inertia|blade_mass|blade_com|blade_inertia) =")

# The singular state of rocker 1..3 in pure heave: the rod is tangent to the
# rocker circle (|C - B| . dC/dphi = 0) at this angle, to the last bit.
PHI_TANGENT = "1.2722641256100202"


WORKDIR = None  # every run happens here (a command may write files into its cwd)


def run(args, timeout=120, file_size_limit=None):
    """(exit status, stdout, stderr); status None when the run had to be killed after `timeout` s."""
    limit = None
    if file_size_limit is not None:
        def limit():
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_size_limit, file_size_limit))
    try:
        p = subprocess.run([SWASH, *args], capture_output=True, timeout=timeout, cwd=WORKDIR, preexec_fn=limit)
    except subprocess.TimeoutExpired:
        return None, "", ""
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")


class Case:
    def __init__(self, command, args, code, mentions=(), what="", needs_reference=False, timeout=120,
                 file_size_limit=None):
        self.command, self.args, self.code = command, list(args), code
        self.mentions, self.what = list(mentions), what
        self.needs_reference = needs_reference
        self.timeout, self.file_size_limit = timeout, file_size_limit


def replace_value(args, option, value):
    """args with option's value replaced (as --opt=value, so any value is one token)."""
    out, k = [], 0
    while k < len(args):
        if args[k] == option:
            out.append("%s=%s" % (option, value))
            k += 2
        else:
            out.append(args[k])
            k += 1
    if not any(a.startswith(option + "=") for a in out):
        out.append("%s=%s" % (option, value))
    return out


def without(args, option):
    out, k = [], 0
    while k < len(args):
        if args[k] == option:
            k += 2
        else:
            out.append(args[k])
            k += 1
    return out


# ------------------------------------------------------------------ parameter files
def template():
    code, out, err = run(["params", "--default"])
    assert code == 0 and err == "", "swash params --default failed: %r" % err
    return out


def line_of(text, regex):
    for k, line in enumerate(text.split("\n"), 1):
        if re.search(regex, line):
            return k
    raise AssertionError("no line matches %r in the template" % regex)


def edit(text, regex, replacement):
    new, n = re.subn(regex, replacement, text, count=1, flags=re.M)
    assert n == 1, "template edit %r matched nothing" % regex
    return new


def param_files(tmp):
    """(name, path, mentions, what) for every kind of bad parameter file."""
    t = template()
    files = []

    def add(name, text, mentions, what):
        path = os.path.join(tmp, name + ".toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        files.append((name, path, [path + ":"] + mentions, what))

    servo = t.split("[[servo]]")  # the text before the first servo table, then one piece per servo
    ln = line_of(t, r"^height = ")
    add("syntax", edit(t, r"^height = 0\.06", "height = 0.06.1"), [":%d:" % ln, "TOML syntax error"],
        "TOML syntax error")
    add("unterminated_table", edit(t, r"^\[rotor\.blade\]", "[rotor.blade"), ["TOML syntax error"],
        "unterminated table header")
    ln = line_of(t, r"^hub_height = ")
    add("unknown_key", edit(t, r"^hub_height =", "hub_hieght ="),
        [":%d:1:" % ln, "rotor.hub_hieght", "unknown key", "did you mean 'hub_height'"], "unknown key (a typo)")
    add("unknown_table", edit(t, r"^\[rotor\]", "[rotr]"), ["rotr", "unknown table"], "unknown table")
    # A misspelt key comes before the "missing key" it causes (which is reported at its table, above it).
    ln = line_of(t, r"^rod = ")
    add("transposed_key", edit(t, r"^rod =", "rdo ="), [":%d:1:" % ln, "servo[1].rdo", "did you mean 'rod'?"],
        "a key with two letters swapped ('rdo')")
    add("far_misspelt_key", edit(t, r"^rod =", "rrdoo ="), [":%d:1:" % ln, "unknown key 'rrdoo'"],
        "a key too far from any to suggest, before the missing key it causes")
    add("number_beyond_double", edit(t, r"^rod = 0\.06", 'rod = "1e400 mm"'),
        [":%d:7:" % ln, "servo[1].rod", "'1e400 mm': the number is out of the range of a double"],
        "a unit string whose number is beyond a double")
    ln = line_of(t, r"^\[rotor\.blade\]")
    add("missing_key", edit(t, r"^link = 0\.06.*\n", ""), [":%d:1:" % ln, "rotor.blade.link", "missing key"],
        "missing key")
    add("missing_table", t[:t.index("[rotor.blade]")], ["rotor.blade", "missing table"], "missing table")
    add("two_servos", "[[servo]]".join(servo[:3]) + servo[3][servo[3].index("\n# The rotating"):],
        ["servo", "3 or 4 [[servo]] tables, got 2"], "two servo tables")
    add("five_servos", t.replace("\n# The rotating", ("\n[[servo]]" + servo[3].split("\n\n")[0]) * 2 +
                                 "\n# The rotating", 1), ["servo", "got 5"], "five servo tables")
    add("empty", "", ["plate", "missing"], "empty file (every key missing)")
    ln = line_of(t, r"^rod = ")
    add("wrong_type", edit(t, r"^rod = 0\.06", "rod = true"), [":%d:7:" % ln, "servo[1].rod", "must be a number"],
        "a boolean where a number belongs")
    add("unknown_unit", edit(t, r"^rod = 0\.06", 'rod = "60 furlongs"'), [":%d:7:" % ln, "unknown unit 'furlongs'"],
        "a length with an unknown unit")
    ln = line_of(t, r"^rod_mass = ")
    add("nan_value", edit(t, r"^rod_mass = 0\.0", "rod_mass = nan"), [":%d:" % ln, "servo[1].rod_mass", "finite"],
        "non-finite value")
    ln = line_of(t, r"^rod = ")
    add("negative_length", edit(t, r"^rod = 0\.06", "rod = -0.06"), [":%d:" % ln, "servo[1].rod", "positive"],
        "negative length")
    ln = line_of(t, r"^mass = 0\.001702 ")
    add("negative_mass", edit(t, r"^mass = 0\.001702 ", "mass = -0.001 "), [":%d:" % ln, "servo[2].mass", "negative"],
        "negative mass")
    ln = line_of(t, r"^grip_inertia = ")
    add("impossible_inertia", edit(t, r"^grip_inertia = \[2\.3282e-05, 2\.678e-05, 6\.316e-06\]",
                                   "grip_inertia = [2.3282e-05, 2.678e-05, 6.316e-05]"),
        [":%d:" % ln, "rotor.blade.grip_inertia", "triangle inequality"], "inertia breaking the triangle inequality")
    add("inertia_count", edit(t, r"^ring_inertia = \[9\.462e-06, 1\.9117e-05, 9\.793e-06\]",
                              "ring_inertia = [9.462e-06, 1.9117e-05]"),
        ["rotor.ring_inertia", "3 numbers"], "inertia with 2 elements")
    ln = line_of(t, r"^rod = ")
    add("not_closing", edit(t, r"^rod = 0\.06", "rod = 0.2"), [":%d:1:" % ln, "servo[1].rod", "too long by 110 mm"],
        "the design pose does not close (pushrod)")
    ln = line_of(t, r"^link = ")
    add("not_closing_upper", edit(t, r"^link = 0\.06", "link = 0.2"),
        [":%d:" % ln, "rotor.blade.link", "too long by"], "the design pose does not close (pitch link)")
    add("servo_travel", edit(t, r"^travel = \[-1\.0471975511965976, 1\.0471975511965976\]", "travel = [0.1, 1.0]"),
        ["servo[1].travel", "strictly inside"], "servo travel without the reference angle")
    # Angles in the wrong unit: the range table (degrees written as radians are refused, not wrapped).
    ln = line_of(t, r"^guide_azimuth = ")
    add("guide_azimuth_180", edit(t, r"^guide_azimuth = .*$", "guide_azimuth = 180"),
        [":%d:17:" % ln, "plate.guide_azimuth", "180 rad is beyond +-360 deg", "did you mean degrees? write \"180 deg\""],
        "guide_azimuth = 180 (degrees written as radians)")
    add("guide_azimuth_400_deg", edit(t, r"^guide_azimuth = .*$", 'guide_azimuth = "400 deg"'),
        [":%d:17:" % ln, "plate.guide_azimuth", "400 deg is beyond +-360 deg", "the range of an azimuth"],
        "guide_azimuth = \"400 deg\"")
    ln = line_of(t, r"^travel = ")
    add("travel_50", edit(t, r"^travel = \[[^\]]*\]", "travel = [-50, 50]"),
        [":%d:11:" % ln, "servo[1].travel", "[0]: -50 rad is beyond +-180 deg", "write \"-50 deg\""],
        "travel = [-50, 50] (degrees written as radians)")
    add("axis_not_unit", edit(t, r"^axis = \[0\.0, 0\.0, -1\.0\]", "axis = [0.0, 0.0, -2.0]"),
        ["servo[1].axis", "unit vector"], "servo axis not a unit vector")
    add("blades", edit(t, r"^blades = 2", "blades = 9"), ["rotor.blades", "1 to 8"], "9 blades")
    add("ring_yaw", edit(t, r'^ring_yaw = "relative"', 'ring_yaw = "fixed"'), ["rotor.ring_yaw", '"fixed"'],
        "unknown ring yaw")
    add("partial_mass_data", edit(t, r"^grip_mass = .*\n", ""), ["rotor.blade.grip_mass", "all or nothing"],
        "one mass key left out (the mass data is all or nothing)")
    add("gravity_after_table", t.replace("gravity = 9.81", "") + "\ngravity = 9.81\n", ["gravity", "top-level"],
        "top-level key after a table")
    path = os.path.join(tmp, "binary.toml")
    with open(path, "wb") as f:
        f.write(b"gravity = 9.81\n\xff\xfe\x00\n")
    files.append(("binary", path, [path + ":2:", "invalid UTF-8"], "invalid UTF-8 (binary)"))
    missing = os.path.join(tmp, "no-such-file.toml")
    files.append(("nonexistent", missing, [missing + ":", "cannot open"], "nonexistent path"))
    files.append(("directory", tmp, [tmp + ":", "directory"], "a directory"))
    files.append(("device", "/dev/zero", ["/dev/zero", "not a regular file (a device)"], "a device that never ends"))
    fifo = os.path.join(tmp, "fifo.toml")
    os.mkfifo(fifo)
    files.append(("fifo", fifo, [fifo + ":", "not a regular file (a FIFO)"], "a FIFO (nobody writes to it)"))
    files.append(("empty_name", "", ["cannot open"], "empty file name"))
    if os.geteuid() != 0:  # root reads a mode-000 file all the same
        path = os.path.join(tmp, "unreadable.toml")
        with open(path, "w") as f:
            f.write(t)
        os.chmod(path, 0)
        files.append(("unreadable", path, [path + ":", "Permission denied"], "unreadable file"))
    return files, t


# ------------------------------------------------------------------ the table
def number_cases(cmd, options, base=None):
    """Malformed, non-finite, beyond-double and missing values of scalar options."""
    base = VALID[cmd] if base is None else base
    cases = []
    for opt in options:
        for bad in MALFORMED:
            cases.append(Case(cmd, replace_value(base, opt, bad), 2, [opt], "malformed %s %r" % (opt, bad)))
        for bad in NON_FINITE:
            cases.append(Case(cmd, replace_value(base, opt, bad), 2, [opt, "finite"], "non-finite %s %r" % (opt, bad)))
        for bad in BEYOND_DOUBLE:
            cases.append(Case(cmd, replace_value(base, opt, bad), 2, [opt, "range"], "beyond double %s %r" % (opt, bad)))
        cases.append(Case(cmd, base + [opt], 2, [opt], "%s without its value" % opt))
        cases.append(Case(cmd, base + [opt + "="], 2, [opt], "%s= with nothing after '='" % opt))
    return cases


def list_cases(cmd, opt, count, base=None, where=""):
    """A list of the wrong length, with a trailing comma, with bad items; `where` names the mechanism."""
    base = VALID[cmd] if base is None else base
    cases = []
    good = ["0"] * count
    for n in (count - 1, count + 1, 1 if count > 2 else 4):
        if n == count:
            continue
        cases.append(Case(cmd, replace_value(base, opt, ",".join(["0"] * n)), 2, [opt, str(count)],
                          "%s with %d items%s" % (opt, n, where)))
    cases.append(Case(cmd, replace_value(base, opt, ",".join(good) + ","), 2, [opt], "%s trailing comma%s" % (opt, where)))
    for k in (0, count - 1):
        for bad in LIST_ITEMS_BAD:
            items = list(good)
            items[k] = bad
            cases.append(Case(cmd, replace_value(base, opt, ",".join(items)), 2, [opt, "item %d" % (k + 1)],
                              "%s item %d = %r%s" % (opt, k + 1, bad, where)))
    cases.append(Case(cmd, base + [opt], 2, [opt], "%s without its value%s" % (opt, where)))
    return cases


def missing_cases(cmd, required):
    return [Case(cmd, without(VALID[cmd], opt), 2, [opt], "missing %s" % opt) for opt in required]


# Commands with a --closure option, and those that check the paper closure against the rotor.
CLOSURE_COMMANDS = ("ik", "fk", "id", "simulate", "validate", "compare-mixers", "workspace", "pitch-curve",
                    "servo-loads")


def common_cases(cmd, base):
    """The options every command has (--params, --template) and --closure where there is one."""
    cases = [
        Case(cmd, base + ["--bogus"], 2, ["--bogus"], "unknown option"),
        Case(cmd, base + ["--params"], 2, ["--params"], "--params without its value"),
        Case(cmd, base + ["--template"], 2, ["--template"], "--template without its value"),
        Case(cmd, base + ["--template", "h3-121"], 2, ["--template", "'h3-121'", "h3-120", "h4-45"],
             "unknown template"),
        Case(cmd, base + ["--template", ""], 2, ["--template", "''"], "--template ''"),
        Case(cmd, base + ["--template", "H4-90"], 2, ["--template", "'H4-90'"], "template names are lower case"),
        Case(cmd, base + ["--template", "h3-120", "--params", os.path.join(WORKDIR, "..", "good.toml")], 2,
             ["--params", "--template"], "--template with --params"),
        Case(cmd, base + ["--template", "h3-120", "--template", "h3-135"], 2, ["--template"], "--template twice"),
    ]
    if cmd in CLOSURE_COMMANDS:
        cases += [
            Case(cmd, base + ["--closure", "fast"], 2, ["--closure", "'fast'", "exact or paper"], "unknown --closure"),
            Case(cmd, base + ["--model", "exact"], 2, ["--model"], "--model (renamed --closure)"),
        ]
    return cases


def params_file_cases(cmd, base, files):
    # timeout: a FIFO waited on would hang the run; it must be refused at once
    return [Case(cmd, base + ["--params", path], 2, mentions, "--params: " + what, timeout=20)
            for _, path, mentions, what in files]


def angle_cases(cmd, base, name, bad_rad, bad_deg, good="0"):
    """An angle flag typed in degrees as radians (the hint names the -deg twin), beyond its range in degrees,
    and given together with its twin."""
    flag, twin = "--" + name, "--" + name + "-deg"
    rest = without(without(base, flag), twin)
    return [
        Case(cmd, rest + [flag, bad_rad], 2, [flag, "beyond", "did you mean degrees? use " + twin],
             "%s %s: degrees typed as radians" % (flag, bad_rad)),
        Case(cmd, rest + [twin, bad_deg], 2, [twin, "beyond"], "%s %s: beyond the range" % (twin, bad_deg)),
        Case(cmd, rest + [flag, good, twin, good], 2, [flag, twin, "one of them"], "%s with %s" % (flag, twin)),
    ]


# Valid invocations on the 4-servo, 4-blade template h4-90 (lists of n + 1 and n_b items).
VALID4 = {
    "fk": ["--phi", "0.1,-0.2,0.05,0.02", "--template", "h4-90"],
    "id": ["--q", "0.1,-0.05,0.2,0.1,0.3", "--qd", "1,2,-1,0.5,15.7", "--qdd", "10,-5,3,1,0.5", "--template", "h4-90"],
}
# A kinematic-only description fails every dynamics command the same way.
DYNAMICS = {
    "id": VALID["id"],
    "simulate": VALID["simulate"],
    "validate": VALID["validate"],
    "servo-loads": ["--collective-steps", "1", "--cyclic-steps", "1", "--rpm-steps", "1", "--azimuths", "1"],
    "figures": ["--out", "figs"],
}
# Commands the table knows besides VALID's.
KNOWN = ("compare-mixers", "workspace", "pitch-curve", "servo-loads", "figures")

# The required options of the commands checked for their common options only.
REQUIRED = {"stack-fit": ["--stack", "px4"], "correction": ["--stack", "px4"], "stack-params": ["--stack", "px4"]}
FLIGHT = {
    "compare-mixers": ["--collective-steps", "1", "--cyclic-steps", "2", "--directions", "2"],
    "workspace": ["--collective-steps", "1", "--directions", "4"],
    "pitch-curve": ["--samples", "8"],
    "servo-loads": DYNAMICS["servo-loads"],
}


def commands_files(tmp):
    """(path, mentions, what) of bad command histories for --commands."""
    out = []

    def add(name, text, mentions, what):
        path = os.path.join(tmp, name + ".csv")
        with open(path, "w") as f:
            f.write(text)
        out.append((path, [path] + mentions, what))

    head = "t,collective,az0,az90\n"
    add("short", head + "0,0,0,0\n0.01,0,0,0\n0.02,0,0,0\n", ["at least 4 rows", "got 3"], "3 rows (the spline needs 4)")
    add("empty", "", ["empty", "no header line"], "an empty file")
    add("missing_column", "t,collective,az0\n0,0,0\n", [":1:", "missing column 'az90'"], "a missing column")
    add("unknown_column", head[:-1] + ",colour\n0,0,0,0,1\n", [":1:", "unknown column 'colour'"], "an unknown column")
    add("time_order", head + "0,0,0,0\n0.01,0,0,0\n0.01,0,0,0\n0.02,0,0,0\n",
        [":4:", "increase", "row 3: t = 0.01 s repeats row 2's t = 0.01 s"], "times that do not increase")
    add("time_unsorted", head + "0,0,0,0\n0.02,0,0,0\n0.01,0,0,0\n0.03,0,0,0\n",
        [":4:", "row 3: t = 0.01 s comes before row 2's t = 0.02 s", "sorted"], "rows out of time order")
    add("not_a_number", head + "0,0,0,0\n0.01,0,abc,0\n0.02,0,0,0\n0.03,0,0,0\n", [":3:", "'abc'"],
        "a value that is not a number")
    add("non_finite", head + "0,0,0,0\n0.01,0,0,inf\n0.02,0,0,0\n0.03,0,0,0\n", [":3:"], "a non-finite value")
    add("short_row", head + "0,0,0,0\n0.01,0,0\n0.02,0,0,0\n0.03,0,0,0\n", [":3:"], "a row with too few cells")
    add("long_row", head + "0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0\n0.03,0,0,0\n", [":3:"], "a row with too many cells")
    add("moments", head[:-1] + ",moment1\n0,0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0,0\n0.03,0,0,0,0\n",
        [":1:", "moment"], "moment columns for one blade of two")
    add("rad_and_deg", "t,collective,collective_deg,az0,az90\n0,0,0,0,0\n",
        [":1:", "columns 'collective' and 'collective_deg' are both given", "keep one"],
        "a column in radians and in degrees")
    add("three_point_and_harmonic", "t,collective,az0,az90,cyclic_lat,cyclic_lon\n0,0,0,0,0,0\n",
        [":1:", "three-point command (az0, az90) or a harmonic one (cyclic_lat, cyclic_lon), not both"],
        "three-point and harmonic columns together")
    add("harmonic_half", "t,collective,cyclic_lat\n0,0,0\n", [":1:", "missing column 'cyclic_lon'"],
        "a harmonic command without cyclic_lon")
    add("cyclic_lat_6_rad", "t,collective,cyclic_lat,cyclic_lon\n" + "".join("%g,0,6,0\n" % (0.01 * k)
                                                                            for k in range(4)),
        [":2:", "cyclic_lat = 6 rad is beyond +-90 deg", "name the column cyclic_lat_deg"],
        "cyclic_lat = 6 (degrees in radians)")
    add("rpm_and_speed", head[:-1] + ",rotor_rpm,rotor_speed\n0,0,0,0,1500,157\n",
        [":1:", "columns 'rotor_rpm' and 'rotor_speed' are both given"], "the rotor speed in rpm and in rad/s")
    # Angles and speeds in the wrong unit: the range table, as on the command line.
    rows = lambda cells: "".join("%g,%s\n" % (0.01 * k, cells) for k in range(4))  # noqa: E731
    add("collective_6_rad", head + rows("0,0,0").replace("0,0,0,0\n0.01", "0,6,0,0\n0.01", 1),
        [":2:", "collective = 6 rad is beyond +-90 deg", "did you mean degrees? name the column collective_deg"],
        "collective = 6 (degrees in a radian column)")
    add("collective_400_deg", "t,collective_deg,az0_deg,az90_deg\n" + rows("400,0,0"),
        [":2:", "collective_deg = 400 deg is beyond +-90 deg", "a blade pitch"], "collective_deg = 400")
    add("az90_deg_radians", "t,collective,az0,az90\n" + rows("0,0,-60"),
        [":2:", "az90 = -60 rad is beyond", "name the column az90_deg"], "az90 = -60 (degrees in radians)")
    add("az0_far_beyond", "t,collective,az0,az90\n" + rows("0,-400,0"),
        [":2:", "az0 = -400 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch"],
        "az0 = -400 (beyond the range in either unit: no question)")
    add("rotor_rpm_1e9", head[:-1] + ",rotor_rpm\n" + rows("0,0,0,1e9"),
        [":2:", "rotor_rpm = 1000000000 rpm is beyond +-10000 rpm", "a rotor speed"], "rotor_rpm = 1e9")
    add("rotor_speed_rpm", head[:-1] + ",rotor_speed\n" + rows("0,0,0,1500"),
        [":2:", "rotor_speed = 1500 rad/s is beyond", "did you mean rpm? name the column rotor_rpm"],
        "rotor_speed = 1500 (rpm in a rad/s column)")
    add("binary", "t,collective,az0,az90\n\x01\x02,\xff\n", [":2:", "expected 4 values"], "control characters")
    return out


def build_cases(tmp):
    files, t = param_files(tmp)
    cases = []

    def path_of(text, name):
        p = os.path.join(tmp, name + ".toml")
        with open(p, "w") as f:
            f.write(text)
        return p

    # Every servo's travel +-0.05 rad: commands beyond several servos' travel.
    tight = path_of(re.sub(r"^travel = \[[^\]]*\]", "travel = [-0.05, 0.05]", t, flags=re.M), "tight_travel")
    cases += [
        Case("ik", ["--params", tight, "--collective", "0.2", "--az0", "0.15", "--az90", "0.25"], 3,
             ["servo 3 travel exceeded: 0.3167 rad"], "beyond three servos' travel: the furthest is named"),
        Case("fk", ["--params", tight, "--phi", "0.1,0.2,0.3"], 3, ["servo 3: phi = 0.29999999999999999", "by 0.25 rad"],
             "fk beyond three servos' travel: the furthest is named"),
        # Unknown or misspelt options: the first typed, and the option meant.
        Case("ik", ["--colective", "0.1", "--az0", "0", "--az90", "0"], 2,
             ["unknown option '--colective'; did you mean --collective?"], "misspelt option"),
        Case("ik", ["--collective", "0.1", "--cyclic-lonn", "0", "--clsoure", "exact"], 2,
             ["unknown option '--cyclic-lonn'; did you mean --cyclic-lon?"], "two misspelt options: the first typed"),
        Case("simulate", ["--t-end", "0.01", "--rotor-sped=3"], 2,
             ["unknown option '--rotor-sped'; did you mean --rotor-speed?"], "misspelt option written with '='"),
        Case("fk", ["--phi", "0,0,0", "0.1"], 2, ["unexpected argument '0.1'"], "a stray value"),
    ]
    # Unit slips in a file that only plausibility catches (kg mm^2 typed as kg m^2): refused by --strict,
    # warned on stderr (exit 0) without it.
    blade_mm = path_of(edit(edit(t, r"^blade_mass = 0\.0 ", "blade_mass = 0.16 "), r"^blade_inertia = \[[^\]]*\]",
                            "blade_inertia = [6300, 6348, 48]"), "blade_inertia_kg_mm2")
    arm_mm = path_of(edit(edit(t, r"^mass = 0\.001776 ", "mass = 0.003 "), r"^inertia = 9\.25\S* ", "inertia = 0.1 "),
                     "arm_inertia_kg_mm2")
    cases += [
        Case("params", ["--check", blade_mm, "--strict"], 2,
             [blade_mm, "rotor.blade.blade_inertia[0]", "6300 kg m^2 is 1.09375e+07 times m L^2", "160 g blade",
              "kg mm^2 or g cm^2 typed as kg m^2?", "(and 2 more; without --strict they are warnings)"],
             "--strict: blade_inertia = [6300, 6348, 48] kg m^2 of a 160 g blade (kg mm^2 typed as kg m^2)"),
        Case("params", ["--check", arm_mm, "--strict"], 2,
             [arm_mm, "servo[1].inertia", "0.1 kg m^2 is 13333.3 times m L^2", "3 g servo arm",
              "(without --strict, a warning)"], "--strict: a 0.1 kg m^2 servo arm of 3 g"),
        # A mechanism that cannot follow the figures' motion: exit 3 with the library's message (not exit 1,
        # internal error), and no output directory made (main()'s check of WORKDIR finds one left behind).
        Case("figures", ["--template", "h4-90", "--out", os.path.join("new", "figs"), "--no-reference"], 3,
             ["at t = 0.546 s (sample 546): lower rod 4 (B4C4) cannot reach its rocker"],
             "figures of H4-90 (its fourth rod cannot follow the paper's motion)"),
    ]
    kin = path_of("\n".join(line for line in t.split("\n") if not MASS_KEYS.match(line)) + "\n", "kinematic_only")
    heavy = path_of(edit(t, r"^mass = 0\.05853 ", "mass = 58.53 "), "heavy_plate")
    # arms 8 times as long (0.2 m), their pivots moved out so that the design pose still closes
    longer = lambda m: "pivot = [%r, %s]" % (float(m.group(1)) + 0.175, m.group(2))  # noqa: E731
    long_arms = path_of(re.sub(r"^pivot = \[([^,]*), ([^\]]*)\]", longer, t, flags=re.M)
                        .replace("arm = [-0.025, 0.0, 0.0]", "arm = [-0.2, 0.0, 0.0]"), "long_arms")

    # ik
    cases += number_cases("ik", ["--collective", "--az0", "--az90"])
    cases += number_cases("ik", ["--cyclic-lat", "--cyclic-lon"], ["--collective", "0.1"])
    cases += missing_cases("ik", ["--collective", "--az0", "--az90"])
    for name in ("collective", "az0", "az90"):
        cases += angle_cases("ik", VALID["ik"], name, "1.6", "90.5")
    for name in ("cyclic-lat", "cyclic-lon"):
        cases += angle_cases("ik", ["--collective", "0.1"], name, "1.6", "-90.5")
    cases += [
        Case("ik", ["--collective", "0", "--collective", "0.1", "--az0", "0", "--az90", "0"], 2, ["--collective"],
             "option given twice"),
        Case("ik", VALID["ik"] + ["--cyclic-lat", "0.1"], 2, ["--az0", "--cyclic-lat", "not both"],
             "three-point and harmonic command together"),
        Case("ik", ["--collective", "0.1", "--az90", "0.1", "--cyclic-lon-deg", "2"], 2, ["not both"],
             "--az90 with --cyclic-lon-deg"),
        Case("ik", ["--collective", "0.1", "--cyclic-lat", "0.1", "--az0-deg", "1", "--az90-deg", "1"], 2,
             ["not both"], "harmonic with a three-point command in degrees"),
        Case("ik", ["--collective", "1.5", "--az0", "0", "--az90", "0"], 3,
             ["cannot reach its rocker", "rod 2 (B2C2)", "too short by 57.45 mm"],
             "unreachable: collective beyond the rockers"),
        Case("ik", ["--collective", "1.5", "--template", "h4-90"], 3, ["cannot reach", "mm"],
             "unreachable on h4-90"),
        Case("ik", ["--collective", "-1", "--az0", "0.8", "--az90", "0"], 3, ["az0", "no pose gives", "mm"],
             "unreachable: az0 no upper rod can give"),
        Case("ik", ["--collective", "-1", "--az0", "-1.3", "--az90", "-1"], 3, ["dead point", "az0 (theta_az0)"],
             "az0 past the pitch horn's dead point"),
        Case("ik", ["--collective", "-0.5", "--az0", "0", "--az90", "-1.3"], 3, ["dead point", "az90 (theta_az90)"],
             "az90 past the pitch horn's dead point"),
        # 6 rad would wrap to -16 deg: refused, with the hint
        Case("ik", ["--collective", "6", "--az0", "6", "--az90", "6"], 2, ["--collective", "did you mean degrees"],
             "degrees typed as radians everywhere"),
        Case("ik", ["--collective-deg", "6", "--az0-deg", "6", "--az90-deg", "6", "--collective", "0.1"], 2,
             ["--collective", "--collective-deg", "one of them"], "an angle and its twin"),
        Case("ik", ["--collective", "0.2", "--az0", "0.2", "--az90", "0.2",
                    "--params", path_of(edit(t, r"^travel = \[-1\.0471975511965976, 1\.0471975511965976\]",
                                             "travel = [-1.0471975511965976, 0.2]"), "narrow_servo1")], 3,
             ["travel exceeded", "servo 1", "above its maximum"], "servo travel of a --params mechanism"),
        Case("ik", VALID["ik"] + ["--template", "h3-120", "--closure", "paper"], 2,
             ["--closure paper", "paper's rotor", "use the exact closure"], "paper closure on H3-120"),
    ]
    # servo
    cases += number_cases("servo", ["--h", "--alpha", "--beta"])
    cases += missing_cases("servo", ["--h", "--alpha", "--beta"])
    for name in ("alpha", "beta"):
        cases += angle_cases("servo", VALID["servo"], name, "-1.6", "-91")
    cases += [
        Case("servo", ["--h", "0.2", "--alpha", "0", "--beta", "0"], 3, ["rod 1 (B1C1)", "too short by", "mm"],
             "unreachable: 0.2 m up"),
        Case("servo", ["--h", "-0.2", "--alpha", "0", "--beta", "0"], 3, ["rod 1", "mm"], "unreachable: 0.2 m down"),
        Case("servo", ["--h", "0", "--alpha", "0", "--beta", "1.5"], 3, ["rod 3 (B3C3)", "mm"], "unreachable: tilt 1.5 rad"),
        Case("servo", ["--h", "0", "--alpha", "0", "--beta", "1.5", "--template", "h4-90"], 3, ["rod", "mm"],
             "unreachable on h4-90"),
        Case("servo", ["--h", "1e300", "--alpha", "0", "--beta", "0"], 3, ["cannot reach"], "out of range: h 1e300"),
    ]
    # fk
    cases += list_cases("fk", "--phi", 3)
    cases += list_cases("fk", "--phi", 4, VALID4["fk"], " (h4-90)")
    cases += number_cases("fk", ["--azimuth"])
    cases += missing_cases("fk", ["--phi"])
    cases += angle_cases("fk", VALID["fk"], "phi", "0,3.2,0", "0,0,-181", good="0,0,0")
    cases += angle_cases("fk", VALID4["fk"], "phi", "0,0,0,3.2", "0,0,0,-181", good="0,0,0,0")
    cases += angle_cases("fk", VALID["fk"], "azimuth", "6.3", "361")
    cases += [
        Case("fk", ["--phi", "0,0,0", "--all", "--azimuth-deg", "1"], 2, ["--all"], "--all with --azimuth-deg"),
        Case("fk", ["--phi", "0,0,0", "--all", "--azimuth", "1"], 2, ["--all"], "--all with --azimuth"),
        Case("fk", ["--phi", "0,0,0", "--all", "--closure", "paper"], 2, ["--all"], "--all with --closure"),
        Case("fk", ["--phi", "0,0,0,0", "--all", "--template", "h4-90"], 2, ["--all", "3-servo", "4 servos"],
             "--all on a 4-servo plate"),
        Case("fk", ["--phi", "1.1,0,0"], 3, ["servo 1", "beyond its travel", "0.052802448803402", "--ignore-travel"],
             "servo 1 beyond its travel"),
        Case("fk", ["--phi-deg", "0,0,-61"], 3, ["servo 3", "beyond its travel"], "servo 3 beyond its travel"),
        Case("fk", ["--phi", "1.1,0,0", "--all"], 3, ["servo 1", "travel"], "--all beyond the travel"),
        Case("fk", ["--phi-deg", "0,0,0,56", "--template", "h4-90"], 3, ["servo 4", "travel"],
             "servo 4 of h4-90 beyond its travel (+-55 deg)"),
        Case("fk", ["--phi=-3,-3,0", "--ignore-travel"], 3, ["cannot reach its pitch horn", "blade 1 (D1E1)", "mm"],
             "unreachable: upper rod of blade 1"),
        Case("fk", ["--phi=-1.7004,-0.467301,-2.82576", "--azimuth=-1.67", "--ignore-travel"], 3,
             ["blade 2 (D2E2)", "mm"], "unreachable: upper rod of blade 2"),
        Case("fk", ["--phi=-3,1.5,0", "--ignore-travel"], 3, ["did not converge"], "continuation does not converge"),
        Case("fk", ["--phi=-2.19381,2.0846,1.58265", "--ignore-travel"], 3, ["did not converge", "residual", "mm"],
             "not converged, with its residual"),
        Case("fk", VALID["fk"] + ["--template", "h3-140", "--closure", "paper"], 2, ["--closure paper"],
             "paper closure on H3-140"),
    ]
    # id
    for opt, n in (("--q", 4), ("--qd", 4), ("--qdd", 4)):
        cases += list_cases("id", opt, n)
    cases += list_cases("id", "--moments", 2)
    for opt, n in (("--q", 5), ("--qd", 5), ("--qdd", 5)):
        cases += list_cases("id", opt, n, VALID4["id"], " (h4-90)")
    cases += list_cases("id", "--moments", 4, VALID4["id"], " (h4-90)")
    cases += missing_cases("id", ["--q", "--qd", "--qdd"])
    cases += angle_cases("id", VALID["id"], "q", "0,3.2,0,0", "0,0,0,400", good="0,0,0,0")
    tangent = ",".join([PHI_TANGENT] * 3)
    cases += [
        Case("id", ["--q", tangent + ",0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"], 3,
             ["serial singularity", "rocker 1"], "singular: arm 1 tangent to its rod"),
        Case("id", ["--q=-3,1.5,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"], 3, ["did not converge"],
             "no working assembly mode"),
        Case("id", ["--q=-3,-3,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"], 3, ["blade 1", "mm"],
             "unreachable: upper rod of blade 1"),
        # the rotor rate (the last item of --qd) is a rotor speed of the range table, as simulate --rotor-speed
        Case("id", ["--q", "0,0,0,0", "--qd", "0,0,0,1e300", "--qdd", "0,0,0,0"], 2,
             ["--qd: item 4 of 4: 1e+300 rad/s is beyond +-10000 rpm", "the range of a rotor speed"],
             "out of range: rotor speed 1e300"),
        Case("id", ["--q", "0,0,0,0", "--qd", "0,0,0,1500", "--qdd", "0,0,0,0"], 2,
             ["--qd: item 4 of 4: 1500 rad/s is beyond", "did you mean rpm? 1500 rpm is 157.079632679 rad/s"],
             "rotor speed typed in rpm"),
        Case("id", VALID4["id"][:2] + ["--qd", "1,2,-1,0.5,-2000"] + VALID4["id"][4:], 2,
             ["--qd: item 5 of 5: -2000 rad/s", "did you mean rpm?"], "rotor speed typed in rpm (h4-90)"),
        Case("id", ["--q", "0,0,0,0", "--qd", "1e200,0,0,0", "--qdd", "0,0,0,0"], 3, ["overflowed"],
             "out of range: servo rate 1e200"),
        Case("id", VALID4["id"][:-1] + ["h3-90"], 2, ["--q", "4"], "5 coordinates for a 3-servo mechanism"),
    ]
    # simulate
    sim_scalars = ["--t-begin", "--t-end", "--dt", "--am", "--moment-frequency", "--rotor-speed", "--rotor-phase",
                   "--phi1-offset"]
    cases += number_cases("simulate", sim_scalars)
    sim = VALID["simulate"]
    cases += angle_cases("simulate", sim, "rotor-phase", "6.3", "361")
    cases += angle_cases("simulate", sim, "phi1-offset", "3.2", "181")
    cases += angle_cases("simulate", sim + ["--template", "h4-45"], "phi4-offset", "3.2", "181")
    big = os.path.join(tmp, "big.csv")
    cases += [
        Case("simulate", sim + ["--progress", "--quiet"], 2, ["--progress", "--quiet"], "--progress with --quiet"),
        # SIGXFSZ must not kill the run: write() fails with EFBIG, the temporary is removed (checked below)
        Case("simulate", ["--t-end", "0.5", "--out", big], 4, ["--out", big, "File too large"],
             "--out beyond the file-size limit (ulimit -f)", file_size_limit=4096),
        Case("simulate", sim + ["--out", os.path.join(tmp, "dangling-link")], 2, ["--out", "leads to no file"],
             "--out is a symbolic link to nothing"),
        # A character device is written in place (/dev/null works, test_output.py); a FIFO or a link
        # to one would be replaced by a file: refused.
        Case("simulate", sim + ["--out", os.path.join(tmp, "fifo-link")], 2, ["--out", "is a FIFO, not a regular file"],
             "--out is a symbolic link to a FIFO", timeout=20),
        Case("simulate", sim + ["--out", "/dev/full"], 4, ["--out", "'/dev/full'", "No space left on device"],
             "--out /dev/full (a device that is always full)"),
    ]
    cases += [
        Case("simulate", sim + ["--dt", "-0.001"], 2, ["step", "positive"], "negative step"),
        Case("simulate", sim + ["--dt", "0"], 2, ["step", "positive"], "zero step"),
        Case("simulate", ["--t-begin", "1", "--t-end", "0.5"], 2, ["before"], "end before start"),
        Case("simulate", ["--t-end=-0.001"], 2, ["before"], "end before the default start"),
        Case("simulate", ["--dt", "1e-12"], 2, ["1e8 samples"], "absurd sample count (2e12)"),
        Case("simulate", ["--t-begin", "1e308", "--t-end", "1.7e308"], 2, ["1e8 samples"], "absurd time span"),
        Case("simulate", ["--t-begin=-1.7e308", "--t-end", "1.7e308"], 2, ["samples"], "time span beyond double"),
        Case("simulate", ["--dt", "1e-7"], 2, ["on stdout", "--out"], "2e7 samples to stdout"),
        Case("simulate", sim + ["--phi1", "0.1,2"], 2, ["--phi1", "3 or 5"], "trajectory term with 2 items"),
        Case("simulate", sim + ["--phi2", "0.1,2,3,4"], 2, ["--phi2", "3 or 5"], "trajectory term with 4 items"),
        Case("simulate", sim + ["--phi3", "0.1,nan,3"], 2, ["--phi3", "finite"], "non-finite trajectory term"),
        Case("simulate", sim + ["--phi1", "0.1,x,3,0,0"], 2, ["--phi1", "item 2"], "malformed trajectory term"),
        Case("simulate", sim + sum((["--phi1", "0.1,1,1"] for _ in range(5)), []), 2, ["--phi1", "at most 4 terms"],
             "too many trajectory terms"),
        Case("simulate", sim + ["--phi4", "0.1,1,0"], 2, ["--phi4", "3 servos"], "--phi4 on a 3-servo mechanism"),
        Case("simulate", sim + ["--phi4-offset-deg", "1"], 2, ["--phi4-offset", "3 servos"],
             "--phi4-offset on a 3-servo mechanism"),
        Case("simulate", sim + ["--phi4", "0.1,1", "--template", "h4-90"], 2, ["--phi4", "3 or 5"],
             "servo 4 term with 2 items"),
        Case("simulate", sim + ["--scenario", "hover"], 2, ["--scenario", "hover"], "unknown scenario"),
        Case("simulate", ["--t-end", "1", "--phi1", "4,3,0"], 3, ["t = 0.258 s (sample 258)", "did not converge"],
             "trajectory leaving the working mode (which sample)"),
        Case("simulate", ["--t-end", "0.5", "--params", long_arms], 3,
             ["t = 0.053 s (sample 53)", "cannot reach its pitch horn", "blade 2 (D2E2)", "mm"],
             "paper motion unreachable by a --params mechanism (which sample, which rod, how much)"),
        Case("simulate", ["--t-end", "0", "--phi1-offset", PHI_TANGENT, "--phi2-offset", PHI_TANGENT,
                          "--phi3-offset", PHI_TANGENT, "--phi1", "0,0,0", "--phi2", "0,0,0", "--phi3", "0,0,0"], 3,
             ["t = 0 s (sample 0)", "serial singularity", "rocker 1"], "singular state at t = 0"),
        # A rotor speed beyond the range table's 10000 rpm is refused before the run (it used to overflow).
        Case("simulate", ["--t-end", "0.01", "--rotor-speed", "1e300"], 2,
             ["--rotor-speed", "1e+300 rad/s is beyond +-10000 rpm", "the range of a rotor speed"],
             "rotor speed 1e300 rad/s: beyond the range"),
        Case("simulate", ["--t-end", "0.01", "--rotor-speed", "1500"], 2,
             ["--rotor-speed", "beyond +-10000 rpm", "did you mean rpm?", "1500 rpm is 157.07963"],
             "rotor speed 1500 rad/s: rpm typed as rad/s"),

        Case("simulate", sim + ["--out", "/nonexistent-dir/x.csv"], 2, ["--out", "No such file"],
             "--out in a missing directory"),
        Case("simulate", sim + ["--out", "/proc/version"], 2, ["--out", "/proc/"], "--out where nothing can be created"),
        Case("simulate", sim + ["--out", tmp], 2, ["--out", "is a directory"], "--out is a directory"),
        Case("simulate", sim + ["--out", os.path.join(tmp, "fifo.toml")], 2, ["--out", "is a FIFO"],
             "--out is a FIFO", timeout=20),
        Case("simulate", sim + ["--out="], 2, ["--out"], "--out= with no name"),
        Case("simulate", sim + ["--out", ""], 2, ["--out", "empty file name"], "--out ''"),
    ]
    # --commands: bad histories (file:line), what a history cannot be given with
    good_csv = os.path.join(tmp, "good.csv")
    with open(good_csv, "w") as f:
        f.write("t,collective,az0,az90\n0,0,0,0\n0.01,0,0.01,0\n0.02,0,0.02,0\n0.03,0,0.03,0\n")
    far_csv = os.path.join(tmp, "far.csv")
    with open(far_csv, "w") as f:
        f.write("t,collective,az0,az90\n0,0,0,0\n0.01,0,0,0\n0.02,1.5,0,0\n0.03,0,0,0\n")
    for cmd in ("simulate", "validate"):
        for path, mentions, what in commands_files(tmp):
            cases.append(Case(cmd, ["--commands", path], 2, mentions, "--commands: " + what, timeout=20))
        cases += [
            Case(cmd, ["--commands", os.path.join(tmp, "none.csv")], 2, ["none.csv", "cannot open"],
                 "--commands: nonexistent file"),
            Case(cmd, ["--commands", tmp], 2, [tmp, "directory"], "--commands: a directory"),
            Case(cmd, ["--commands", os.path.join(tmp, "fifo.toml")], 2, ["fifo.toml", "FIFO"],
                 "--commands: a FIFO", timeout=20),
            Case(cmd, ["--commands", "/dev/zero"], 2, ["/dev/zero", "device"], "--commands: a device", timeout=20),
            Case(cmd, ["--commands"], 2, ["--commands"], "--commands without its value"),
            Case(cmd, ["--commands", good_csv, "--t-end", "1"], 2, ["--commands", "--t-end"],
                 "--commands with --t-end"),
            Case(cmd, ["--commands", good_csv, "--dt", "0.01"], 2, ["--commands", "--dt"], "--commands with --dt"),
            Case(cmd, ["--commands", good_csv, "--scenario", "paper"], 2, ["--commands", "--scenario"],
                 "--commands with --scenario"),
            Case(cmd, ["--commands", far_csv], 3, ["t = 0.02 s", "mm"], "--commands: a row the rods cannot reach",
                 needs_reference=cmd == "validate"),
        ]
    cases += [Case("simulate", ["--commands", good_csv, opt, val], 2, ["--commands", opt], "--commands with " + opt)
              for opt, val in (("--t-begin", "0"), ("--phi1", "0.1,1,0"), ("--phi2-offset", "0.1"),
                               ("--phi3-offset-deg", "1"), ("--phi4", "0.1,1,0"))]
    # validate: the request is checked before the reference is needed, so
    # these hold in a build without Simbody too.
    cases += number_cases("validate", ["--t-end", "--dt", "--am"])
    val = VALID["validate"]
    cases += [
        Case("validate", val + ["--dt", "-1"], 2, ["step", "positive"], "negative step"),
        Case("validate", val + ["--dt", "0"], 2, ["step"], "zero step"),
        Case("validate", ["--t-end=-1"], 2, ["before"], "end before start"),
        Case("validate", ["--dt", "1e-12"], 2, ["1e8 samples"], "absurd sample count"),
        Case("validate", ["--dt", "1e-6"], 2, ["samples", "reference is slow"], "2e6 samples of the reference"),
        Case("validate", val + ["--scenario", "hover"], 2, ["--scenario"], "unknown scenario"),
        Case("validate", val + ["--out", "/nonexistent-dir/v.csv"], 2, ["--out"], "--out in a missing directory"),
        Case("validate", val + ["--out", tmp], 2, ["--out", "is a directory"], "--out is a directory"),
        Case("validate", val + ["--out", os.path.join(tmp, "fifo.toml")], 2, ["--out", "is a FIFO"],
             "--out is a FIFO", timeout=20),
        Case("validate", val + ["--table", "--out", "-"], 2, ["--table", "--out -"], "--table with --out - (both on stdout)"),
        Case("validate", val + ["--progress", "--quiet"], 2, ["--progress", "--quiet"], "--progress with --quiet"),
        # Arms 8 times as long: the paper's servo motion tilts the plate beyond what the pitch links can follow.
        Case("validate", ["--t-end", "0.5", "--params", long_arms], 3, ["t = 0.053 s (sample 53)", "blade 2"],
             "paper motion unreachable by a --params mechanism", needs_reference=True),
    ]
    # params
    good = path_of(t, "good")
    cases += [
        Case("params", [], 2, ["--default", "--list", "--check", "--show"], "no mode"),
        Case("params", ["--default", "--check", good], 2, ["--default", "--check"], "--default with --check"),
        Case("params", ["--check", "--show", good], 2, ["--check", "--show"], "--check with --show"),
        Case("params", ["--list", "--show"], 2, ["--list", "--show"], "--list with --show"),
        Case("params", ["--list", "--default"], 2, ["--list", "--default"], "--list with --default"),
        Case("params", ["--list", good], 2, ["--list", "no file"], "--list with a file"),
        Case("params", ["--list", "--template", "h3-120"], 2, ["--list", "--template"], "--list with --template"),
        Case("params", ["--default", good], 2, ["--default"], "--default with a file"),
        Case("params", ["--default", "--params", good], 2, ["--default"], "--default with --params"),
        Case("params", ["--check"], 2, ["--check", "FILE"], "--check without a file"),
        Case("params", ["--check", "--template", "h3-120"], 2, ["--check", "FILE"], "--check of a template (no file)"),
        Case("params", ["--check", good, "--params", good], 2, ["once"], "two files"),
        Case("params", ["--check", good, "--template", "h3-120"], 2, ["once"], "a file and a template"),
        Case("params", ["--check", good, good], 2, [], "two positional files"),
        Case("params", ["--strict"], 2, ["--strict", "--check"], "--strict alone"),
        Case("params", ["--show", "--strict"], 2, ["--strict", "--check"], "--strict with --show"),
        Case("params", ["--check", heavy, "--strict"], 2, [heavy, "plate.mass", "heavier than 10 kg",
                                                         "without --strict, a warning"],
             "--check --strict: an implausible plate mass (grams typed as kg)"),
        Case("params", ["--check", "--strict", "--params", heavy], 2, ["plate.mass"], "--strict with --params FILE"),
        # the contradiction is refused before either file is read (it used to report the --params file only)
        Case("params", ["--check", good, "--params", os.path.join(tmp, "empty.toml")], 2, ["once"],
             "--check FILE with a bad --params FILE"),
        Case("params", ["--show", os.path.join(tmp, "empty.toml"), "--params", good], 2, ["once"],
             "--show a bad FILE with --params FILE"),
    ]
    # A kinematic-only description: the dynamics refuse it before they start.
    for cmd, base in DYNAMICS.items():
        cases.append(Case(cmd, base + ["--params", kin], 2, [kin, "mass data", "kinematics-only"],
                          "kinematic-only --params"))
    # The flight commands and figures: the angle twins and the output options.
    cases += angle_cases("pitch-curve", [], "collective", "1.6", "91")
    cases += angle_cases("pitch-curve", ["--az90", "0"], "az0", "-1.6", "-91")
    cases += angle_cases("pitch-curve", ["--cyclic", "0"], "direction", "6.3", "361")
    cases += [
        Case("pitch-curve", ["--plot", "-"], 2, ["--plot", "stdout"], "--plot - (an image on stdout)"),
        Case("pitch-curve", ["--template", "h3-90", "--mixer", "paper"], 2, ["--closure paper"],
             "--mixer paper on a 5-blade rotor"),
        Case("workspace", ["--out", os.path.join(tmp, "dangling-link")], 2, ["--out", "leads to no file"],
             "--out is a symbolic link to nothing"),
        Case("servo-loads", DYNAMICS["servo-loads"] + ["--distribution", "equal"], 2,
             ["--distribution", "'equal'", "minimum_norm", "first_three"], "unknown --distribution"),
        Case("figures", ["--out", "-"], 2, ["--out", "stdout"], "--out - (figures are files)"),
    ]
    for cmd, base in FLIGHT.items():
        cases.append(Case(cmd, base + ["--template", "h4-90", "--closure", "paper"], 2,
                          ["--closure paper", "paper's rotor"], "paper closure on H4-90"))
    for _, path, mentions, what in files:
        cases.append(Case("params", ["--check", path], 2, mentions, "--check: " + what, timeout=20))
        cases.append(Case("params", ["--show", path], 2, mentions, "--show: " + what, timeout=20))

    # Every bad parameter file through every command's --params, and the
    # common options: the table of known commands ...
    for cmd in ("ik", "servo", "fk", "id", "simulate", "validate", "params"):
        cases += params_file_cases(cmd, VALID[cmd], files)
        cases += common_cases(cmd, VALID[cmd])
    for cmd, base in list(FLIGHT.items()) + [("figures", DYNAMICS["figures"])]:
        cases += params_file_cases(cmd, base, files)
        cases += common_cases(cmd, base)
    return cases, files


def listed_commands():
    code, out, _ = run(["--help"])
    assert code == 0
    cmds, in_subs = [], False
    for line in out.split("\n"):
        if line.strip().lower().startswith("subcommands"):
            in_subs = True
            continue
        if in_subs:
            m = re.match(r"^\s+([a-z][a-z0-9_-]*)\s", line)
            if m:
                cmds.append(m.group(1))
            elif line.strip() == "":
                in_subs = False
    return cmds


def check(case, has_reference):
    if case.needs_reference and not has_reference:
        return None  # skipped
    code, out, err = run(case.args if case.command is None else [case.command, *case.args], case.timeout,
                         case.file_size_limit)
    what = "swash %s %s (%s)" % (case.command, " ".join(repr(a) if (" " in a or a == "") else a for a in case.args),
                                 case.what)
    problems = []
    if code is None:
        problems.append("still running after %d s (a hang): killed" % case.timeout)
        code = case.code
    elif code < 0:
        problems.append("killed by signal %d (a crash)" % -code)
    elif code != case.code:
        problems.append("exit %d, want %d" % (code, case.code))
    if out != "":
        problems.append("stdout not empty: %r" % out[:200])
    if not (err.endswith("\n") and err.count("\n") == 1):
        problems.append("stderr is not exactly one line: %r" % err[:600])
    prefix = "swash %s: error: " % case.command
    if not err.startswith(prefix):
        problems.append("stderr does not start with %r: %r" % (prefix, err[:300]))
    elif len(err.strip()) <= len(prefix):
        problems.append("empty message")
    for m in case.mentions:
        if m not in err:
            problems.append("message does not mention %r: %r" % (m, err.strip()[:400]))
    if VERBOSE:
        print("%s  %s\n      -> [%d] %s" % ("FAIL" if problems else "ok  ", what, code, err.strip()[:300]))
    return (what, problems)


def main():
    global SWASH, VERBOSE
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_bad_input.py PATH/TO/swash [-v]\n")
        return 2
    global WORKDIR
    SWASH = os.path.abspath(sys.argv[1])
    VERBOSE = "-v" in sys.argv[2:]
    tmp = tempfile.mkdtemp(prefix="swash-bad-input-")
    WORKDIR = os.path.join(tmp, "cwd")
    os.mkdir(WORKDIR)
    os.symlink(os.path.join(tmp, "nothing-here"), os.path.join(tmp, "dangling-link"))
    os.symlink(os.path.join(tmp, "fifo.toml"), os.path.join(tmp, "fifo-link"))  # the FIFO param_files() makes
    try:
        code, _, err = run(["validate", "--t-end", "0"])
        has_reference = not (code == 2 and "without the Simbody reference" in err)
        cases, files = build_cases(tmp)

        # Commands swash lists that the table does not know: the options every
        # command has (--params in --help; a bad file refused when the command
        # runs with no other option). Known commands must all be listed.
        listed = listed_commands()
        failures, counts, passed, skipped = [], {}, 0, 0
        for cmd in list(VALID) + list(KNOWN):
            if cmd not in listed:
                failures.append(("swash --help", ["does not list %r" % cmd]))
        for cmd in listed:
            code, out, err = run([cmd, "--help"])
            if code != 0 or "--params" not in out:
                failures.append(("swash %s --help" % cmd, ["no --params option (exit %d)" % code]))
            if cmd not in VALID and cmd not in KNOWN:
                print("note: %r is not in the bad-input table; checking its common options only" % cmd)
                required = REQUIRED.get(cmd, [])
                cases += [Case(cmd, required + ["--bogus"], 2, ["--bogus"], "unknown option")]
                # A bad file is refused before the command does any work, so
                # this probe has no side effect; it tells whether the command
                # gets that far without options of its own (none required).
                _, path, _, _ = files[0]
                if path in run([cmd] + required + ["--params", path])[2]:
                    cases += params_file_cases(cmd, required, files)
        for case in cases:
            r = check(case, has_reference)
            if r is None:
                skipped += 1
                continue
            counts[case.command] = counts.get(case.command, 0) + 1
            what, problems = r
            if problems:
                failures.append((what, problems))
            else:
                passed += 1
        # Nothing left behind by the --out cases, nothing written by a failed run.
        leftovers = [n for n in os.listdir(tmp) if ".tmp-" in n] + os.listdir(WORKDIR)
        if leftovers:
            failures.append(("--out cases", ["temporaries left behind: %r" % leftovers]))

        if skipped and os.environ.get("SWASHPLATE_NO_SKIP") == "1":
            failures.append(("validate cases", ["%d skipped (no Simbody reference) under SWASHPLATE_NO_SKIP=1" % skipped]))
        for what, problems in failures:
            print("FAIL %s\n     %s" % (what, "\n     ".join(problems)))
        total = sum(counts.values())
        print("bad-input cases: %d (%s)%s" % (total, ", ".join("%s %d" % kv for kv in counts.items()),
                                              ", %d skipped (no Simbody reference)" % skipped if skipped else ""))
        print("%d passed, %d failed" % (passed, len(failures)))
        return 1 if failures else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
