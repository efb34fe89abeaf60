"""Runs the real lab in a window and drives it through the ImGui Test Engine.

Started by tests/gui/test_gui.py as a subprocess (one window for all steps,
so the suite stays short on two cores):

    python tests/gui/driver.py OUT_DIR

Each step acts as a user would (clicks, drags, keys, typing a path) and then
reads the application state or the 3D view's texture. The results, one entry
per step, go to OUT_DIR/results.json; the pytest side asserts on them and does
the comparisons that need a second, headless renderer.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui.app import Lab  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from app.scenefiles.images import load_scene_from_png  # noqa: E402
from app.state.state import load_preset  # noqa: E402
from tests.gui.frames import view_pixels  # noqa: E402
from tests.gui.instrument_steps import STEPS as INSTRUMENT_STEPS  # noqa: E402
from tests.gui.steps_loop import Ctx, Step, drop_files, run_steps, settle, start_lab  # noqa: E402

WINDOW = (1280, 720)


def highlight_pixels(ctx: Ctx, lab: Lab, save: Path | None = None) -> int:
    """Pixels of the view where the red sphere's specular highlight shows: red
    saturated, green well above the sphere's own (about 25) and not grey (the floor)."""
    px = view_pixels(ctx, lab)
    if save is not None:
        np.save(save, px)
    p = px.astype(int)
    return int(((p[..., 0] > 200) & (p[..., 1] > 60) & (p[..., 2] < p[..., 0] - 20)).sum())


# ---------------------------------------------------------------- steps


def step_load_preset(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref("//Controls")
    ctx.item_open("Scene")
    ctx.combo_click("##preset/###specular-falloff")
    settle(ctx)
    loaded = lab.state.preset_name
    same = lab.state.scene == load_preset("specular-falloff")
    ctx.combo_click("##preset/###phong-full")
    settle(ctx)
    return {"loaded": loaded, "equal_to_file": same, "back": lab.state.preset_name,
            "back_equal": lab.state.scene == load_preset("phong-full")}


def step_shininess(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref("//Controls")
    lab.state.show_glyphs = False  # the glyph sphere is white too: keep it out of the count
    lab.state.selected_object = 0
    settle(ctx)
    before_n = lab.state.scene.objects[0].material.shininess
    before = highlight_pixels(ctx, lab, out / "shininess-before.npy")
    ctx.item_drag_with_delta("**/##shininess", imgui.ImVec2(60, 0))
    settle(ctx)
    after_n = lab.state.scene.objects[0].material.shininess
    after = highlight_pixels(ctx, lab, out / "shininess-after.npy")
    # One drag is one undo step.
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    settle(ctx)
    undone_n = lab.state.scene.objects[0].material.shininess
    lab.state.show_glyphs = True
    return {"shininess_before": before_n, "shininess_after": after_n,
            "highlight_before": before, "highlight_after": after, "after_undo": undone_n}


def step_light_type(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref("//Controls")
    ctx.item_open("Lights")
    lab.state.selected_light = 0
    settle(ctx)

    def controls() -> dict[str, bool]:
        settle(ctx, 2)
        names = ("Position", "Axis", "Direction", "Cutoff", "Warn exponent p", "kc",
                 "Intensity")
        return {n: bool(ctx.item_exists(f"light0/{n}/##x") or ctx.item_exists(f"light0/{n}"))
                for n in names}

    seen = {"point": controls()}
    for kind in ("spot", "directional", "ambient"):
        ctx.item_click(f"light0/{kind}")
        seen[kind] = controls()
        seen[kind]["type_now"] = lab.state.scene.lights[0].type.value  # type: ignore[assignment]
    for _ in range(3):
        ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    settle(ctx)
    return {"controls": seen, "after_undo": lab.state.scene.lights[0].type.value}


def step_screenshot(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    # Put the light where its glyph shows in the view: the screenshot must not carry it.
    state = lab.state
    light = state.scene.lights[0]
    from dataclasses import replace

    moved = replace(light, position=(0.9, 0.9, 1.6))
    state.edit(replace(state.scene, lights=(moved, *state.scene.lights[1:])))
    state.show_glyphs = True
    settle(ctx)
    view = view_pixels(ctx, lab)
    ctx.key_press(imgui.Key.f12)
    settle(ctx)
    shot = lab.last_screenshot
    scene_file = out / "scene-at-screenshot.toml"
    scene_file.write_text(presets.dumps(state.scene))
    preset_title = load_preset(state.preset_name).title if state.preset_name else None
    view_file = out / "view-with-glyphs.npy"
    np.save(view_file, view)
    result = {"path": str(shot.resolve()) if shot else None, "scene": str(scene_file),
              "view": str(view_file), "status": state.status, "preset": state.preset_name,
              "preset_title": preset_title}
    # A folder that cannot be made (a file is in the way): a status, not a crash.
    blocker = out / "blocker"
    blocker.write_text("")
    good_dir, lab.screenshot_dir = lab.screenshot_dir, blocker / "screenshots"
    before = state.scene
    ctx.key_press(imgui.Key.f12)
    settle(ctx)
    result["unwritable_status"] = state.status
    result["unwritable_kept_scene"] = state.scene == before
    lab.screenshot_dir = good_dir
    # The button, at a slide size.
    from app.state.state import ShotSize

    state.shot_size = ShotSize.FULL_HD
    ctx.item_open("//Controls/View and classroom")
    ctx.item_click("//Controls/**/Screenshot (F12)")
    settle(ctx)
    big = lab.last_screenshot
    result["full_hd_path"] = str(big.resolve()) if big and big != shot else None
    state.shot_size = ShotSize.VIEW
    lab.last_screenshot = shot
    return result


def step_reopen(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    state = lab.state
    shot = lab.last_screenshot
    expected = state.scene
    # Change the scene first, so that the reopen has something to restore.
    from dataclasses import replace

    state.edit(replace(state.scene, background=(0.2, 0.3, 0.4)))
    state.mark_saved(out / "scratch.toml")  # not dirty: Open does not ask
    ctx.set_ref("//Controls")
    bad = out / "not-a-scene.toml"
    bad.write_text("this is = not [valid toml\n")
    before_bad = state.scene
    _open_by_typing(ctx, bad)
    bad_status, bad_kept = state.status, state.scene == before_bad
    _open_by_typing(ctx, shot) if shot else None
    same = replace(state.scene, title=expected.title, description=expected.description)
    return {"restored": same == expected, "status": state.status,
            "bad_status": bad_status, "bad_kept_scene": bad_kept, "title": state.scene.title,
            "picker": state.document_label(long=True)}


def _open_by_typing(ctx: Ctx, path: Path) -> None:
    ctx.item_click("//Controls/**/Open...")
    settle(ctx)
    # Typing ends with Enter, which is OK.
    ctx.item_input_value("//Enter a path/##path", str(path))
    settle(ctx)


def step_drop(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """A file dropped on the window: the callback glfw calls, with the path it gives."""
    from dataclasses import replace

    state = lab.state
    shot = lab.last_screenshot
    expected = load_scene_from_png(shot) if shot else None
    state.edit(replace(state.scene, background=(0.5, 0.1, 0.1)))
    state.mark_saved(out / "scratch2.toml")
    if shot is None or not drop_files(lab, [shot]):
        return {"registered": False}
    settle(ctx)
    return {"registered": True, "restored": state.scene == expected, "status": state.status}


def step_save_as_asks(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    existing = out / "existing.toml"
    existing.write_text("# a file the user cares about\n")
    ctx.item_click("//Controls/**/Save As...")
    settle(ctx)
    ctx.item_input_value("//Enter a path/##path", str(existing))
    settle(ctx)
    asked = bool(ctx.item_exists("//Replace file?/Cancel"))
    if asked:
        ctx.item_click("//Replace file?/Cancel")
        settle(ctx)
    return {"asked": asked, "kept": existing.read_text() == "# a file the user cares about\n"}


def step_presentation(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    settle(ctx)
    width_panels = lab.viewport.size[0] if lab.viewport else 0
    ctx.key_press(imgui.Key.tab)
    settle(ctx, 4)
    presenting = lab.state.presentation
    width_full = lab.viewport.size[0] if lab.viewport else 0
    ctx.key_press(imgui.Key.tab)
    settle(ctx, 4)
    ctx.key_press(imgui.Key.f11)
    settle(ctx, 10)
    full_screen = bool(getattr(lab.window, "fullscreen", False))
    display_full = tuple(imgui.get_io().display_size)
    ctx.key_press(imgui.Key.f11)
    settle(ctx, 10)
    windowed_again = not getattr(lab.window, "fullscreen", True)
    return {"presenting": presenting, "view_width_with_panels": width_panels,
            "view_width_presenting": width_full, "back": not lab.state.presentation,
            "full_screen": full_screen, "display_full": display_full,
            "windowed_again": windowed_again,
            "display_after": tuple(imgui.get_io().display_size)}


def step_mouse_in_view(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    state = lab.state
    state.selected_object = 0
    cam = state.scene.camera
    settle(ctx)
    ctx.mouse_move_to_pos(imgui.ImVec2(300, 300))
    ctx.mouse_down(0)
    ctx.mouse_move_to_pos(imgui.ImVec2(380, 320))
    ctx.mouse_up(0)
    settle(ctx)
    orbited = state.scene.camera
    selection_after_drag = state.selected_object
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    settle(ctx)
    restored = state.scene.camera == cam
    # A click without a drag on the floor (bottom of the view) selects the plane.
    ctx.mouse_move_to_pos(imgui.ImVec2(440, 650))
    ctx.mouse_click(0)
    settle(ctx)
    picked = state.selected_object
    ctx.mouse_move_to_pos(imgui.ImVec2(440, 300))
    ctx.mouse_wheel_y(2)
    settle(ctx)
    zoomed = state.scene.camera
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    settle(ctx)
    # Drag the light's sphere: the light moves, the camera does not.
    from app.state import picking

    w, h = lab.viewport.size if lab.viewport else (1, 1)
    positions = [hd for hd in picking.handles(state.scene) if hd.kind == "position"]
    light_dragged = camera_kept = False
    at = picking.screen_position(state.scene, w, h, positions[0].point) if positions else None
    if at is not None:
        index, (x, y) = positions[0].light, at
        light_before, cam_before = state.scene.lights[index].position, state.scene.camera
        ctx.mouse_move_to_pos(imgui.ImVec2(x, y))
        ctx.mouse_down(0)
        ctx.mouse_move_to_pos(imgui.ImVec2(x + 40, y + 10))
        ctx.mouse_up(0)
        settle(ctx)
        light_dragged = state.scene.lights[index].position != light_before
        camera_kept = state.scene.camera == cam_before
    import math

    return {"light_dragged": light_dragged, "camera_kept_while_dragging_light": camera_kept,
            "eye_moved": orbited.eye != cam.eye,
            "distance_kept": abs(math.dist(orbited.eye, orbited.target)
                                 - math.dist(cam.eye, cam.target)) < 1e-6,
            "selection_after_drag": selection_after_drag, "undo_restored": restored,
            "click_picked": picked,
            "zoomed_closer": math.dist(zoomed.eye, zoomed.target)
            < math.dist(cam.eye, cam.target)}


def step_animation(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    state = lab.state
    state.selected_light = 0
    before = state.scene.lights[0].position
    ctx.set_ref("//Controls")
    ctx.item_open("View and classroom")
    ctx.item_check("**/Orbit the light")
    settle(ctx, 20)
    moving = state.scene.lights[0].position
    idling_while_animating = lab.runner_params.fps_idling.enable_idling if lab.runner_params \
        else None
    viewport = lab.viewport
    assert viewport is not None
    shown = viewport.shown_texture
    motion = {"reduced": viewport.reduced, "scale": viewport.motion_scale,
              "shown_size": list(shown.size) if shown is not None else None,
              "view_size": list(viewport.size)}
    ctx.item_uncheck("**/Orbit the light")
    state.show_glyphs = False  # the comparison below is with a glyph-free render
    settle(ctx, 3)
    idling_after = lab.runner_params.fps_idling.enable_idling if lab.runner_params else None
    motion["reduced_after"] = viewport.reduced
    np.save(out / "still-view.npy", view_pixels(ctx, lab))
    (out / "still-scene.toml").write_text(presets.dumps(state.scene))
    state.show_glyphs = True
    import math

    return {"motion": motion, "still_view": str(out / "still-view.npy"),
            "still_scene": str(out / "still-scene.toml"),
            "moved": moving != before,
            "radius_kept": abs(math.hypot(moving[0], moving[2])
                               - math.hypot(before[0], before[2])) < 1e-6,
            "height_kept": abs(moving[1] - before[1]) < 1e-9,
            "idling_while_animating": idling_while_animating, "idling_after": idling_after}


def step_exit_asks(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    from dataclasses import replace

    state = lab.state
    state.edit(replace(state.scene, background=(0.1, 0.1, 0.1)))
    proceed = lab.confirm_exit()  # what hello_imgui calls when the window is closed
    settle(ctx, 3)
    asked = bool(ctx.item_exists("//Unsaved changes/Discard"))
    if asked:
        ctx.item_click("//Unsaved changes/Cancel")
    settle(ctx)
    still_running = lab.runner_params is not None and not lab.runner_params.app_shall_exit
    # Close again and answer "Save As...": once saved, the lab quits. (The quit
    # itself is caught here, so that the test run can finish.)
    quit_requests: list[bool] = []
    lab.request_exit = lambda: quit_requests.append(True)  # type: ignore[method-assign]
    lab.confirm_exit()
    settle(ctx, 3)
    ctx.item_click("//Unsaved changes/Save As...")
    settle(ctx)
    target = out / "saved-on-exit.toml"
    ctx.item_input_value("//Enter a path/##path", str(target))
    settle(ctx, 3)
    return {"exit_allowed_at_once": proceed, "asked": asked, "still_running": still_running,
            "saved_then_quit": bool(quit_requests) and target.exists()
            and presets.load(target) == state.scene and not state.dirty}


def step_measure(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Stats > Measure: the frame's error against the reference, and its heat map."""
    state = lab.state
    state.show_glyphs = False
    settle(ctx, 2)
    ctx.set_ref("//Controls")
    ctx.item_open("Stats")
    ctx.item_click("**/Measure")
    for _ in range(600):  # the reference takes about a second; the lab stays live
        ctx.yield_()
        if lab.measurer.result is not None and not lab.measurer.busy:
            break
    result = lab.measurer.result
    assert result is not None, lab.measurer.failure or "no measurement came back"
    settle(ctx, 2)
    ctx.item_check("**/Show the error heat map")
    settle(ctx, 3)
    shown_heatmap = state.show_heatmap
    (out / "measured-scene.toml").write_text(presets.dumps(result.scene))
    np.save(out / "measured-heatmap.npy", result.error.heatmap_rgb_u8)
    e = result.error
    ctx.item_uncheck("**/Show the error heat map")
    state.show_glyphs = True
    settle(ctx, 2)
    return {"max_abs": e.max_abs, "rmse": e.rmse, "share": e.share_over_1_255,
            "pixels": e.pixels, "size": list(result.size), "status": state.status,
            "shown_heatmap": shown_heatmap, "scene": str(out / "measured-scene.toml"),
            "heatmap": str(out / "measured-heatmap.npy")}


STEPS: tuple[tuple[str, Step], ...] = (
    ("load_preset", step_load_preset),
    ("shininess", step_shininess),
    ("light_type", step_light_type),
    ("screenshot", step_screenshot),
    ("reopen", step_reopen),
    ("drop", step_drop),
    ("save_as_asks", step_save_as_asks),
    ("presentation", step_presentation),
    ("mouse_in_view", step_mouse_in_view),
    ("animation", step_animation),
    ("measure", step_measure),
    *INSTRUMENT_STEPS,  # issue 7's instruments (tests/gui/instrument_steps.py)
    ("exit_asks", step_exit_asks),
)


def main(out: Path) -> int:
    lab = start_lab(out, "phong-full", chdir=True)
    return run_steps(lab, STEPS, out, out / "results.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve()))
