"""Plots of the flight-controller commands of swash (docs/flight.md), drawn from their JSON alone.

    python3 -m swashplate.flight_plots KIND IN.json OUT.png [--format png|svg] [--dpi 120]

KIND is the swash command whose JSON output IN.json is ('-' reads stdin):

 compare-mixers  the worst blade-pitch error of each linear law over collective x cyclic
                 (needs the rows: ``swash compare-mixers --rows``), the plate height at zero
                 collective against the cyclic, and the collective-cyclic coupling;
 workspace       polar plot of the largest cyclic in each direction, one curve per
                 collective, and the zero-collective limit marked with its binding constraint;
 pitch-curve     theta_b1 and theta_b2 over one revolution with the commanded and the
                 delivered collective and cyclic, and the harmonics of theta_b1;
 servo-loads     the worst torque of each servo (N mm and kg cm) with its state, and, when
                 the JSON has them (``--breakdown``), the worst torques against the rotor
                 speed and against the blade-moment amplitude.

``swash KIND ... --plot OUT.png`` runs this module with the command's JSON. The JSON is in SI
units and radians; the axes show degrees, mm and N mm. Exit status 2 for unusable input or a
missing matplotlib, 0 on success. The functions return ``matplotlib.figure.Figure`` objects
(no pyplot, no global backend change): ``fig = workspace(json.load(f))``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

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
SERVO_COLORS = ("tab:red", "tab:green", "tab:blue")
KINDS = ("compare-mixers", "workspace", "pitch-curve", "servo-loads")


class InputError(ValueError):
    """The JSON is not what the plot needs (exit status 2)."""


def _figure(width, height):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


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


def _travel_text(data):
    t = data.get("servo_travel")
    if not t:
        return ""
    lo, hi = {round(a * DEG, 2) for a, _ in t}, {round(b * DEG, 2) for _, b in t}
    if len(lo) == 1 and len(hi) == 1 and -next(iter(lo)) == next(iter(hi)):
        return f"servo travel \u00b1{next(iter(hi)):g}\u00b0"
    return "servo travel " + ", ".join(f"[{a * DEG:.4g}, {b * DEG:.4g}]\u00b0" for a, b in t)


# ---------------------------------------------------------------- compare-mixers

def _compare_arrays(data):
    g = data["grid"]
    nc, na, nd = int(g["collective_steps"]), int(g["cyclic_steps"]), int(g["directions"])
    rows = data["rows"]
    if len(rows) != nc * na * nd:
        raise InputError(f"{len(rows)} rows for a {nc} x {na} x {nd} grid")
    coll = np.array([rows[i * na * nd]["collective"] for i in range(nc)])
    cyc = np.array([rows[j * nd]["cyclic"] for j in range(na)])
    out = {"coll": coll, "cyc": cyc, "nc": nc, "na": na, "nd": nd}
    for law in LAWS:
        err = np.full((nc, na, nd), np.nan)
        ecoll = np.full((nc, na, nd), np.nan)
        ecyc = np.full((nc, na, nd, 2), np.nan)
        for n, r in enumerate(rows):
            lr = r[law]
            if not (r["reachable"] and lr["status"] == "ok" and lr["within_travel"]):
                continue
            i, rest = divmod(n, na * nd)
            j, k = divmod(rest, nd)
            e = lr["error"]
            err[i, j, k] = lr["error_max"]
            ecoll[i, j, k] = e[0]
            ecyc[i, j, k] = (e[1] - e[0], e[2] - e[0])
        out[law] = (err, ecoll, ecyc)
    return out


def compare_mixers(data: dict):
    """Error maps of the linear laws, the plate drop and the coupling."""
    _need(data, "grid", "summary", "plate_drop")
    if "rows" not in data:
        raise InputError("the compare-mixers JSON has no rows: run swash compare-mixers --rows (--plot adds them)")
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
        if s["worst_row"] >= 0:
            wc = s["worst_command"]
            i = int(np.argmin(np.abs(a["coll"] - wc[0])))
            j = int(np.argmin(np.abs(a["cyc"] - s["worst_cyclic"])))
            ex, ey = _edges(coll_deg), _edges(cyc_deg)
            ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j], fill=False, ec="tab:cyan",
                                   lw=2.5, zorder=4))
            title += (f"\nworst {s['error_max'] * DEG:.3f}\u00b0 at \u03b80 = {wc[0] * DEG:.1f}\u00b0, "
                      f"cyclic {s['worst_cyclic'] * DEG:.1f}\u00b0 toward {s['worst_direction'] * DEG:.0f}\u00b0")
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
    c = _deg([d["cyclic"] for d in pd])
    drop_ax.plot(c, [d["h_exact"] * 1e3 for d in pd], color="k", lw=2, label="exact mixer: h(\u03b80) kept")
    for law, key, ls in (("linear", "h_linear", "-"), ("linear_arm_horn", "h_arm_horn", "-"),
                         ("linear_arm", "h_arm", (0, (4, 3)))):
        lo = np.array([d[key][0] for d in pd]) * 1e3
        hi = np.array([d[key][1] for d in pd]) * 1e3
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
    g = data["grid"]
    fig.suptitle("Linear mixing vs the exact mixer: blade pitch each law delivers on the exact mechanism "
                 f"(closure: {data.get('model', 'exact')})\n"
                 f"grid: collective \u00b1{g['collective_max'] * DEG:g}\u00b0 ({g['collective_steps']}) \u00d7 "
                 f"cyclic 0\u2026{g['cyclic_max'] * DEG:g}\u00b0 ({g['cyclic_steps']}) \u00d7 {g['directions']} "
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


def workspace(data: dict):
    """Polar plot of the true cyclic limit, one curve per collective, and the
    zero-collective limit marked with its binding constraint."""
    _need(data, "grid", "rows", "zero_collective", "collective_range")
    from matplotlib import colormaps, colors

    g = data["grid"]
    nc, nd = int(g["collective_steps"]), int(g["directions"])
    rows = data["rows"]
    if len(rows) != nc * nd:
        raise InputError(f"{len(rows)} rows for a {nc} x {nd} grid")
    fig = _figure(15.0, 7.6)
    left = fig.add_subplot(1, 2, 1, projection="polar")
    right = fig.add_subplot(1, 2, 2, projection="polar")
    cmax = g["collective_max"] * DEG or 1.0
    norm = colors.Normalize(-cmax, cmax)
    base = colormaps["plasma"]
    cmap = lambda x: base(0.85 * x)  # noqa: E731  (no pale yellow)
    for i in range(nc):
        rr = rows[i * nd:(i + 1) * nd]
        th = np.array([r["direction"] for r in rr] + [rr[0]["direction"] + 2 * math.pi])
        rad = _deg([r["max_cyclic"] for r in rr] + [rr[0]["max_cyclic"]])
        t0 = rr[0]["collective"] * DEG
        left.plot(th, rad, color=cmap(norm(t0)), lw=1.5, label=f"\u03b80 = {t0:+.1f}\u00b0")
    z = data["zero_collective"]["rows"]
    th0 = np.array([r["direction"] for r in z] + [z[0]["direction"] + 2 * math.pi])
    r0 = _deg([r["max_cyclic"] for r in z] + [z[0]["max_cyclic"]])
    left.plot(th0, r0, "k--", lw=1.4, label="\u03b80 = 0 exactly")
    left.set_title("largest cyclic in each direction, one curve per collective", fontsize=11, pad=18)
    left.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), title="collective", title_fontsize=8)

    right.plot(th0, r0, color="0.5", lw=1.0, zorder=1)
    groups = {}
    for r in z:
        groups.setdefault((r["constraint"], int(r["index"])), []).append(r)
    markers = {"servo_max": "^", "servo_min": "v", "lower_rod": "s", "upper_rod": "D", "none": "o"}
    for (kind, idx), rr in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        color = SERVO_COLORS[idx - 1] if kind.startswith("servo") and 1 <= idx <= 3 else "k"
        right.scatter([r["direction"] for r in rr], _deg([r["max_cyclic"] for r in rr]), s=22, zorder=3,
                      marker=markers.get(kind, "o"), color=color, label=_constraint_label(kind, idx))
    zmin, zmax = data["zero_collective"]["min"], data["zero_collective"]["max"]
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
    rmax = max(float(np.nanmax(r0)),
               max(float(np.nanmax(_deg([r["max_cyclic"] for r in rows]))), 1e-3)) * 1.08
    for ax in (left, right):
        ax.set_ylim(0, rmax)
        ax.set_rlabel_position(112.5)
        ax.tick_params(labelsize=8)
        ax.set_xlabel("direction \u03c8 of the cyclic (azimuth of blade 1's pitch peak); radius: |c| (deg)",
                      fontsize=9)
    cr = data["collective_range"]
    fig.suptitle("True cyclic limit: the largest cyclic the servos and rods reach, by direction "
                 f"(exact mixer, closure: {data.get('model', 'exact')}, {_travel_text(data)})\n"
                 f"collective range at zero cyclic: {cr['min'] * DEG:.2f}\u00b0 "
                 f"({_constraint_label(cr['at_min']['constraint'], cr['at_min']['index'])}) to "
                 f"{cr['max'] * DEG:+.2f}\u00b0 "
                 f"({_constraint_label(cr['at_max']['constraint'], cr['at_max']['index'])})", fontsize=12)
    return fig


# ---------------------------------------------------------------- pitch-curve

def pitch_curve(data: dict):
    """theta_b1, theta_b2 over a revolution with the commanded and delivered
    collective and cyclic, and the harmonic content of theta_b1."""
    _need(data, "input", "harmonics", "samples")
    s = data["samples"]
    psi = np.array([x["azimuth"] for x in s])
    b1, b2 = np.array([x["theta_b1"] for x in s]), np.array([x["theta_b2"] for x in s])
    cmd, h = data["input"], data["harmonics"]
    c0, c90 = cmd["az0"] - cmd["collective"], cmd["az90"] - cmd["collective"]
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
    top.plot(wrap, np.append(b1, b1[0]) * DEG, color="tab:red", lw=2.0, label=r"$\theta_{b1}$ (blade 1)")
    top.plot(wrap, np.append(b2, b2[0]) * DEG, color="tab:blue", lw=2.0, label=r"$\theta_{b2}$ (blade 2)")
    top.plot(fine * DEG, commanded * DEG, color="0.3", lw=1.2, ls=":",
             label=r"commanded: $\theta_0 + c_0\cos\psi + c_{90}\sin\psi$")
    top.plot(fine * DEG, delivered * DEG, color="tab:red", lw=1.0, ls="--",
             label=r"delivered first harmonic: $a_0 + a_1\cos\psi + b_1\sin\psi$")
    top.axhline(cmd["collective"] * DEG, color="0.3", lw=0.8, ls=":")
    top.axhline(h["collective"] * DEG, color="tab:red", lw=0.8, ls="--")
    top.plot([0, 90, 360], np.array([cmd["az0"], cmd["az90"], cmd["az0"]]) * DEG, "ko", mfc="w", ms=7,
             label=r"commanded $\theta_{az0}$, $\theta_{az90}$")
    top.set_xlim(0, 360)
    top.set_xticks(range(0, 361, 30))
    top.set_xlabel("rotor azimuth \u03c8 of blade 1 (deg)")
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
    dev.set_xlabel("rotor azimuth \u03c8 (deg)")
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

    err = data.get("error", {})
    fig.suptitle(
        "Blade pitch over one revolution: commanded vs delivered "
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
           f"M_b = ({st['loads'][0]:+.2f},\n{st['loads'][1]:+.2f}) N m")
    if any(st["servo_rate"]) or any(st["servo_accel"]):
        txt += ("\nrates (" + ", ".join(f"{v:g}" for v in st["servo_rate"]) + ") rad/s"
                "\naccel (" + ", ".join(f"{v:g}" for v in st["servo_accel"]) + ") rad/s\u00b2")
    return txt


def servo_loads(data: dict):
    """Worst torque per servo (N mm, kg cm) with its state; by rotor speed and
    by blade-moment amplitude when the JSON has the breakdown."""
    _need(data, "grid", "counts", "servos")
    breakdown = "by_rpm" in data and "by_moment" in data
    fig = _figure(16.0 if breakdown else 8.0, 6.6)
    grid = fig.add_gridspec(1, 3 if breakdown else 1, width_ratios=(1.3, 1, 1) if breakdown else None)
    bars = fig.add_subplot(grid[0, 0])
    sv = data["servos"]
    t = np.array([abs(s["torque"]) for s in sv]) * NMM
    x = np.arange(1, len(sv) + 1)
    bars.bar(x, t, color=SERVO_COLORS[:len(sv)], width=0.6)
    for xi, s, ti in zip(x, sv, t):
        if not s["found"]:
            bars.text(xi, 0, "no reachable state", ha="center", va="bottom", fontsize=8)
            continue
        bars.text(xi, ti * 0.5, f"{ti:.0f} N mm\n= {abs(s['torque_kgcm']):.2f} kg cm", ha="center", va="center",
                  fontsize=10, color="w", fontweight="bold")
        bars.text(xi, ti * 1.02, _state_text(s["state"]), ha="center", va="bottom", fontsize=8)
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
        rpm = [r["rpm"] for r in data["by_rpm"]]
        mom = [r["blade_moment_max"] for r in data["by_moment"]]
        # the three servos are nearly equal: different dashes and markers keep each visible
        styles = (dict(ls="-", marker="o", ms=7), dict(ls="--", marker="s", ms=5), dict(ls=":", marker="^", ms=5))
        for i in range(3):
            by_rpm.plot(rpm, [abs(r["torque"][i]) * NMM for r in data["by_rpm"]], color=SERVO_COLORS[i], lw=1.6,
                        label=f"servo {i + 1}", **styles[i])
            by_m.plot(mom, [abs(r["torque"][i]) * NMM for r in data["by_moment"]], color=SERVO_COLORS[i], lw=1.6,
                      label=f"servo {i + 1}", **styles[i])
        by_rpm.set_xlabel("rotor speed (rpm)")
        by_rpm.set_title("worst torque at each rotor speed\n(every command, azimuth and blade moment)", fontsize=10)
        by_m.set_xlabel("blade-moment amplitude M: M_b1, M_b2 in [\u2212M, M] (N m)")
        by_m.set_title("worst torque against the blade-moment amplitude\n(every command, rotor speed and azimuth)",
                       fontsize=10)
        for ax in (by_rpm, by_m):
            ax.set_ylabel("worst |torque| (N mm)")
            ax.set_ylim(0, top / 1.6 * 1.1)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower right")
            s2 = ax.secondary_yaxis("right", functions=(lambda v: v / NMM / KGCM, lambda v: v * NMM * KGCM))
            s2.set_ylabel("(kg cm)")
    g, n = data["grid"], data["counts"]
    extra = ""
    if g["servo_rate_max"] or g["servo_accel_max"]:
        extra = f", servo rates \u00b1{g['servo_rate_max']:g} rad/s, accelerations \u00b1{g['servo_accel_max']:g} rad/s\u00b2"
    fig.suptitle(
        f"Servo sizing: worst servo torque over {n['states']} steady states (closure: {data.get('model', 'exact')})\n"
        f"collective \u00b1{g['collective_max'] * DEG:g}\u00b0, cyclic 0\u2026{g['cyclic_max'] * DEG:g}\u00b0 "
        f"\u00d7 {g['directions']} directions, {g['rpm_min']:g}\u2013{g['rpm_max']:g} rpm, "
        f"{g['azimuths']} azimuths, |M_b| \u2264 {g['blade_moment_max']:g} N m{extra}"
        + (f"; {n['unreachable_commands']} commands unreachable" if n["unreachable_commands"] else "")
        + (f"; {n['failed']} states failed" if n["failed"] else ""),
        fontsize=12)
    return fig


PLOTS = {"compare-mixers": compare_mixers, "workspace": workspace, "pitch-curve": pitch_curve,
         "servo-loads": servo_loads}


def draw(kind: str, data: dict):
    """The figure of `kind` (a swash command name) for its JSON `data`."""
    kind = kind.replace("_", "-")
    if kind not in PLOTS:
        raise InputError(f"unknown plot '{kind}' (expected one of: {', '.join(KINDS)})")
    if not isinstance(data, dict):
        raise InputError("the JSON is not an object")
    if data.get("command", kind) != kind:
        raise InputError(f"the JSON is the output of swash {data['command']}, not of swash {kind}")
    try:
        return PLOTS[kind](data)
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
