"""Comparing the lab's image with fixed function's: the id pass and the interior mask.

Coverage comes from an id pass through both pipelines: each object's material
replaced by a pure emission that names the object, which both pipelines write
exactly. A pixel is compared when it and its 3x3 neighbourhood show one and
the same object in both id maps (silhouettes are left out: the two pipelines
transform vertices in a different order, so a pixel centre on an edge may fall
on either side of it).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from app.model.scene import Material, Scene
from app.render.renderer import Renderer
from tests.helpers import interior

# Each object's id colour in the id pass is (ID_STEP * (i + 1), 0, 0) / 255.
ID_STEP = 40
MAX_OBJECTS = 255 // ID_STEP


def id_scene(scene: Scene) -> Scene:
    """Every object a pure emission naming it, so that both pipelines write its id exactly."""
    if len(scene.objects) > MAX_OBJECTS:
        raise ValueError(f"at most {MAX_OBJECTS} objects get an id colour")
    objects = tuple(
        dataclasses.replace(
            obj,
            material=Material(ka=(0.0, 0.0, 0.0), kd=(0.0, 0.0, 0.0), ks=(0.0, 0.0, 0.0),
                              shininess=1.0, emission=(ID_STEP * (i + 1) / 255.0, 0.0, 0.0)),
        )
        for i, obj in enumerate(scene.objects)
    )
    return dataclasses.replace(scene, background=(0.0, 0.0, 0.0), objects=objects)


# ---------------------------------------------------------------- masks


def object_ids(id_image: np.ndarray) -> np.ndarray:
    """(H, W) int: 0 for the background, i + 1 where object i is drawn."""
    ids = np.rint(id_image[..., 0].astype(np.float64) / ID_STEP).astype(np.int64)
    return np.where(id_image.max(axis=-1) == 0, 0, ids)


def describe_worst(diff: np.ndarray, lab: np.ndarray, ff: np.ndarray, tolerance: int) -> str:
    y, x, c = np.unravel_index(int(np.argmax(diff)), diff.shape)
    lab_rgb, ff_rgb = (tuple(int(v) for v in image[y, x]) for image in (lab, ff))
    return (
        f"max |lab - ff| = {diff.max()}/255 at pixel (x={x}, y={y}) channel {'RGB'[c]}: "
        f"lab {lab_rgb}, fixed function {ff_rgb}; "
        f"{int((diff > tolerance).any(axis=-1).sum())} pixels over {tolerance}/255"
    )


@dataclasses.dataclass(frozen=True)
class Comparison:
    lab: np.ndarray  # the lab's image (H, W, 3) uint8
    diff: np.ndarray  # |lab - fixed function| per channel, (H, W, 3) int
    interior: np.ndarray  # (H, W) bool: compared pixels
    covered: np.ndarray  # (H, W) bool: the same object in both images
    lab_ids: np.ndarray  # (H, W) int: the lab's id pass


def compare(renderer: Renderer, lab_scene: Scene, ff_scene: Scene,
            ff_image: np.ndarray, ff_id_image: np.ndarray) -> Comparison:
    """The lab's render of ``lab_scene`` against fixed function's of ``ff_scene``
    (at the fixed-function image's size)."""
    height, width = ff_image.shape[:2]
    lab = renderer.render_image(lab_scene, width, height)
    lab_ids = object_ids(renderer.render_image(id_scene(ff_scene), width, height))
    ff_ids = object_ids(ff_id_image)
    diff = np.abs(lab.astype(np.int16) - ff_image.astype(np.int16))
    covered = (lab_ids > 0) & (ff_ids == lab_ids)
    # Compared: pixels whose 3x3 neighbourhood is one and the same object in both id maps.
    inner = interior(lab_ids, ff_ids, neighbourhood=8, background=0)
    return Comparison(lab, diff, inner, covered, lab_ids)




def worst_interior(result: Comparison) -> int:
    """The largest per-channel difference over the compared pixels."""
    return int(np.where(result.interior[..., None], result.diff, 0).max())
