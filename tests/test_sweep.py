"""`lightlab sweep`: contact sheets of one scene across a range of values."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from app.content import sweep
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.helpers import lightlab


def test_a_log_sweep_writes_seven_labelled_tiles(tmp_path: Path, renderer: Renderer) -> None:
    sheet, tiles = tmp_path / "s.png", tmp_path / "tiles"
    run = lightlab("sweep", "course-init", "--vary", "material.shininess=1:1000:7:log",
                   "-o", str(sheet), "--tiles", str(tiles), "--size", "96x96")
    assert run.returncode == 0, run.stderr
    assert "sweep [" in run.stderr, "a progress bar"
    written = sorted(tiles.glob("*.png"))
    assert len(written) == 7
    shininess = [load_scene_from_png(p).objects[0].material.shininess for p in written]
    assert shininess == pytest.approx([1, 10**0.5, 10, 10**1.5, 100, 10**2.5, 1000])
    # Each tile is exactly what `--set` of its value renders.
    base = presets.load(presets.find("course-init"))
    for path, n in zip(written, shininess, strict=True):
        expected = renderer.render_image(
            presets.apply_override(base, f"material.shininess={n!r}"), 96, 96)
        assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), expected)
    # A higher exponent, a smaller highlight: the share of near-peak pixels falls.
    tops = [np.mean(np.asarray(Image.open(p).convert("L")) > 200) for p in written]
    assert all(b <= a for a, b in itertools.pairwise(tops)) and tops[0] > tops[-1]
    # The sheet: seven tiles in one row, a label band under each with text in it.
    pixels = np.asarray(Image.open(sheet).convert("L")).astype(int)
    assert pixels.shape[1] > 7 * 96 and pixels.shape[0] > 96
    band = pixels[96 + 8:]  # below the tiles
    columns = np.array_split(band, 7, axis=1)
    assert all((c > 150).sum() > 20 for c in columns), "every tile has a caption"
    assert len({(c > 150).tobytes() for c in columns}) == 7, "each caption differs"
    assert load_scene_from_png(sheet) == base, "the sheet reopens as the base scene"


def test_two_varies_make_a_grid(tmp_path: Path) -> None:
    sheet = tmp_path / "grid.png"
    run = lightlab("sweep", "course-init", "--vary", "material.shininess=4:64:3:log",
                   "--vary", "material.kd=0.2:1:2", "-o", str(sheet), "--size", "64x48")
    assert run.returncode == 0, run.stderr
    width, height = Image.open(sheet).size
    assert 3 * 64 < width < 4 * 64 and 2 * 48 < height < 3 * 48 + 120


def test_the_layout_walks_across_then_down() -> None:
    base = presets.load(presets.find("course-init"))
    layout = sweep.tiles(base, [sweep.parse_vary("material.shininess=1:9:2"),
                                sweep.parse_vary("objects[0].resolution=8:32:3:log")])
    assert [(t.column, t.row) for t in layout] == [(c, r) for r in range(3) for c in range(2)]
    assert [t.scene.objects[0].resolution for t in layout] == [8, 8, 16, 16, 32, 32]
    assert layout[3].caption == ("shininess = 9", "resolution = 16")


@pytest.mark.parametrize("vary, words", [
    ("material.shininess=1", "expected START:STOP"),
    ("material.shininess=a:b", "START and STOP must be numbers"),
    ("material.shininess=0:10:5:log", "a log sweep needs START and STOP above 0"),
    ("material.shininess=1:10:999", "N must be 1 ... 64"),
])
def test_bad_varies_are_one_line_errors(vary: str, words: str) -> None:
    with pytest.raises(presets.PresetError, match=words) as caught:
        sweep.parse_vary(vary)
    assert "\n" not in str(caught.value)


def test_an_unknown_key_fails_before_anything_is_written(tmp_path: Path) -> None:
    run = lightlab("sweep", "course-init", "--vary", "material.glossiness=1:2",
                   "-o", str(tmp_path / "s.png"))
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "material.glossiness" in run.stderr
    assert not list(tmp_path.iterdir())


def test_outputs_are_checked_before_drawing_and_a_failed_sweep_replaces_nothing(
        tmp_path: Path) -> None:
    sheet = tmp_path / "s.png"
    first = lightlab("sweep", "course-init", "--vary", "material.shininess=1:9:2",
                     "-o", str(sheet), "--size", "16x16")
    assert first.returncode == 0, first.stderr
    before = sheet.read_bytes()
    # --tiles names a file, not a folder: refused before any tile is drawn,
    # and the earlier sheet (the lab's own, so replaceable) is kept as it was.
    (tmp_path / "notes.txt").write_text("mine")
    run = lightlab("sweep", "course-init", "--vary", "material.shininess=3:5:2",
                   "-o", str(sheet), "--tiles", str(tmp_path / "notes.txt"), "--size", "16x16")
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "notes.txt" in run.stderr and "sweep [" not in run.stderr, run.stderr
    assert sheet.read_bytes() == before
    # A file of the user's where a tile would go: the same, and no tile written.
    tiles = tmp_path / "tiles"
    tiles.mkdir()
    (tiles / "001-shininess-5.png").write_bytes(b"my drawing")
    run = lightlab("sweep", "course-init", "--vary", "material.shininess=3:5:2",
                   "-o", str(sheet), "--tiles", str(tiles), "--size", "16x16")
    assert run.returncode == 2 and "001-shininess-5.png" in run.stderr, run.stderr
    assert sheet.read_bytes() == before
    assert sorted(p.name for p in tiles.iterdir()) == ["001-shininess-5.png"]
    assert (tiles / "001-shininess-5.png").read_bytes() == b"my drawing"


def test_a_sheet_over_the_memory_budget_is_refused_before_drawing(tmp_path: Path) -> None:
    # Before: 400 tiles of 4096x4096 went past 14 GiB and kept growing.
    run = lightlab("sweep", "course-init", "--vary", "material.shininess=1:9:20",
                   "--vary", "material.ks=0:1:20", "-o", str(tmp_path / "s.png"),
                   "--size", "4096x4096")
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "400 tiles make a sheet over 81920x81920 pixels" in run.stderr
    assert "sweep [" not in run.stderr and not list(tmp_path.iterdir())
    base = presets.load(presets.find("course-init"))
    row = sweep.tiles(base, [sweep.parse_vary("material.shininess=1:9:3")])
    sweep.check_size(row, (4096, 4096))  # 3 tiles: 288 MiB, a 12288-pixel row
    with pytest.raises(presets.PresetError, match="65536 pixels a side"):
        sweep.check_size(sweep.tiles(base, [sweep.parse_vary("material.shininess=1:9:17")]),
                         (4096, 16))


@pytest.mark.parametrize(("across", "down"), [
    ("material.shininess=1:9:2", "objects[0].material.shininess=1:9:2"),
    ("light.intensity=0:1:2", "lights[00].intensity=1:2:2"),
    ("material.kd=0:1:2", "material.kd=0:1:3"),
])
def test_a_grid_that_varies_one_value_twice_is_refused(across: str, down: str) -> None:
    # Before: the second --vary overwrote the first in every tile, silently.
    base = presets.load(presets.find("course-init"))
    varies = [sweep.parse_vary(across), sweep.parse_vary(down)]
    with pytest.raises(presets.PresetError, match="already varies"):
        sweep.tiles(base, varies)


def test_two_different_values_still_make_a_grid() -> None:
    base = presets.load(presets.find("course-init"))
    layout = sweep.tiles(base, [sweep.parse_vary("material.kd=0:1:2"),
                                sweep.parse_vary("material.ks=0:1:2")])
    assert len(layout) == 4
