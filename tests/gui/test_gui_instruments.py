"""Checks of the teaching instruments' steps (tests/gui/instrument_steps.py):
what the real window showed against app.teaching.probe, the float64 reference,
app.teaching.curves's curves, app.teaching.termviews and app.teaching.codegen. They read the run
test_gui.py reads: the `lab_run` fixture (tests/gui/conftest.py)."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from typing import Any

import numpy as np

from app.model.scene import SpecularModel
from app.model.variants import variant_for
from app.reference import render as reference
from app.render.renderer import Renderer
from app.render.source import assemble
from app.scenefiles import presets
from app.state.instruments import SplitMode, split_scenes
from app.teaching import curves as teaching
from app.teaching import probe as probing
from app.teaching import termviews
from app.teaching.codegen import fixed_function_c
from app.teaching.equation import equation_text
from tests.gui.runner import step
from tests.helpers import interior


def test_ctrl_click_probes_the_pixel_and_matches_the_reference(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "probe")
    assert data["pixel"] == data["asked"], "Ctrl+click probes the pixel under the mouse"
    assert data["camera_kept"] and data["selection_kept"], "a probe click is not an orbit"
    scene = presets.load(data["scene"])
    (w, h), (x, y) = data["size"], data["pixel"]
    expected = probing.probe(scene, w, h, x, y)
    assert expected is not None and data["object"] == expected.object_index == 0
    # The panel's numbers are app.teaching.probe's ...
    assert np.allclose(data["reference"], expected.reference, rtol=0, atol=1e-12)
    assert np.allclose(data["total"], expected.at_pixel.total, rtol=0, atol=1e-12)
    lp = expected.at_pixel.lights[0]
    for name in ("n_dot_l", "r_dot_v", "angle_nl", "angle_rv", "attenuation",
                 "diffuse_factor", "specular_factor"):
        assert math.isclose(data[name], getattr(lp, name), rel_tol=0, abs_tol=1e-12), name
    assert max(data["specular"]) > 0.05, "the probed pixel is in the highlight"
    # ... and the reference's at that pixel ...
    ref = reference.render(scene, w, h).color[y, x]
    assert np.allclose(data["reference"], ref, rtol=0, atol=1e-9)
    # ... and the GPU's read back is within 1/255 of it.
    assert data["gpu"] is not None
    assert np.abs(np.subtract(data["gpu"], data["reference"])).max() <= 1.0 / 255 + 1e-9
    equation = data["equation"]
    assert equation.startswith("R: I = ") and "^60" in equation
    assert data["arrow_pixels"] > 50, "the vectors are drawn at the probed point"
    # What the panel SHOWS (ImGui's log of the text it drew), against numbers
    # computed here, not the ones the GUI stored.
    text = _section(data["panel_text"], "Pixel probe")
    assert _probe_panel_problems(text, scene, w, h, x, y) == []
    # Control: the same reading rejects a panel showing another pixel's numbers.
    other = text.replace(f"reference {_c(expected.reference)}", "reference (0.500, 0.500, 0.500)")
    assert len(_probe_panel_problems(other, scene, w, h, x, y)) == 1


def _section(text: str, title: str) -> str:
    """One collapsing header's text from a whole frame's log."""
    start = text.index(f"### {title} ###")
    end = text.find("###", start + len(title) + 8)
    return text[start:end if end > 0 else None]


def _c(v: Any) -> str:
    return "(" + ", ".join(f"{c:.3f}" for c in v) + ")"


def _numbers(text: str, after: str) -> list[float]:
    """The numbers on the first shown line that starts with `after`."""
    for line in text.splitlines():
        if line.strip().startswith(after):
            return [float(n) for n in re.findall(r"[-+]?\d+\.\d+|[-+]?\d+",
                                                   line.strip()[len(after):])]
    return []


def _probe_panel_problems(text: str, scene: Any, w: int, h: int, x: int, y: int) -> list[str]:
    problems = []
    if f"Pixel ({x}, {y})" not in text:
        problems.append("the probed pixel is not named")
    ref = reference.render(scene, w, h).color[y, x]
    shown_ref = _numbers(text, "reference")[:3]
    if not (len(shown_ref) == 3 and np.abs(np.subtract(shown_ref, ref)).max() <= 5e-4 + 1e-9):
        problems.append(f"reference shown {shown_ref}, computed {ref}")
    gpu = _numbers(text, "GPU ")[:3]
    if not (len(gpu) == 3 and np.abs(np.subtract(gpu, ref)).max() <= 1 / 255 + 5e-4):
        problems.append(f"GPU shown {gpu}, not within 1/255 of {ref}")
    expected = probing.probe(scene, w, h, x, y)
    assert expected is not None
    lp = expected.at_pixel.lights[0]
    for label, value in (("N·L =", lp.n_dot_l), ("R·V =", lp.r_dot_v)):
        shown = _numbers(text, label)[:1]
        if not (shown and abs(shown[0] - value) <= 5e-5 + 1e-12):
            problems.append(f"{label} shown {shown}, computed {value:.5f}")
    total = _numbers(text, "sum")[:3]
    if not (len(total) == 3 and np.abs(np.subtract(total, ref)).max() <= 5e-4 + 1e-9):
        problems.append(f"sum shown {total}, the reference is {ref}")
    for line in equation_text(expected).splitlines():
        if line not in text:
            problems.append(f"equation line missing: {line}")
    return problems


def test_the_plots_are_marked_at_the_probed_values(lab_run: dict[str, Any]) -> None:
    probe = step(lab_run, "probe")
    data = step(lab_run, "plots")
    marks = data["marks"]
    n = data["n_before"]
    assert data["model_before"] == "phong"
    x, y = marks["Specular lobe"]
    assert (x, y) == (probe["angle_rv"], probe["specular_factor"])
    on_curve = teaching.specular_lobe(n, [x], SpecularModel.PHONG, axis="mirror")[0]
    assert math.isclose(y, on_curve, abs_tol=1e-9), "the mark lies on the lobe"
    x, y = marks["Lambert"]
    assert (x, y) == (probe["angle_nl"], probe["diffuse_factor"])
    assert math.isclose(y, teaching.lambert([x])[0], abs_tol=1e-9)
    x, y = marks["Attenuation"]
    assert (x, y) == (probe["distance"], probe["attenuation"])
    scene = presets.load(probe["scene"])
    k = scene.lights[data["light"]].attenuation
    assert math.isclose(y, teaching.attenuation_curve(k, [x])[0], rel_tol=1e-12)
    assert "Warn spot" not in marks, "phong-full's light is a point light"
    converted = data["converted"]
    assert converted["model"] == "blinn"
    assert math.isclose(converted["n"], teaching.blinn_exponent_matching_phong(n))
    assert data["undone"]


def test_split_view_halves_are_the_two_settings(lab_run: dict[str, Any],
                                                renderer: Renderer) -> None:
    data = step(lab_run, "split")
    assert data["mode"] == SplitMode.GOURAUD_PHONG.value and data["camera_kept"]
    assert 0.30 < data["split_x"] < 0.37, "the line was dragged to a third of the view"
    scene = presets.load(data["scene"])
    w, h = data["size"]
    a, b = split_scenes(scene, SplitMode.GOURAUD_PHONG, "phong-full")
    image_a = renderer.render_image(a, w, h).astype(int)
    image_b = renderer.render_image(b, w, h).astype(int)
    assert np.abs(image_a - image_b).max() > 20, "Gouraud and Phong differ somewhere"
    split = np.load(data["split"]).astype(int)
    columns = np.arange(w) + 0.5 < data["split_x"] * w
    assert np.abs(split[:, columns] - image_a[:, columns]).max() <= 1
    assert np.abs(split[:, ~columns] - image_b[:, ~columns]).max() <= 1
    difference = np.load(data["difference"]).astype(int)
    expected = np.rint(255 * termviews.amplified_difference(
        image_a.astype(np.uint8), image_b.astype(np.uint8), data["gain"])).astype(int)
    assert np.abs(difference - expected).max() <= 1
    assert (difference > 0).any()


def test_term_views_match_termviews_on_the_cpu(lab_run: dict[str, Any],
                                               renderer: Renderer) -> None:
    data = step(lab_run, "termview")
    scene = presets.load(data["scene"])
    files = data["files"]
    gpu = {k: np.load(v).astype(np.float64) for k, v in files.items()}
    h, w = gpu["n_dot_l"].shape[:2]
    dots = termviews.dot_images(scene, w, h, data["light"])
    inner = interior(dots.object_id)
    assert inner.sum() > 1000
    for name, values in (("n_dot_l", dots.n_dot_l), ("r_dot_v", dots.r_dot_v)):
        cpu = termviews.signed_false_colour(values)
        err = np.abs(gpu[name] / 255.0 - cpu).max(axis=-1)[inner]
        assert err.max() <= 2.0 / 255, f"{name}: {err.max() * 255:.2f}/255"
    # Overexposure: the marked pixels are the reference's, the rest the lit image.
    image = reference.render(scene, w, h)
    mask = termviews.overexposure_mask(image)
    marker = np.rint(255 * np.asarray(data["marker"])).astype(int)
    marked = (gpu["overexposure"].astype(int) == marker).all(axis=-1)
    assert mask[inner].sum() > 20, "the test scene has overexposed pixels"
    agree = (marked == mask)[inner].mean()
    assert agree > 0.999, f"marker agrees with the reference on {agree:.4%} of pixels"
    lit = renderer.render_image(scene, w, h).astype(int)
    keep = inner & ~marked
    assert np.abs(gpu["overexposure"].astype(int)[keep] - lit[keep]).max() <= 1


def test_normals_show_and_hide(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "normals")
    assert data["shown"] and data["changed_pixels"] > 500 and data["back"]


def _lines(text: str) -> str:
    """The text's non-blank lines, one per line: what was drawn, whatever
    blank lines the log puts between the lines of a multi-line text."""
    return "\n".join(line for line in text.splitlines() if line.strip())


def test_code_view_shows_the_fixed_function_c_and_the_variant_glsl(
        lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "code_view")
    scene = presets.load(data["scene"])
    expected_c = fixed_function_c(scene)
    assert data["c"] == expected_c
    assert data["clipboard"] == data["c"], "Copy puts the C on the clipboard"
    expected = assemble("mesh.frag", variant_for(scene).defines()).text
    assert data["glsl"] == data["variant_fragment"] == expected
    # The text boxes SHOW that text (ImGui's log of what it drew, line by
    # line: the code box logs each line as it draws it) ...
    assert _lines(expected_c) in _lines(_section(data["c_shown"], "Code view"))
    assert _lines(expected) in _lines(_section(data["glsl_shown"], "Code view"))
    # ... and not another scene's (control: the C of shininess 61, not 60).
    obj = scene.objects[0]
    other = replace(scene, objects=(replace(obj, material=replace(
        obj.material, shininess=obj.material.shininess + 1.0)), *scene.objects[1:]))
    assert fixed_function_c(other) not in data["c_shown"]


def test_energy_budget_panel_warns_where_kd_plus_ks_exceeds_one(lab_run: dict[str, Any]) -> None:
    shown = step(lab_run, "energy")["shown"]
    for name, case in shown.items():
        text = _section(case["text"], "Energy budget")
        assert f"of object {case['object']}" in text, name
        # The budget's parts: what is reflected (kd + ks) and what is let
        # through (transmission, 0 unless the case sets it).
        t = case.get("transmission", (0.0, 0.0, 0.0))
        over = [c for c, d, s, u in zip("RGB", case["kd"], case["ks"], t, strict=True)
                if d + s + u > 1.0]
        warning = [line for line in text.splitlines()
                   if line.startswith("kd + ks + transmission > 1")]
        if over:
            assert len(warning) == 1 and warning[0].startswith(
                f"kd + ks + transmission > 1 in {', '.join(over)}:"), (name, warning)
        else:
            assert warning == [], f"{name}: a warning for a material within budget"
    assert {"over", "red_over", "within"} <= set(shown), "one case of each"
