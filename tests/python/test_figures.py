"""swashplate.figures on any mechanism: n servo rows and n_b blade curves,
the paper closure only where it applies, titles that name the mechanism and
the closure, and the command line's --template and exit status 3 for a
mechanism that cannot follow the scenario (ctest `figures` draws Table 1's)."""

import numpy as np
import pytest

import swashplate as sp
from conftest import gentle_scenario

pytest.importorskip("matplotlib")
from swashplate import figures  # noqa: E402


def _texts(fig):
    return fig._suptitle.get_text() + " " + " ".join(a.get_title() for a in fig.axes)


@pytest.mark.parametrize("name", ["h3-90", "h4-45"])
def test_figures_of_a_template(name, tmp_path):
    m = sp.Model(sp.Params.template(name))
    data = figures.compute(gentle_scenario(dt=0.05), model=m, reference=False)
    assert data["mechanism"] == f"template {name}" and data["paper"] is None
    assert data["servo_count"] == m.servo_count and data["blades"] == m.blades
    f7, f8, f9, f10, f11 = (f(data) for f in figures.FIGURES)
    assert f"template {name}" in f7._suptitle.get_text() and "exact closure" in f7._suptitle.get_text()
    # every blade, and no paper closure on this rotor
    assert len([ln for ln in f8.axes[0].get_lines() if "exact" in ln.get_label()]) == m.blades
    assert "the paper's planar closure applies to the paper's rotor only" in " ".join(
        t.get_text() for t in f8.axes[1].texts)
    assert "paper closure" not in _texts(f9) and "complete (exact closure)" in _texts(f9)
    # one row per servo
    assert len(f9.axes) == m.servo_count and len(f11.axes) == 3 * m.servo_count
    assert len(f10.axes[0].get_lines()) == m.servo_count
    np.testing.assert_array_equal(f9.axes[-1].get_lines()[0].get_ydata(), data["exact"]["tau"][:, -1] * 1e3)
    if m.servo_count == 4:
        paths = figures.write_all(str(tmp_path), formats=("png",), data=data, dpi=30)
        assert len(paths) == 5 and all((tmp_path / p.split("/")[-1]).stat().st_size > 5000 for p in paths)


def test_figures_of_table1_have_both_closures():
    sc = sp.Scenario.paper()
    sc.dt = 0.05
    data = figures.compute(sc, reference=False)
    assert data["mechanism"] == "Table 1 data" and data["paper"] is not None
    assert figures.describe(sc).startswith("paper example: ")
    assert "complete (exact and paper closures)" in figures.figure9(data)._suptitle.get_text()


def test_figures_command_line(tmp_path, capsys):
    # a mechanism that cannot follow the paper's full motion: exit 3 and the failing sample
    assert figures.main(["--out", str(tmp_path), "--template", "h4-90", "--formats", "png", "--no-reference"]) == 3
    assert "lower rod 4 (B4C4) cannot reach" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        figures.main(["--out", str(tmp_path), "--template", "h5-72"])
    assert e.value.code == 2 and "no mechanism template 'h5-72'" in capsys.readouterr().err
