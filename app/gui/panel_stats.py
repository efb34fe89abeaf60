"""Stats panel: frame time (CPU, and GPU by a timer query), FPS, triangles, variant."""

from __future__ import annotations

from imgui_bundle import imgui

from app.gui.viewport import FrameStats
from app.model.scene import Frequency, LightType, Scene, Sides, SpecularModel
from app.state.measure import Measurer
from app.state.state import AppState

FREQUENCY_WORDS = {Frequency.FLAT: "flat (per face)", Frequency.GOURAUD: "per-vertex Gouraud",
                   Frequency.PHONG: "per-pixel Phong"}
SPECULAR_WORDS = {SpecularModel.PHONG: "Phong (R·V)ⁿ", SpecularModel.BLINN: "Blinn (N·H)ⁿ"}
SIDES_WORDS = {Sides.ONE: "one side lit", Sides.TWO: "two sides lit", Sides.ABS: "|N·L|"}


def describe(scene: Scene) -> str:
    """The shading the scene is drawn with, in words: "per-pixel Phong,
    Blinn (N·H)ⁿ, one side lit, infinite viewer, 1 directional light"."""
    s = scene.shading
    counts = []
    for kind in (LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT):
        n = sum(1 for light in scene.lights if light.enabled and light.type is kind)
        if n:
            counts.append(f"{n} {kind.value} light{'s' * (n != 1)}")
    lights = ", ".join(counts) or "no light but ambient"
    viewer = "local viewer" if s.local_viewer else "infinite viewer"
    return (f"{FREQUENCY_WORDS[s.frequency]}, {SPECULAR_WORDS[s.specular]}, "
            f"{SIDES_WORDS[s.sides]}, {viewer}, {lights}")


def draw(stats: FrameStats, frame_ms: float, state: AppState | None = None,
         measurer: Measurer | None = None, view_size: tuple[int, int] = (0, 0),
         work_ms: float | None = None) -> None:
    io = imgui.get_io()
    imgui.text(f"FPS (ImGui average): {io.framerate:.1f}")
    if work_ms is not None:
        imgui.text(f"Frame work, CPU: {work_ms:.2f} ms")
        imgui.set_item_tooltip("What the last frame cost on the CPU, from its start to the "
                               "swap: panels, scene drawing and ImGui, without the wait "
                               "for input while idle (with vsync on, the swap's wait for "
                               "the display is in it)")
    imgui.text(f"Frame interval: {frame_ms:.0f} ms" if frame_ms > 100 else
               f"Frame interval: {frame_ms:.2f} ms")
    imgui.set_item_tooltip("Wall time since the frame before. While nothing happens the lab "
                           "idles at a few frames per second, so this is long and means "
                           "nothing about speed")
    imgui.text(f"Scene draw, CPU: {stats.cpu_draw_ms:.2f} ms   GPU: {stats.gpu_ms:.2f} ms")
    imgui.set_item_tooltip("The GPU figure is a GL_TIME_ELAPSED query around the scene "
                           "and glyphs, read a frame late so it never stalls; measured only "
                           "when the scene is redrawn")
    imgui.text(f"Triangles: {stats.triangles}")
    if state is not None:
        imgui.text_wrapped(f"Shading: {describe(state.scene)}")
    imgui.text_disabled(f"Variant: {stats.variant}")
    imgui.set_item_tooltip("The compiled shader variant's short name (docs/variants.md)")
    imgui.text(f"Last shader compile: {stats.compile_seconds * 1e3:.1f} ms")
    imgui.text(f"Scene redraws: {stats.redraws}")
    if state is not None and measurer is not None:
        _measure(state, measurer, view_size)


def _measure(state: AppState, measurer: Measurer, view_size: tuple[int, int]) -> None:
    imgui.separator()
    imgui.begin_disabled(measurer.busy)
    if imgui.button("Measure"):
        state.want_measure = True
    imgui.end_disabled()
    imgui.set_item_tooltip("The current frame's error against the float64 reference "
                           "(about a second at 1280x720; the lab stays live meanwhile)")
    # Beside the button only when there is something to say: a bare same_line()
    # put the next section's header (Exercise) on the button's line.
    if measurer.busy:
        imgui.same_line()
        imgui.text("measuring...")
    elif measurer.failure:
        imgui.same_line()
        imgui.text(measurer.failure)
    m = measurer.result
    if m is None:
        return
    current = m.is_for(state.scene, view_size)
    e = m.error
    if not current:
        imgui.text_disabled("(the scene or the view changed since: Measure again)")
    imgui.text(f"Error, interior: max {e.max_abs:.2e}  RMSE {e.rmse:.2e}")
    imgui.text(f"  {e.share_over_1_255:.2%} of {e.pixels} pixels off by more than 1/255")
    imgui.text(f"  silhouette ({e.silhouette.pixels} px): max {e.silhouette.max_abs:.2e}")
    imgui.set_item_tooltip(f"Against the {e.reference}; the reference took "
                           f"{e.reference_seconds:.2f} s")
    imgui.begin_disabled(not current)
    _, state.show_heatmap = imgui.checkbox("Show the error heat map", state.show_heatmap)
    imgui.end_disabled()
    imgui.set_item_tooltip("Blue: within one 8-bit step; yellow to red: further off "
                           "(logarithmic); grey: background in both")
