"""The paper's Figures 7-11 for its numerical example (docs/model.md, section 6),
on any mechanism.

    python3 -m swashplate.figures [--out DIR] [--formats png,svg] [--dt 1e-3] [--t-end 2] [--am 0.6]
                                  [--commands FILE.csv] [--no-reference]
                                  [--params FILE | --template NAME]

writes fig07_servo_angles, fig08_blade_pitch, fig09_servo_torques,
fig10_inertia_gravity and fig11_body_shares as PNG and SVG:

 7. servo angles prescribed vs recovered by inverse kinematics from the plate
    pose (the library's tracked pose, and Simbody's), with relative errors;
 8. blade pitches, exact closure vs the paper's planar closure (vs Simbody);
 9. servo torques, complete model and simplified model (vs Simbody);
10. servo torques from inertia and gravity alone (A_m = 0);
11. each body's share of each servo's torque.

Each figure's subtitle names what was computed: the scenario (its servo
trajectories, rotor speed and blade-moment amplitude; "paper example" when
it is the paper's) and the mechanism ("Table 1 data", a template by its name,
or the parameter file of --params); its title names the closure of every
curve. On a mechanism of n servos and n_b blades the figures have n servo
rows and n_b blade curves; the paper's planar closure is drawn only for the
paper's rotor topology (Model.closures), and a servo the scenario does not
drive (the fourth of a 4-servo plate) follows the plate.

--t-end and --am change the paper's scenario (its end time and blade-moment
amplitude); --commands runs a command history instead of its servo motion
(the CSV of `swash simulate --commands`, docs/cli.md), with the scenario's
rotor speed and moments where the file has no columns for them, so that any
helicopter can get its figures from its own motion.

The Simbody reference curves are drawn when the build has
``swashplate.reference`` (CMake target swashplate_reference); otherwise the
figures say that they are omitted. With 4 servos the reference shares the
torques in another way (servos 1-3 carry the load), so its servo torques are
not drawn beside ours. The computations use SI units and
radians; only the axes show degrees and N mm.

The functions build figures with ``matplotlib.figure.Figure`` (no pyplot, no
global backend change), so they can also be used from a notebook:
``fig = figure9(compute(model=swashplate.Model(swashplate.Params.template("h3-120"))))``.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
from matplotlib.figure import Figure

from . import KinematicsError, Model, PARTS, Params, Scenario, servo_angles, simulate, stack_parts
from .flight_plots import mechanism_text

#: File names (without extension) of the figures, in the paper's order.
NAMES = ("fig07_servo_angles", "fig08_blade_pitch", "fig09_servo_torques", "fig10_inertia_gravity",
         "fig11_body_shares")

NMM = 1e3  # N m -> N mm
TABLE1 = "Table 1 data"
NO_REFERENCE = "Simbody reference not available in this build (swashplate.reference): its curves are omitted"
REFERENCE_OFF = "Simbody reference curves omitted on request (--no-reference)"
NO_PAPER = "the paper's planar closure applies to the paper's rotor only: exact closure alone"
COLORS = ("tab:red", "tab:green", "tab:blue", "tab:purple")
BLADE_COLORS = ("tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive")
PART_LABELS = {"arms": "servo arms", "plate": "non-rotating plate", "ring": "rotating ring",
               "grips": "blade grips", "blades": "blades (inertia)", "lower_rods": "pushrods",
               "upper_rods": "pitch links", "loads": r"blade loads $M_b$"}


def _load_reference():
    try:
        from . import reference
    except ImportError:
        return None
    return reference


def _wave(w) -> str:
    """One term A sin(w1 t + p1) cos(w2 t + p2) in LaTeX, constant factors kept."""
    def arg(f, p):
        t = f"{f:g}t" if f else ""
        if p:
            t = f"{t} {'+' if p > 0 else '-'} {abs(p):g}" if t else f"{p:g}"
        return t if f and not p else f"({t or 0})"
    cos = "" if w.w2 == 0 and w.p2 == 0 else rf"\,\cos {arg(w.w2, w.p2)}"
    return rf"{w.amplitude:g}\,\sin {arg(w.w1, w.p1)}{cos}"


def describe(scenario: Scenario, mechanism: str = TABLE1, commands: str | None = None) -> str:
    """The scenario and the mechanism in words, for a subtitle: "paper example:
    phi_1 = 0.4 sin 13t cos 12t, ..., rotor 150 rpm, A_m = 600 N mm,\nTable 1 data"
    (the mechanism on a line of its own); for a command history, "command
    history FILE" in place of the servo motion."""
    if commands is not None:
        return (f"command history {os.path.basename(commands)} (rotor {scenario.rotor_speed * 30 / np.pi:g} rpm "
                f"and $A_m$ = {scenario.moment_amplitude * NMM:g} N mm where it has no columns),\n{mechanism}")
    servos = []
    for i, traj in enumerate(scenario.servos):
        terms = [_wave(w) for w in traj.terms]
        if traj.offset or not terms:
            terms.insert(0, f"{traj.offset:g}")
        servos.append(rf"$\varphi_{i + 1} = {' + '.join(terms)}$")
    text = (", ".join(servos) + f" rad, rotor {scenario.rotor_speed * 30 / np.pi:g} rpm, "
            + f"$A_m$ = {scenario.moment_amplitude * NMM:g} N mm,\n{mechanism}")
    paper = Scenario.paper()
    same = all(getattr(scenario, k) == getattr(paper, k) for k in
               ("rotor_speed", "rotor_phase", "moment_amplitude", "moment_frequency"))
    if same and [repr(t) for t in scenario.servos] == [repr(t) for t in paper.servos]:
        text = "paper example: " + text
    return text


NO_REFERENCE_HISTORY = "the Simbody reference runs scenarios only: its curves are omitted for a command history"


def compute(scenario: Scenario | None = None, model: Model | Params | None = None, reference: bool = True,
            mechanism: str | None = None, commands: str | None = None) -> dict:
    """Everything the figures draw, for `scenario` (the paper's example when
    None) and its twin with A_m = 0, on `model` (Table 1 when None).
    `mechanism` names the model in the subtitles (default: "Table 1 data" for
    Table 1, a template by its name, else its servo layout and rotor). Keys:
    scenario, mechanism, servo_count, blades, exact, paper (None when the
    rotor takes only the exact closure), inertia (simulate results), phi_ik
    (servo angles from the exact poses), paper_note, and, when the Simbody
    reference is available and asked for, ref, ref_inertia and ref_phi_ik
    (else None, and reference_note says why). `commands`: the path of a
    command history run instead of the scenario's servo motion (simulate's
    commands=); the scenario fills in what the file leaves out."""
    m = Model() if model is None else model if isinstance(model, Model) else Model(model)
    sc = Scenario.paper() if scenario is None else scenario.copy()
    if mechanism is None:
        mechanism = TABLE1 if m.params.to_toml() == Params.table1().to_toml() else mechanism_text(model)
    data = {
        "scenario": sc,
        "commands": None if commands is None else os.fspath(commands),
        "mechanism": mechanism,
        "servo_count": m.servo_count,
        "blades": m.blades,
        "exact": simulate(sc, "exact", model=m, commands=commands),
        "paper": simulate(sc, "paper", model=m, commands=commands) if "paper" in m.closures else None,
        "paper_note": None if "paper" in m.closures else NO_PAPER,
        "inertia": simulate(sc, "exact", model=m, commands=commands, loads=False),
    }
    data["phi_ik"] = servo_angles(data["exact"]["pose"], model=m)
    data["ref"] = data["ref_inertia"] = data["ref_phi_ik"] = None
    ref = _load_reference() if reference and commands is None else None
    data["reference_note"] = (None if ref is not None else REFERENCE_OFF if not reference
                              else NO_REFERENCE_HISTORY if commands is not None else NO_REFERENCE)
    if ref is not None:
        zero = sc.copy()
        zero.moment_amplitude = 0.0
        data["ref"] = ref.simulate(sc, params=m.params)
        data["ref_inertia"] = ref.simulate(zero, params=m.params)
        data["ref_phi_ik"] = servo_angles(data["ref"]["pose"], model=m)
    return data


def _figure(data, rows, title, height=2.6, cols=1, **grid):
    fig = Figure(figsize=(9.0 if cols == 1 else 12.0, 1.5 + height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex="col", squeeze=False, **grid)
    fig.suptitle(title + "\n" + describe(data["scenario"], data["mechanism"], data.get("commands")), fontsize=11)
    return fig, axes


def _note(fig, data, text=None):
    if text is None and data["ref"] is not None:
        return
    fig.supxlabel(text or data["reference_note"], fontsize=8, color="0.35", style="italic")


def _headroom(ax, fraction=0.35):
    """Room above the curves for a legend in the upper corner."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + fraction * (hi - lo))


def _placeholder(ax, title, text):
    """A panel with nothing to draw: its title and why."""
    ax.set_title(title, fontsize=10)
    ax.set_yticks([])
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=9, color="0.35")


def _floor(x):
    # log axes: exact zeros drawn at the bottom of the axis instead of dropped
    return np.maximum(np.abs(x), 1e-18)


def _closures(data) -> str:
    return "exact and paper closures" if data["paper"] is not None else "exact closure"


def figure7(data: dict) -> Figure:
    """Servo angles: prescribed vs recovered by inverse kinematics from the
    plate pose (tracked by the library's direct kinematics; and Simbody's),
    with the relative errors."""
    r = data["exact"]
    t, phi = r["t"], r["phi"]
    fig, ax = _figure(data, 2, "Figure 7 - servo angles: prescribed vs recovered by inverse kinematics from the "
                               "plate pose (exact closure)")
    a, b = ax[0, 0], ax[1, 0]
    scale = np.maximum(np.abs(phi).max(axis=0), 1e-300)
    for i in range(phi.shape[1]):
        col = COLORS[i % len(COLORS)]
        a.plot(t, np.degrees(phi[:, i]), color=col, lw=1.6, label=rf"$\varphi_{i + 1}$ prescribed")
        a.plot(t[::40], np.degrees(data["phi_ik"][::40, i]), "o", ms=3.5, mfc="none", color=col,
               label=rf"$\varphi_{i + 1}$ IK of the tracked pose")
        b.semilogy(t, _floor(data["phi_ik"][:, i] - phi[:, i]) / scale[i], color=col, lw=0.8,
                   label=rf"$\varphi_{i + 1}$, IK of the library's pose")
        if data["ref_phi_ik"] is not None:
            a.plot(t[20::40], np.degrees(data["ref_phi_ik"][20::40, i]), "x", ms=4, color=col,
                   label=rf"$\varphi_{i + 1}$ IK of Simbody's pose")
            b.semilogy(t, _floor(data["ref_phi_ik"][:, i] - phi[:, i]) / scale[i], color=col, lw=0.8,
                       ls=":", label=rf"$\varphi_{i + 1}$, IK of Simbody's pose")
    a.set_ylabel("servo angle (deg)")
    # A command history drives every servo through the mixer.
    driven = phi.shape[1] if data.get("commands") else len(data["scenario"].servos)
    extra = f"; servos {driven + 1}-{phi.shape[1]} follow the plate" if driven < phi.shape[1] else ""
    a.set_title(f"(a) prescribed motion and the angles recovered from the plate pose{extra}", fontsize=10)
    _headroom(a, 0.45)
    a.legend(ncol=3, fontsize=7, loc="upper right")
    b.set_ylabel(r"$|\varphi_{IK} - \varphi| \,/\, \max|\varphi_i|$")
    b.set_xlabel("time t (s)")
    b.set_ylim(1e-18, 1e-10)
    b.set_title("(b) relative errors (exact zeros drawn at 1e-18)", fontsize=10)
    b.legend(ncol=3, fontsize=7, loc="upper right")
    _note(fig, data)
    return fig


def figure8(data: dict) -> Figure:
    """Blade pitches: exact closure vs the paper's planar closure (eq. 24, the
    paper's rotor only), and the Simbody reference."""
    ex, pa, ref = data["exact"], data["paper"], data["ref"]
    t = ex["t"]
    title = ("Figure 8 - blade pitch: exact 3-D closure vs the paper's planar closure" if pa is not None
             else "Figure 8 - blade pitch: exact 3-D closure")
    fig, ax = _figure(data, 3, title + (" vs Simbody" if ref is not None else ""), height=2.3)
    a, b, c = ax[:, 0]
    for i in range(ex["theta_b"].shape[1]):
        col = BLADE_COLORS[i % len(BLADE_COLORS)]
        a.plot(t, np.degrees(ex["theta_b"][:, i]), color=col, lw=1.6, label=rf"$\theta_{{b{i + 1}}}$ exact")
        if pa is not None:
            a.plot(t, np.degrees(pa["theta_b"][:, i]), color=col, lw=1.0, ls="--",
                   label=rf"$\theta_{{b{i + 1}}}$ paper")
            b.plot(t, np.degrees(pa["theta_b"][:, i] - ex["theta_b"][:, i]), color=col, lw=1.0,
                   label=rf"$\theta_{{b{i + 1}}}$: paper $-$ exact")
        if ref is not None:
            a.plot(t[::40], np.degrees(ref["theta_b"][::40, i]), "x", ms=4, color="k",
                   label="Simbody" if i == 0 else None)
            c.semilogy(t, _floor(np.degrees(ref["theta_b"][:, i] - ex["theta_b"][:, i])), color=col, lw=0.8,
                       label=rf"$\theta_{{b{i + 1}}}$: |Simbody $-$ exact|")
    a.set_ylabel("blade pitch (deg)")
    a.set_title(f"(a) pitch of the {ex['theta_b'].shape[1]} blades", fontsize=10)
    _headroom(a, 0.25)
    a.legend(ncol=5, fontsize=7, loc="upper right")
    b.set_ylabel("difference (deg)")
    if pa is not None:
        worst = np.degrees(np.abs(pa["theta_b"] - ex["theta_b"]).max())
        b.set_title(f"(b) the planar closure's error: up to {worst:.3f} deg", fontsize=10)
        b.legend(fontsize=7, loc="upper right")
    else:
        _placeholder(b, "(b) the paper's planar closure", data["paper_note"])
    c.set_ylabel("|difference| (deg)")
    c.set_xlabel("time t (s)")
    if ref is not None:
        worst = np.degrees(np.abs(ref["theta_b"] - ex["theta_b"]).max())
        c.set_title(f"(c) exact closure vs Simbody: up to {worst:.1e} deg", fontsize=10)
        c.set_ylim(1e-18, 1e-8)
        c.legend(fontsize=7, loc="upper right")
    else:
        _placeholder(c, "(c) exact closure vs Simbody", data["reference_note"])
    _note(fig, data)
    return fig


def figure9(data: dict) -> Figure:
    """Servo torques: the complete model (every body, gravity, the blade
    loads) and the simplified model (the loads only), vs Simbody."""
    ex, pa, ref = data["exact"], data["paper"], data["ref"]
    t = ex["t"]
    n = ex["tau"].shape[1]
    ref = ref if n == 3 else None  # 4 servos: the reference shares the torques otherwise
    am = data["scenario"].moment_amplitude * NMM
    fig, ax = _figure(data, n, f"Figure 9 - servo torques, A_m = {am:g} N mm: complete ({_closures(data)}) vs "
                               "simplified model" + (" vs Simbody" if ref is not None else ""), height=2.3)
    for i in range(n):
        a = ax[i, 0]
        a.plot(t, ex["tau"][:, i] * NMM, color="tab:red", lw=1.6, label="complete (exact closure)")
        if pa is not None:
            a.plot(t, pa["tau"][:, i] * NMM, color="tab:orange", lw=0.9, ls="--", label="complete (paper closure)")
        a.plot(t, ex["simplified"]["tau"][:, i] * NMM, color="tab:blue", lw=1.2, label="simplified (blade loads only)")
        if ref is not None:
            a.plot(t[::25], ref["tau"][::25, i] * NMM, "k.", ms=3, label="Simbody (complete)")
        a.set_ylabel(rf"$\tau_{i + 1}$ (N mm)")
        a.set_title(f"servo {i + 1}" + (" (4 servos: the distribution of inverse_dynamics)" if n == 4 and i == 0 else ""),
                    fontsize=10)
    _headroom(ax[0, 0], 0.2)
    ax[0, 0].legend(ncol=4, fontsize=7, loc="upper right")
    ax[n - 1, 0].set_xlabel("time t (s)")
    if ref is not None:
        d = np.abs(ref["tau"] - ex["tau"]).max() * NMM
        _note(fig, data, f"largest |Simbody - complete (exact)| = {d:.1e} N mm")
    elif data["ref"] is not None:
        _note(fig, data, "4 servos: Simbody's torques are another distribution (servos 1-3 carry the load), "
                         "not drawn")
    else:
        _note(fig, data)
    return fig


def figure10(data: dict) -> Figure:
    """Servo torques from inertia and gravity alone (A_m = 0)."""
    z, ref = data["inertia"], data["ref_inertia"]
    t = z["t"]
    ref = ref if z["tau"].shape[1] == 3 else None  # 4 servos: as in figure 9
    fig, ax = _figure(data, 1, "Figure 10 - servo torques from inertia and gravity only (A_m = 0, exact closure)"
                               + (", vs Simbody" if ref is not None else ""), height=3.6)
    a = ax[0, 0]
    for i in range(z["tau"].shape[1]):
        a.plot(t, z["tau"][:, i] * NMM, color=COLORS[i % len(COLORS)], lw=1.4, label=rf"$\tau_{i + 1}$")
    if ref is not None:
        for i in range(z["tau"].shape[1]):
            a.plot(t[::25], ref["tau"][::25, i] * NMM, ".", color="k", ms=3, label="Simbody" if i == 0 else None)
    _headroom(a, 0.15)
    a.set_ylabel("torque (N mm)")
    a.set_xlabel("time t (s)")
    full = np.abs(data["exact"]["tau"]).max() * NMM
    a.set_title(f"peak {np.abs(z['tau']).max() * NMM:.1f} N mm, vs {full:.0f} N mm with the blade loads "
                f"(Figure 9)", fontsize=10)
    a.legend(ncol=4, fontsize=8, loc="upper right")
    _note(fig, data)
    return fig


def figure11(data: dict) -> Figure:
    """Each body's share of each servo's torque (inertia + gravity per body,
    and the blade loads), as time series and as RMS values."""
    r = data["exact"]
    t = r["t"]
    n = r["tau"].shape[1]
    shares = stack_parts(r["parts"]) * NMM  # (N, parts, n + 1)
    used = [k for k, p in enumerate(PARTS) if np.abs(shares[:, k, :n]).max() > 0]
    unused = [PART_LABELS[PARTS[k]] for k in range(len(PARTS)) if k not in used]
    bodies = [k for k in used if PARTS[k] != "loads"]
    loads = PARTS.index("loads")
    cmap = {"arms": "tab:brown", "plate": "tab:purple", "ring": "tab:cyan", "grips": "tab:green",
            "blades": "tab:olive", "lower_rods": "tab:gray", "upper_rods": "tab:pink", "loads": "tab:red"}
    fig, ax = _figure(data, n, "Figure 11 - each body's share of each servo's torque (complete model, exact closure)",
                      height=2.4, cols=3, width_ratios=[2.2, 2.2, 1.3])
    fig.set_size_inches(15.0, fig.get_size_inches()[1])
    rms = np.sqrt(np.mean(shares[:, :, :n] ** 2, axis=0))  # (parts, n)
    for i in range(n):
        a, b, bar = ax[i]
        a.plot(t, r["tau"][:, i] * NMM, color="k", lw=1.4, label="total")
        a.plot(t, shares[:, loads, i], color=cmap["loads"], lw=1.0, label=PART_LABELS["loads"])
        a.set_ylabel(rf"$\tau_{i + 1}$ (N mm)")
        a.set_title(f"({'abcd'[i]}) servo {i + 1}: total and the blade loads' share", fontsize=10)
        for k in bodies:
            b.plot(t, shares[:, k, i], color=cmap[PARTS[k]], lw=1.0, label=PART_LABELS[PARTS[k]])
        b.axhline(0, color="0.6", lw=0.5)
        b.set_ylabel("share (N mm)")
        b.set_title(f"servo {i + 1}: each body's share (inertia + gravity)", fontsize=10)
        bar.barh([PART_LABELS[PARTS[k]] for k in used], [rms[k, i] for k in used],
                 color=[cmap[PARTS[k]] for k in used])
        bar.set_xscale("log")
        bar.invert_yaxis()
        bar.tick_params(axis="y", labelsize=7)
        bar.set_title(f"RMS share of $\\tau_{i + 1}$ (log scale)", fontsize=10)
    _headroom(ax[0, 0], 0.25)
    ax[0, 0].legend(ncol=2, fontsize=7, loc="upper right")
    _headroom(ax[0, 1], 0.6)
    ax[0, 1].legend(ncol=3, fontsize=7, loc="upper right")
    for a in ax[n - 1, :2]:
        a.set_xlabel("time t (s)")
    ax[n - 1, 2].set_xlabel("RMS (N mm)")
    if unused:
        _note(fig, data, f"zero in {data['mechanism']} (massless), not drawn: " + ", ".join(unused))
    return fig


FIGURES = (figure7, figure8, figure9, figure10, figure11)


def write_all(out_dir: str, formats=("png", "svg"), data: dict | None = None, reference: bool = True,
              dpi: int = 130) -> list:
    """Write every figure into out_dir in each format; returns the paths."""
    data = compute(reference=reference) if data is None else data
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for name, make in zip(NAMES, FIGURES):
        fig = make(data)
        for ext in formats:
            path = os.path.join(out_dir, f"{name}.{ext}")
            fig.savefig(path, dpi=dpi)
            paths.append(path)
    return paths


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swashplate.figures", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=".", help="output directory (created if needed; default: .)")
    ap.add_argument("--formats", default="png,svg", help="comma-separated file formats (default: png,svg)")
    ap.add_argument("--dt", type=float, default=None, help="sample step in s (default: the paper's 1e-3)")
    ap.add_argument("--t-end", type=float, default=None, help="end time in s (default: the paper's 2)")
    ap.add_argument("--am", type=float, default=None, help="blade-moment amplitude A_m in N m (default: the paper's 0.6)")
    ap.add_argument("--commands", metavar="FILE", default=None,
                    help="a command history (CSV of swash simulate --commands) instead of the paper's servo motion")
    ap.add_argument("--no-reference", action="store_true", help="omit the Simbody reference curves")
    which = ap.add_mutually_exclusive_group()
    which.add_argument("--params", metavar="FILE", help="the mechanism's parameter file (default: Table 1)")
    which.add_argument("--template", metavar="NAME", help="a mechanism template (swashplate.templates())")
    a = ap.parse_args(argv)
    sc = Scenario.paper()
    if a.commands is not None and (a.dt is not None or a.t_end is not None):
        ap.error("--commands gives the times: it takes no --dt or --t-end")
    if a.dt is not None:
        sc.dt = a.dt
    if a.t_end is not None:
        sc.t_end = a.t_end
    if a.am is not None:
        sc.moment_amplitude = a.am
    if sc.check():
        ap.error(sc.check())
    model, mechanism = None, None
    try:
        if a.params is not None:
            model, mechanism = Model(Params.from_file(a.params)), "mechanism " + a.params
        elif a.template is not None:
            model = Model(Params.template(a.template))
    except (OSError, ValueError) as e:  # ParamsError, InputError: the file, line, key and what is wrong
        ap.error(str(e))
    try:
        data = compute(sc, model=model, reference=not a.no_reference, mechanism=mechanism, commands=a.commands)
    except KinematicsError as e:  # the mechanism cannot follow the scenario (exit 3, as swash's)
        print(f"figures: {e}", file=sys.stderr)
        return 3
    except ValueError as e:  # InputError: a command history that cannot be read
        ap.error(str(e))
    if data["reference_note"]:
        print("note: " + data["reference_note"], file=sys.stderr)
    for p in write_all(a.out, [f for f in a.formats.split(",") if f], data=data):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
