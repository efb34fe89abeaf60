"""A lecture's steps as pictures and as slides (`lightlab lecture render` and
`lightlab lecture export`).

A step's picture is its scene rendered at 16:9 with the step's labels drawn under
their objects, as the lab's window draws them. A slide is a page: the heading
above the picture and the caption below it, and for a handout the speaker notes
under the caption. The PDF holds each page as one lossless image (img2pdf embeds
the PNG's pixels as they are; Pillow's own PDF writer would store them as JPEG),
so the picture on a page is the picture `lecture render` writes.
"""

from __future__ import annotations

import functools
import importlib.util
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from app import files
from app.content import sweep
from app.content.lectures import STEP_CHUNK, Lecture, Step, step_marker
from app.geometry.light_placement import object_bounds
from app.model.scene import Scene
from app.model.transforms import screen_position
from app.scenefiles import presets

Draw = Callable[[Scene, int, int], np.ndarray]  # (scene, width, height) -> (h, w, 3) uint8
PICTURE_SIZE = (1280, 720)  # 16:9, a projector's shape
PAGE_MARGIN = 0.04  # of the page's width, around everything
LABEL_GAP_PX = 6


def shown_labels(scene: Scene, labels: Sequence[str] = ()) -> tuple[str, ...]:
    """The texts under the objects: a lecture step's own, else the scene's
    (each object's `label`, as specular-falloff names its n)."""
    if any(labels):
        return tuple(labels)
    return tuple(obj.label for obj in scene.objects)


def label_anchors(scene: Scene, width: int, height: int) -> list[tuple[float, float] | None]:
    """Where each object's label goes, in pixels from the top left: centred
    under the object's lowest point on screen (its bounding box's corners
    projected), so that a label never covers its object."""
    out: list[tuple[float, float] | None] = []
    for b in object_bounds(scene):
        corners = [(x, y, z) for x in (b.low[0], b.high[0]) for y in (b.low[1], b.high[1])
                   for z in (b.low[2], b.high[2])]
        seen = [p for p in (screen_position(scene.camera, width, height, c) for c in corners)
                if p is not None]
        centre = screen_position(scene.camera, width, height, b.centre)
        if centre is None or not seen:
            out.append(None)
            continue
        out.append((centre[0], max(y for _, y in seen) + LABEL_GAP_PX))
    return out


def draw_labels(pixels: np.ndarray, scene: Scene, labels: Sequence[str]) -> np.ndarray:
    """The picture with the labels drawn on a dark box each (readable on a
    highlight or on black), kept inside the picture."""
    if not any(labels):
        return pixels
    h, w = pixels.shape[:2]
    image = Image.fromarray(pixels, mode="RGB")
    draw = ImageDraw.Draw(image, "RGBA")
    face = font(max(12, h // 24))
    for text, at in zip(labels, label_anchors(scene, w, h), strict=False):
        if not text or at is None:
            continue
        left, top, right, bottom = draw.textbbox((0, 0), text, font=face)
        pad = max(2, h // 180)
        tw, th = right - left + 2 * pad, bottom - top + 2 * pad
        x = min(max(at[0] - tw / 2, 0), w - tw)
        y = min(max(at[1], 0), h - th)
        draw.rectangle((x, y, x + tw, y + th), fill=(0, 0, 0, 184))
        draw.text((x + pad - left, y + pad - top), text, font=face, fill=(255, 255, 255))
    return np.asarray(image).copy()


def step_picture(step: Step, draw: Draw, size: tuple[int, int] = PICTURE_SIZE) -> np.ndarray:
    """The step as the class sees it: its scene (the motion's start) and its labels."""
    return draw_labels(draw(step.scene, *size), step.scene, shown_labels(step.scene, step.labels))


def step_png(lecture: Lecture, step: Step, pixels: np.ndarray) -> bytes:
    """A lab PNG of the step: it carries the scene, and the lecture and step
    number, so that opening it opens the lecture there."""
    from app.scenefiles.images import png_data

    return png_data(pixels, step.scene, {STEP_CHUNK: step_marker(lecture, step)})


def step_file_name(step: Step) -> str:
    return f"step-{step.number:02d}.png"


# ---------------------------------------------------------------- slides


def slide(step: Step, picture: np.ndarray, *, notes: bool = False) -> Image.Image:
    """One page: heading, the picture at its own pixels, caption, and the notes
    for a handout. The page is as wide as the picture plus its margins."""
    ph, pw = picture.shape[:2]
    margin = round(PAGE_MARGIN * pw)
    sizes = _type_sizes(ph)
    heading_face, caption_face = font(sizes["heading"]), font(sizes["caption"])
    notes_face = font(sizes["notes"])
    width = pw + 2 * margin
    caption_lines = _wrapped("\n".join(step.caption_lines), caption_face, pw)
    notes_lines = _wrapped(step.notes, notes_face, pw) if notes and step.notes else []
    line = sizes["caption"] * 1.35
    note_line = sizes["notes"] * 1.35
    heading_h = sizes["heading"] * 1.6
    height = round(margin + heading_h + ph + margin / 2 + line * len(caption_lines)
                   + (margin / 2 + note_line * (len(notes_lines) + 1) if notes_lines else 0)
                   + margin)
    page = Image.new("RGB", (width, height), (255, 255, 255))
    draw = ImageDraw.Draw(page)
    draw.text((margin, margin), step.heading, font=heading_face, fill=(20, 20, 20))
    top = round(margin + heading_h)
    page.paste(Image.fromarray(picture, mode="RGB"), (margin, top))
    y = top + ph + margin / 2
    for text in caption_lines:
        draw.text((margin, y), text, font=caption_face, fill=(20, 20, 20))
        y += line
    if notes_lines:
        y += margin / 2
        draw.text((margin, y), "Notes", font=notes_face, fill=(110, 110, 110))
        y += note_line
        for text in notes_lines:
            draw.text((margin, y), text, font=notes_face, fill=(70, 70, 70))
            y += note_line
    return page


@functools.lru_cache(maxsize=16)
def font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """DejaVu Sans, which has the notes' Greek and symbols (gamma, squared, the dot; Pillow's
    own font draws a gamma as a box), from matplotlib's data, found without importing
    matplotlib; Pillow's font where it is not there."""
    spec = importlib.util.find_spec("matplotlib")
    if spec is not None and spec.origin is not None:
        path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf"
        if path.is_file():
            return ImageFont.truetype(str(path), size)
    return sweep.font(size)


def _wrapped(text: str, face: ImageFont.FreeTypeFont | ImageFont.ImageFont,
             width: int) -> list[str]:
    """The text's lines broken at spaces to fit `width` pixels in `face`, measured."""
    out: list[str] = []
    for paragraph in text.splitlines() or [""]:
        line = ""
        for word in paragraph.split(" "):
            tried = f"{line} {word}" if line else word
            if line and face.getlength(tried) > width:
                out.append(line)
                line = word
            else:
                line = tried
        out.append(line)
    return out


def _type_sizes(picture_height: int) -> dict[str, int]:
    """Font sizes in pixels, in proportion to the picture: a slide reads the same at any size."""
    return {"heading": max(16, picture_height // 14), "caption": max(12, picture_height // 26),
            "notes": max(10, picture_height // 34)}


def picture_box(picture_size: tuple[int, int]) -> tuple[int, int, int, int]:
    """Where `slide` puts the picture on its page: (x, y, width, height) in pixels."""
    pw, ph = picture_size
    margin = round(PAGE_MARGIN * pw)
    return margin, round(margin + _type_sizes(ph)["heading"] * 1.6), pw, ph


def pdf_bytes(pages: Iterator[Image.Image]) -> bytes:
    """The pages as one PDF, each a lossless image at 96 pixels per inch."""
    import img2pdf

    encoded = [files.png_bytes(np.asarray(page)) for page in pages]
    layout = img2pdf.get_fixed_dpi_layout_fun((96, 96))
    data = img2pdf.convert(encoded, layout_fun=layout)
    assert isinstance(data, bytes)
    return data


def check_output_folder(out: Path) -> None:
    """`lecture render -o DIR`: a folder, never a file name."""
    if out.suffix.lower() in (".png", ".pdf", ".toml") and not out.is_dir():
        raise presets.PresetError(str(out), "", "-o is the folder the steps' PNGs go into")
