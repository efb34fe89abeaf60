"""The code view's part for a mesh from a file: its triangles as OpenGL vertex arrays.

A built-in mesh is drawn in the course's way (glNormal3f / glVertex3f in a
loop); a file mesh has no formula, so its data goes through client-side vertex
arrays: positions and normals as the lab draws them (fitted into the unit
sphere, its normals chosen), and counter-clockwise triangle indices. A small
mesh's arrays are written out in full; a big one's would swamp the view, so
its sizes are given and the arrays are left for the program to load.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.model.scene import SceneObject

MAX_INLINE_VERTICES = 200


def vertex_array_c(index: int, obj: SceneObject) -> list[str]:
    from app.geometry.mesh_files import load
    from app.scenefiles.presets import PresetError

    name = Path(obj.path).name
    try:
        loaded = load(obj)
    except PresetError as e:
        return [f"/* Object {index}: {name} cannot be read ({e.message}). */", ""]
    mesh = loaded.mesh
    v, t = len(mesh.positions), len(mesh.triangles)
    size = "its own size" if obj.keep_size else "fitted into the unit sphere"
    normals = "the file's own normals" if loaded.own_normals else \
        f"smooth normals split at {obj.crease_angle:g} degrees"
    lines = [f"/* Object {index}: {name}, {t:,} triangles over {v:,} vertices ({size}, "
             f"{normals}).",
             " * Drawn from vertex arrays by display(). */"]
    if v <= MAX_INLINE_VERTICES:
        lines += [_floats(f"object_{index}_positions", mesh.positions),
                  _floats(f"object_{index}_normals", mesh.normals),
                  f"static const GLuint object_{index}_triangles[] = {{"
                  + ", ".join(str(int(i)) for i in mesh.triangles.ravel()) + "};",
                  f"void lab_draw_object_{index}(void)", "{",
                  f"    lab_draw_arrays(object_{index}_positions, object_{index}_normals, "
                  f"object_{index}_triangles, {t});", "}"]
    else:
        lines += [f"/* {v:,} vertices are too many to show here: load them (x, y, z floats",
                  f" * each) and the {t:,} index triples, then call",
                  f" * lab_draw_arrays(positions, normals, triangles, {t}) from lab_draw_mesh. */",
                  f"void lab_draw_object_{index}(void)", "{", f"    lab_draw_mesh({index});", "}"]
    return [*lines, ""]


def draw_arrays_c() -> list[str]:
    """The one helper every file mesh is drawn with."""
    return ["/* Triangles from client-side arrays (OpenGL 1.1 vertex arrays). */",
            "void lab_draw_arrays(const GLfloat *positions, const GLfloat *normals,",
            "                     const GLuint *triangles, GLsizei count)", "{",
            "    glEnableClientState(GL_VERTEX_ARRAY);",
            "    glEnableClientState(GL_NORMAL_ARRAY);",
            "    glVertexPointer(3, GL_FLOAT, 0, positions);",
            "    glNormalPointer(GL_FLOAT, 0, normals);",
            "    glDrawElements(GL_TRIANGLES, 3 * count, GL_UNSIGNED_INT, triangles);",
            "    glDisableClientState(GL_NORMAL_ARRAY);",
            "    glDisableClientState(GL_VERTEX_ARRAY);", "}", ""]


def _floats(name: str, values: np.ndarray) -> str:
    body = ", ".join(f"{float(x)!r}f" for x in values.ravel())
    return f"static const GLfloat {name}[] = {{{body}}};"
