"""swashplate.mechanism_points and swashplate.drawing on every template: the
points are the kinematics' own (rods at their lengths, the pitches of
blade_pitch, the guide's and driver's pins in their planes); a drawing puts
each marked ball and pivot where projecting the library's point puts it
(read from the drawn artists, not from pixels), true to scale and the same
scale on both axes of every orthographic view; images and animations are
written and not empty; the module's command line exits 2 for bad input and
3 for a state the mechanism cannot take."""

import importlib.util
import io
import json
import math

import numpy as np
import pytest

import swashplate as sp
from conftest import TEMPLATES, gentle_scenario, reachable_poses

from swashplate import drawing  # noqa: E402  (matplotlib is imported only to draw)

# The tests that draw need matplotlib; the points, states and frame indices do not.
needs_matplotlib = pytest.mark.skipif(importlib.util.find_spec("matplotlib") is None,
                                      reason="matplotlib is not installed")


def _model(name):
    return sp.Model(sp.Params.template(name))


# ---------------------------------------------------------------- the points

@pytest.mark.parametrize("name", TEMPLATES)
def test_points_are_the_kinematics(name, rng):
    m = _model(name)
    x = reachable_poses(rng, 20, model=m, h=4e-3, a=0.12, b=0.12)
    az = rng.uniform(-math.pi, math.pi, 20)
    p = sp.mechanism_points(x, None, az, model=m)
    n, nb = m.servo_count, m.blades
    assert p["pivot"].shape == (20, n, 3) and p["ring_ball"].shape == (20, nb, 3) and p["grip"].shape == (20, nb, 3, 3)
    # the pose's own servo angles: every rod at its length
    np.testing.assert_allclose(p["phi"], sp.servo_angles(x, model=m), atol=1e-15)
    np.testing.assert_allclose(p["residual"], 0.0, atol=1e-15)
    rods = np.array([s.rod for s in m.params.servos])
    np.testing.assert_allclose(np.linalg.norm(p["plate_ball"] - p["arm_ball"], axis=-1), np.broadcast_to(rods, (20, n)),
                               rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(p["horn_ball"] - p["ring_ball"], axis=-1), m.params.rotor.blade.link,
                               rtol=1e-13)
    np.testing.assert_allclose(p["theta_b"], sp.blade_pitch(x, az, model=m), atol=1e-15)
    H, HR = m.params.plate.height, m.params.rotor.hub_height
    np.testing.assert_allclose(p["plate_centre"][:, 1], H + x[:, 0], atol=1e-16)
    np.testing.assert_allclose(p["hub_centre"], np.broadcast_to([0, H + HR, 0], (20, 3)), atol=1e-16)
    # the arm balls on their circles, the rotations orthonormal
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", p["grip"][:, 0], p["grip"][:, 0]),
                               np.broadcast_to(np.eye(3), (20, 3, 3)), atol=1e-14)
    np.testing.assert_allclose(p["plate_normal"], p["plate_rotation"][:, :, 1], atol=1e-15)
    np.testing.assert_allclose(p["ring_rotation"][:, :, 1], p["plate_normal"], atol=1e-14)
    # the horn ball turns about the feathering axis through Q
    np.testing.assert_allclose(np.einsum("nkj,nkj->nk", p["feathering_axis"], p["horn_ball"] - p["hub_centre"][:, None]),
                               np.dot(m.params.rotor.blade.feathering_axis, m.params.rotor.blade.horn), atol=1e-14)
    # the guide's pin stays in the vertical plane through the shaft at psi_g
    psi_g = m.params.plate.guide_azimuth
    normal = np.array([math.sin(psi_g), 0.0, math.cos(psi_g)])  # horizontal, normal to radial(psi_g)
    np.testing.assert_allclose(p["guide_point"] @ normal, 0.0, atol=1e-15)
    if p["driver"]:
        # the driver's pin stays in the hub's vertical plane at theta_t + psi_d
        nd = np.cross(p["driver_radial"], [0.0, 1.0, 0.0])
        np.testing.assert_allclose(np.einsum("ni,ni->n", p["driver_point"], nd), 0.0, atol=1e-15)
    else:
        np.testing.assert_array_equal(p["driver_point"], 0.0)


def test_points_from_given_angles_report_the_mismatch():
    phi = np.array([0.1, -0.05, 0.02])
    x = sp.direct_kinematics(phi)
    p = sp.mechanism_points(x, phi)
    np.testing.assert_allclose(p["residual"], 0.0, atol=1e-14)
    q = sp.mechanism_points(np.zeros(3), phi)  # the design pose with other servo angles: the rods do not close
    assert np.abs(q["residual"]).max() > 1e-4


def test_points_errors():
    with pytest.raises(sp.InputError, match="azimuth"):
        sp.mechanism_points(np.zeros(3), [0.0, 0.0, 0.0], float("nan"))
    with pytest.raises(sp.KinematicsError):
        sp.mechanism_points([0.2, 0.0, 0.0])  # no servo angles reach that high
    with pytest.raises(sp.InputError):
        sp.mechanism_points(np.zeros(3), closure="paper", model=_model("h3-120"))
    r = sp.mechanism_points(np.array([[0.0, 0, 0], [0.2, 0, 0]]), errors="mask")
    np.testing.assert_array_equal(r["ok"], [True, False])


def test_state_solves_each_kind_of_input():
    cmd = (0.1, 0.15, 0.05)
    a = drawing.state(command=cmd)
    phi, pose = sp.mix(np.array(cmd), return_pose=True)
    np.testing.assert_allclose(a["phi"], phi, atol=1e-15)
    b = drawing.state(phi=phi)
    np.testing.assert_allclose(b["plate_ball"], a["plate_ball"], atol=1e-12)
    c = drawing.state(pose=pose, azimuth=0.3)
    np.testing.assert_allclose(c["theta_b"], sp.blade_pitch(pose, 0.3), atol=1e-15)
    with pytest.raises(sp.KinematicsError):
        drawing.state(command=(1.2, 1.2, 1.2))
    with pytest.raises(sp.InputError):
        drawing.state(pose=pose, phi=phi)
    # angles beyond the travel (Table 1: +-60 deg) are refused as `swash draw --phi` refuses them,
    # and drawn with ignore_travel=True (its plate is where servo_angles puts those angles)
    with pytest.raises(sp.KinematicsError, match="servo 1 travel exceeded"):
        drawing.state(phi=(1.1, 0, 0))
    d = drawing.state(phi=(1.1, 0, 0), ignore_travel=True)
    np.testing.assert_allclose(sp.servo_angles(sp.direct_kinematics((1.1, 0, 0), ignore_travel=True)), d["phi"],
                               atol=1e-12)


def test_state_takes_a_parameter_file(tmp_path):
    """model= a path draws the file's mechanism (as Model(path)), bit for bit."""
    p = sp.Params.template("h4-90")
    (tmp_path / "h4.toml").write_text(p.to_toml())
    a = drawing.state(tmp_path / "h4.toml", command=(0.1, 0.05, 0.02))
    b = drawing.state(p, command=(0.1, 0.05, 0.02))
    assert set(a) == set(b) and a["phi"].shape == (4,)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


# ---------------------------------------------------------------- the drawing

def _projection_of(ax, q):
    from mpl_toolkits.mplot3d import proj3d

    x, y, _ = proj3d.proj_transform(q[0], q[1], q[2], ax.M)
    return np.asarray(ax.transData.transform((x, y)))


@needs_matplotlib
@pytest.mark.parametrize("name", ["table1", "h3-120", "h4-90", "h3-135"])
def test_drawn_points_are_the_library_points(name):
    m = _model(name)
    pts = drawing.state(m, command=(0.05, 0.1, 0.0), azimuth=0.4)
    views = tuple(drawing.VIEWS)
    fig = drawing.draw(pts, model=m, views=views)
    drawn = drawing.projected_points(fig)
    where = drawing.point_positions(pts)
    expected = {f"A{i + 1}" for i in range(m.servo_count)} | {f"D{k + 1}" for k in range(m.blades)}
    assert expected <= set(where) and ("P" in where) == (m.params.rotor.ring_yaw == "driver")
    for view in views:
        ax = fig.swashplate_drawing["axes"][view]
        assert set(drawn[view]) == set(where)
        # each marker where the 3-D axes project the library's point (mm, plot axes)
        for name_, p in where.items():
            q = drawing.plot_coordinates(p)
            np.testing.assert_allclose(drawn[view][name_], _projection_of(ax, q), atol=1e-6, err_msg=f"{view} {name_}")
        # an orthographic view, true to scale: the picture is the points' two
        # in-plane plot coordinates times one scale, the same on both axes
        right, up = {"front": (1, 2), "side": (0, 2), "top": (1, 0), "iso": (None, None)}[view]
        if right is None:
            continue
        sign = {"front": (1, 1), "side": (1, 1), "top": (-1, 1)}[view]
        names = sorted(where)
        q = np.array([drawing.plot_coordinates(where[k]) for k in names])
        px = np.array([drawn[view][k] for k in names])
        for axis, (col, s) in enumerate(((right, sign[0]), (up, sign[1]))):
            A = np.column_stack([s * q[:, col], np.ones(len(q))])
            coef, *_ = np.linalg.lstsq(A, px[:, axis], rcond=None)
            np.testing.assert_allclose(A @ coef, px[:, axis], atol=1e-6)
            if axis == 0:
                scale = coef[0]
            else:
                assert coef[0] > 0 and scale > 0
                np.testing.assert_allclose(coef[0], scale, rtol=1e-9, err_msg=f"{view}: unequal scales")


@needs_matplotlib
def test_draw_titles_and_the_design_pose():
    fig = drawing.draw()
    title = fig._suptitle.get_text()
    assert "Table 1" in title and "exact closure" in title and "h = 0.000 mm" in title
    fig = drawing.draw(drawing.state(_model("h4-90")), model=_model("h4-90"), views=("top",))
    assert "template h4-90" in fig._suptitle.get_text()
    with pytest.raises(sp.InputError, match="unknown view"):
        drawing.draw(views=("back",))


@needs_matplotlib
def test_images_are_written(tmp_path):
    fig = drawing.draw(drawing.state(command=(0.1, 0.15, 0.05)), views=("iso", "top"))
    png, svg = tmp_path / "t.png", tmp_path / "t.svg"
    drawing.save(fig, str(png))
    drawing.save(fig, str(svg))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    text = svg.read_text()
    assert "<svg" in text and svg.stat().st_size > 50_000


# ---------------------------------------------------------------- animation

def test_frame_indices():
    t = np.arange(0, 2.0005, 1e-3)
    idx = drawing.frame_indices(t, 20)
    assert len(idx) == 41 and idx[0] == 0 and idx[-1] == 2000
    np.testing.assert_allclose(np.diff(t[idx]), 0.05, atol=1e-12)
    sparse = np.array([0.0, 0.3, 0.35, 1.0])
    np.testing.assert_array_equal(drawing.frame_indices(sparse, 20), [0, 1, 2, 3])


@needs_matplotlib
@pytest.mark.parametrize("name", ["table1", "h4-45"])
def test_animation(name, tmp_path):
    from PIL import Image

    m = _model(name)
    sc = gentle_scenario(dt=5e-3)
    sc.t_end = 0.2
    r = sp.simulate(sc, model=m)
    out = tmp_path / "a.gif"
    seen = []
    info = drawing.animate(drawing.motion_from_simulation(r), str(out), model=m, fps=20, dpi=40,
                           progress=lambda k, n: seen.append((k, n)))
    assert info["frames"] == 5 and seen[-1] == (5, 5) and info["fps"] == 20
    img = Image.open(out)
    assert img.format == "GIF" and img.n_frames == 5 and out.stat().st_size > 10_000


# ---------------------------------------------------------------- the command line

@needs_matplotlib
def test_main_draw_and_errors(tmp_path, capsys):
    out = tmp_path / "d.png"
    x = sp.plate_pose(np.array([0.05, 0.1, 0.0]))
    pose = ",".join(repr(float(v)) for v in x)
    assert drawing.main(["draw", str(out), "--pose", pose, "--view", "iso,top", "--template", "h3-120"]) == 0
    assert out.stat().st_size > 20_000
    assert drawing.main(["draw", str(tmp_path / "e.png"), "--pose", "0.2,0,0"]) == 3
    assert "cannot reach" in capsys.readouterr().err
    assert drawing.main(["draw", str(tmp_path / "e.png"), "--pose", "0,0,0", "--view", "back"]) == 2
    assert drawing.main(["draw", str(tmp_path / "e.png"), "--pose", "0,x,0"]) == 2
    assert not (tmp_path / "e.png").exists()


@needs_matplotlib
def test_main_animate(tmp_path, monkeypatch, capsys):
    sc = gentle_scenario(dt=1e-2)
    sc.t_end = 0.1
    r = sp.simulate(sc)
    motion = {k: np.asarray(r[k]).tolist() for k in ("t", "phi", "pose", "azimuth", "theta_b", "tau")}
    motion["mechanism"] = "Table 1"
    monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps(motion)))
    out = tmp_path / "a.gif"
    assert drawing.main(["animate", "-", str(out), "--fps", "20", "--progress"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["frames"] == 3 and "progress 3 3" in cap.err
    monkeypatch.setattr("sys.stdin", io.StringIO("{}"))
    assert drawing.main(["animate", "-", str(tmp_path / "b.gif")]) == 2
    assert not (tmp_path / "b.gif").exists()


def test_clockwise_rotor_draws_each_grip_on_its_blade_side():
    # rotation = "cw": the feathering axis points inward (positive pitch stays leading edge up);
    # 'blade_direction' is -u, and the drawn grip and blade stub extend along it, on the side of
    # the grip's centre of mass, as on the ccw twin
    p_ccw = sp.Params.template("h3-140")
    p_cw = sp.Params.template("h3-140")
    p_cw.rotor.rotation = "cw"
    p_cw.rotor.blade.feathering_axis = -np.asarray(p_ccw.rotor.blade.feathering_axis)
    tips = {}
    for name, p in (("ccw", p_ccw), ("cw", p_cw)):
        m = sp.Model(p)
        pts = sp.mechanism_points(np.zeros(3), None, 0.4, model=m)
        assert pts["rotation"] == name
        sign = -1.0 if name == "cw" else 1.0
        np.testing.assert_allclose(pts["blade_direction"], sign * pts["feathering_axis"], atol=0)
        Q = pts["hub_centre"]
        for k in range(m.blades):
            tip, corners = drawing._grip_geometry(pts, k)
            out = tip - Q
            com = pts["grip"][k] @ np.asarray(p.rotor.blade.grip_com)
            assert np.dot(out, com) > 0, (name, k)
            assert np.dot(corners.mean(axis=0) - Q, pts["blade_direction"][k]) > 0, (name, k)
        tips[name] = drawing._grip_geometry(pts, 0)[0]
    np.testing.assert_allclose(tips["cw"], tips["ccw"], atol=1e-12)


@pytest.mark.parametrize("name", [t for t in TEMPLATES if t != "table1"] + ["table1"])
def test_dimensions_label_every_measured_quantity(name):
    # draw_dimensions writes, in the figure's own text artists, every key of the measured form
    # (docs/params.md) with its value, recomputed here from the vectors: per servo the hub's
    # distance and azimuth, the ball's radius and azimuth, the arm's length, the rod; for blade 1
    # its azimuth, the horn's length and offset, the ring ball's radius and the link
    m = _model(name)
    fig = drawing.draw_dimensions(m)
    drawn = "\n".join(t.get_text() for ax in fig.axes for t in ax.texts)
    pr = m.params
    for i, s in enumerate(pr.servos):
        A, a, c, b = (np.asarray(v) for v in (s.pivot, s.axis, s.arm, s.ball))
        K = A + np.dot(a, c) * a
        expected = {
            "axis_distance": f"{math.hypot(K[0], K[2]) * 1e3:.4g} mm",
            "axis_azimuth": f"{math.degrees(math.atan2(0.0 - K[2], K[0])) + 0.0:.4g}\u00b0",  # 180, not -180
            "axis_height": f"{K[1] * 1e3:.4g} mm",
            "arm_length": f"{np.linalg.norm(c) * 1e3:.4g} mm",
            "ball_radius": f"{math.hypot(b[0], b[2]) * 1e3:.4g} mm",
            "rod": f"{s.rod * 1e3:.4g} mm",
        }
        for key, value in expected.items():
            assert f"{key} {value}" in drawn or f"{key} {value.replace('-0 ', '0 ')}" in drawn, (name, i, key, value)
        for key in drawing.SERVO_DIMENSIONS:
            assert sum(1 for line in drawn.split("\n") if line.startswith(key + " ")) >= pr.servo_count, (name, key)
    u = np.asarray(pr.rotor.blade.feathering_axis)
    E = np.asarray(pr.rotor.blade.horn)
    D = np.asarray(pr.rotor.blade.ring_ball)
    sign = -1.0 if pr.rotor.rotation == "cw" else 1.0
    out = sign * u
    expected = {
        "azimuth": f"{math.degrees(math.atan2(0.0 - out[2], out[0])) + 0.0:.4g}\u00b0",
        "horn_offset": f"{np.dot(E, out) * 1e3:.4g} mm",
        "horn_length": f"{np.linalg.norm(E - np.dot(E, out) * out - E[1] * np.array([0, 1, 0])) * 1e3:.4g} mm",
        "ring_ball_radius": f"{math.hypot(D[0], D[2]) * 1e3:.4g} mm",
        "link": f"{pr.rotor.blade.link * 1e3:.4g} mm",
        "hub_height": f"{pr.rotor.hub_height * 1e3:.4g} mm",
        "height": f"{pr.plate.height * 1e3:.4g} mm",
    }
    for key, value in expected.items():
        assert f"{key} {value}" in drawn, (name, key, value)
    for key in drawing.MECHANISM_DIMENSIONS:
        assert any(line.startswith(key + " ") or (" " + key + " ") in line for line in drawn.split("\n")), (name, key)
    assert fig.swashplate_dimensions["mechanism"]["rotation"] == "rotation " + pr.rotor.rotation
    buf = io.BytesIO()
    drawing.save(fig, buf, fmt="png")
    assert buf.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"


def test_dimensions_need_a_measured_form():
    p = sp.Params.template("h3-120")
    s = p.servos[0]
    s.axis = np.array([0.0, 0.6, -0.8])  # a tilted output axis has no measured form
    with pytest.raises(sp.InputError, match="servo\\[1\\].axis: the output axis is not horizontal"):
        p.measured()
