"""Drawings and animations of the mechanism in 3-D, true to scale.

Every coordinate comes from the library (:func:`swashplate.mechanism_points`,
core/mechanism_points.hpp): the servo pivots A_i and arm balls C_i, the plate
balls B_i and centre O', the ring balls D_k, the horn balls E_k, the hub
centre Q, the guide's pin and the driver's; this module only projects and
draws them. The functions build ``matplotlib.figure.Figure`` objects (no
pyplot, no global backend change)::

    from swashplate import drawing
    pts = drawing.state(command=(0.1, 0.15, 0.05))        # Table 1, a pitch command
    fig = drawing.draw(pts, views=("iso", "top"))
    fig.savefig("table1.png")

Plot axes: (x, y, z) = (X0, -Z0, Y0) of {0} in mm, so that z points up the
shaft, x to the nose and y to the helicopter's left; the views are
orthographic with equal scaling on all three axes, so every length in the
plane of a view is true to scale against the axes' millimetres:

 iso    from the front right, above;
 front  from the nose (the helicopter's left on the right of the picture);
 side   from the right (starboard), the nose to the right;
 top    from above, the nose up.

As the command line uses it (``swash draw``, ``swash animate``)::

    python3 -m swashplate.drawing draw OUT.png --pose H,ALPHA,BETA --phi P1,..,PN
        [--azimuth T] [--closure exact|paper] [--view iso,top] [--format png|svg] [--dimensions]
        [--params FILE | --template NAME] [--mechanism TEXT]
    python3 -m swashplate.drawing animate IN.json OUT.gif [--fps 20] [--view iso]
        [--progress] [--params FILE | --template NAME]

(``animate`` reads the motion, the JSON object swash animate writes, from IN.json
or stdin with '-'; with --progress it prints "progress K N" on stderr after each
frame). Exit status 2 for unusable input or a missing matplotlib, 3 for a state
the mechanism cannot take, 0 on success. SI units and radians in every input;
the axes show mm, the titles mm and degrees.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from . import InputError, KinematicsError, Model, Params, direct_kinematics, mechanism_points, mix, servo_angles
from .flight_plots import mechanism_text

DEG = 180.0 / math.pi
MM = 1e3
NMM = 1e3  # N m -> N mm

#: Camera of each view: (elevation, azimuth) in degrees, matplotlib's
#: convention on the plot axes (x, y, z) = (X0, -Z0, Y0).
VIEWS = {
    "iso": (24.0, -55.0),
    "front": (0.0, 0.0),
    "side": (0.0, -90.0),
    "top": (90.0, 180.0),
}
VIEW_TITLES = {
    "iso": "iso (front right, above)",
    "front": "front (from the nose)",
    "side": "side (from the right)",
    "top": "top (nose up)",
}
SERVO_COLORS = ("tab:red", "tab:green", "tab:blue", "tab:purple")
BLADE_COLORS = ("tab:orange", "tab:cyan", "tab:olive", "tab:pink", "tab:brown", "tab:gray", "gold", "navy")
#: Every point a drawing marks, by kind: what each name means.
POINT_KINDS = {
    "A": "servo pivot A_i (on its output axis)",
    "C": "servo arm ball C_i",
    "B": "plate ball B_i",
    "D": "ring ball D_k",
    "E": "horn ball E_k",
    "O'": "plate centre O'",
    "Q": "hub centre Q",
    "G": "guide pin (stays in the guide's vertical plane)",
    "P": "driver pin (stays in the hub's vertical plane)",
}


def plot_coordinates(p):
    """Points of {0} in m, (..., 3), as plot coordinates in mm: (X0, -Z0, Y0)."""
    p = np.asarray(p, dtype=float)
    return MM * np.stack([p[..., 0], -p[..., 2], p[..., 1]], axis=-1)


def _model(model):
    return Model() if model is None else model if isinstance(model, Model) else Model(model)


def state(model=None, *, pose=None, phi=None, command=None, azimuth=0.0, closure="exact", ignore_travel=False):
    """The mechanism's points (:func:`swashplate.mechanism_points`) at one state,
    given by exactly one of: a plate pose (h, alpha, beta) (the servo angles by
    inverse kinematics), servo angles phi (the pose by direct kinematics, the
    working assembly mode; angles beyond a servo's travel raise KinematicsError
    unless ignore_travel=True, as ``swash draw --phi``) or a three-point pitch
    command (theta_0, theta_az0, theta_az90) (the exact mixer). Raises
    KinematicsError for a state the mechanism cannot take, InputError for bad
    input."""
    m = _model(model)
    given = [v is not None for v in (pose, phi, command)]
    if sum(given) > 1:
        raise InputError("give one of pose, phi or command")
    if command is not None:
        phi, pose = mix(np.asarray(command, dtype=float), closure=closure, model=m, return_pose=True)
    elif phi is not None:
        phi = np.asarray(phi, dtype=float)
        pose = direct_kinematics(phi, model=m, ignore_travel=ignore_travel)
    elif pose is None:
        pose = np.zeros(3)
    return mechanism_points(np.asarray(pose, dtype=float), None if phi is None else np.asarray(phi, dtype=float),
                            float(azimuth), closure=closure, model=m)


def _circle(centre, R, radius, y=0.0, n=72):
    t = np.linspace(0.0, 2.0 * math.pi, n)
    ex, ey, ez = R[:, 0], R[:, 1], R[:, 2]
    return centre + y * ey + radius * (np.cos(t)[:, None] * ex + np.sin(t)[:, None] * ez)


def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def _grip_geometry(p, k):
    """Grip k's root Q, its tip, and the blade stub's corners (m, {0}).

    The grip and blade extend along the blade's outward direction, s u_k
    ('blade_direction': the feathering axis for a ccw rotor, its opposite for a
    cw one, whose axis points inward so that positive pitch is leading edge up).
    """
    Q = p["hub_centre"]
    u = p["blade_direction"][k] if "blade_direction" in p else p["feathering_axis"][k]
    E = p["horn_ball"][k]
    horn = np.linalg.norm(E - Q)
    length = max(1.6 * abs(np.dot(E - Q, u)), 1.2 * horn, 0.8 * p["plate_radius"])
    tip = Q + length * u
    # The blade's chord at zero pitch is horizontal and normal to the span:
    # turned with the grip frame it shows the pitch.
    R = p["grip"][k]
    u0 = R.T @ u
    chord0 = _unit(np.cross(np.array([0.0, 1.0, 0.0]), u0))
    if not np.any(chord0):
        chord0 = np.array([1.0, 0.0, 0.0])
    chord = R @ chord0
    span, half = 0.9 * length, 0.18 * length
    root, end = tip, tip + span * u
    corners = np.array([root - half * chord, end - half * chord, end + half * chord, root + half * chord])
    return tip, corners


def _extent(points):
    """Every place a drawing reaches (m, {0}), (k, 3): for the axis limits."""
    p = points
    pts = [np.zeros((1, 3)), p["pivot"], p["centre"], p["arm_ball"], p["plate_ball"], p["ring_ball"],
           p["horn_ball"], p["plate_centre"][None], p["hub_centre"][None]]
    for k in range(p["blades"]):
        tip, corners = _grip_geometry(p, k)
        pts += [tip[None], corners]
    r = max(p["plate_radius"], p["ring_radius"])
    O = p["plate_centre"]
    pts.append(np.array([O + [r, 0, 0], O - [r, 0, 0], O + [0, 0, r], O - [0, 0, r]]))
    return np.concatenate([np.atleast_2d(a) for a in pts], axis=0)


def _limits(extent):
    """Cube limits (mm, plot axes) around the extent: equal scaling on all axes."""
    q = plot_coordinates(extent)
    lo, hi = q.min(axis=0), q.max(axis=0)
    centre, half = (lo + hi) / 2, 0.55 * float(np.max(hi - lo))
    return [(c - half, c + half) for c in centre]


def _line(ax, a, b, **kw):
    q = plot_coordinates(np.array([a, b]))
    return ax.plot(q[:, 0], q[:, 1], q[:, 2], **kw)[0]


def _poly(ax, pts, **kw):
    q = plot_coordinates(np.asarray(pts))
    return ax.plot(q[:, 0], q[:, 1], q[:, 2], **kw)[0]


def _label(ax, at, text, labels, **kw):
    if labels:
        q = plot_coordinates(at)
        ax.text(q[0], q[1], q[2], text, fontsize=kw.pop("fontsize", 6.5), **kw)


def _mark(ax, markers, name, at, labels, marker="o", color="k", size=4.5, label=True):
    q = plot_coordinates(np.asarray(at)[None])[0]
    line = ax.plot([q[0]], [q[1]], [q[2]], linestyle="none", marker=marker, color=color, markersize=size,
                   markeredgecolor="k", markeredgewidth=0.5, zorder=5)[0]
    markers[name] = line
    if label and labels:
        ax.text(q[0], q[1], q[2], " " + name, fontsize=6, color="k")
    return line


def draw_mechanism(ax, p, labels=True):
    """Draw one state of the mechanism into a 3-D axes; returns {point name: Line3D}
    of every marked ball and pivot (A1.., C1.., B1.., D1.., E1.., O', Q, G, P)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    markers = {}
    n, nb = p["servo_count"], p["blades"]
    O, Q, R_NR, R_R = p["plate_centre"], p["hub_centre"], p["plate_rotation"], p["ring_rotation"]
    r_plate, r_ring = p["plate_radius"], p["ring_radius"]
    scale = max(r_plate, 1e-3)

    # The shaft, from the servo platform's level (the origin) to above the hub.
    top = Q + np.array([0.0, 0.25 * max(Q[1] - O[1], scale), 0.0])
    _line(ax, np.zeros(3), top, color="0.45", linewidth=3.0, solid_capstyle="round")
    _label(ax, top, "shaft", labels, color="0.3")
    # The nose direction, at the origin.
    nose = np.array([1.4 * scale, 0.0, 0.0])
    q0, q1 = plot_coordinates(np.zeros(3)), plot_coordinates(nose)
    ax.quiver(q0[0], q0[1], q0[2], *(q1 - q0), color="k", arrow_length_ratio=0.18, linewidth=1.0)
    ax.text(q1[0], q1[1], q1[2], " nose (X0)", fontsize=7, color="k", fontweight="bold")

    # The plate: a disc through its balls, the balls on spokes.
    rim = _circle(O, R_NR, r_plate)
    q = plot_coordinates(rim)
    ax.add_collection3d(Poly3DCollection([q], facecolor="0.75", edgecolor="0.35", alpha=0.25, linewidth=0.8))
    _label(ax, rim[len(rim) * 3 // 8], "plate", labels, color="0.25", fontsize=7)
    # The ring: its own circle (a little above the plate when its balls are).
    if p["closure"] == "exact" and nb > 0:
        y_ring = float((R_R.T @ (p["ring_ball"][0] - O))[1])
    else:
        y_ring = 0.0
    ring = _circle(O, R_R, r_ring, y=y_ring)
    _poly(ax, ring, color="tab:brown", linewidth=1.6)
    _label(ax, ring[len(ring) * 5 // 8], "ring", labels, color="tab:brown", fontsize=7)
    _mark(ax, markers, "O'", O, labels, marker="+", color="k", size=7)

    # The anti-rotation guide: its pin on the plate, the vertical slot it runs in.
    G, ey = p["guide_point"], np.array([0.0, 1.0, 0.0])
    slot = 0.45 * scale
    _line(ax, G - slot * ey, G + slot * ey, color="k", linewidth=2.2, alpha=0.6)
    _label(ax, G + slot * ey, "guide", labels)
    _mark(ax, markers, "G", G, labels, marker="s", color="yellow", size=4)

    # The servos: pivot, output axis, arm (A -> K -> C), pushrod (C -> B).
    for i in range(n):
        c = SERVO_COLORS[i % len(SERVO_COLORS)]
        A, a, K, C, B = (p[key][i] for key in ("pivot", "axis", "centre", "arm_ball", "plate_ball"))
        arm = np.linalg.norm(C - K)
        _line(ax, A - 0.5 * arm * a, A + 0.5 * arm * a, color=c, linewidth=1.0, linestyle=":")
        if np.linalg.norm(K - A) > 1e-9:
            _line(ax, A, K, color=c, linewidth=2.5)
        _line(ax, K, C, color=c, linewidth=3.0, solid_capstyle="round")
        _label(ax, (K + C) / 2, f"servo arm {i + 1}", labels, color=c)
        _line(ax, C, B, color=c, linewidth=1.4)
        _label(ax, (C + 2 * B) / 3, f"pushrod {i + 1}", labels, color=c)
        _line(ax, O, B, color="0.4", linewidth=0.8)
        _mark(ax, markers, f"A{i + 1}", A, labels, marker="s", color=c, size=4.5)
        _mark(ax, markers, f"C{i + 1}", C, labels, color=c)
        _mark(ax, markers, f"B{i + 1}", B, labels, color=c)

    # The hub, its grips and their blade stubs, the pitch links.
    for k in range(nb):
        c = BLADE_COLORS[k % len(BLADE_COLORS)]
        D, E, u = p["ring_ball"][k], p["horn_ball"][k], p["feathering_axis"][k]
        tip, corners = _grip_geometry(p, k)
        _line(ax, Q, tip, color=c, linewidth=3.2, solid_capstyle="round")
        _label(ax, tip, f"grip {k + 1}", labels, color=c)
        foot = Q + np.dot(E - Q, u) * u
        _line(ax, foot, E, color=c, linewidth=2.0)
        ax.add_collection3d(Poly3DCollection([plot_coordinates(corners)], facecolor=c, edgecolor=c, alpha=0.3,
                                             linewidth=0.6))
        _line(ax, D, E, color=c, linewidth=1.4)
        _label(ax, (D + E) / 2, f"link {k + 1}", labels, color=c)
        _line(ax, O + y_ring * (R_R @ ey), D, color="tab:brown", linewidth=0.8, linestyle="--")
        _mark(ax, markers, f"D{k + 1}", D, labels, color=c)
        _mark(ax, markers, f"E{k + 1}", E, labels, marker="D", color=c, size=4)
    _mark(ax, markers, "Q", Q, labels, marker="o", color="0.45", size=6)
    _label(ax, Q + np.array([0.0, 0.08 * scale, 0.0]), "hub", labels, color="0.3")

    # The driver: the ring's pin and the hub's vertical slot it runs in.
    if p["driver"]:
        P, rad = p["driver_point"], p["driver_radial"]
        arm_end = Q + np.dot(P - Q, rad) * rad
        _line(ax, Q, arm_end, color="k", linewidth=2.0, alpha=0.6)
        _line(ax, arm_end, np.array([arm_end[0], P[1] - 0.2 * scale, arm_end[2]]), color="k", linewidth=2.0,
              alpha=0.6)
        _label(ax, arm_end, "driver", labels)
        _mark(ax, markers, "P", P, labels, marker="s", color="yellow", size=4)
    return markers


def _setup_axes(ax, view, limits):
    elev, azim = VIEWS[view]
    ax.set_proj_type("ortho")
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    ax.set_box_aspect((1.0, 1.0, 1.0), zoom=1.2)
    ax.set_xlabel("x = X0, nose (mm)", fontsize=7, labelpad=-4)
    ax.set_ylabel("y = -Z0, left (mm)", fontsize=7, labelpad=-4)
    ax.set_zlabel("z = Y0, up (mm)", fontsize=7, labelpad=-4)
    ax.tick_params(labelsize=6, pad=-1)
    # The axis a view looks along collapses to a point: no ticks or label there.
    along = {"front": ax.xaxis, "side": ax.yaxis, "top": ax.zaxis}.get(view)
    if along is not None:
        along.set_ticks([])
        along.set_label_text("")
    ax.set_title(VIEW_TITLES[view], fontsize=9)


def _check_views(views):
    views = tuple(views)
    if not views:
        raise InputError("no view: give one or more of " + ", ".join(VIEWS))
    for v in views:
        if v not in VIEWS:
            raise InputError(f"unknown view {v!r} (expected one of: {', '.join(VIEWS)})")
    return views


def state_text(p):
    """The state in words for a title (mm and degrees)."""
    h, a, b = p["pose"] if "pose" in p else (0, 0, 0)
    phi = ", ".join(f"{v * DEG:.2f}" for v in p["phi"])
    th = ", ".join(f"{v * DEG:.2f}" for v in p["theta_b"])
    text = (f"h = {h * MM:.3f} mm, \u03b1 = {a * DEG:.2f}\u00b0, \u03b2 = {b * DEG:.2f}\u00b0; "
            f"\u03c6 = ({phi})\u00b0; \u03b8t = {math.remainder(p['azimuth'], 2 * math.pi) * DEG:.1f}\u00b0; "
            f"\u03b8b = ({th})\u00b0")
    res = np.abs(np.asarray(p["residual"]))
    if res.size and res.max() > 1e-9:
        text += f"; largest rod mismatch {res.max() * MM:.3g} mm"
    return text


def _with_state(points, pose, phi, azimuth):
    p = dict(points)
    p["pose"] = np.asarray(pose, dtype=float)
    p["azimuth"] = float(azimuth)
    return p


def draw(points=None, *, model=None, views=("iso",), title=None, labels=True, dpi=None):
    """A figure of the mechanism at one state: `points` from :func:`state` (or
    :func:`swashplate.mechanism_points` of a single state; the design pose of
    `model` when None), in each of `views` (names of VIEWS), side by side.
    `title` names the mechanism (default: from `model`). The figure records
    its marked points: :func:`projected_points` reads where they were drawn."""
    from matplotlib.figure import Figure
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

    views = _check_views(views)
    m = _model(model)
    if points is None:
        points = state(m)
    p = dict(points)
    if "pose" not in p:
        p["pose"] = _pose_of(p, m)
    if "azimuth" not in p:
        p["azimuth"] = float(np.arctan2(np.sin(p["blade_azimuth"][0]), np.cos(p["blade_azimuth"][0])))
    cols = 1 if len(views) == 1 else 2
    rows = (len(views) + cols - 1) // cols
    fig = Figure(figsize=(7.5 * cols, 7.0 * rows + 0.6), dpi=dpi or 100)
    limits = _limits(_extent(p))
    record = {"views": views, "axes": {}, "markers": {}, "points": p}
    for j, view in enumerate(views):
        ax = fig.add_subplot(rows, cols, j + 1, projection="3d")
        _setup_axes(ax, view, limits)
        record["markers"][view] = draw_mechanism(ax, p, labels=labels)
        record["axes"][view] = ax
    name = title if title is not None else mechanism_text(m)
    fig.suptitle(f"{name}, {p['closure']} closure, ring {p['ring_yaw']}\n{state_text(p)}", fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.9, wspace=0.05, hspace=0.08)
    fig.swashplate_drawing = record
    return fig


def _mm(v):
    return f"{v * MM:.4g} mm"


def _deg(v):
    return f"{v * DEG:.4g}\u00b0"


#: The measured form's keys a dimension drawing labels (docs/params.md, "The measured form"),
#: per servo and for the rest of the mechanism; draw_dimensions() writes each as "key value".
SERVO_DIMENSIONS = ("axis_azimuth", "axis_distance", "axis_height", "axis_orientation", "arm_length", "arm_angle",
                    "arm_com", "ball_radius", "ball_azimuth", "ball_height", "rod", "travel")
MECHANISM_DIMENSIONS = ("height", "guide_azimuth", "blades", "rotation", "hub_height", "ring_yaw", "driver_azimuth",
                        "azimuth", "horn_length", "horn_side", "horn_offset", "horn_height", "ring_ball_radius",
                        "ring_ball_azimuth", "ring_ball_height", "link")


def dimension_labels(model):
    """Every quantity of the measured form of `model`'s description, as the
    lines draw_dimensions() writes: {'servo': [[line, ...] per servo],
    'mechanism': {key: line}}; each line is "key value" in mm and degrees
    (azimuths counter-clockwise from the nose seen from above). Raises
    InputError where the description has no measured form."""
    m = _model(model)
    pr = m.params
    meas = pr.measured()
    servos = []
    for i, v in enumerate(meas["servos"]):
        orient = v["axis_orientation"] if v["axis_orientation"] != "angle" else _deg(v["axis_angle"])
        lines = {
            "axis_azimuth": f"axis_azimuth {_deg(v['axis_azimuth'])}",
            "axis_distance": f"axis_distance {_mm(v['axis_distance'])}",
            "axis_height": f"axis_height {_mm(v['axis_height'])}",
            "axis_orientation": f"axis_orientation {orient}",
            "arm_length": f"arm_length {_mm(v['arm_length'])}",
            "arm_angle": f"arm_angle {_deg(v['arm_angle'])}",
            "arm_com": f"arm_com {_mm(v['arm_com'])}" if pr.has_mass_data else "arm_com (no mass data)",
            "ball_radius": f"ball_radius {_mm(v['ball_radius'])}",
            "ball_azimuth": f"ball_azimuth {_deg(v['ball_azimuth'])}",
            "ball_height": f"ball_height {_mm(v['ball_height'])}",
            "rod": f"rod {_mm(v['rod'])}",
            "travel": f"travel {_deg(v['travel'][0])} to {_deg(v['travel'][1])}",
        }
        servos.append(lines)
    b, r = meas["blade"], pr.rotor
    mech = {
        "height": f"height {_mm(pr.plate.height)}",
        "guide_azimuth": f"guide_azimuth {_deg(pr.plate.guide_azimuth)}",
        "blades": f"blades {r.blades}",
        "rotation": f"rotation {r.rotation}",
        "hub_height": f"hub_height {_mm(r.hub_height)}",
        "ring_yaw": f"ring_yaw {r.ring_yaw}",
        "driver_azimuth": (f"driver_azimuth {_deg(r.driver_azimuth)}" if r.ring_yaw == "driver"
                           else "driver_azimuth (relative ring: none)"),
        "azimuth": f"azimuth {_deg(b['azimuth'])} (blade 1 at \u03b8t = 0)",
        "horn_length": f"horn_length {_mm(b['horn_length'])}",
        "horn_side": f"horn_side {b['horn_side']}",
        "horn_offset": f"horn_offset {_mm(b['horn_offset'])}",
        "horn_height": f"horn_height {_mm(b['horn_height'])}",
        "ring_ball_radius": f"ring_ball_radius {_mm(b['ring_ball_radius'])}",
        "ring_ball_azimuth": f"ring_ball_azimuth {_deg(b['ring_ball_azimuth'])}",
        "ring_ball_height": f"ring_ball_height {_mm(b['ring_ball_height'])}",
        "link": f"link {_mm(b['link'])}",
    }
    return {"servo": servos, "mechanism": mech}


def draw_dimensions(model=None, *, title=None, dpi=None):
    """The design pose of `model` (plate level at its height, every servo at
    phi_ref, theta_t = 0) with every quantity of its measured form drawn and
    labelled where it is measured (docs/measuring.md): for each servo the
    arm's hub on its output axis (azimuth, distance from the shaft, height
    above the servo platform), the axis's orientation, the arm's length,
    angle and centre of mass, the plate ball's radius, azimuth and height, the
    pushrod and the travel; for the plate its height and the guide's azimuth;
    for the rotor the blade count, rotation, hub height, ring yaw and
    driver's azimuth, blade 1's azimuth, its horn (length, side, offset,
    height), its ring ball (radius, azimuth, height) and its link. Two views,
    iso and top. The figure records the labels it wrote
    (fig.swashplate_dimensions: {'servo': [...], 'mechanism': {...}}, as
    dimension_labels())."""
    from matplotlib.figure import Figure
    import mpl_toolkits.mplot3d  # noqa: F401

    m = _model(model)
    labels = dimension_labels(m)
    p = dict(state(m))
    p["pose"] = np.zeros(3)
    p["azimuth"] = 0.0
    fig = Figure(figsize=(22, 11), dpi=dpi or 100)
    limits = _limits(_extent(p))
    O, Q = p["plate_centre"], p["hub_centre"]
    ey = np.array([0.0, 1.0, 0.0])
    texts = {"servo": [], "mechanism": {}}
    for j, view in enumerate(("iso", "top")):
        ax = fig.add_subplot(1, 2, j + 1, projection="3d")
        _setup_axes(ax, view, limits)
        draw_mechanism(ax, p, labels=False)
        first = j == 0

        def note(at, lines, color):
            # The iso view carries every label; the top view the azimuths and radii again.
            q = plot_coordinates(np.asarray(at))
            ax.text(q[0], q[1], q[2], "\n".join(lines), fontsize=6.3, color=color,
                    bbox=dict(boxstyle="round,pad=0.15", fc="w", ec=color, alpha=0.8, lw=0.5))

        for i, lines in enumerate(labels["servo"]):
            c = SERVO_COLORS[i % len(SERVO_COLORS)]
            A, a, K, C, B = (p[key][i] for key in ("pivot", "axis", "centre", "arm_ball", "plate_ball"))
            foot = np.array([0.0, K[1], 0.0])
            _line(ax, foot, K, color=c, linewidth=0.8, linestyle="--")          # axis_distance at axis_azimuth
            _line(ax, np.array([K[0], 0.0, K[2]]), K, color=c, linewidth=0.8, linestyle=":")  # axis_height
            _line(ax, O, B, color=c, linewidth=0.8, linestyle="--")             # ball_radius at ball_azimuth
            if first:
                # Outward from the shaft, the hub's label further out than the arm's, so that they part.
                out = np.array([K[0], 0.0, K[2]])
                out = out / max(np.linalg.norm(out), 1e-9) * max(p["plate_radius"], 1e-3)
                note(K + 1.1 * out - 0.35 * np.linalg.norm(out) * ey,
                     [f"servo {i + 1}", lines["axis_azimuth"], lines["axis_distance"], lines["axis_height"],
                      lines["axis_orientation"]], c)
                note(C + 0.25 * out + 0.25 * np.linalg.norm(out) * ey,
                     [lines["arm_length"], lines["arm_angle"], lines["arm_com"], lines["travel"]], c)
                note(B + 0.12 * (B - O) + 0.01 * ey, [lines["ball_radius"], lines["ball_azimuth"], lines["ball_height"]],
                     c)
                note((C + B) / 2, [lines["rod"]], c)
                texts["servo"].append([lines[k] for k in SERVO_DIMENSIONS])
            else:
                q = plot_coordinates(K)
                ax.text(q[0], q[1], q[2], f" {i + 1}: {lines['axis_azimuth']}, {lines['axis_distance']}", fontsize=6.3,
                        color=c)
                q = plot_coordinates(B)
                ax.text(q[0], q[1], q[2], f" {i + 1}: {lines['ball_azimuth']}, {lines['ball_radius']}", fontsize=6.3,
                        color=c)
        mech = labels["mechanism"]
        if first:
            # The plate's height above the servo platform and the hub's above the plate.
            _line(ax, np.zeros(3), O, color="k", linewidth=0.8, linestyle=":")
            note(0.5 * O + np.array([0.0, 0.0, 0.02 * max(p["plate_radius"], 1e-3)]), [mech["height"]], "k")
            note(0.5 * (O + Q), [mech["hub_height"], mech["blades"], mech["rotation"]], "k")
            note(p["guide_point"], [mech["guide_azimuth"]], "k")
            driver_at = p["driver_point"] if p["driver"] else O + np.array([0.0, 0.0, -0.8 * p["ring_radius"]])
            note(driver_at, [mech["ring_yaw"], mech["driver_azimuth"]], "k")
            bc = BLADE_COLORS[0]
            D, E = p["ring_ball"][0], p["horn_ball"][0]
            tip, _ = _grip_geometry(p, 0)
            note(tip, [f"blade 1: {mech['azimuth']}"], bc)
            note(E + 0.02 * ey, [mech["horn_length"], mech["horn_side"], mech["horn_offset"], mech["horn_height"]], bc)
            _line(ax, O, D, color=bc, linewidth=0.8, linestyle="--")
            note(D - 0.03 * ey, [mech["ring_ball_radius"], mech["ring_ball_azimuth"], mech["ring_ball_height"]], bc)
            note((D + E) / 2, [mech["link"]], bc)
            texts["mechanism"] = dict(mech)
        else:
            q = plot_coordinates(p["horn_ball"][0])
            ax.text(q[0], q[1], q[2], " " + mech["ring_ball_azimuth"], fontsize=6.3, color=BLADE_COLORS[0])
        ax.set_title(VIEW_TITLES[view], fontsize=9)
    name = title if title is not None else mechanism_text(m)
    fig.suptitle(f"{name}: the measured form at the design pose (lengths in mm; azimuths counter-clockwise from the "
                 f"nose seen from above, 90\u00b0 = left; heights of the servos above the servo platform, of the "
                 f"balls above the plate's centre)", fontsize=10)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.93, wspace=0.02)
    fig.swashplate_dimensions = texts
    return fig


def _pose_of(p, m):
    """The pose behind points without one: O' gives h, R_NR gives alpha and beta."""
    H = m.params.plate.height
    psi = m.params.plate.guide_azimuth
    c, s = math.cos(psi), math.sin(psi)
    Ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    RG = Ry.T @ p["plate_rotation"] @ Ry  # Rz(alpha) Rx(beta)
    return np.array([p["plate_centre"][1] - H, math.atan2(RG[1, 0], RG[0, 0]), math.atan2(RG[2, 1], RG[2, 2])])


def projected_points(fig):
    """Where each marked point of a :func:`draw` figure lands on the picture:
    {view: {name: (x, y)}} in display pixels, read from the drawn artists
    (the figure is rendered first)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    record = fig.swashplate_drawing
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    out = {}
    for view, markers in record["markers"].items():
        ax = record["axes"][view]
        out[view] = {name: tuple(ax.transData.transform(line.get_xydata()[0])) for name, line in markers.items()}
    return out


def point_positions(points):
    """{name: position in {0} (m)} of every point a drawing marks, from the
    library's points (the names of :func:`draw_mechanism`)."""
    p = points
    out = {"O'": p["plate_centre"], "Q": p["hub_centre"], "G": p["guide_point"]}
    for i in range(p["servo_count"]):
        out[f"A{i + 1}"] = p["pivot"][i]
        out[f"C{i + 1}"] = p["arm_ball"][i]
        out[f"B{i + 1}"] = p["plate_ball"][i]
    for k in range(p["blades"]):
        out[f"D{k + 1}"] = p["ring_ball"][k]
        out[f"E{k + 1}"] = p["horn_ball"][k]
    if p["driver"]:
        out["P"] = p["driver_point"]
    return out


def save(fig, path, fmt=None, dpi=None):
    """Write the figure (png or svg, from `fmt` or the file name)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.savefig(path, format=fmt, dpi=dpi)


# ---------------------------------------------------------------- animation

def motion_from_simulation(result):
    """The motion :func:`animate` draws from a :func:`swashplate.simulate` result."""
    return {key: np.asarray(result[key]) for key in ("t", "phi", "pose", "azimuth", "theta_b", "tau")}


def frame_indices(t, fps):
    """The samples shown at `fps` frames per second: the first sample at or
    after each frame time t_0 + j / fps (every sample when they are sparser)."""
    t = np.asarray(t, dtype=float)
    if fps <= 0:
        raise InputError("fps must be positive")
    if t.size == 0:
        return np.zeros(0, dtype=int)
    frames = np.arange(t[0], t[-1] + 0.5 / fps, 1.0 / fps)
    idx = np.searchsorted(t, frames - 1e-9 * max(1.0, abs(t[-1])))
    idx = np.unique(np.clip(idx, 0, t.size - 1))
    return idx


#: The most frames one GIF may hold (every frame is kept in memory until the file is written).
MAX_FRAMES = 3000


def animate(motion, out, *, model=None, fps=20, views=("iso",), title=None, progress=None, dpi=80):
    """Write the motion as a GIF: the mechanism at each frame (`views`) beside
    the blade pitches and servo torques as live traces. `motion`: a dict with
    't' (N,), 'phi' (N, n), 'pose' (N, 3), 'azimuth' (N,), 'theta_b' (N, n_b) and
    'tau' (N, n) (e.g. :func:`motion_from_simulation`), in SI units and radians.
    Frames are decimated to `fps` (:func:`frame_indices`); `progress(k, n)`
    is called after each frame. Returns {'frames', 'fps', 'duration'}."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image
    import mpl_toolkits.mplot3d  # noqa: F401

    views = _check_views(views)
    m = _model(model)
    mo = {k: np.asarray(motion[k], dtype=float) for k in ("t", "phi", "pose", "azimuth", "theta_b", "tau")}
    t = mo["t"]
    if t.ndim != 1 or t.size < 1 or np.any(np.diff(t) <= 0):
        raise InputError("the motion's times must be one strictly increasing array")
    idx = frame_indices(t, fps)
    if idx.size > MAX_FRAMES:
        raise InputError(f"{idx.size} frames at {fps:g} fps, more than {MAX_FRAMES}: lower the frame rate")
    pts = mechanism_points(mo["pose"][idx], mo["phi"][idx], mo["azimuth"][idx], closure=motion.get("closure", "exact"),
                           model=m)
    frames = [_with_state({k: (v[j] if isinstance(v, np.ndarray) else v) for k, v in pts.items()},
                          mo["pose"][i], mo["phi"][i], mo["azimuth"][i]) for j, i in enumerate(idx)]
    ext = np.concatenate([_extent(f) for f in frames[:: max(1, len(frames) // 50)] + [frames[-1]]], axis=0)
    limits = _limits(ext)

    nv = len(views)
    fig = Figure(figsize=(12.0, 6.4 if nv == 1 else 4.2 * nv), dpi=dpi)
    FigureCanvasAgg(fig)
    gs = fig.add_gridspec(max(2, nv), 2, width_ratios=(1.25, 1.0), left=0.02, right=0.97, top=0.9, bottom=0.08,
                          hspace=0.35, wspace=0.12)
    axes3d = []
    for j, view in enumerate(views):
        span = slice(j * max(2, nv) // nv, (j + 1) * max(2, nv) // nv)
        axes3d.append((view, fig.add_subplot(gs[span, 0], projection="3d")))
    a_pitch = fig.add_subplot(gs[: max(2, nv) // 2, 1])
    a_tau = fig.add_subplot(gs[max(2, nv) // 2:, 1], sharex=a_pitch)
    live = []
    for k in range(mo["theta_b"].shape[1]):
        c = BLADE_COLORS[k % len(BLADE_COLORS)]
        a_pitch.plot(t, mo["theta_b"][:, k] * DEG, color=c, alpha=0.2, linewidth=0.8)
        live.append((a_pitch.plot([], [], color=c, linewidth=1.3, label=f"blade {k + 1}")[0], mo["theta_b"][:, k] * DEG))
    for i in range(mo["tau"].shape[1]):
        c = SERVO_COLORS[i % len(SERVO_COLORS)]
        a_tau.plot(t, mo["tau"][:, i] * NMM, color=c, alpha=0.2, linewidth=0.8)
        live.append((a_tau.plot([], [], color=c, linewidth=1.3, label=f"servo {i + 1}")[0], mo["tau"][:, i] * NMM))
    cursors = [a.axvline(t[0], color="k", linewidth=0.8) for a in (a_pitch, a_tau)]
    a_pitch.set_ylabel("blade pitch \u03b8b (\u00b0)", fontsize=8)
    a_tau.set_ylabel("servo torque \u03c4 (N mm)" + (", least-norm" if mo["tau"].shape[1] == 4 else ""), fontsize=8)
    a_tau.set_xlabel("t (s)", fontsize=8)
    for a in (a_pitch, a_tau):
        a.grid(True, alpha=0.3)
        a.tick_params(labelsize=7)
        a.legend(fontsize=7, loc="upper right", ncol=2)
    name = title if title is not None else mechanism_text(m)
    header = fig.suptitle("", fontsize=9)

    images = []
    for j, i in enumerate(idx):
        p = frames[j]
        for view, ax in axes3d:
            ax.cla()
            _setup_axes(ax, view, limits)
            draw_mechanism(ax, p, labels=False)
        for line, y in live:
            line.set_data(t[: i + 1], y[: i + 1])
        for c in cursors:
            c.set_xdata([t[i], t[i]])
        header.set_text(f"{name}, {p['closure']} closure: t = {t[i]:.3f} s\n{state_text(p)}")
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3]).quantize(colors=255, method=Image.Quantize.MEDIANCUT))
        if progress:
            progress(j + 1, len(idx))
    duration = max(20, int(round(1000.0 / fps / 10.0)) * 10)  # GIF delays are whole centiseconds
    with open(out, "wb") as f:
        images[0].save(f, format="GIF", save_all=True, append_images=images[1:], duration=duration, loop=0)
    return {"frames": len(images), "fps": 1000.0 / duration, "duration": len(images) * duration / 1000.0}


# ---------------------------------------------------------------- command line

def _numbers(text, what):
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        raise InputError(f"{what}: expected comma-separated numbers, got {text!r}") from None
    if not all(math.isfinite(x) for x in v):
        raise InputError(f"{what}: expected finite numbers")
    return v


def _load_model(a):
    if a.params is not None:
        return Model(Params.from_file(a.params))
    if a.template is not None:
        return Model(Params.template(a.template))
    return Model()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swashplate.drawing", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    d = sub.add_parser("draw", help="one state into OUT (.png or .svg)")
    d.add_argument("out")
    d.add_argument("--pose", required=True, help="h,alpha,beta (m, rad)")
    d.add_argument("--phi", help="phi_1,..,phi_n (rad); default: the pose's inverse kinematics")
    d.add_argument("--azimuth", type=float, default=0.0, help="theta_t (rad)")
    d.add_argument("--closure", choices=("exact", "paper"), default="exact")
    d.add_argument("--format", choices=("png", "svg"), default=None)
    d.add_argument("--dpi", type=float, default=None)
    d.add_argument("--dimensions", action="store_true",
                   help="the design pose with every quantity of the measured form labelled (the state options are "
                        "ignored)")
    an = sub.add_parser("animate", help="a motion (JSON) into OUT.gif")
    an.add_argument("input", help="the motion's JSON, '-' for stdin")
    an.add_argument("out")
    an.add_argument("--fps", type=float, default=20.0)
    an.add_argument("--progress", action="store_true")
    for p in (d, an):
        p.add_argument("--view", default="iso", help="comma-separated views: " + ", ".join(VIEWS))
        p.add_argument("--mechanism", default=None, help="how the title names the mechanism")
        which = p.add_mutually_exclusive_group()
        which.add_argument("--params", metavar="FILE")
        which.add_argument("--template", metavar="NAME")
    a = ap.parse_args(argv)
    try:
        model = _load_model(a)
        views = _check_views([v for v in a.view.split(",") if v])
        if a.what == "draw" and a.dimensions:
            save(draw_dimensions(model, title=a.mechanism), a.out, fmt=a.format, dpi=a.dpi)
            return 0
        if a.what == "draw":
            pose = _numbers(a.pose, "--pose")
            phi = None if a.phi is None else _numbers(a.phi, "--phi")
            pts = mechanism_points(np.array(pose), None if phi is None else np.array(phi), a.azimuth,
                                   closure=a.closure, model=model)
            pts = _with_state(pts, pose, pts["phi"], a.azimuth)
            fig = draw(pts, model=model, views=views, title=a.mechanism)
            save(fig, a.out, fmt=a.format, dpi=a.dpi)
            return 0
        text = sys.stdin.read() if a.input == "-" else open(a.input).read()
        motion = json.loads(text)

        def report(k, n):
            print(f"progress {k} {n}", file=sys.stderr, flush=True)

        r = animate(motion, a.out, model=model, fps=a.fps, views=views, title=a.mechanism or motion.get("mechanism"),
                    progress=report if a.progress else None)
        print(json.dumps(r))
        return 0
    except KinematicsError as e:
        print(f"drawing: {e}", file=sys.stderr)
        return 3
    except (InputError, OSError, ValueError, KeyError) as e:  # ParamsError is an InputError
        print(f"drawing: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
