"""Drives the real lab through a user's own content (tests/gui/test_content_gui.py):
a mesh file dropped on the window, the Sweep... dialog, Record.

    python tests/gui/content_driver.py OUT_DIR [--shots]

--shots also takes Xvfb screenshots of the whole window at 1x and 2x UI scale
(`import -window root`), for a person to look at.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui import panel_sweep  # noqa: E402
from app.gui.app import Lab  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from tests.gui.frames import view_pixels  # noqa: E402
from tests.gui.steps_loop import Ctx, drop_files, run_steps, start_lab  # noqa: E402
from tests.scenes import lumpy_torus  # noqa: E402

WINDOW = (1280, 720)


def wait(ctx: Ctx, done: Any, frames: int = 600) -> bool:
    for _ in range(frames):
        if done():
            return True
        ctx.yield_()
    return bool(done())


def step_drop_mesh(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    lab.state.show_glyphs = False
    path = out / "bunny.obj"
    mesh = lumpy_torus()
    mesh.vertex_normals  # noqa: B018 - so the export carries them
    mesh.export(path)
    before = len(lab.state.scene.objects)
    camera = lab.state.scene.camera
    np.save(out / "before-drop-view.npy", view_pixels(ctx, lab))
    dropped = drop_files(lab, [path])
    ctx.yield_(3)
    added = len(lab.state.scene.objects) - before
    status = lab.state.status
    # What the class sees the moment it is added, and where it was put.
    np.save(out / "dropped-view.npy", view_pixels(ctx, lab))
    (out / "dropped-scene.toml").write_text(presets.dumps(lab.state.scene))
    recent = [str(p) for p in lab.recent.paths]
    # Only the dropped mesh, tilted to show its lobes: Remove the sphere.
    lab.state.selected_object = 0
    ctx.set_ref("//Controls")
    ctx.item_open("Objects")
    ctx.item_click("**/Remove object")
    ctx.yield_(3)
    obj = lab.state.scene.objects[0]
    lab.state.edit(replace(lab.state.scene, camera=camera, objects=(replace(
        obj, transform=replace(obj.transform, position=(0.0, 0.0, 0.0),
                               rotation=(-60.0, 20.0, 0.0))),)))
    lab.state.selected_object = 0
    ctx.yield_(5)
    pixels = view_pixels(ctx, lab)
    np.save(out / "mesh-view.npy", pixels)
    (out / "mesh-scene.toml").write_text(presets.dumps(lab.state.scene))
    return {"dropped": dropped, "added": added, "status": status, "recent": recent,
            "mesh": lab.state.scene.objects[0].mesh,
            "path": lab.state.scene.objects[0].path, "objects": len(lab.state.scene.objects)}


def step_sweep_dialog(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref("//Controls")
    ctx.item_open("Sweep and record")
    panel_sweep.FORM.tile = 64
    ctx.item_click("**/Sweep...")
    ctx.yield_(3)
    ctx.item_click("//$FOCUSED/Make the sheet")
    ctx.yield_(3)
    sheets = sorted((out / "screenshots").glob("*.png"))
    return {"status": lab.state.status, "sheets": [str(p) for p in sheets]}


def step_record(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    lab.state.animate_light = True  # an orbiting light: something to record
    panel_sweep.FORM.record_seconds = 1.0
    ctx.set_ref("//Controls")
    ctx.item_click("**/Record")
    finished = wait(ctx, lambda: not lab.recorder.active, 2000)
    lab.state.animate_light = False
    clips = sorted((out / "screenshots").glob("*.mp4"))
    return {"finished": finished, "status": lab.state.status, "clips": [str(p) for p in clips],
            "size": list(lab.recorder.size)}


def step_shots(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    taken = []
    if shutil.which("import") is None:
        return {"taken": taken}
    ctx.set_ref("//Controls")
    ctx.item_close("Sweep and record")
    ctx.item_close("View and classroom")
    ctx.item_close("Shading")
    ctx.item_open("Objects")
    for scale in (1.0, 2.0):
        lab.state.ui_scale = scale
        ctx.yield_(5)
        ctx.scroll_to_item("**/Crease angle", imgui.internal.Axis.y)
        ctx.yield_(10)
        target = out / f"gui-mesh-{scale:g}x.png"
        subprocess.run(["import", "-window", "root", str(target)], check=False, timeout=30)
        taken.append(str(target))
        panel_sweep.FORM.grid = True
        panel_sweep.FORM.want_open = True
        ctx.yield_(10)
        target = out / f"gui-sweep-dialog-{scale:g}x.png"
        subprocess.run(["import", "-window", "root", str(target)], check=False, timeout=30)
        taken.append(str(target))
        ctx.item_click("//$FOCUSED/Cancel")
        ctx.yield_(3)
    lab.state.ui_scale = 1.0
    return {"taken": taken}


STEPS = [("drop_mesh", step_drop_mesh), ("sweep_dialog", step_sweep_dialog),
         ("record", step_record)]


def main(out: Path, shots: bool) -> int:
    lab = start_lab(out, "course-init", chdir=True)
    steps = STEPS + ([("shots", step_shots)] if shots else [])
    return run_steps(lab, steps, out, out / "results.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve(), "--shots" in sys.argv[2:]))
