"""The GUI's tables that need no window: tooltips, shortcuts, wide lines."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from app.gui import shortcuts, tooltips
from app.gui.panel_stats import describe
from app.render.wide_lines import quads
from app.state.state import load_preset

GUI = Path(__file__).resolve().parents[1] / "app" / "gui"


def test_every_tooltip_a_panel_asks_for_exists() -> None:
    """Each key a panel asks for is a field's path (its tip is the field's
    declaration) or one of the few controls of the GUI's own."""
    asked = set()
    for path in GUI.glob("panel_*.py"):
        text = path.read_text()
        asked |= set(re.findall(r'tooltips\.tip\("([^"{]+)"\)', text))
        # The f-string families: tip(f"light.{name}") over kc, kl, kq etc.
        for family in re.findall(r'tooltips\.tip\(f"([\w.]+)\.\{', text):
            assert family in {"light", "material", "shading", "shading.terms"}, family
    assert {"light.color", "light.position", "light.spot_cutoff", "material.library"} <= asked
    for key in asked:
        assert tooltips.text(key), key  # a path to no field raises
    # Each radio row of the Shading panel asks for shading.<its field>
    # (a missing one raised KeyError in the panel as soon as Flat was chosen).
    rows = re.findall(r'_radio_row\(state, "(\w+)"', (GUI / "panel_shading.py").read_text())
    assert {"frequency", "flat_normal", "sides"} <= set(rows), rows
    for key in [f"shading.{f}" for f in rows] + [
            f"material.{n}" for n in ("ka", "kd", "ks", "emission", "transmission")] + [
            f"light.{n}" for n in ("kc", "kl", "kq")] + [
            f"shading.terms.{n}" for n in ("ambient", "diffuse", "specular", "emission")]:
        assert tooltips.text(key), key


def test_a_fields_tooltip_is_its_declaration() -> None:
    from app.model.fields import FIELDS

    assert tooltips.text("material.kd") == "kd: diffuse reflectance, in Ld·kd·max(N·L, 0)"
    assert tooltips.text("objects[3].material.kd") == FIELDS[("Material", "kd")].tip
    assert tooltips.text("lights[2].position") == FIELDS[("Light", "position")].tip
    for key, symbol in (("material.ks", "ks"), ("material.ka", "ka"), ("light.kq", "kq"),
                        ("material.shininess", "n"), ("light.ambient", "La")):
        assert tooltips.text(key).startswith(symbol + ":")


def test_the_help_table_is_the_dispatch_table() -> None:
    keys = [(s.key, s.ctrl, s.shift) for s in shortcuts.KEYS]
    assert len(keys) == len(set(keys)), "one action per key and modifiers"
    listed = " ".join(s.keys for s in shortcuts.TABLE)
    assert "Ctrl+click in the view" in listed  # the probe (issue 17)
    for s in shortcuts.KEYS:
        assert s.action, s
        # Every key row is shown in Help, or is the second key of the row above.
        assert s.keys or any(o.action == s.action and o.keys for o in shortcuts.KEYS)


def test_stats_say_the_variant_in_words() -> None:
    assert describe(load_preset("course-init")) == (
        "per-vertex Gouraud, Blinn (N·H)ⁿ, one side lit, infinite viewer, 1 directional light")


def test_a_wide_line_is_its_width_in_pixels_on_screen() -> None:
    # Identity matrices: the points are NDC. A horizontal segment in a
    # 200 x 100 view, 4 px wide: its quad spans 4 px vertically (0.08 NDC).
    corners = quads([[[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]]], np.eye(4), (200, 100), 4.0)
    assert corners.shape == (6, 3)
    assert np.isclose(corners[:, 1].max() - corners[:, 1].min(), 4.0 / 50.0)
    # Square caps: half the width past each end (2 px = 0.02 NDC across 200 px).
    assert np.isclose(corners[:, 0].max(), 0.52) and np.isclose(corners[:, 0].min(), -0.52)


def test_a_wide_line_is_cut_at_the_near_plane() -> None:
    # GL clip space: z >= -w is in front. A segment from behind (w < 0) to
    # in front keeps only its front part; one wholly behind is dropped.
    behind_to_front = np.array([[[0.0, 0.0, -3.0], [0.0, 0.5, 0.5]]])
    flip = np.diag([1.0, 1.0, 1.0, 1.0])
    flip[3] = [0.0, 0.0, 1.0, 1.0]  # w = z + 1: z = -3 is behind, z = 0.5 in front
    corners = quads(behind_to_front, flip, (100, 100), 2.0)
    assert len(corners) == 6 and np.all(np.isfinite(corners))
    assert len(quads(np.array([[[0.0, 0.0, -3.0], [0.1, 0.0, -2.5]]]), flip, (100, 100),
                     2.0)) == 0
