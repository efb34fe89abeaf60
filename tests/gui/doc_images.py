"""Pictures of the lab for docs/gui.md, taken in a real window (not a test).

    python tests/gui/doc_images.py docs/images     # under Xvfb when DISPLAY is unset
    python tests/gui/doc_images.py --instruments docs/images   # docs/instruments.md's
    python tests/gui/doc_images.py --exercise docs/images      # docs/exercises.md's

Drives the app with the ImGui Test Engine as driver.py does, and captures the
whole window with the engine's screenshot (the same pixels a user sees).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from imgui_bundle import imgui  # noqa: E402
from imgui_bundle.immapp import testing  # noqa: E402

from app.gui.runner import run_with_test  # noqa: E402
from app.gui.xvfb import some_display  # noqa: E402
from app.state.state import load_preset  # noqa: E402
from tests.gui.steps_loop import start_lab  # noqa: E402

WINDOW = (1400, 860)


def main(out: Path) -> None:
    out = out.resolve()
    lab = start_lab(out, "rgb-lights")

    def test(ctx: Any) -> None:
        ctx.yield_(10)
        ctx.set_ref("//Controls")
        ctx.item_click("**/Light 1: point")
        ctx.yield_(5)
        testing.capture(ctx, str(out / "gui-main.png"))
        ctx.combo_click("##preset/###warn-spotlight")
        ctx.item_click("**/Light 0: spot")
        ctx.item_close("Objects")
        # Zoom out and orbit a little with the mouse, so the cone shows.
        ctx.mouse_move_to_pos(imgui.ImVec2(500, 400))
        ctx.mouse_wheel_y(-4)
        ctx.mouse_down(0)
        ctx.mouse_move_to_pos(imgui.ImVec2(540, 330))
        ctx.mouse_up(0)
        ctx.yield_(5)
        testing.capture(ctx, str(out / "gui-spotlight.png"))
        ctx.item_open("Objects")
        ctx.combo_click("##preset/###teapot-brass")
        lab.state.presentation = True
        ctx.yield_(8)
        testing.capture(ctx, str(out / "gui-presentation.png"))
        lab.state.presentation = False
        ctx.yield_(3)

    run_with_test(lab, test, WINDOW)


MAIN_HEADERS = ("Scene", "Lights", "Objects", "Material", "Shading", "View and classroom")


def instruments(out: Path) -> None:
    """The teaching instruments' pictures for docs/instruments.md."""
    from dataclasses import replace

    from app.state.instruments import SplitMode, TermMode
    from tests.gui.instrument_steps import ctrl_click, highlight_pixel

    out = out.resolve()
    lab = start_lab(out, "phong-full")
    state = lab.state

    def only(ctx: Any, *headers: str) -> None:
        """Close the everyday panels; open the instruments' ones asked for."""
        ctx.set_ref("//Controls")
        for name in (*MAIN_HEADERS, "Pixel probe", "Plots", "Split and term views",
                     "Energy budget", "Code view"):
            if name in headers:
                ctx.item_open(name)
            elif ctx.item_exists(name):
                ctx.item_close(name)
        ctx.yield_(5)

    def load(name: str) -> None:
        scene = load_preset(name)
        state.replace_document(scene, preset_name=name, path=None,
                               status=f"Preset {name}: {scene.title}")

    def test(ctx: Any) -> None:
        ctx.yield_(10)
        state.show_glyphs = False
        x, y = highlight_pixel(lab)
        ctrl_click(ctx, x, y)
        only(ctx, "Pixel probe")
        testing.capture(ctx, str(out / "gui-probe.png"))
        # The plots on Warn's spotlight, probed in its pool of light.
        load("warn-spotlight")
        state.probe_pixel = None
        ctx.yield_(3)
        ctrl_click(ctx, 582, 338)  # beside the highlight
        only(ctx, "Plots")
        ctx.scroll_to_bottom("//Controls")
        ctx.yield_(3)
        testing.capture(ctx, str(out / "gui-plots.png"))
        state.probe_pixel = None
        # Gouraud | Phong on a coarse sphere: the highlight Gouraud misses.
        load("phong-coarse")
        state.split_mode = SplitMode.GOURAUD_PHONG
        only(ctx, "Split and term views")
        testing.capture(ctx, str(out / "gui-split.png"))
        state.split_difference = True
        state.difference_gain = 16.0
        ctx.yield_(5)
        testing.capture(ctx, str(out / "gui-difference.png"))
        state.split_difference = False
        state.split_mode = SplitMode.OFF
        state.show_normals = True
        load("gouraud-coarse")
        only(ctx, "View and classroom")
        # Orbit down a little, so the normals stand out from the outline.
        ctx.mouse_move_to_pos(imgui.ImVec2(700, 300))
        ctx.mouse_down(0)
        ctx.mouse_move_to_pos(imgui.ImVec2(760, 360))
        ctx.mouse_up(0)
        ctx.yield_(5)
        testing.capture(ctx, str(out / "gui-normals.png"))
        state.show_normals = False
        load("rgb-lights")
        state.term_mode, state.term_light = TermMode.N_DOT_L, 1
        only(ctx, "Split and term views")
        testing.capture(ctx, str(out / "gui-termview.png"))
        load("phong-full")
        state.term_mode = TermMode.OVEREXPOSURE
        ctx.yield_(5)
        testing.capture(ctx, str(out / "gui-overexposure.png"))
        state.term_mode = TermMode.OFF
        load("course-init")
        only(ctx, "Code view")
        testing.capture(ctx, str(out / "gui-codeview.png"))
        m = state.scene.objects[0].material
        objects = (replace(state.scene.objects[0],
                           material=replace(m, kd=(0.8, 0.6, 0.3), ks=(0.5, 0.5, 0.5))),
                   *state.scene.objects[1:])
        state.edit(replace(state.scene, objects=objects))
        only(ctx, "Material", "Energy budget")
        testing.capture(ctx, str(out / "gui-energy.png"))

    run_with_test(lab, test, WINDOW)


def exercise(out: Path) -> None:
    """docs/exercises.md's picture: the Exercise window on the diffuse exercise,
    a correct answer graded, a pixel of the picture probed."""
    import tempfile
    import time

    out = out.resolve()
    lab = start_lab(out, "phong-full", warm_up=False)
    panel = lab.exercise
    folder = Path(tempfile.mkdtemp(prefix="lightlab-doc-"))
    answer = folder / "diffuse.glsl"
    answer.write_text("// lightlab exercise: diffuse\n"
                      "float diffuse(vec3 N, vec3 L) {\n    return max(dot(N, L), 0.0);\n}\n")

    def test(ctx: Any) -> None:
        ctx.yield_(5)
        ctx.set_ref("//Controls")
        ctx.item_open("Exercise")
        ctx.combo_click("Exercise##pick/###diffuse")
        panel.open(answer)
        panel.check()
        start = time.monotonic()
        while (panel.busy or panel.grade is None) and time.monotonic() - start < 60:
            ctx.yield_()
        ctx.yield_(5)
        assert panel.picture_rect is not None
        x, y, side = panel.picture_rect
        ctx.mouse_move_to_pos(imgui.ImVec2(x + side * 0.62, y + side * 0.4))
        ctx.mouse_click(0)
        ctx.mouse_move_to_pos(imgui.ImVec2(x + side + 40, y + side + 60))  # off the cross
        ctx.yield_(5)
        testing.capture(ctx, str(out / "exercise-panel.png"))

    run_with_test(lab, test, (1280, 760))


if __name__ == "__main__":
    import os

    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    target = Path(args[0] if args else ROOT / "docs" / "images")
    with some_display() as display:
        os.environ["DISPLAY"] = display
        if "--instruments" in sys.argv:
            instruments(target)
        elif "--exercise" in sys.argv:
            exercise(target)
        else:
            main(target)
