"""Issue 26: every budget checked from the request, before the work, and the
Python API keeping the command line's promises: each attack is one line of
PresetError (a ValueError), never a moderngl, numpy or Python traceback."""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from pathlib import Path

import pytest

from app import api, files
from app.content import animate, sweep
from app.model import budgets
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from app.state import settings


def _one_line(e: pytest.ExceptionInfo[BaseException]) -> str:
    text = str(e.value)
    assert "\n" not in text and len(text) < 300, text
    return text


@pytest.mark.parametrize(("width", "height", "words"), [
    (0, 0, "expected 1 ... 8192 pixels, got 0"),
    (-5, 10, "got -5"),
    (100_000, 100_000, "got 100000"),
    (10.5, 10, "expected a whole number of pixels"),
    (True, 10, "expected a whole number of pixels"),
])
def test_the_api_checks_a_pictures_size_as_the_command_line_does(
        width: object, height: object, words: str) -> None:
    scene = api.load("course-init")
    for draw in (scene.render, scene.reference):
        with pytest.raises(PresetError) as e:
            draw(width, height)  # type: ignore[arg-type]
        assert words in _one_line(e)


def test_a_reference_too_big_is_refused_before_a_byte_is_allocated(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from app.reference import render as reference

    def never(*_: object, **__: object) -> None:
        raise AssertionError("the reference was started")

    monkeypatch.setattr(reference, "render", never)
    with pytest.raises(PresetError) as e:
        api.load("course-init").reference(8000, 8000)
    assert "the float64 reference draws at most" in _one_line(e)
    with pytest.raises(PresetError):
        api.load("course-init").reference(20000, 20000)
    # Within the budget it is drawn (here: the stand-in says so).
    with pytest.raises(AssertionError, match="started"):
        api.load("course-init").reference(1024, 1024)
    assert budgets.REFERENCE_BUDGET // budgets.REFERENCE_BYTES_PER_PIXEL >= 1024 * 1024


def test_save_writes_only_a_png(tmp_path: Path) -> None:
    with pytest.raises(PresetError) as e:
        api.load("course-init").save(tmp_path / "pic.jpg", 8, 8)
    assert "a lab picture is a .png file" in _one_line(e)
    assert list(tmp_path.iterdir()) == []


def test_set_with_a_value_no_preset_holds_is_one_line() -> None:
    for value in (None, object(), {1: 2}):
        with pytest.raises(PresetError) as e:
            api.load("course-init").set("material.shininess", value)
        assert "expected a value a preset can hold" in _one_line(e)


def test_rendering_from_another_thread_says_which_thread_draws() -> None:
    scene = api.load("course-init")
    assert scene.render(4, 4).shape == (4, 4, 3)  # this thread draws first
    caught: list[BaseException] = []

    def elsewhere() -> None:
        try:
            scene.render(4, 4)
        except BaseException as e:
            caught.append(e)

    worker = threading.Thread(target=elsewhere)
    worker.start()
    worker.join()
    assert len(caught) == 1 and isinstance(caught[0], PresetError), caught
    assert "the API draws on the thread that first drew" in str(caught[0])
    assert scene.render(4, 4).shape == (4, 4, 3)  # and this thread still can


@pytest.mark.parametrize(("seconds", "fps"), [(1e308, 240.0), (1e6, 240.0), (float("inf"), 1.0)])
def test_frames_are_counted_as_numbers_before_any_integer(seconds: float, fps: float) -> None:
    with pytest.raises(PresetError) as e:
        animate.frame_count(seconds, fps)
    _one_line(e)


@pytest.mark.parametrize(("text", "words"), [
    ("material.shininess=1:1000:²", "expected a whole number"),
    ("material.shininess=1:1000:٣", "expected a whole number"),
    ("material.shininess=1:1000:" + "9" * 40, "at most 30 digits"),
    ("material.shininess=1e308:-1e308:3", "beyond the float range"),
])
def test_vary_counts_and_ranges(text: str, words: str) -> None:
    with pytest.raises(PresetError) as e:
        sweep.parse_vary(text)
    assert words in _one_line(e)


def test_an_index_of_five_thousand_digits_is_out_of_range() -> None:
    scene = presets.load(presets.find("course-init"))
    with pytest.raises(PresetError) as e:
        presets.apply_override(scene, f"objects[{'9' * 5000}].material.kd=[1, 0, 0]")
    assert "list index out of range" in _one_line(e)


def test_whole_number_takes_ascii_digits_only() -> None:
    assert budgets.whole_number("042", "x", "n") == 42
    for text in ("", "-1", "1.5", "²", " 1"):
        with pytest.raises(PresetError):
            budgets.whole_number(text, "x", "n")


def _polygon_files(folder: Path) -> dict[str, bytes]:
    """Twelve faces of 100 vertices each (12 x 98 = 1,176 triangles) in every
    format that can say so, one OBJ face joined over two lines with `\\`."""
    import struct

    import numpy as np
    import trimesh

    n, faces = 100, 12
    angle = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    points = np.column_stack([np.cos(angle), np.sin(angle), np.zeros(n)])
    ring = " ".join(str(i + 1) for i in range(n))
    half = ring.index(" 41 ")
    obj = "".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in points)
    obj += f"f {ring[:half]} \\\n{ring[half:]}\n" + f"f {ring}\n" * (faces - 1)
    head = (f"ply\nformat {{}} 1.0\nelement vertex {n}\nproperty float x\nproperty float y\n"
            f"property float z\nelement face {faces}\nproperty list uchar int vertex_indices\n"
            "end_header\n")
    rows = "".join(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in points)
    rows += f"{n} {' '.join(map(str, range(n)))}\n" * faces
    record = struct.pack("<B", n) + np.arange(n, dtype="<i4").tobytes()
    fan = np.array([[0, i, i + 1] for i in range(1, n - 1)] * faces)
    return {
        "poly.obj": obj.encode(),
        "poly.ply": (head.format("ascii") + rows).encode(),
        "binary.ply": (head.format("binary_little_endian").encode()
                       + points.astype("<f4").tobytes() + record * faces),
        "facets.stl": trimesh.exchange.stl.export_stl_ascii(
            trimesh.Trimesh(points, fan, process=False)).encode(),
    }


@pytest.mark.parametrize("block", [1 << 20, 97], ids=["whole-lines", "lines-over-blocks"])
def test_triangles_are_counted_from_polygon_sizes_before_trimesh_parses(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, block: int) -> None:
    """Before: the OBJ pre-count counted face lines (12,000 faces of 1,000
    vertices took 1.1 GiB before "has 11,976,000 triangles"), PLY counted its
    faces, and an ASCII STL was not counted at all (2.1 M facets: 14 to 32 s in
    1.8 GiB). Now each is what trimesh will make of it, k - 2 a polygon, and is
    refused over the budget before trimesh reads a byte; a block smaller than a
    line (97 bytes) counts the same."""
    import trimesh

    from app.geometry import mesh_budget, mesh_counts, mesh_files

    made = {}
    for name, data in _polygon_files(tmp_path).items():
        (tmp_path / name).write_bytes(data)
        made[name] = len(trimesh.load(tmp_path / name, process=False).faces)
    assert set(made.values()) == {12 * 98}, made  # what trimesh builds, fan by fan

    def parse(*_: object, **__: object) -> None:
        raise AssertionError("trimesh was asked to parse it")

    monkeypatch.setattr(trimesh, "load", parse)
    monkeypatch.setattr(mesh_counts, "_BLOCK", block)
    monkeypatch.setattr(mesh_budget, "MAX_TRIANGLES", 12 * 98 - 1)  # 12 faces: 12 lines pass
    for name in made:
        mesh_files.forget_loaded()
        with pytest.raises(PresetError) as e:
            mesh_files.load(mesh_files.file_object(tmp_path / name))
        # Counting stops once past the budget: a small block may stop before the end.
        said = "has 1,176" if block == 1 << 20 else "has (at least )?1,176"
        assert re.search(f"{name}: {said} triangles; the lab draws at most 1,175 triangles "
                         "per object$", _one_line(e)), e.value


_DEEP = "x = " + "[" * 5000 + "]" * 5000 + "\n"  # 20 KB


def _settings(folder: Path) -> str:
    (folder / "settings.toml").write_text("ui_scale = 1.0\n" + _DEEP)
    used, said = settings.load(folder / "settings.toml")
    assert used == settings.Settings() and not (folder / "settings.toml").exists()
    return said or ""


def _preset(folder: Path) -> str:
    (folder / "scene.toml").write_text(_DEEP)
    with pytest.raises(PresetError) as e:
        presets.load(folder / "scene.toml")
    return str(e.value)


def _recovery(folder: Path) -> str:
    from app.state import recovery

    (folder / f"{recovery.PREFIX}999999999.toml").write_text(_DEEP)  # no such process
    (left,) = recovery.leftovers(folder)
    assert left.scene is None
    return left.error or ""


def _lecture(folder: Path) -> str:
    from app.content import lectures

    (folder / "talk.toml").write_text('title = "t"\n' + _DEEP)
    with pytest.raises(PresetError) as e:
        lectures.load(folder / "talk.toml")
    return str(e.value)


def _exercise(folder: Path) -> str:
    from app.grading import catalogue

    (folder / "deep.toml").write_text(_DEEP)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(catalogue, "exercise_dir", lambda: folder)
        with pytest.raises(catalogue.ExerciseError) as e:
            catalogue.load("deep")
    return str(e.value)


def _set_value(folder: Path) -> str:
    from app.model.scene import Scene

    with pytest.raises(PresetError) as e:  # the value is refused before any scene is touched
        presets.apply_override(Scene(), "material.kd=" + _DEEP.removeprefix("x = ").strip())
    return str(e.value)


@pytest.mark.parametrize(("read", "words"), [
    (_settings, "not a settings file: arrays or tables nested more than 16 deep); kept as"),
    (_preset, "scene.toml: is not valid TOML: arrays or tables nested more than 16 deep"),
    (_recovery, "is not valid TOML: arrays or tables nested more than 16 deep"),
    (_lecture, "talk.toml: is not valid TOML: arrays or tables nested more than 16 deep"),
    (_exercise, "deep.toml: not TOML (arrays or tables nested more than 16 deep)"),
    (_set_value, "material.kd: expected a value a preset can hold"),
], ids=["settings", "preset", "recovery", "lecture", "exercise", "set-value"])
def test_every_toml_reader_refuses_deep_nesting_before_parsing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        read: Callable[[Path], str], words: str) -> None:
    """Before: tomllib's RecursionError, which the settings reader did not
    catch (the lab did not start) and each other reader caught in its own list.
    Now every reader goes through app.disk.toml_text: refused in one line by a
    scan, before tomllib sees a character."""
    from app.disk import toml_text

    parsed: list[str] = []
    monkeypatch.setattr(toml_text.tomllib, "loads", parsed.append)
    message = read(tmp_path)
    assert words in message and "\n" not in message, message
    assert parsed == [], "the deep file was parsed"


def test_anything_tomllib_raises_is_a_bad_file(monkeypatch: pytest.MonkeyPatch) -> None:
    from app.disk import toml_text

    def broken(text: str) -> None:
        raise MemoryError

    monkeypatch.setattr(toml_text.tomllib, "loads", broken)
    with pytest.raises(settings.SettingsError, match="not a settings file: MemoryError"):
        settings.parse(b"ui_scale = 1.0\n")
    with pytest.raises(PresetError, match="is not valid TOML: MemoryError"):
        presets.loads("title = 't'\n", "p.toml")


def _glb_outside(folder: Path) -> Path:
    import json
    import struct

    (folder / "sub").mkdir()
    data = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    (folder / "x.bin").write_bytes(data)
    gltf = {"asset": {"version": "2.0"}, "buffers": [{"byteLength": len(data), "uri": "../x.bin"}],
            "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 1, 0]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]}
    (folder / "sub" / "tri.gltf").write_text(json.dumps(gltf))
    return folder / "sub" / "tri.gltf"


def _inf_vertex(folder: Path) -> Path:
    (folder / "inf.obj").write_text("v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return folder / "inf.obj"


@pytest.mark.parametrize(("make", "words"), [
    (_inf_vertex, "inf.obj: has vertex positions that are not finite numbers"),
    (_glb_outside, "tri.gltf: refers to ../x.bin outside its folder; the lab reads only "
                   "files beside the glTF"),
], ids=["inf-vertex", "gltf-outside"])
def test_a_mesh_files_error_is_one_line_with_nothing_of_the_libraries_before_it(
        tmp_path: Path, make: Callable[[Path], Path], words: str) -> None:
    """Before: numpy's "invalid value encountered in matmul" printed before the
    inf vertex's error (two lines), and the glTF's advised "pass
    FilePathResolver(path, allow_anywhere=True)", trimesh's internals."""
    from tests.helpers import lightlab

    mesh = make(tmp_path)
    scene = tmp_path / "scene.toml"
    scene.write_text(f'[[objects]]\nmesh = "file"\npath = "{mesh.relative_to(tmp_path)}"\n')
    run = lightlab("show", str(scene))
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and words in run.stderr, run.stderr
    assert "FilePathResolver" not in run.stderr


def test_what_trimesh_warns_is_folded_into_the_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import logging
    import warnings

    import trimesh

    from app.geometry import mesh_files

    path = tmp_path / "m.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    real = trimesh.load

    def noisy(*args: object, **kwargs: object) -> object:
        logging.getLogger("trimesh").warning("odd header\nsecond line")
        warnings.warn("a library's own warning", UserWarning, stacklevel=1)
        if fail:
            raise ValueError("cannot read it")
        return real(*args, **kwargs)

    monkeypatch.setattr(trimesh, "load", noisy)
    fail = True
    with pytest.raises(PresetError) as e:
        mesh_files.load(mesh_files.file_object(path))
    assert _one_line(e).endswith("m.obj: is not a mesh trimesh can read (ValueError: cannot "
                                 "read it; trimesh warned: odd header)")
    fail = False
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        mesh_files.load(mesh_files.file_object(path))
    assert [str(w.message) for w in said] == ["m.obj: trimesh warned: odd header (and 1 more)"]


def test_dash_is_standard_output_where_text_is_written_and_refused_elsewhere(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Before: `exercise new diffuse -o -` wrote a file named "-"; render,
    report and lecture render made a folder of that name. Now "-" is standard
    output for the command that writes text, and every other output path
    meets app.files.check_not_standard_output (or its command's own check of
    the suffix first): one line, nothing made."""
    from app.grading import catalogue
    from tests.files_support import one_line_error, run_cli

    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli("exercise", "new", "diffuse", "-o", "-")
    assert (code, err) == (0, "") and out == catalogue.load("diffuse").template()
    sweep_args = ("sweep", "course-init", "--vary", "material.shininess=1:10:2")
    refusals = {
        ("render", "course-init", "-o", "-"): "'-' is standard output",
        ("report", "-o", "-"): "'-' is standard output",
        (*sweep_args, "-o", "s.png", "--tiles", "-"): "'-' is standard output",
        ("lecture", "render", "lighting", "-o", "-"): "'-' is standard output",
        (*sweep_args, "-o", "-"): "the sheet is a .png file",
        ("animate", "course-init", "--orbit-light", "0", "-o", "-"): "expected a .mp4",
        ("lecture", "export", "lighting", "-o", "-"): "the slides are a .pdf file",
        ("grade", "x.glsl", "--report", "-"): "a report is .md or .csv",
    }
    for args, words in refusals.items():
        code, _, err = run_cli(*args)
        assert code == 2 and words in one_line_error(err), (args, err)
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(files.FileWriteError, match="'-' is standard output"):
        files.write_file(Path("-"), "text", force=True)
    files.write_file(tmp_path / "-", "a file named '-', by its whole path\n")
    assert (tmp_path / "-").is_file()


@pytest.mark.parametrize("removed", ["out-before-the-sheet", "out-after-the-sheet",
                                     "tiles-after-a-tile"])
def test_a_folder_removed_midway_is_not_made_again(tmp_path: Path, removed: str) -> None:
    """Before: a sweep whose output folder was removed midway ended in one
    line but made its tiles folder again, and left it empty. Now a batch
    (files.Plan) makes a folder at most once, and one that was there and is
    gone stops it in one line; the folders it made are not left behind."""
    import shutil
    from collections.abc import Iterable, Iterator

    import numpy as np

    out = tmp_path / "out"
    out.mkdir()
    scene = presets.load(presets.find("course-init"))
    layout = sweep.tiles(scene, [sweep.parse_vary("material.shininess=1:10:3")])
    pixels = [np.zeros((8, 8, 3), np.uint8) for _ in layout]
    batch = sweep.plan(out / "s.png", layout, out / "tiles")  # checked: out is there
    gone = tmp_path / "out" / ("tiles" if removed.startswith("tiles") else "")

    def tiles() -> Iterator[np.ndarray]:  # written after the sheet, one by one
        for n, tile in enumerate(pixels):
            if n == (1 if removed.startswith("tiles") else 0):
                shutil.rmtree(gone)  # someone removes it while the sweep writes
            yield tile

    images: Iterable[np.ndarray] = tiles()
    if removed == "out-before-the-sheet":  # while the tiles are drawn, before any write
        shutil.rmtree(gone)
        images = pixels
    with pytest.raises(files.FileWriteError) as e:
        sweep.write(out / "s.png", sweep.contact_sheet(pixels, layout), scene, layout,
                    images, out / "tiles", checked=batch)  # the tiles, as they come
    assert f"{gone}: was removed while the command ran; not making it again" in _one_line(e)
    assert not gone.exists(), "made again"
    left = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*"))
    assert left == (["out", "out/s.png"] if removed.startswith("tiles") else []), left
