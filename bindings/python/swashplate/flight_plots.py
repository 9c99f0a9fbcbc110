"""Plots of the flight-controller analyses of swashplate (docs/flight.md).

From Python, each function computes through the library's bindings and returns a
``matplotlib.figure.Figure`` (no pyplot, no global backend change)::

    from swashplate import flight_plots, WorkspaceOptions
    fig = flight_plots.workspace(options=WorkspaceOptions(directions=36))
    fig = flight_plots.workspace(swashplate.cyclic_workspace())   # or a result you have

 compare_mixers  the worst blade-pitch error of each linear law over collective x cyclic
                 (swashplate.compare_mixers), the plate height at zero collective against
                 the cyclic, and the collective-cyclic coupling;
 workspace       polar plot of the largest cyclic in each direction, one curve per
                 collective, and the zero-collective limit marked with its binding
                 constraint (swashplate.cyclic_workspace);
 pitch_curve     every blade's pitch over one revolution with the commanded and the
                 delivered collective and cyclic, and the harmonics of theta_b1
                 (swashplate.pitch_curve);
 servo_loads     the worst torque of each servo (N mm and kg cm) with its state, and the
                 worst torques against the rotor speed and against the blade-moment
                 amplitude (swashplate.size_servos);
 stack_fit       a flight stack's blade-pitch error over the command grid, its defaults
                 beside its best settings: polar maps (cyclic direction x magnitude) at
                 the grid collectives and every row's error against the cyclic (drawn
                 from the JSON of swash stack-fit only: the fit has no binding);
 tolerance       the measured quantities' contributions to the exact mixer's blade-pitch
                 uncertainty (bars, with the target) and its 2-sigma over the command
                 envelope (polar maps per collective), from the JSON of swash tolerance.

Each also accepts the JSON object of the matching swash command, which is how
``swash KIND ... --plot OUT.png`` uses this module:

    python3 -m swashplate.flight_plots KIND IN.json OUT.png [--format png|svg] [--dpi 120]

(KIND: compare-mixers, workspace, pitch-curve, servo-loads, stack-fit, tolerance; '-' reads stdin). The results
are in SI units and radians; the axes show degrees, mm and N mm. Exit status 2 for
unusable input or a missing matplotlib, 0 on success.

Any mechanism: the functions take model= (a Model, a Params, a parameter file's
path or None for Table 1), as the bindings do; the titles name it (a template by
its name, a file by its path) and the closure. A result computed elsewhere is
titled with the model= passed beside it, and a JSON object with its "mechanism"
entry when it has one.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys

import numpy as np

from . import _swashplate as _sp

DEG = 180.0 / math.pi
NMM = 1e3  # N m -> N mm
KGCM = 0.0980665  # N m per kg cm
LAWS = ("exact", "linear", "linear_arm", "linear_arm_horn")
LAW_LABELS = {
    "exact": "exact mixer",
    "linear": "linear law",
    "linear_arm": "linear + arm correction (asin)",
    "linear_arm_horn": "linear + arm and horn correction (asin_sin)",
}
LAW_COLORS = {"exact": "k", "linear": "tab:red", "linear_arm": "tab:orange", "linear_arm_horn": "tab:blue"}
SERVO_COLORS = ("tab:red", "tab:green", "tab:blue", "tab:purple")
KINDS = ("compare-mixers", "workspace", "pitch-curve", "servo-loads", "stack-fit", "tolerance")
MOMENT_LEVELS = 5  # the servo-loads breakdown's blade-moment amplitudes 0, M/4, ..., M (as swash's)


class InputError(ValueError):
    """The JSON is not what the plot needs (exit status 2)."""


def _figure(width, height):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _is_json(result):
    """A swash command's JSON object (its "command" names the command)."""
    return isinstance(result.get("command"), str)


def _need(data, *keys):
    for k in keys:
        if k not in data:
            raise InputError(f"the JSON has no '{k}' (is it the output of the right swash command?)")


def _deg(x):
    return np.degrees(np.asarray(x, dtype=float))


def _edges(values):
    """Cell edges around grid values (for pcolormesh)."""
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def mechanism_text(model=None):
    """How a title names the mechanism of model= (a Model, a Params, a parameter
    file's path or None): "template h4-90" when its description is a template's,
    else "mechanism FILE" for a path (as swash titles --params FILE), else its
    servo layout and rotor ("4 servos at 90, -90, 180, 0 deg, 4 blades, driver ring")."""
    path = isinstance(model, (str, bytes, os.PathLike))
    params = model if isinstance(model, _sp.Params) else _sp.Model(model).params if path or model is None else model.params
    text = params.to_toml(False)
    for t in _sp.templates():
        if _sp.Params.template(t["name"]).to_toml(False) == text:
            return "Table 1 (the paper's machine)" if t["name"] == "table1" else f"template {t['name']}"
    if path:
        return "mechanism " + os.fsdecode(model)
    return repr(params)[len("<swashplate.Params "):-1]


def _json_mechanism(data):
    """The mechanism a swash JSON names, if it does."""
    m = data.get("mechanism")
    return m if isinstance(m, str) and m else "the mechanism of the JSON"


def _travel_text(data):
    t = data.get("servo_travel")
    if t is None or not len(t):
        return ""
    lo, hi = {round(a * DEG, 2) for a, _ in t}, {round(b * DEG, 2) for _, b in t}
    if len(lo) == 1 and len(hi) == 1 and -next(iter(lo)) == next(iter(hi)):
        return f"servo travel \u00b1{next(iter(hi)):g}\u00b0"
    return "servo travel " + ", ".join(f"[{a * DEG:.4g}, {b * DEG:.4g}]\u00b0" for a, b in t)


# ---------------------------------------------------------------- compare-mixers

def _status_code(sid):
    """The Error value of a machine-output status id ("ok" or the table's id)."""
    return 0 if sid == "ok" else int(_sp.Error.__members__[sid].value)


def _compare_from_json(data):
    """The JSON of swash compare-mixers --rows as the result of swashplate.compare_mixers."""
    _need(data, "grid", "summary", "plate_drop")
    if "rows" not in data:
        raise InputError("the compare-mixers JSON has no rows: run swash compare-mixers --rows (--plot adds them)")
    g = data["grid"]
    shape = (int(g["collective_steps"]), int(g["cyclic_steps"]), int(g["directions"]))
    rows = data["rows"]
    if len(rows) != shape[0] * shape[1] * shape[2]:
        raise InputError(f"{len(rows)} rows for a {shape[0]} x {shape[1]} x {shape[2]} grid")
    arr = lambda f, extra=(): np.array([f(r) for r in rows]).reshape(shape + extra)  # noqa: E731
    out = {"command": arr(lambda r: (r["collective"], r["az0"], r["az90"]), (3,)),
           "cyclic": arr(lambda r: r["cyclic"]), "direction": arr(lambda r: r["direction"]),
           "reachable": arr(lambda r: bool(r["reachable"]))}
    for law in LAWS:
        out[law] = {"status": arr(lambda r: _status_code(r[law]["status"])),
                    "within_travel": arr(lambda r: bool(r[law]["within_travel"])),
                    "error": arr(lambda r: r[law]["error"], (3,)), "error_max": arr(lambda r: r[law]["error_max"])}
    pd = data["plate_drop"]
    drop = {"cyclic": np.array([d["cyclic"] for d in pd]), "h_exact": np.array([d["h_exact"] for d in pd])}
    for key in ("h_linear", "h_arm", "h_arm_horn"):
        drop[key] = np.array([d[key] for d in pd], dtype=float).reshape(-1, 2)
    summary = {law: {"error_max": s["error_max"], "row": int(s["worst_row"]), "outside_travel": s["outside_travel"],
                     "collective_from_cyclic": s["collective_from_cyclic"],
                     "cyclic_from_collective": s["cyclic_from_collective"]} for law, s in data["summary"].items()}
    opts = _sp.CompareOptions(collective_max=g["collective_max"], collective_steps=shape[0],
                              cyclic_max=g["cyclic_max"], cyclic_steps=shape[1], directions=shape[2],
                              closure=data.get("closure", "exact"))
    return {"options": opts, "servo_travel": np.array(data.get("servo_travel", []), dtype=float), "rows": out,
            "summary": summary, "plate_drop": drop, "mechanism": _json_mechanism(data)}


def _compare_arrays(result):
    rows = result["rows"]
    nc, na, nd = rows["reachable"].shape
    out = {"coll": rows["command"][:, 0, 0, 0], "cyc": rows["cyclic"][0, :, 0], "nc": nc, "na": na, "nd": nd}
    for law in LAWS:
        lr = rows[law]
        valid = rows["reachable"] & (lr["status"] == 0) & lr["within_travel"]
        e = np.asarray(lr["error"], dtype=float)
        err = np.where(valid, lr["error_max"], np.nan)
        ecoll = np.where(valid, e[..., 0], np.nan)
        ecyc = np.where(valid[..., None], e[..., 1:] - e[..., :1], np.nan)
        out[law] = (err, ecoll, ecyc)
    return out


def compare_mixers(result=None, *, options=None, model=None):
    """Error maps of the linear laws, the plate drop and the coupling.

    result: what swashplate.compare_mixers returns, or the JSON of swash
    compare-mixers --rows; None computes swashplate.compare_mixers(options, model=model)."""
    if result is None:
        result = _sp.compare_mixers(options, model=model)
    elif _is_json(result):
        result = _compare_from_json(result)
    data = result
    mechanism = data.get("mechanism") or mechanism_text(model)
    from matplotlib.patches import Rectangle

    a = _compare_arrays(data)
    coll_deg, cyc_deg = _deg(a["coll"]), _deg(a["cyc"])
    fig = _figure(16.0, 9.6)
    grid = fig.add_gridspec(2, 3, height_ratios=(1.15, 1.0))
    maps = [fig.add_subplot(grid[0, c]) for c in range(3)]
    drop_ax, cfc_ax, cfc2_ax = (fig.add_subplot(grid[1, c]) for c in range(3))

    laws = LAWS[1:]
    worst_maps = {}
    for law in laws:
        err = a[law][0]
        with np.errstate(invalid="ignore"):
            m = np.where(np.all(np.isnan(err), axis=2), np.nan, np.nanmax(np.nan_to_num(err, nan=-1.0), axis=2))
        worst_maps[law] = _deg(m)
    vmax = max(float(np.nanmax(m)) if np.isfinite(m).any() else 0.0 for m in worst_maps.values()) or 1.0
    mesh = None
    for ax, law in zip(maps, laws):
        m = worst_maps[law]
        mesh = ax.pcolormesh(_edges(coll_deg), _edges(cyc_deg), m.T, cmap="magma_r", vmin=0.0, vmax=vmax,
                             shading="flat")
        s = data["summary"][law]
        title = LAW_LABELS[law]
        if s["row"] >= 0:
            i, j, k = np.unravel_index(int(s["row"]), (a["nc"], a["na"], a["nd"]))
            wc = data["rows"]["command"][i, j, k]
            ex, ey = _edges(coll_deg), _edges(cyc_deg)
            ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j], fill=False, ec="tab:cyan",
                                   lw=2.5, zorder=4))
            title += (f"\nworst {s['error_max'] * DEG:.3f}\u00b0 at \u03b80 = {wc[0] * DEG:.1f}\u00b0, "
                      f"cyclic {data['rows']['cyclic'][i, j, k] * DEG:.1f}\u00b0 toward "
                      f"{data['rows']['direction'][i, j, k] * DEG:.0f}\u00b0")
        if s.get("outside_travel"):
            title += f"\n({s['outside_travel']} commands leave the servo travel)"
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("collective \u03b80 (deg)")
        # cell values, when the grid is small enough to read them
        if m.size <= 130:
            for i, c in enumerate(coll_deg):
                for j, y in enumerate(cyc_deg):
                    if np.isfinite(m[i, j]):
                        ax.text(c, y, f"{m[i, j]:.2f}", ha="center", va="center", fontsize=6.5,
                                color="w" if m[i, j] > 0.55 * vmax else "k")
    maps[0].set_ylabel("cyclic magnitude |c| (deg)")
    maps[0].text(0.0, -0.16, "cell: worst over the directions; cyan: the worst command of the law", fontsize=8,
                 color="0.3", transform=maps[0].transAxes)
    fig.colorbar(mesh, ax=maps, shrink=0.9, pad=0.01,
                 label=f"worst blade-pitch error over the {a['nd']} directions (deg)")

    # plate height at zero collective against the cyclic
    pd = data["plate_drop"]
    c = _deg(pd["cyclic"])
    drop_ax.plot(c, np.asarray(pd["h_exact"]) * 1e3, color="k", lw=2, label="exact mixer: h(\u03b80) kept")
    for law, key, ls in (("linear", "h_linear", "-"), ("linear_arm_horn", "h_arm_horn", "-"),
                         ("linear_arm", "h_arm", (0, (4, 3)))):
        lo = np.asarray(pd[key])[:, 0] * 1e3
        hi = np.asarray(pd[key])[:, 1] * 1e3
        drop_ax.fill_between(c, lo, hi, color=LAW_COLORS[law], alpha=0.2, lw=0)
        drop_ax.plot(c, lo, color=LAW_COLORS[law], lw=1.6, ls=ls, label=LAW_LABELS[law])
        drop_ax.plot(c, hi, color=LAW_COLORS[law], lw=1.6, ls=ls)
    drop_ax.set_xlabel("cyclic magnitude |c| (deg)")
    drop_ax.set_ylabel("plate centre height h (mm)")
    drop_ax.set_title("plate drop: height at zero collective against the cyclic\n"
                      "(band: range over the directions)", fontsize=10)
    drop_ax.legend(fontsize=7.5, loc="lower left")

    # coupling: the collective the cyclic adds, the cyclic the collective changes
    i0 = int(np.argmin(np.abs(a["coll"])))
    for law in LAWS:
        _, ecoll, ecyc = a[law]
        with np.errstate(invalid="ignore"):
            d1 = np.abs(ecoll - ecoll[:, :1, :1])  # vs the same collective without cyclic
            d1[:, 0, :] = np.nan
            d2 = np.linalg.norm(ecyc - ecyc[i0:i0 + 1], axis=3)  # vs the same cyclic at theta0 ~ 0
            d2[i0] = np.nan
        y1 = [np.nan if np.all(np.isnan(d1[:, j])) else np.nanmax(d1[:, j]) * DEG for j in range(a["na"])]
        y2 = [np.nan if np.all(np.isnan(d2[i])) else np.nanmax(d2[i]) * DEG for i in range(a["nc"])]
        y1[0] = 0.0
        y2[i0] = 0.0
        s = data["summary"][law]
        cfc_ax.plot(cyc_deg, y1, "o-", ms=3.5, color=LAW_COLORS[law], lw=1.4,
                    label=f"{LAW_LABELS[law]}: {s['collective_from_cyclic'] * DEG:.3f}\u00b0")
        cfc2_ax.plot(coll_deg, y2, "o-", ms=3.5, color=LAW_COLORS[law], lw=1.4,
                     label=f"{LAW_LABELS[law]}: {s['cyclic_from_collective'] * DEG:.3f}\u00b0")
    cfc_ax.set_xlabel("cyclic magnitude |c| (deg)")
    cfc_ax.set_ylabel("collective error change (deg)")
    cfc_ax.set_title("coupling: collective the cyclic adds\n"
                     "max over \u03b80 and directions of |e\u03b80(\u03b80, c) \u2212 e\u03b80(\u03b80, 0)|", fontsize=10)
    cfc_ax.legend(fontsize=7.5, loc="upper left", title="worst", title_fontsize=7.5)
    cfc2_ax.set_xlabel("collective \u03b80 (deg)")
    cfc2_ax.set_ylabel("cyclic error change (deg)")
    cfc2_ax.set_title("coupling: cyclic the collective changes\n"
                      f"max over the cyclic grid of |e_c(\u03b80, c) \u2212 e_c({coll_deg[i0]:g}\u00b0, c)|",
                      fontsize=10)
    cfc2_ax.legend(fontsize=7.5, loc="upper center", title="worst", title_fontsize=7.5)
    for ax in (drop_ax, cfc_ax, cfc2_ax):
        ax.grid(alpha=0.3)
    g = data["options"]
    fig.suptitle(f"Linear mixing vs the exact mixer on {mechanism}: blade pitch each law delivers on the exact "
                 f"mechanism (closure: {g.closure})\n"
                 f"grid: collective \u00b1{g.collective_max * DEG:g}\u00b0 ({g.collective_steps}) \u00d7 "
                 f"cyclic 0\u2026{g.cyclic_max * DEG:g}\u00b0 ({g.cyclic_steps}) \u00d7 {g.directions} "
                 f"directions; error = max over (\u03b80, \u03b8az0, \u03b8az90) of |delivered \u2212 commanded|",
                 fontsize=12)
    return fig


# ---------------------------------------------------------------- workspace

def _constraint_label(kind, index):
    return {
        "servo_max": f"servo {index} at the top of its travel",
        "servo_min": f"servo {index} at the bottom of its travel",
        "lower_rod": f"lower rod {index} cannot reach",
        "upper_rod": "an upper rod cannot reach",
        "none": "not bounded (search limit)",
    }.get(kind, f"{kind} {index}")


def _limits_from_json(rows, shape, with_collective=True):
    """A list of limit objects of the workspace JSON as cyclic_limit arrays."""
    arr = lambda key, f=float: np.array([f(r[key]) for r in rows]).reshape(shape)  # noqa: E731
    out = {"direction": arr("direction"), "max_cyclic": arr("max_cyclic"), "constraint": arr("constraint", str),
           "index": arr("index", int)}
    if with_collective:
        out["collective"] = arr("collective")
    return out


def _workspace_from_json(data):
    """The JSON of swash workspace as the result of swashplate.cyclic_workspace."""
    _need(data, "grid", "rows", "zero_collective", "collective_range")
    g = data["grid"]
    nc, nd = int(g["collective_steps"]), int(g["directions"])
    if len(data["rows"]) != nc * nd:
        raise InputError(f"{len(data['rows'])} rows for a {nc} x {nd} grid")
    z = data["zero_collective"]
    extreme = lambda e: {k: e[k] for k in ("max_cyclic", "direction", "constraint", "index")}  # noqa: E731
    opts = _sp.WorkspaceOptions(collective_max=g["collective_max"], collective_steps=nc, directions=nd,
                                closure=data.get("closure", "exact"))
    return {"options": opts, "servo_travel": np.array(data.get("servo_travel", []), dtype=float),
            "collective_range": data["collective_range"], "rows": _limits_from_json(data["rows"], (nc, nd)),
            "zero": _limits_from_json(z["rows"], (len(z["rows"]),), False), "zero_min": extreme(z["min"]),
            "zero_max": extreme(z["max"]), "mechanism": _json_mechanism(data)}


def workspace(result=None, *, options=None, model=None):
    """Polar plot of the true cyclic limit, one curve per collective, and the
    zero-collective limit marked with its binding constraint.

    result: what swashplate.cyclic_workspace returns, or the JSON of swash
    workspace; None computes swashplate.cyclic_workspace(options, model=model)."""
    if result is None:
        result = _sp.cyclic_workspace(options, model=model)
    elif _is_json(result):
        result = _workspace_from_json(result)
    data = result
    mechanism = data.get("mechanism") or mechanism_text(model)
    from matplotlib import colormaps, colors

    g = data["options"]
    rows = data["rows"]
    nc = rows["max_cyclic"].shape[0]
    fig = _figure(15.0, 7.6)
    left = fig.add_subplot(1, 2, 1, projection="polar")
    right = fig.add_subplot(1, 2, 2, projection="polar")
    cmax = g.collective_max * DEG or 1.0
    norm = colors.Normalize(-cmax, cmax)
    base = colormaps["plasma"]
    cmap = lambda x: base(0.85 * x)  # noqa: E731  (no pale yellow)
    closed = lambda a, shift=0.0: np.append(a, a[0] + shift)  # noqa: E731
    for i in range(nc):
        th = closed(rows["direction"][i], 2 * math.pi)
        rad = _deg(closed(rows["max_cyclic"][i]))
        t0 = rows["collective"][i, 0] * DEG
        left.plot(th, rad, color=cmap(norm(t0)), lw=1.5, label=f"\u03b80 = {t0:+.1f}\u00b0")
    z = data["zero"]
    th0 = closed(z["direction"], 2 * math.pi)
    r0 = _deg(closed(z["max_cyclic"]))
    left.plot(th0, r0, "k--", lw=1.4, label="\u03b80 = 0 exactly")
    left.set_title("largest cyclic in each direction, one curve per collective", fontsize=11, pad=18)
    left.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), title="collective", title_fontsize=8)

    right.plot(th0, r0, color="0.5", lw=1.0, zorder=1)
    groups = {}
    for k in range(len(z["direction"])):
        groups.setdefault((str(z["constraint"][k]), int(z["index"][k])), []).append(k)
    markers = {"servo_max": "^", "servo_min": "v", "lower_rod": "s", "upper_rod": "D", "none": "o"}
    for (kind, idx), ks in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        color = SERVO_COLORS[idx - 1] if kind.startswith("servo") and 1 <= idx <= len(SERVO_COLORS) else "k"
        right.scatter(z["direction"][ks], _deg(z["max_cyclic"][ks]), s=22, zorder=3,
                      marker=markers.get(kind, "o"), color=color, label=_constraint_label(kind, idx))
    zmin, zmax = data["zero_min"], data["zero_max"]
    for e, what in ((zmin, "min"), (zmax, "max")):
        # the label outside the curve, along the ray
        right.annotate(f"{what} {e['max_cyclic'] * DEG:.2f}\u00b0\nat {e['direction'] * DEG:.0f}\u00b0",
                       (e["direction"], e["max_cyclic"] * DEG), fontsize=9, ha="center", va="center",
                       xytext=(48 * math.cos(e["direction"]), 40 * math.sin(e["direction"])),
                       textcoords="offset points",
                       arrowprops=dict(arrowstyle="->", color="0.2"),
                       bbox=dict(boxstyle="round", fc="w", ec="0.6"))
    right.set_title("zero collective: the limit and the constraint that binds there", fontsize=11, pad=18)
    right.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), title="binding constraint",
                 title_fontsize=8)
    rmax = max(float(np.nanmax(r0)), max(float(np.nanmax(_deg(rows["max_cyclic"]))), 1e-3)) * 1.08
    for ax in (left, right):
        ax.set_ylim(0, rmax)
        ax.set_rlabel_position(112.5)
        ax.tick_params(labelsize=8)
        ax.set_xlabel("direction of the cyclic: rotor azimuth \u03b8t of blade 1's pitch peak (blade 1 is then at \u03b8t + \u03c8\u2081); radius: |c| (deg)",
                      fontsize=9)
    cr = data["collective_range"]
    fig.suptitle(f"True cyclic limit of {mechanism}: the largest cyclic the servos and rods reach, by direction "
                 f"(exact mixer, closure: {g.closure}, {_travel_text(data)})\n"
                 f"collective range at zero cyclic: {cr['min'] * DEG:.2f}\u00b0 "
                 f"({_constraint_label(cr['at_min']['constraint'], cr['at_min']['index'])}) to "
                 f"{cr['max'] * DEG:+.2f}\u00b0 "
                 f"({_constraint_label(cr['at_max']['constraint'], cr['at_max']['index'])})", fontsize=12)
    return fig


# ---------------------------------------------------------------- pitch-curve

def _pitch_curve_from_json(data):
    """The JSON of swash pitch-curve as the result of pitch_curve(command=...)'s computation."""
    _need(data, "input", "harmonics", "samples")
    s = data["samples"]
    curve = dict(data["harmonics"])
    curve["amplitude"] = np.array(curve["amplitude"], dtype=float)
    curve["azimuth"] = np.array([x["azimuth"] for x in s], dtype=float)
    if s and "theta_b" in s[0]:  # every blade as one list
        curve["theta_b"] = np.array([x["theta_b"] for x in s], dtype=float)
    else:  # theta_b1, theta_b2, ...
        blades = sorted((k for k in (s[0] if s else {}) if re.fullmatch(r"theta_b[0-9]+", k)), key=lambda k: int(k[7:]))
        curve["theta_b"] = np.array([[x[k] for k in blades] for x in s], dtype=float).reshape(len(s), len(blades))
    cmd = data["input"]
    return {"command": np.array([cmd["collective"], cmd["az0"], cmd["az90"]], dtype=float),
            "mixer": data.get("mixer", "exact"), "closure": data.get("closure", "exact"), "curve": curve,
            "mechanism": _json_mechanism(data)}


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi if a <= -math.pi or a > math.pi else a


def pitch_curve(result=None, *, command=None, samples=72, mixer="exact", closure="exact", model=None):
    """Every blade's pitch over a revolution with the commanded and delivered
    collective and cyclic, and the harmonic content of theta_b1.

    command: (collective, az0, az90) in rad, computed with swashplate.pitch_curve
    (samples, mixer, closure and model as there); or result: the JSON of swash
    pitch-curve."""
    if result is None:
        if command is None:
            raise InputError("pitch_curve needs a command (collective, az0, az90) or a result")
        c = np.asarray(command, dtype=float)
        result = {"command": c, "mixer": mixer, "closure": closure,
                  "curve": _sp.pitch_curve(c, samples=samples, mixer=mixer, closure=closure, model=model)}
    elif _is_json(result):
        result = _pitch_curve_from_json(result)
    data = result
    mechanism = data.get("mechanism") or mechanism_text(model)
    h = data["curve"]
    psi, theta = h["azimuth"], np.asarray(h["theta_b"], dtype=float)
    b1 = theta[:, 0]
    t0, az0, az90 = (float(v) for v in data["command"])
    c0, c90 = az0 - t0, az90 - t0
    amp = math.hypot(c0, c90)
    cmd = {"collective": t0, "az0": az0, "az90": az90, "cyclic": amp, "direction": math.atan2(c90, c0)}
    err = {"collective": h["collective"] - t0, "cyclic_amplitude": h["cyclic_amplitude"] - amp,
           "cyclic_phase": _wrap(h["cyclic_phase"] - cmd["direction"]) if amp > 0 and h["cyclic_amplitude"] > 0
           else 0.0}
    fine = np.linspace(0, 2 * math.pi, 721)
    commanded = cmd["collective"] + c0 * np.cos(fine) + c90 * np.sin(fine)
    delivered = h["collective"] + h["cyclic_cos"] * np.cos(fine) + h["cyclic_sin"] * np.sin(fine)
    first = h["collective"] + h["cyclic_cos"] * np.cos(psi) + h["cyclic_sin"] * np.sin(psi)
    wrap = np.append(psi, 2 * math.pi) * DEG

    fig = _figure(13.0, 8.6)
    grid = fig.add_gridspec(2, 2, height_ratios=(1.5, 1.0))
    top = fig.add_subplot(grid[0, :])
    dev = fig.add_subplot(grid[1, 0])
    har = fig.add_subplot(grid[1, 1])
    blade_colors = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive"]
    for k in range(theta.shape[1]):
        top.plot(wrap, np.append(theta[:, k], theta[0, k]) * DEG, color=blade_colors[k % len(blade_colors)],
                 lw=2.0 if k == 0 else 1.4, label=rf"$\theta_{{b{k + 1}}}$ (blade {k + 1})")
    top.plot(fine * DEG, commanded * DEG, color="0.3", lw=1.2, ls=":",
             label=r"commanded: $\theta_0 + c_0\cos\theta_t + c_{90}\sin\theta_t$")
    top.plot(fine * DEG, delivered * DEG, color="tab:red", lw=1.0, ls="--",
             label=r"delivered first harmonic: $a_0 + a_1\cos\theta_t + b_1\sin\theta_t$")
    top.axhline(cmd["collective"] * DEG, color="0.3", lw=0.8, ls=":")
    top.axhline(h["collective"] * DEG, color="tab:red", lw=0.8, ls="--")
    top.plot([0, 90, 360], np.array([cmd["az0"], cmd["az90"], cmd["az0"]]) * DEG, "ko", mfc="w", ms=7,
             label=r"commanded $\theta_{az0}$, $\theta_{az90}$")
    top.set_xlim(0, 360)
    top.set_xticks(range(0, 361, 30))
    top.set_xlabel("rotor azimuth \u03b8t (deg); blade 1 is at \u03b8t + \u03c8\u2081, counter-clockwise from the nose")
    top.set_ylabel("blade pitch (deg)")
    top.grid(alpha=0.3)
    lo, hi = top.get_ylim()
    top.set_ylim(lo, hi + 0.35 * (hi - lo))
    top.legend(ncol=3, fontsize=8.5, loc="upper right")

    dev.plot(psi * DEG, (b1 - (cmd["collective"] + c0 * np.cos(psi) + c90 * np.sin(psi))) * DEG, color="0.3",
             lw=1.4, label=r"$\theta_{b1}$ $-$ commanded first-order curve")
    dev.plot(psi * DEG, (b1 - first) * DEG, color="tab:red", lw=1.4,
             label=r"$\theta_{b1}$ $-$ its first harmonic (harmonics $\geq$ 2)")
    dev.set_xlim(0, 360)
    dev.set_xticks(range(0, 361, 60))
    dev.set_xlabel("rotor azimuth \u03b8t (deg)")
    dev.set_ylabel("difference (deg)")
    dev.set_title("what the mechanism adds to the command", fontsize=10)
    dev.grid(alpha=0.3)
    dev.legend(fontsize=8, loc="best")

    amp = _deg(h["amplitude"])
    n = np.arange(amp.size)
    har.bar(n, np.maximum(amp, 1e-12), color=["0.5", "tab:red"] + ["tab:purple"] * max(0, amp.size - 2))
    har.set_yscale("log")
    floor = 1e-12  # below: round-off
    har.set_ylim(max(floor, float(np.min(amp[amp > 0])) / 3) if (amp > 0).any() else floor,
                 max(float(amp.max()), floor) * 3)
    har.set_xticks(n)
    har.set_xlabel("harmonic n of \u03b8b1 (0: mean, 1: cyclic; below 1e-12 deg: round-off)")
    har.set_ylabel("amplitude $A_n$ (deg)")
    har.set_title(f"harmonics of \u03b8b1 ({h['samples']} samples); RMS of n \u2265 2: "
                  f"{h['higher_rms'] * DEG:.4f}\u00b0", fontsize=10)
    har.grid(alpha=0.3, axis="y")

    fig.suptitle(
        f"Blade pitch over one revolution on {mechanism}: commanded vs delivered "
        f"(mixer {data.get('mixer', 'exact')}, closure {data.get('closure', 'exact')})\n"
        f"commanded \u03b80 = {cmd['collective'] * DEG:.3f}\u00b0, cyclic {cmd['cyclic'] * DEG:.3f}\u00b0 toward "
        f"{cmd['direction'] * DEG:.2f}\u00b0   \u2192   delivered \u03b80 = {h['collective'] * DEG:.3f}\u00b0, "
        f"cyclic {h['cyclic_amplitude'] * DEG:.3f}\u00b0 toward {h['cyclic_phase'] * DEG:.2f}\u00b0"
        + (f"\ndelivered \u2212 commanded: collective {err['collective'] * DEG:+.3f}\u00b0, cyclic "
           f"{err['cyclic_amplitude'] * DEG:+.3f}\u00b0, phase {err['cyclic_phase'] * DEG:+.3f}\u00b0" if err else ""),
        fontsize=12)
    return fig


# ---------------------------------------------------------------- servo-loads

def _state_text(st):
    c = st["command"]
    txt = (f"\u03b80 {c[0] * DEG:.1f}\u00b0, cyclic {st['cyclic'] * DEG:.1f}\u00b0\n"
           f"toward {st['direction'] * DEG:.0f}\u00b0\n{st['rpm']:.0f} rpm\nazimuth {st['azimuth'] * DEG:.0f}\u00b0\n"
           "M_b = (" + ",\n".join(f"{v:+.2f}" for v in st["loads"]) + ") N m")
    if any(st["servo_rate"]) or any(st["servo_accel"]):
        txt += ("\nrates (" + ", ".join(f"{v:g}" for v in st["servo_rate"]) + ") rad/s"
                "\naccel (" + ", ".join(f"{v:g}" for v in st["servo_accel"]) + ") rad/s\u00b2")
    return txt


def _servo_loads_from_json(data):
    """The JSON of swash servo-loads as the result of servo_loads's computation."""
    _need(data, "grid", "counts", "servos")
    sv = data["servos"]
    g = data["grid"]
    grid = _sp.SizingGrid(**{k: g[k] for k in ("collective_max", "cyclic_max", "rpm_min", "rpm_max",
                                                "blade_moment_max", "servo_rate_max", "servo_accel_max")},
                          **{k: int(g[k]) for k in ("collective_steps", "cyclic_steps", "directions", "rpm_steps",
                                                     "azimuths", "moment_steps", "threads")},
                          closure=data.get("closure", "exact"))
    state = {k: np.array([s["state"][k] for s in sv], dtype=float) for k in sv[0]["state"]} if sv else {}
    out = {"grid": grid, "found": np.array([bool(s["found"]) for s in sv]),
           "torque": np.array([s["torque"] for s in sv], dtype=float),
           "torque_kgcm": np.array([s["torque_kgcm"] for s in sv], dtype=float), "state": state,
           **{k: data["counts"][k] for k in ("commands", "unreachable_commands", "states", "failed")},
           "mechanism": _json_mechanism(data)}
    if "by_rpm" in data and "by_moment" in data:
        out["by_rpm"] = {"rpm": np.array([r["rpm"] for r in data["by_rpm"]], dtype=float),
                         "torque": np.array([r["torque"] for r in data["by_rpm"]], dtype=float)}
        out["by_moment"] = {"blade_moment_max": np.array([r["blade_moment_max"] for r in data["by_moment"]],
                                                         dtype=float),
                            "torque": np.array([r["torque"] for r in data["by_moment"]], dtype=float)}
    return out


def servo_loads_breakdown(grid=None, *, model=None):
    """What the worst case is made of: the worst torques with one rotor speed
    at a time ({'rpm': (k,), 'torque': (k, n)}) and with the blade-moment
    amplitude scaled 0, M/4, ..., M ({'blade_moment_max', 'torque'}), each by
    swashplate.size_servos on the grid (None: the defaults) changed so."""
    g = _sp.SizingGrid() if grid is None else grid
    rpms = [g.rpm_min] if g.rpm_steps == 1 else list(np.linspace(g.rpm_min, g.rpm_max, g.rpm_steps))
    by_rpm = []
    for r in rpms:
        one = g.copy()
        one.rpm_min = one.rpm_max = float(r)
        one.rpm_steps = 1
        by_rpm.append(_sp.size_servos(one, model=model)["torque"])
    moments = [g.blade_moment_max * k / (MOMENT_LEVELS - 1) for k in range(MOMENT_LEVELS)]
    by_moment = []
    for mm in moments:
        one = g.copy()
        one.blade_moment_max = mm
        if mm == 0:
            one.moment_steps = 1
        by_moment.append(_sp.size_servos(one, model=model)["torque"])
    return {"by_rpm": {"rpm": np.array(rpms, dtype=float), "torque": np.array(by_rpm)},
            "by_moment": {"blade_moment_max": np.array(moments), "torque": np.array(by_moment)}}


def servo_loads(result=None, *, grid=None, model=None, breakdown=True):
    """Worst torque per servo (N mm, kg cm) with its state; by rotor speed and
    by blade-moment amplitude when the result has the breakdown.

    result: what swashplate.size_servos returns (with the keys of
    servo_loads_breakdown() added for the side panels), or the JSON of swash
    servo-loads; None computes swashplate.size_servos(grid, model=model) and,
    with breakdown=True, servo_loads_breakdown(grid, model=model)."""
    if result is None:
        result = _sp.size_servos(grid, model=model)
        if breakdown:
            result.update(servo_loads_breakdown(grid, model=model))
    elif _is_json(result):
        result = _servo_loads_from_json(result)
    data = result
    mechanism = data.get("mechanism") or mechanism_text(model)
    breakdown = "by_rpm" in data and "by_moment" in data
    fig = _figure(16.0 if breakdown else 8.0, 6.6)
    grid = fig.add_gridspec(1, 3 if breakdown else 1, width_ratios=(1.3, 1, 1) if breakdown else None)
    bars = fig.add_subplot(grid[0, 0])
    n_servos = len(data["torque"])
    t = np.abs(np.asarray(data["torque"], dtype=float)) * NMM
    x = np.arange(1, n_servos + 1)
    bars.bar(x, t, color=[SERVO_COLORS[i % len(SERVO_COLORS)] for i in range(n_servos)], width=0.6)
    for i, (xi, ti) in enumerate(zip(x, t)):
        if not data["found"][i]:
            bars.text(xi, 0, "no reachable state", ha="center", va="bottom", fontsize=8)
            continue
        bars.text(xi, ti * 0.5, f"{ti:.0f} N mm\n= {abs(data['torque_kgcm'][i]):.2f} kg cm", ha="center",
                  va="center", fontsize=10, color="w", fontweight="bold")
        bars.text(xi, ti * 1.02, _state_text({k: v[i] for k, v in data["state"].items()}), ha="center",
                  va="bottom", fontsize=8)
    bars.set_xticks(x, [f"servo {i}" for i in x])
    bars.set_ylabel("worst |torque| (N mm)")
    top = max(float(t.max()), 1e-9) * 1.6
    bars.set_ylim(0, top)
    sec = bars.secondary_yaxis("right", functions=(lambda v: v / NMM / KGCM, lambda v: v * NMM * KGCM))
    sec.set_ylabel("worst |torque| (kg cm)")
    bars.set_title("worst torque of each servo and the state where it occurs", fontsize=10)
    bars.grid(alpha=0.3, axis="y")
    if breakdown:
        by_rpm, by_m = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[0, 2])
        rpm, mom = data["by_rpm"]["rpm"], data["by_moment"]["blade_moment_max"]
        # the servos are nearly equal: different dashes and markers keep each visible
        styles = (dict(ls="-", marker="o", ms=7), dict(ls="--", marker="s", ms=5), dict(ls=":", marker="^", ms=5))
        for i in range(n_servos):
            style = dict(color=SERVO_COLORS[i % len(SERVO_COLORS)], lw=1.6, label=f"servo {i + 1}",
                         **styles[i % len(styles)])
            by_rpm.plot(rpm, np.abs(data["by_rpm"]["torque"][:, i]) * NMM, **style)
            by_m.plot(mom, np.abs(data["by_moment"]["torque"][:, i]) * NMM, **style)
        by_rpm.set_xlabel("rotor speed (rpm)")
        by_rpm.set_title("worst torque at each rotor speed\n(every command, azimuth and blade moment)", fontsize=10)
        by_m.set_xlabel("blade-moment amplitude M: the blade moments in [\u2212M, M] (N m)")
        by_m.set_title("worst torque against the blade-moment amplitude\n(every command, rotor speed and azimuth)",
                       fontsize=10)
        for ax in (by_rpm, by_m):
            ax.set_ylabel("worst |torque| (N mm)")
            ax.set_ylim(0, top / 1.6 * 1.1)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower right")
            s2 = ax.secondary_yaxis("right", functions=(lambda v: v / NMM / KGCM, lambda v: v * NMM * KGCM))
            s2.set_ylabel("(kg cm)")
    g, n = data["grid"], data
    extra = ""
    if g.servo_rate_max or g.servo_accel_max:
        extra = f", servo rates \u00b1{g.servo_rate_max:g} rad/s, accelerations \u00b1{g.servo_accel_max:g} rad/s\u00b2"
    fig.suptitle(
        f"Servo sizing of {mechanism}: worst servo torque over {n['states']} steady states (closure: {g.closure})\n"
        f"collective \u00b1{g.collective_max * DEG:g}\u00b0, cyclic 0\u2026{g.cyclic_max * DEG:g}\u00b0 "
        f"\u00d7 {g.directions} directions, {g.rpm_min:g}\u2013{g.rpm_max:g} rpm, "
        f"{g.azimuths} azimuths, |M_b| \u2264 {g.blade_moment_max:g} N m{extra}"
        + (f"; {n['unreachable_commands']} commands unreachable" if n["unreachable_commands"] else "")
        + (f"; {n['failed']} states failed" if n["failed"] else ""),
        fontsize=12)
    return fig


# ---------------------------------------------------------------- stack-fit

STACK_SETTINGS = ("defaults", "best")
STACK_LABELS = {"ardupilot": "ArduPilot", "px4": "PX4", "rotorflight": "Rotorflight"}
MAX_STACK_MAPS = 5  # polar maps per settings row (grid collectives, evenly chosen)


def _stack_fit_from_json(data):
    """The JSON of swash stack-fit --rows as arrays (radians): per row its grid
    'index' (collective, cyclic, direction), 'collective', 'cyclic', 'direction',
    'command'; per settings ('defaults', 'best') the report's row errors
    ('error', (n, 3), NaN for a failed row) and its summary numbers."""
    _need(data, "grid", "defaults", "best")
    if "rows" not in data:
        raise InputError("the stack-fit JSON has no rows: run swash stack-fit --rows (--plot adds them)")
    g, rows = data["grid"], data["rows"]
    if len(rows) != int(g["rows"]):
        raise InputError(f"{len(rows)} rows for a grid of {g['rows']} reachable rows")
    arr = lambda f, shape=(-1,): np.array([f(r) for r in rows], dtype=float).reshape(shape)  # noqa: E731
    out = {"grid": {k: (int(g[k]) if k.endswith("steps") or k == "directions" else float(g[k]))
                    for k in ("collective_max", "collective_steps", "cyclic_max", "cyclic_steps", "directions")},
           "unreachable": int(g.get("unreachable", 0)), "stack": data.get("stack", ""),
           "mechanism": _json_mechanism(data), "variant": data.get("fit", {}).get("variant", ""),
           "index": arr(lambda r: r["index"], (-1, 3)).astype(int), "collective": arr(lambda r: r["collective"]),
           "cyclic": arr(lambda r: r["cyclic"]), "direction": arr(lambda r: r["direction"]),
           "command": arr(lambda r: r["command"], (-1, 3))}
    for k in STACK_SETTINGS:
        s = data[k]
        out[k] = {"error": arr(lambda r: [math.nan] * 3 if r[k] is None else r[k], (-1, 3)),
                  **{key: s[key] for key in ("rows", "failed", "error_max", "error_rms", "worst_command",
                                             "collective_from_cyclic")}}
    return out


def stack_fit_arrays(result):
    """What stack_fit draws (radians), from the JSON of swash stack-fit --rows
    or _stack_fit_from_json's arrays: for 'defaults' and 'best', 'error' (n, 3)
    (the report's rows, as given), 'worst' (n,): each row's largest |component|
    (NaN: failed), the y of the scatter panel, and 'map' (nc, na, nd): 'worst'
    at its grid cell, zero cyclic spread over the directions, NaN where no row
    is, the polar maps; 'collectives': the collective indices mapped,
    'collective_values' (nc,), 'cyclic_values' (na,), 'direction_values' (nd,)."""
    if _is_json(result):
        result = _stack_fit_from_json(result)
    g = result["grid"]
    nc, na, nd = g["collective_steps"], g["cyclic_steps"], g["directions"]
    value = lambda lo, hi, n: np.array([lo]) if n == 1 else lo + (hi - lo) * np.arange(n) / (n - 1)  # noqa: E731
    ic, ia, idir = result["index"].T
    out = {"collective_values": value(-g["collective_max"], g["collective_max"], nc),
           "cyclic_values": value(0.0, g["cyclic_max"], na), "direction_values": 2 * math.pi * np.arange(nd) / nd,
           "collectives": sorted({int(round(x)) for x in np.linspace(0, nc - 1, min(nc, MAX_STACK_MAPS))})}
    for k in STACK_SETTINGS:
        e = np.asarray(result[k]["error"], dtype=float)
        with np.errstate(invalid="ignore"):
            worst = np.max(np.abs(e), axis=1) if e.size else np.zeros(0)
        m = np.full((nc, na, nd), np.nan)
        for r in range(len(worst)):
            if ia[r] == 0:
                m[ic[r], 0, :] = worst[r]
            else:
                m[ic[r], ia[r], idir[r]] = worst[r]
        out[k] = {"error": e, "worst": worst, "map": m}
    return out


def stack_fit(result):
    """A flight stack's blade-pitch error against the exact mixer over the
    command grid, its defaults (top) beside its best settings (bottom): polar
    maps of the worst error component at the grid collectives (angle: the
    cyclic direction, radius: the cyclic magnitude, both in degrees) and every
    row's error against the cyclic magnitude.

    result: the JSON of swash stack-fit --rows (or _stack_fit_from_json's
    arrays). There is no binding of the fit, so nothing is computed here."""
    if _is_json(result):
        result = _stack_fit_from_json(result)
    data = result
    a = stack_fit_arrays(data)
    from matplotlib import colormaps, colors

    g = data["grid"]
    coll, cyc, dirs = _deg(a["collective_values"]), _deg(a["cyclic_values"]), a["direction_values"]
    nd = g["directions"]
    maps = a["collectives"]
    fig = _figure(3.4 * len(maps) + 5.6, 8.8)
    grid = fig.add_gridspec(2, len(maps) + 1, width_ratios=[1.0] * len(maps) + [1.45])
    theta_edges = np.linspace(-math.pi / nd, 2 * math.pi - math.pi / nd, nd + 1)
    r_edges = np.clip(_edges(cyc), 0.0, None)
    if len(cyc) == 1:
        r_edges = np.array([0.0, max(float(cyc[0]), 1.0)])
    cmap = colormaps["magma_r"]
    norm_coll = colors.Normalize(-(g["collective_max"] * DEG or 1.0), g["collective_max"] * DEG or 1.0)
    line_cmap = lambda x: colormaps["viridis"](0.9 * x)  # noqa: E731
    stack = STACK_LABELS.get(data["stack"], data["stack"])
    for row, k in enumerate(STACK_SETTINGS):
        s = data[k]
        worst, m = a[k]["worst"], a[k]["map"]
        vmax = float(np.nanmax(worst)) * DEG if np.isfinite(worst).any() else 0.0
        vmax = vmax or 1e-6
        wi = int(np.nanargmax(worst)) if np.isfinite(worst).any() else -1
        mesh, polar = None, []
        for col, i in enumerate(maps):
            ax = fig.add_subplot(grid[row, col], projection="polar")
            polar.append(ax)
            mesh = ax.pcolormesh(theta_edges, r_edges, _deg(m[i]), cmap=cmap, vmin=0.0, vmax=vmax, shading="flat")
            if wi >= 0 and data["index"][wi][0] == i:
                ax.plot([data["direction"][wi]], [data["cyclic"][wi] * DEG], marker="o", ms=9, mfc="none",
                        mec="tab:cyan", mew=2.2)
            ax.set_ylim(0, r_edges[-1])
            ax.set_rlabel_position(112.5)
            ax.tick_params(labelsize=7)
            ax.set_title(f"\u03b80 = {coll[i]:+.1f}\u00b0", fontsize=10, pad=10)
            if row == 1:
                ax.set_xlabel("angle: cyclic direction \u03c8 (deg)\nradius: cyclic |c| (deg)", fontsize=8)
        fig.colorbar(mesh, ax=polar, shrink=0.8, pad=0.02, location="right",
                     label="worst |delivered \u2212 commanded| (deg)")
        sc = fig.add_subplot(grid[row, len(maps)])
        for i in range(g["collective_steps"]):
            sel = data["index"][:, 0] == i
            if sel.any():
                order = np.argsort(data["cyclic"][sel], kind="stable")
                sc.plot(_deg(data["cyclic"][sel][order]), _deg(worst[sel][order]), "o", ms=3.5, alpha=0.8,
                        color=line_cmap(norm_coll(coll[i])), label=f"\u03b80 = {coll[i]:+.1f}\u00b0")
        sc.axhline(s["error_max"] * DEG, color="tab:red", lw=1.0, ls="--",
                   label=f"worst {s['error_max'] * DEG:.3f}\u00b0")
        sc.axhline(s["error_rms"] * DEG, color="0.4", lw=1.0, ls=":", label=f"RMS {s['error_rms'] * DEG:.3f}\u00b0")
        sc.set_xlabel("cyclic magnitude |c| (deg)")
        sc.set_ylabel("worst blade-pitch error of the row (deg)")
        sc.set_ylim(0, vmax * 1.12)
        sc.grid(alpha=0.3)
        sc.legend(fontsize=7, loc="upper left", ncol=2)
        wc = s["worst_command"]
        title = (f"{k}: worst {s['error_max'] * DEG:.3f}\u00b0, RMS {s['error_rms'] * DEG:.3f}\u00b0, "
                 f"collective from cyclic {s['collective_from_cyclic'] * DEG:.3f}\u00b0")
        if wc is not None:
            title += (f"\nworst at (\u03b80, \u03b8az0, \u03b8az90) = ({wc[0] * DEG:.1f}, {wc[1] * DEG:.1f}, "
                      f"{wc[2] * DEG:.1f})\u00b0 (cyan)")
        if s["failed"]:
            title += f"\n{s['failed']} of {s['rows']} rows do not assemble (blank)"
        sc.set_title(title, fontsize=9)
    fig.suptitle(
        f"{stack} on {data['mechanism']}: blade-pitch error of the stack's mixer against the exact mixer, "
        f"defaults (top) and best settings (bottom: {data['variant']})\n"
        f"grid: collective \u00b1{g['collective_max'] * DEG:.4g}\u00b0 ({g['collective_steps']}) \u00d7 "
        f"cyclic 0\u2026{g['cyclic_max'] * DEG:.4g}\u00b0 ({g['cyclic_steps']}) \u00d7 {nd} directions"
        + (f", {data['unreachable']} rows unreachable" if data["unreachable"] else "")
        + "; error = max over (\u03b80, \u03b8az0, \u03b8az90) of |delivered \u2212 commanded|",
        fontsize=12)
    return fig


# ---------------------------------------------------------------- tolerance

MAX_TOLERANCE_BARS = 15


def _tolerance_from_json(data):
    """The JSON of swash tolerance as what tolerance() draws (radians, SI):
    'quantities' (key, kind, contribution, required, tolerance) in ranking
    order, 'map' rows (collective, cyclic, direction, rss, worst_case), the
    'uncertainty' and 'target'."""
    _need(data, "quantities", "ranking", "map", "uncertainty", "target")
    by_key = {q["key"]: q for q in data["quantities"]}
    ranked = [by_key[k] for k in data["ranking"]]
    return {"quantities": ranked, "map": data["map"], "uncertainty": data["uncertainty"],
            "target": float(data["target"]), "mechanism": _json_mechanism(data),
            "readings": data.get("readings_needed", {}).get("count")}


def tolerance(result):
    """The exact mixer's blade-pitch uncertainty from the tolerances of a
    measured description: left, each quantity's 2-sigma contribution at its
    worst envelope point (the largest MAX_TOLERANCE_BARS, degrees) against the
    target; right, the 2-sigma (RSS) over the envelope, one polar map per
    collective (angle: cyclic direction, radius: cyclic magnitude).

    result: the JSON of swash tolerance (or _tolerance_from_json's dict)."""
    if _is_json(result):
        result = _tolerance_from_json(result)
    from matplotlib import colormaps

    q = result["quantities"][:MAX_TOLERANCE_BARS]
    rows = result["map"]
    colls = sorted({round(r["collective"], 12) for r in rows})
    fig = _figure(5.5 + 3.3 * len(colls), 5.2)
    grid = fig.add_gridspec(1, len(colls) + 1, width_ratios=[1.7] + [1.0] * len(colls))
    ax = fig.add_subplot(grid[0, 0])
    y = np.arange(len(q))[::-1]
    contrib = np.array([x["contribution"] for x in q]) * DEG
    colors = ["tab:red" if x["kind"] == "neutral" else "tab:blue" if x["kind"] == "length" else "tab:green" for x in q]
    ax.barh(y, contrib, color=colors)
    ax.set_yticks(y, [x["key"] for x in q], fontsize=8)
    ax.axvline(result["target"] * DEG, color="k", ls="--", lw=1, label=f"target {result['target'] * DEG:.3g}\u00b0")
    ax.set_xscale("log")
    ax.set_xlabel("2-sigma blade-pitch contribution at its worst command (deg)")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3, axis="x")
    ax.set_title("red: servo neutrals, blue: lengths, green: angles", fontsize=9)
    cmap = colormaps["magma_r"]
    vmax = max(2 * r["rss"] for r in rows) * DEG or 1e-6
    mesh = None
    polar = []
    for k, c in enumerate(colls):
        pa = fig.add_subplot(grid[0, k + 1], projection="polar")
        polar.append(pa)
        sel = [r for r in rows if abs(r["collective"] - c) < 1e-12]
        th = [r["direction"] for r in sel]
        rad = [r["cyclic"] * DEG for r in sel]
        val = [2 * r["rss"] * DEG for r in sel]
        mesh = pa.scatter(th, rad, c=val, cmap=cmap, vmin=0, vmax=vmax, s=60)
        pa.set_ylim(0, max(max(rad), 1.0) * 1.15)
        pa.tick_params(labelsize=7)
        pa.set_title(f"\u03b80 = {c * DEG:+.1f}\u00b0", fontsize=10, pad=10)
        pa.set_xlabel("angle: cyclic direction (deg)\nradius: cyclic (deg)", fontsize=8)
    fig.colorbar(mesh, ax=polar, shrink=0.8, pad=0.02, label="2-sigma blade-pitch uncertainty, RSS (deg)")
    u = result["uncertainty"]
    mc = u.get("monte_carlo", {})
    title = (f"{result['mechanism']}: blade-pitch uncertainty of the exact mixer from the measured description's "
             f"tolerances\nworst case {u['worst_case'] * DEG:.3f}\u00b0, 2\u03c3 RSS {u['rss_2sigma'] * DEG:.3f}\u00b0")
    if mc.get("samples"):
        title += f", 2\u03c3 Monte Carlo {2 * mc['sigma'] * DEG:.3f}\u00b0 ({mc['samples']} draws)"
    if result.get("readings") is not None:
        title += f"; {result['readings']} pitch-gauge readings bring it below {result['target'] * DEG:.3g}\u00b0"
    fig.suptitle(title, fontsize=11)
    return fig


PLOTS = {"compare-mixers": compare_mixers, "workspace": workspace, "pitch-curve": pitch_curve,
         "servo-loads": servo_loads, "stack-fit": stack_fit, "tolerance": tolerance}
FROM_JSON = {"compare-mixers": _compare_from_json, "workspace": _workspace_from_json,
             "pitch-curve": _pitch_curve_from_json, "servo-loads": _servo_loads_from_json,
             "stack-fit": _stack_fit_from_json, "tolerance": _tolerance_from_json}


def draw(kind: str, data: dict):
    """The figure of `kind` (a swash command name) for its JSON `data` (what swash --plot passes)."""
    kind = kind.replace("_", "-")
    if kind not in PLOTS:
        raise InputError(f"unknown plot '{kind}' (expected one of: {', '.join(KINDS)})")
    if not isinstance(data, dict):
        raise InputError("the JSON is not an object")
    if data.get("command", kind) != kind:
        raise InputError(f"the JSON is the output of swash {data['command']}, not of swash {kind}")
    try:
        return PLOTS[kind](FROM_JSON[kind](data))
    except (KeyError, IndexError, TypeError) as e:
        raise InputError(f"the JSON does not have what the {kind} plot needs ({type(e).__name__}: {e})") from e


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swashplate.flight_plots", description=__doc__.split("\n\n")[0])
    ap.add_argument("kind", help="the swash command: " + ", ".join(KINDS))
    ap.add_argument("input", help="its JSON output ('-': stdin)")
    ap.add_argument("output", help="the image to write")
    ap.add_argument("--format", choices=("png", "svg"), default=None, help="image format (default: from the name)")
    ap.add_argument("--dpi", type=int, default=110, help="resolution of a PNG (default 110)")
    a = ap.parse_args(argv)
    prog = "flight_plots"
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure  # noqa: F401
    except ImportError as e:
        print(f"{prog}: matplotlib is not available ({e}); install python3-matplotlib", file=sys.stderr)
        return 2
    fmt = a.format or a.output.rsplit(".", 1)[-1].lower()
    if fmt not in ("png", "svg"):
        print(f"{prog}: cannot tell the image format of '{a.output}' (use --format png|svg)", file=sys.stderr)
        return 2
    try:
        if a.input == "-":
            data = json.load(sys.stdin)
        else:
            with open(a.input, encoding="utf-8") as f:
                data = json.load(f)
        fig = draw(a.kind, data)
    except (OSError, ValueError) as e:  # InputError and json.JSONDecodeError are ValueErrors
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    fig.savefig(a.output, format=fmt, dpi=a.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
