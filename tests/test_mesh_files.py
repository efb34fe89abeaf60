"""Meshes from files: every format trimesh writes, read back and lit like the built-ins.

The meshes are made here with trimesh (nothing is downloaded): a lumpy torus
of exactly 70,000 triangles, the Stanford bunny's size, whose normals trimesh
computes independently of the lab, and small shapes whose right answer is
known in closed form (a cube's face normals, an inside-out sphere's volume).
"""

from __future__ import annotations

import dataclasses
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image
from scipy.spatial import cKDTree

from app.geometry import mesh_budget, mesh_files, mesh_normals
from app.geometry.meshes import MeshInputWarning
from app.model.scene import Frequency, Material, Scene, Transform
from app.reference import render as reference
from app.reference.compare import frame_error
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.helpers import lightlab, signed_volume
from tests.scenes import lumpy_torus

FORMATS = ("obj", "ply", "stl", "glb")
W, H = 120, 90
FLOAT_TOLERANCE = 2e-4  # the core's: tests/test_gpu_vs_reference.py


@pytest.fixture(scope="module")
def bunny(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("bunny")
    mesh = lumpy_torus()
    mesh.vertex_normals  # noqa: B018 - computed by trimesh, so the exports carry them
    paths = {}
    for ext in FORMATS:
        paths[ext] = folder / f"bunny.{ext}"
        mesh.export(paths[ext])
    return paths


def _load(path: Path, **options: object) -> mesh_files.LoadedMesh:
    return mesh_files.load(mesh_files.file_object(path, **options))


def _scene(path: Path, frequency: Frequency = Frequency.PHONG) -> Scene:
    base = presets.load(presets.find("course-init"))
    obj = mesh_files.file_object(
        path, transform=Transform(rotation=(-60.0, 20.0, 0.0)),
        material=Material(ks=(0.5, 0.5, 0.5), shininess=40.0))
    return dataclasses.replace(base, objects=(obj,),
                               shading=dataclasses.replace(base.shading, frequency=frequency))


@pytest.mark.parametrize("ext", FORMATS)
def test_every_format_reads_back_fitted_and_outward(bunny: dict[str, Path], ext: str) -> None:
    loaded = _load(bunny[ext])
    mesh = loaded.mesh
    assert len(mesh.triangles) == 70_000
    radius = np.linalg.norm(mesh.positions, axis=1)
    assert radius.max() == pytest.approx(1.0), "fitted into the unit sphere"
    assert signed_volume(mesh) > 0.0, "wound counter-clockwise seen from outside"
    # Normals against trimesh's own (area-weighted) vertex normals of the same
    # surface, matched by position: the file's own where it has them (STL has
    # none, so the lab's crease-split smooth normals stand in).
    source = lumpy_torus()
    centred = source.vertices - source.bounds.mean(axis=0)
    distance, nearest = cKDTree(centred / np.linalg.norm(centred, axis=1).max()).query(
        mesh.positions)
    assert distance.max() < 1e-5, "the file's vertices, fitted"
    expected = np.asarray(source.vertex_normals)[nearest]
    cosine = np.einsum("ij,ij->i", mesh.normals, expected)
    assert loaded.own_normals is (ext != "stl")
    assert cosine.min() > (0.9999 if loaded.own_normals else 0.999)


def test_crease_angle_splits_a_cubes_edges_and_not_a_smooth_one(tmp_path: Path) -> None:
    path = tmp_path / "box.stl"
    trimesh.creation.box(extents=(2.0, 2.0, 2.0)).export(path)  # STL: no vertex normals
    sharp = _load(path).mesh  # default 30 degrees: every cube edge (90) is a crease
    assert len(sharp.positions) == 24
    assert np.allclose(np.abs(sharp.normals).max(axis=1), 1.0), "face normals on each face"
    smooth = _load(path, crease_angle=120.0).mesh  # nothing is a crease
    assert len(smooth.positions) == 8
    assert np.allclose(np.abs(smooth.normals), 1.0 / np.sqrt(3.0)), "corner diagonals"


def test_inconsistent_winding_is_repaired_in_one_line(tmp_path: Path) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    faces = np.array(sphere.faces)
    faces[:7] = faces[:7, ::-1]
    path = tmp_path / "mixed.off"
    trimesh.Trimesh(sphere.vertices, faces, process=False).export(path)
    with pytest.warns(MeshInputWarning, match=r"mixed.off: reversed the winding of 7 of 320"):
        mesh = _load(path).mesh
    assert signed_volume(mesh) == pytest.approx(_signed_volume_of(sphere), rel=1e-9)


def test_each_piece_is_wound_outward_on_its_own() -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    v, f = np.asarray(sphere.vertices), np.asarray(sphere.faces)
    mixed = f.copy()
    mixed[:7] = mixed[:7, ::-1]
    points = np.concatenate([v, v + np.array([3.0, 0.0, 0.0])])
    faces = np.concatenate([mixed, f[:, ::-1] + len(v)])  # the second inside out
    fixed, flipped = mesh_normals.consistent_winding(points, faces)
    assert flipped == 7 + 320
    for piece in (fixed[:320], fixed[320:]):
        a, b, c = (points[piece[:, k]] - points[piece].mean(axis=(0, 1)) for k in range(3))
        assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() > 0.0


def test_an_inside_out_file_is_turned_outward(tmp_path: Path) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    path = tmp_path / "inside-out.stl"
    trimesh.Trimesh(sphere.vertices, np.array(sphere.faces)[:, ::-1], process=False).export(path)
    with pytest.warns(MeshInputWarning, match="reversed the winding of 320 of 320"):
        mesh = _load(path).mesh
    assert signed_volume(mesh) > 0.0


def test_an_open_piece_keeps_the_files_winding() -> None:
    """Only a closed piece has an inside to be turned out of: an open one (a
    bowl, a sheet) is wound consistently and otherwise left as the file has
    it, even where its "signed volume" about the origin comes out negative."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    v, f = np.asarray(sphere.vertices), np.asarray(sphere.faces)
    # The upper half, as a bowl: open along its rim, wound outward (its
    # volume term about the origin positive), and the same bowl inside out.
    upper = f[(v[f][:, :, 1] > 0.0).all(axis=1)]
    for faces, sign in ((upper, 1.0), (upper[:, ::-1], -1.0)):
        a, b, c = (v[faces[:, k]] for k in range(3))
        assert np.sign(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) == sign
        fixed, flipped = mesh_normals.consistent_winding(v, faces)
        assert flipped == 0 and np.array_equal(fixed, faces), sign


def test_a_file_wound_against_its_own_normals_follows_the_normals(tmp_path: Path) -> None:
    """An OBJ whose faces are wound clockwise seen from outside while its
    vertex normals point out (a mirrored export): the normals say which side
    is out, and every triangle is turned to agree with them."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    v = np.asarray(sphere.vertices)
    lines = [f"v {x:.9f} {y:.9f} {z:.9f}" for x, y, z in v]
    lines += [f"vn {x:.9f} {y:.9f} {z:.9f}" for x, y, z in v / np.linalg.norm(v, axis=1)[:, None]]
    lines += [f"f {c + 1}//{c + 1} {b + 1}//{b + 1} {a + 1}//{a + 1}"
              for a, b, c in np.asarray(sphere.faces)]
    path = tmp_path / "mirrored.obj"
    path.write_text("\n".join(lines) + "\n")
    with pytest.warns(MeshInputWarning, match="mirrored.obj: reversed the winding of 320 of 320"):
        loaded = _load(path)
    assert loaded.own_normals
    assert signed_volume(loaded.mesh) > 0.0, "outward, as the normals say"


def _signed_volume_of(mesh: trimesh.Trimesh) -> float:
    scale = 1.0 / np.linalg.norm(mesh.vertices, axis=1).max()
    return float(mesh.volume * scale**3)


def test_keep_size_keeps_the_files_units(tmp_path: Path) -> None:
    path = tmp_path / "big.ply"
    trimesh.creation.box(extents=(10.0, 4.0, 2.0)).export(path)
    kept = _load(path, keep_size=True).mesh
    assert np.allclose(kept.positions.max(axis=0), (5.0, 2.0, 1.0))


def test_bad_files_are_one_line_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"\x00\x01 not a mesh at all " * 10)
    text = tmp_path / "notes.obj"
    text.write_text("hello\nworld\n")
    cases = {
        tmp_path / "absent.obj": "no such file",
        garbage: "garbage.stl: ",
        text: "contains no triangles",
        tmp_path / "mesh.xyz": "expected a mesh file",
    }
    (tmp_path / "mesh.xyz").write_text("1 2 3\n")
    for path, words in cases.items():
        with pytest.raises(presets.PresetError) as caught:
            _load(path)
        message = str(caught.value)
        assert words in message and "\n" not in message, message
    box = tmp_path / "box.obj"
    trimesh.creation.box().export(box)
    monkeypatch.setattr(mesh_budget, "MAX_TRIANGLES", 10)
    with pytest.raises(presets.PresetError,
                       match=r"has 12 (faces|triangles); the lab draws at most 10"):
        _load(box)


def test_a_path_that_is_not_a_regular_file_is_one_line(tmp_path: Path) -> None:
    import os

    loop = tmp_path / "loop.obj"
    loop.symlink_to(tmp_path / "other.obj")
    (tmp_path / "other.obj").symlink_to(loop)
    folder = tmp_path / "folder.obj"
    folder.mkdir()
    fifo = tmp_path / "pipe.obj"
    os.mkfifo(fifo)
    # Before: the loop was pathlib's RuntimeError (a traceback, exit 1), the
    # FIFO "is empty", the folder trimesh's "string is not a file".
    cases = {loop: "loop.obj: cannot be followed (Symlink loop",
             folder: "folder.obj: is a folder, not a mesh file",
             fifo: "pipe.obj: is not a regular file; not reading it"}
    for path, words in cases.items():
        with pytest.raises(presets.PresetError) as caught:
            _load(path)
        assert words in str(caught.value) and "\n" not in str(caught.value), caught.value
    # A preset naming the loop, and --set naming it: one line, exit status 2.
    preset = tmp_path / "scene.toml"
    preset.write_text('[[objects]]\nmesh = "file"\npath = "loop.obj"\n')
    for args in (["show", str(preset)], ["show", "course-init", "--set",
                                          f"objects[0].path={loop}"]):
        run = lightlab(*args)
        assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
        assert "cannot be followed" in run.stderr


@pytest.mark.parametrize(("corners", "words"), [
    ("1e308 0 0\nv -1e308 0 0\nv 0 1e308 0", "has a vertex coordinate of 1e+308"),
    ("1e30 0 0\nv 0 1e30 0\nv 0 0 1e30", "has a vertex coordinate of 1e+30"),
    ("0 0 0\nv 1e-300 0 0\nv 0 1e-300 0", "has only degenerate (zero-area) triangles"),
], ids=["overflow", "float32", "degenerate"])
def test_coordinates_that_cannot_be_drawn_are_one_line(
        tmp_path: Path, corners: str, words: str) -> None:
    # Before: OverflowError and ValueError tracebacks, and float32 casts to inf.
    path = tmp_path / "m.obj"
    path.write_text(f"v {corners}\nf 1 2 3\n")
    for keep in (False, True):
        with pytest.raises(presets.PresetError) as caught:
            _load(path, keep_size=keep)
        assert f"m.obj: {words}" in str(caught.value), caught.value


def test_dropping_a_symbolic_link_loop_on_the_lab_keeps_the_scene(tmp_path: Path) -> None:
    from app.state.mesh_open import add_mesh_file
    from app.state.state import AppState

    loop = tmp_path / "loop.obj"
    loop.symlink_to(tmp_path / "back.obj")
    (tmp_path / "back.obj").symlink_to(loop)
    scene = presets.load(presets.find("course-init"))
    state = AppState(scene=scene, saved_scene=scene, origin_scene=scene)
    assert not add_mesh_file(state, loop)  # before: the path's resolve raised out of it
    assert state.scene == scene and state.status.startswith("Not added: ")
    assert "cannot be followed" in state.status


def test_the_files_a_mesh_names_are_read_within_the_budget(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import json

    # A glTF whose buffer is a valid triangle padded past the budget (before:
    # trimesh read any buffer whole; an 8 GiB sparse one took 44 s and 8 GiB).
    buffer = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype="<f4").tobytes()
    (tmp_path / "big.bin").write_bytes(buffer + bytes(4000))
    gltf = {"asset": {"version": "2.0"},
            "buffers": [{"byteLength": len(buffer), "uri": "big.bin"}],
            "bufferViews": [{"buffer": 0, "byteLength": len(buffer)}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                           "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]}
    path = tmp_path / "tri.gltf"
    path.write_text(json.dumps(gltf))
    assert len(_load(path).mesh.triangles) == 1, "within the budget it loads"
    mesh_files.forget_loaded()
    monkeypatch.setattr(mesh_budget, "MAX_FILE_BYTES", 4000)
    with pytest.raises(presets.PresetError) as caught:
        _load(path)
    assert "tri.gltf: names big.bin, which is 4036 bytes; at most" in str(caught.value)


def test_reopening_a_picture_never_hashes_a_mesh_over_the_budget(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.model.scene import SceneObject

    big = tmp_path / "big.obj"
    big.write_bytes(b"v 0 0 0\n" * 20)
    monkeypatch.setattr(mesh_budget, "MAX_FILE_BYTES", 100)

    def whole_read(path: Path) -> str:
        raise AssertionError(f"{path} was read whole to hash it")

    monkeypatch.setattr(mesh_files, "content_hash", whole_read)
    scene = Scene(objects=(SceneObject(mesh="file", path=str(big), hash="0" * 64),))
    with pytest.warns(MeshInputWarning, match="changed since pic.png was made"):
        found = mesh_files.relocated(scene, tmp_path / "pic.png")
    assert found.objects[0].path == str(big) and found.objects[0].hash == ""
    with pytest.raises(presets.PresetError, match="a mesh file is at most"):
        mesh_files.check_files(found)


def test_face_counts_are_checked_before_trimesh_parses(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import struct

    def unparsed(*args: object, **kwargs: object) -> None:
        raise AssertionError("trimesh was asked to parse it")

    # Before: trimesh built every array first (3 million OBJ faces: 3 s and
    # 640 MB to be refused); a PLY declaring 10^12 faces but holding one loaded.
    monkeypatch.setattr(mesh_budget, "MAX_TRIANGLES", 5)
    monkeypatch.setattr(trimesh, "load", unparsed)
    tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    ply_head = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                "property float y\nproperty float z\nelement face {}\n"
                "property list uchar int vertex_indices\nend_header\n")
    files = {
        "many.obj": (("f 1 2 3\n" + tri) * 2 + "f 1 2 3\n" * 6, "has 8 triangles"),
        "lying.ply": (ply_head.format(10**12) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                      "declares 1,000,000,000,000 faces"),
        "minus.ply": (ply_head.format(-1), "its header declares -1 face elements"),
        "vertices.ply": (ply_head.format(1).replace("vertex 3", "vertex 1000000000000")
                         + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                         "its header declares 1,000,000,000,000 vertices, but only 27 bytes "
                         "follow it"),
        "big.off": ("OFF\n3 999 0\n0 0 0\n", "declares 999 faces"),
        "same.off": ("OFF 3 6 0\n", "declares 6 faces"),
    }
    for name, (text, _) in files.items():
        (tmp_path / name).write_text(text)
    stl = tmp_path / "short.stl"
    stl.write_bytes(bytes(80) + struct.pack("<I", 4_000_000_000) + bytes(50))
    files["short.stl"] = ("", "its header declares 4,000,000,000 triangles, which take "
                          "200,000,000,084 bytes; the file has 134")
    for name, (_, words) in files.items():
        with pytest.raises(presets.PresetError) as caught:
            _load(tmp_path / name)
        assert f"{name}: {words}" in str(caught.value), caught.value
        assert "\n" not in str(caught.value)


@pytest.mark.parametrize("ext, frequency", [
    ("obj", Frequency.GOURAUD), ("obj", Frequency.PHONG), ("ply", Frequency.PHONG),
    ("stl", Frequency.GOURAUD), ("glb", Frequency.PHONG)], ids=str)
def test_the_70k_mesh_matches_the_same_geometry_reference(
    renderer: Renderer, bunny: dict[str, Path], ext: str, frequency: Frequency
) -> None:
    scene = _scene(bunny[ext], frequency)
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    ref = reference.render(scene, W, H)
    mask = ref.interior(margin=1)
    assert mask.mean() > 0.1
    err = np.abs(gpu.astype(np.float64) - ref.color)[mask]
    assert err.max() <= FLOAT_TOLERANCE, f"max error {err.max():.2e}"
    assert ref.color[mask].mean() > 0.05


def test_measure_says_exact_geometry_is_not_applicable(
    renderer: Renderer, bunny: dict[str, Path]
) -> None:
    scene = _scene(bunny["ply"])
    frame = renderer.render_image(scene, 64, 48)
    error = frame_error(scene, frame, 64, 48)
    assert "exact geometry: not applicable" in error.reference
    assert error.max_abs <= 2.0 / 255.0


def test_render_a_file_mesh_and_reopen_it_from_its_png(
    tmp_path: Path, bunny: dict[str, Path]
) -> None:
    own = tmp_path / "own"
    own.mkdir()
    mesh = own / "bunny.glb"
    shutil.copy(bunny["glb"], mesh)
    out = own / "shot.png"
    run = lightlab("render", "course-init", "--set", f"objects[0].path={mesh}",
                    "-o", str(out), "--size", "64x48")
    assert run.returncode == 0, run.stderr
    obj = load_scene_from_png(out).objects[0]
    assert (obj.mesh, Path(obj.path)) == ("file", mesh.resolve())
    assert obj.hash == mesh_files.content_hash(mesh)

    # Moved together to another folder: found beside the picture.
    moved = tmp_path / "moved"
    own.rename(moved)
    assert Path(load_scene_from_png(moved / "shot.png").objects[0].path) == \
        (moved / "bunny.glb").resolve()

    # Changed: one warning line, drawn as it is now.
    (moved / "bunny.glb").write_bytes(trimesh.creation.icosphere().export(file_type="glb"))
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        load_scene_from_png(moved / "shot.png")
    assert any("changed since shot.png was made" in str(w.message) for w in seen)

    # Missing: a one-line error on the command line.
    (moved / "bunny.glb").unlink()
    run = lightlab("render", str(moved / "shot.png"), "-o", str(tmp_path / "again.png"))
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "bunny.glb is missing" in run.stderr, run.stderr


def test_lightlab_render_draws_every_format_and_each_png_reopens(
    tmp_path: Path, bunny: dict[str, Path], renderer: Renderer
) -> None:
    # Presets beside their meshes, which they name relative to their own folder.
    folder = tmp_path / "presets"
    (folder / "meshes").mkdir(parents=True)
    for ext, path in bunny.items():
        shutil.copy(path, folder / "meshes" / path.name)
        (folder / f"{ext}.toml").write_text(
            f'[[objects]]\nmesh = "file"\npath = "meshes/{path.name}"\n'
            '[objects.transform]\nrotation = [-60.0, 20.0, 0.0]\n')
    run = lightlab("render", str(folder), "-o", str(tmp_path / "out"), "--size", "64x48")
    assert run.returncode == 0, run.stderr
    for ext, path in bunny.items():
        png = tmp_path / "out" / f"{ext}.png"
        scene = load_scene_from_png(png)
        assert Path(scene.objects[0].path) == (folder / "meshes" / path.name).resolve()
        assert scene.objects[0].hash == mesh_files.content_hash(path)
        pixels = np.asarray(Image.open(png).convert("RGB"))
        assert np.array_equal(pixels, renderer.render_image(scene, 64, 48)), ext
        assert (pixels.max(axis=-1) > 40).mean() > 0.1, f"{ext}: the mesh is in the picture"


def test_a_file_object_needs_a_path() -> None:
    with pytest.raises(presets.PresetError, match=r"objects\[0\].path: expected the mesh file"):
        presets.loads('[[objects]]\nmesh = "file"\n', "part.toml")


def test_the_code_view_draws_a_file_mesh_from_vertex_arrays(tmp_path: Path) -> None:
    from app.teaching.codegen import fixed_function_c
    from tests.c_compile import CC, compile_c

    path = tmp_path / "box.stl"
    trimesh.creation.box().export(path)
    scene = presets.apply_override(presets.load(presets.find("course-init")),
                                   f'objects[0].path="{path}"')
    code = fixed_function_c(scene)
    assert "glDrawElements(GL_TRIANGLES" in code
    assert "box.stl, 12 triangles over 24 vertices" in code
    if CC is not None:
        compile_c(code, tmp_path, "box", shared=False)


def test_the_probe_explains_a_pixel_of_a_file_mesh(bunny: dict[str, Path]) -> None:
    from app.teaching.probe import probe

    scene = _scene(bunny["stl"])
    ref = reference.render(scene, 64, 48)
    ys, xs = np.nonzero(ref.interior(margin=2))
    y, x = int(ys[len(ys) // 2]), int(xs[len(xs) // 2])
    found = probe(scene, 64, 48, x + 0.5, y + 0.5)
    assert found is not None and found.object_index == 0
    assert found.reference == pytest.approx(tuple(ref.color[y, x]), abs=1e-9)


def test_the_lab_adds_an_opened_mesh_and_says_when_a_pictures_mesh_changed(
    tmp_path: Path, renderer: Renderer
) -> None:
    from app.scenefiles.images import save_png
    from app.state import documents
    from app.state.state import AppState

    state = AppState.from_scene(presets.load(presets.find("course-init")))
    mesh = tmp_path / "part.stl"
    trimesh.creation.box().export(mesh)
    assert documents.open_path(state, mesh)
    assert len(state.scene.objects) == 2 and state.selected_object == 1
    assert state.scene.objects[1].material == Material(), "the default material"
    assert state.status.startswith("Added part.stl: 12 triangles, smooth normals")
    assert not documents.open_path(state, tmp_path / "absent.ply")
    assert "Not added" in state.status and len(state.scene.objects) == 2

    picture = tmp_path / "shot.png"
    save_png(picture, renderer.render_image(state.scene, 32, 32), state.scene)
    trimesh.creation.icosphere(subdivisions=1).export(mesh)
    assert documents.open_path(state, picture)
    assert "part.stl: changed since shot.png was made" in state.status
    mesh.unlink()
    assert not documents.open_path(state, picture)
    assert "Not opened" in state.status and "part.stl is missing" in state.status


def test_the_term_views_of_a_file_mesh_match_the_cpus(
    renderer: Renderer, bunny: dict[str, Path]
) -> None:
    from app.model.variants import Output
    from app.render.renderer import TermView
    from app.teaching import termviews

    scene = _scene(bunny["glb"])
    dots = termviews.dot_images(scene, 64, 48, 0)
    inside = reference.render(scene, 64, 48).interior(margin=1)
    assert inside.mean() > 0.1
    gpu = renderer.render_image(scene, 64, 48, dtype="f32",
                                term=TermView(Output.N_DOT_L, scene.lights[0]))
    err = np.abs(gpu - termviews.signed_false_colour(dots.n_dot_l)).max(axis=-1)[inside]
    assert err.max() < 1e-3


def test_a_text_mesh_that_is_not_utf8_still_loads(tmp_path: Path) -> None:
    """An OBJ from an old tool, its comment in Latin-1 ("café" as byte 0xE9):
    trimesh decodes it with charset-normalizer. Without it the file was
    refused as 'not a mesh trimesh can read (ModuleNotFoundError...)'."""
    path = tmp_path / "old.obj"
    path.write_bytes(b"# caf\xe9 model\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert len(_load(path).mesh.triangles) == 1


def test_a_package_trimesh_lacks_is_named_not_blamed_on_the_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

    def missing(*_: object, **__: object) -> None:
        raise ModuleNotFoundError("No module named 'charset_normalizer'", name="charset_normalizer")

    monkeypatch.setattr(trimesh, "load", missing)
    with pytest.raises(presets.PresetError) as caught:
        _load(path)
    message = str(caught.value)
    assert "needs the Python package 'charset_normalizer'" in message
    assert "not a mesh" not in message and "\n" not in message
