"""Draw a Scene with Mesa's legacy fixed-function pipeline, for the equivalence test.

The lighting here is done by OpenGL itself: glLight*, glLightModel*,
glMaterial*, glShadeModel, and per-vertex normals and positions through the
client-side vertex and normal arrays (glNormalPointer / glVertexPointer feed
the same attributes as glNormal3f / glVertex3f). No shader is involved. The
mapping from the lab's scene is the table "OpenGL's fixed function in these
terms" in docs/lighting-model.md.

moderngl's EGL context is core profile, which has no glLight or glBegin, so
this uses PyOpenGL's own EGL binding for a compatibility-profile context. Both
libraries would fight over the current context in one process, so the
rendering runs in a child process (``python -m tests.fixed_function DIR``):
the parent pickles the jobs into DIR, the child writes one .npy array per job.
OpenGL is imported only in the child, after the environment selects EGL.

Besides a Scene (with, for the negative controls, a MesaChange), a job may be
a C program with light.c's init/reshape/display (Program), gluSphere in
GL_FEEDBACK mode (Feedback: the vertices GLU really emits), or matrices
built by gluLookAt / gluPerspective / glOrtho / glRotate (Matrices).
"""

from __future__ import annotations

import ctypes
import os
import pickle
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.geometry import meshes
from app.model.scene import (
    MAX_LIGHTS,
    FlatNormal,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
)
from app.model.transforms import model_matrix, projection_matrix, view_matrix

# glMaterial's GL_SHININESS and glLight's GL_SPOT_EXPONENT accept [0, 128] only.
MAX_GL_EXPONENT = 128.0

_REPO = Path(__file__).resolve().parents[1]
_JOBS = "jobs.pkl"
_CHILD_TIMEOUT_S = 120.0
# Set in the child before OpenGL is imported: PyOpenGL picks its platform then.
_CHILD_ENV = {"PYOPENGL_PLATFORM": "egl", "EGL_PLATFORM": "surfaceless"}



@dataclass(frozen=True)
class Program:
    """A shared library with light.c's reshape(w, h), init() and display()."""

    library: str


@dataclass(frozen=True)
class Feedback:
    """gluSphere(q, 1.0, slices, stacks) in GL_FEEDBACK mode: what GLU really emits."""

    slices: int
    stacks: int


@dataclass(frozen=True)
class Matrices:
    """Matrices as Mesa computes them: each entry a sequence of calls, each
    (name, arguments) with name one of gluLookAt, gluPerspective, glOrtho,
    glTranslated, glRotated, glScaled, applied to the identity; the result is
    read back with glGetFloatv."""

    calls: tuple[tuple[tuple[str, tuple[float, ...]], ...], ...]


@dataclass(frozen=True)
class MesaChange:
    """A deliberate change on Mesa's side, for the negative controls of what
    no scene field can change in the lab: the comparison must then fail."""

    provoking_first: bool = False  # GL_FIRST_VERTEX_CONVENTION instead of OpenGL's last
    # Normals lit as if transformed by the model matrix itself, not its
    # inverse transpose: Mesa is fed M^T M n, which its (VM)^-T takes to V M n.
    model_normals: bool = False


# (scene, width, height), (scene, width, height, path of a shared library
# compiled from app.teaching.codegen's C, which then sets the GL state instead), or
# (Program, width, height): a whole C program draws.
Job = (tuple[Scene, int, int] | tuple[Scene, int, int, str] | tuple[Program, int, int]
       | tuple[Feedback, int, int] | tuple[Matrices, int, int]
       | tuple[Scene, int, int, MesaChange])


# ---------------------------------------------------------------- the parent's side


def check_supported(scene: Scene) -> None:
    """Raise ValueError unless fixed-function OpenGL computes what the lab does for ``scene``."""
    shading = scene.shading
    if any(any(o.material.transmission) for o in scene.objects):
        raise ValueError("fixed-function materials have no transmission")
    if shading.specular is not SpecularModel.BLINN:
        raise ValueError(f"fixed function computes Blinn's specular only, not {shading.specular}")
    if shading.frequency not in (Frequency.FLAT, Frequency.GOURAUD):
        raise ValueError(f"fixed function lights per vertex only, not {shading.frequency}")
    if shading.sides not in (Sides.ONE, Sides.TWO):
        raise ValueError(f"fixed function has no {shading.sides!r} sides")
    terms = shading.terms
    if not (terms.ambient and terms.diffuse and terms.specular and terms.emission):
        raise ValueError("fixed function cannot switch single terms off")
    lights = _gl_lights(scene)
    if len(lights) > MAX_LIGHTS:
        raise ValueError(f"fixed function has {MAX_LIGHTS} lights, the scene {len(lights)}")
    for light in lights:
        if light.type is not LightType.SPOT:
            continue
        if not 0.0 <= light.spot_exponent <= MAX_GL_EXPONENT:
            raise ValueError(f"GL_SPOT_EXPONENT must be in [0, 128], got {light.spot_exponent}")
        if not 0.0 <= light.spot_cutoff <= 90.0:
            raise ValueError(f"GL_SPOT_CUTOFF must be in [0, 90], got {light.spot_cutoff}")
    for obj in scene.objects:
        if not 0.0 <= obj.material.shininess <= MAX_GL_EXPONENT:
            raise ValueError(f"GL_SHININESS must be in [0, 128], got {obj.material.shininess}")


def render_fixed_function(scene: Scene, width: int, height: int) -> np.ndarray:
    """The scene drawn by fixed-function OpenGL: uint8 (height, width, 3), top row first."""
    return render_fixed_function_many([(scene, width, height)])[0]


def render_fixed_function_many(jobs: Sequence[Job]) -> list[np.ndarray]:
    """Several renders in one child process (one context, one start-up)."""
    for job in jobs:
        if isinstance(job[0], Scene):
            check_supported(job[0])
    with tempfile.TemporaryDirectory(prefix="lightlab-ff-") as tmp:
        folder = Path(tmp)
        with (folder / _JOBS).open("wb") as f:
            pickle.dump(list(jobs), f)
        env = dict(os.environ)
        env.update(_CHILD_ENV)
        env["PYTHONPATH"] = os.pathsep.join(
            [str(_REPO), *filter(None, [os.environ.get("PYTHONPATH")])]
        )
        done = subprocess.run(
            [sys.executable, "-m", "tests.fixed_function", str(folder)],
            cwd=_REPO, env=env, capture_output=True, text=True, timeout=_CHILD_TIMEOUT_S,
            check=False,
        )
        if done.returncode != 0:
            raise RuntimeError(
                f"the fixed-function child failed (exit {done.returncode}):\n{done.stderr}"
            )
        return [np.load(folder / _image_name(i)) for i in range(len(jobs))]


def mesa_matrices(calls: Sequence[Sequence[tuple[str, tuple[float, ...]]]]) -> np.ndarray:
    """`_FixedFunction.matrices`: each call sequence's matrix, computed by Mesa."""
    job = Matrices(tuple(tuple(c) for c in calls))
    return render_fixed_function_many([(job, 0, 0)])[0]


def glu_feedback(counts: Sequence[tuple[int, int]]) -> list[np.ndarray]:
    """`_FixedFunction.feedback` of gluSphere for each (slices, stacks), in one child."""
    return render_fixed_function_many([(Feedback(*c), 0, 0) for c in counts])


def _image_name(i: int) -> str:
    return f"image{i:03d}.npy"


def _gl_lights(scene: Scene) -> list[Light]:
    """The lights that become GL_LIGHTi: enabled and not ambient (those go into Ia)."""
    return [light for light in scene.active_lights() if light.type is not LightType.AMBIENT]


# ---------------------------------------------------------------- the child's side


class _FixedFunction:
    """A compatibility-profile EGL context with no surface, drawing into FBOs."""

    def __init__(self) -> None:
        for key, value in _CHILD_ENV.items():
            if os.environ.get(key) != value:
                raise RuntimeError(f"{key} must be {value!r} before OpenGL is imported")

        from OpenGL import EGL, GL

        self.gl = GL
        display = EGL.eglGetDisplay(EGL.EGL_DEFAULT_DISPLAY)
        major, minor = EGL.EGLint(), EGL.EGLint()
        if not EGL.eglInitialize(display, ctypes.pointer(major), ctypes.pointer(minor)):
            raise RuntimeError("eglInitialize failed")
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise RuntimeError("eglBindAPI(EGL_OPENGL_API) failed")
        # EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which no surfaceless
        # config has; the pbuffer bit matches one (no surface is ever made).
        attributes = (EGL.EGLint * 5)(
            EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT,
            EGL.EGL_SURFACE_TYPE, EGL.EGL_PBUFFER_BIT,
            EGL.EGL_NONE,
        )
        config, count = EGL.EGLConfig(), EGL.EGLint()
        EGL.eglChooseConfig(display, attributes, ctypes.pointer(config), 1, ctypes.pointer(count))
        if count.value < 1:
            raise RuntimeError("no EGL config renders desktop OpenGL")
        context = EGL.eglCreateContext(display, config, EGL.EGL_NO_CONTEXT, None)
        if not context:
            raise RuntimeError("eglCreateContext failed")
        if not EGL.eglMakeCurrent(display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, context):
            raise RuntimeError("eglMakeCurrent failed")
        version = GL.glGetString(GL.GL_VERSION).decode()
        if "Core" in version:  # Mesa names the profile: "4.5 (Compatibility Profile) Mesa"
            raise RuntimeError(f"a core-profile context has no fixed function: {version}")
        self._targets: dict[tuple[int, int], int] = {}

    def _framebuffer(self, width: int, height: int) -> int:
        gl = self.gl
        key = (width, height)
        if key not in self._targets:
            fbo = gl.glGenFramebuffers(1)
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo)
            colour, depth = gl.glGenRenderbuffers(2)
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, colour)
            gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, gl.GL_RGBA8, width, height)
            gl.glFramebufferRenderbuffer(
                gl.GL_FRAMEBUFFER, gl.GL_COLOR_ATTACHMENT0, gl.GL_RENDERBUFFER, colour
            )
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, depth)
            gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, gl.GL_DEPTH_COMPONENT24, width, height)
            gl.glFramebufferRenderbuffer(
                gl.GL_FRAMEBUFFER, gl.GL_DEPTH_ATTACHMENT, gl.GL_RENDERBUFFER, depth
            )
            status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
            if status != gl.GL_FRAMEBUFFER_COMPLETE:
                raise RuntimeError(f"framebuffer incomplete: 0x{status:x}")
            self._targets[key] = int(fbo)
        return self._targets[key]

    def render(self, scene: Scene, width: int, height: int,
               c_library: str | None = None, change: MesaChange | None = None) -> np.ndarray:
        gl = self.gl
        change = change or MesaChange()
        check_supported(scene)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._framebuffer(width, height))
        gl.glViewport(0, 0, width, height)
        gl.glDisable(gl.GL_SCISSOR_TEST)
        gl.glDisable(gl.GL_BLEND)
        gl.glDisable(gl.GL_CULL_FACE)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LESS)
        gl.glDepthMask(gl.GL_TRUE)
        camera = scene.camera
        view = view_matrix(camera)
        flat = scene.shading.frequency is Frequency.FLAT
        # Face-normal flat shading is the textbook's; GL_FLAT lights the
        # provoking vertex with its own normal, so that option needs no change.
        unweld = flat and scene.shading.flat_normal is FlatNormal.FACE
        if c_library:
            # The C code app.teaching.codegen wrote sets every piece of GL state itself.
            return self.render_program(c_library, width, height, scene)
        gl.glClearColor(*scene.background, 1.0)
        gl.glMatrixMode(gl.GL_PROJECTION)
        _load_matrix(gl, projection_matrix(camera, width / height))
        gl.glMatrixMode(gl.GL_MODELVIEW)
        # Lights are set under the viewing transform alone: their positions
        # and spot directions are then world-space values, as in the lab.
        _load_matrix(gl, view)
        self._lights(scene)
        self._light_model(scene)
        gl.glEnable(gl.GL_LIGHTING)
        gl.glEnable(gl.GL_NORMALIZE)  # the lab normalises after the normal matrix
        gl.glShadeModel(gl.GL_FLAT if flat else gl.GL_SMOOTH)
        gl.glClearDepth(1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glDisable(gl.GL_COLOR_MATERIAL)
        # OpenGL's default, stated: a flat triangle takes its last vertex's colour.
        gl.glProvokingVertex(gl.GL_FIRST_VERTEX_CONVENTION if change.provoking_first
                             else gl.GL_LAST_VERTEX_CONVENTION)
        gl.glFrontFace(gl.GL_CCW)
        for obj in scene.objects:
            _load_matrix(gl, view @ model_matrix(obj.transform))
            self._material(obj.material)
            if meshes.is_glu_sphere(obj) and not unweld and not change.model_normals:
                # GLU's own sphere, drawn by Mesa's libGLU: not the lab's copy.
                self._glu_sphere(obj.slices, obj.stacks)
            else:
                self._arrays(self._mesh(obj, unweld, change))
        return self._read(width, height)

    @staticmethod
    def _mesh(obj: SceneObject, unweld: bool, change: MesaChange) -> meshes.MeshData:
        mesh = meshes.object_mesh(obj)
        if unweld:
            mesh = mesh.unwelded()  # each triangle's vertices carry its face normal
        if change.model_normals:
            m = model_matrix(obj.transform)[:3, :3]
            mesh = meshes.MeshData(mesh.positions, mesh.normals @ (m.T @ m).T, mesh.triangles)
        return mesh

    def _arrays(self, mesh: meshes.MeshData) -> None:
        gl = self.gl
        # float32, as the lab uploads them.
        positions = np.ascontiguousarray(mesh.positions, dtype=np.float32)
        normals = np.ascontiguousarray(mesh.normals, dtype=np.float32)
        indices = np.ascontiguousarray(mesh.triangles, dtype=np.uint32)
        gl.glEnableClientState(gl.GL_VERTEX_ARRAY)
        gl.glEnableClientState(gl.GL_NORMAL_ARRAY)
        gl.glVertexPointer(3, gl.GL_FLOAT, 0, positions)
        gl.glNormalPointer(gl.GL_FLOAT, 0, normals)
        gl.glDrawElements(gl.GL_TRIANGLES, indices.size, gl.GL_UNSIGNED_INT, indices)
        gl.glDisableClientState(gl.GL_VERTEX_ARRAY)
        gl.glDisableClientState(gl.GL_NORMAL_ARRAY)

    def _glu_sphere(self, slices: int, stacks: int) -> None:
        """gluSphere(q, 1.0, slices, stacks) as the original GLUT's glutSolidSphere calls it."""
        from OpenGL import GLU

        quadric = GLU.gluNewQuadric()
        GLU.gluQuadricDrawStyle(quadric, GLU.GLU_FILL)
        GLU.gluQuadricNormals(quadric, GLU.GLU_SMOOTH)
        GLU.gluSphere(quadric, 1.0, slices, stacks)
        GLU.gluDeleteQuadric(quadric)

    def render_program(self, library_path: str, width: int, height: int,
                       scene: Scene | None = None) -> np.ndarray:
        """A C program's init(), reshape(w, h) and display() (light.c's shape,
        called in GLUT's order), drawn. Its `lab_draw_mesh(object)`, where it
        has one, draws ``scene``'s object through vertex arrays."""
        gl = self.gl
        library = ctypes.CDLL(library_path)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._framebuffer(width, height))
        self._reset_state()
        callback = None
        if scene is not None and hasattr(library, "lab_draw_mesh"):
            unweld = (scene.shading.frequency is Frequency.FLAT
                      and scene.shading.flat_normal is FlatNormal.FACE)

            def draw_mesh(index: int) -> None:
                self._arrays(self._mesh(scene.objects[index], unweld, MesaChange()))

            callback = ctypes.CFUNCTYPE(None, ctypes.c_int)(draw_mesh)
            pointer = ctypes.c_void_p.in_dll(library, "lab_draw_mesh")
            pointer.value = ctypes.cast(callback, ctypes.c_void_p).value
        library.init()
        library.reshape(width, height)
        library.display()
        del callback  # kept alive until display() has drawn
        return self._read(width, height)

    def feedback(self, job: Feedback) -> np.ndarray:
        """(T, 3, 6): per triangle and vertex, in the order Mesa emits them, the
        object-space position and the normal (through GL_NORMAL_MAP texture
        generation, which feedback reports as s, t, r). Feedback reports the
        vertices' own colours even under GL_FLAT, so which vertex provokes is
        left to the image tests (tests/test_fixed_function.py)."""
        gl = self.gl
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._framebuffer(4, 4))
        self._reset_state()
        gl.glViewport(0, 0, 4, 4)
        gl.glMatrixMode(gl.GL_PROJECTION)
        gl.glLoadIdentity()
        # Window coordinates (x + 2, y + 2, (z + 2) / 4): nothing of the unit sphere is clipped.
        gl.glOrtho(-2.0, 2.0, -2.0, 2.0, 2.0, -2.0)
        gl.glMatrixMode(gl.GL_MODELVIEW)
        gl.glLoadIdentity()
        texture = gl.glGenTextures(1)
        gl.glBindTexture(gl.GL_TEXTURE_2D, texture)
        gl.glTexImage2D(gl.GL_TEXTURE_2D, 0, gl.GL_RGBA, 1, 1, 0, gl.GL_RGBA,
                        gl.GL_UNSIGNED_BYTE, b"\xff" * 4)
        gl.glEnable(gl.GL_TEXTURE_2D)  # feedback reports texture coordinates only then
        for coordinate, switch in ((gl.GL_S, gl.GL_TEXTURE_GEN_S), (gl.GL_T, gl.GL_TEXTURE_GEN_T),
                                   (gl.GL_R, gl.GL_TEXTURE_GEN_R)):
            gl.glTexGeni(coordinate, gl.GL_TEXTURE_GEN_MODE, gl.GL_NORMAL_MAP)
            gl.glEnable(switch)
        gl.glFeedbackBuffer(1 << 24, gl.GL_4D_COLOR_TEXTURE)
        gl.glRenderMode(gl.GL_FEEDBACK)
        self._glu_sphere(job.slices, job.stacks)
        items = gl.glRenderMode(gl.GL_RENDER)
        for switch in (gl.GL_TEXTURE_GEN_S, gl.GL_TEXTURE_GEN_T, gl.GL_TEXTURE_GEN_R,
                       gl.GL_TEXTURE_2D):
            gl.glDisable(switch)
        gl.glDeleteTextures([texture])
        out = np.zeros((len(items), 3, 6))
        for k, item in enumerate(items):
            token, *vertices = item
            if token != gl.GL_POLYGON_TOKEN or len(vertices) != 3:
                raise RuntimeError(f"feedback item {k}: expected a triangle, got {item!r}")
            for v, vertex in enumerate(vertices):
                x, y, z = (float(c) for c in vertex.vertex[:3])
                out[k, v, :3] = (x - 2.0, y - 2.0, 4.0 * z - 2.0)
                out[k, v, 3:] = [float(c) for c in vertex.texture[:3]]
        return out

    def matrices(self, job: Matrices) -> np.ndarray:
        """(N, 4, 4) float32 matrices for column vectors (numpy order)."""
        from OpenGL import GLU

        gl = self.gl
        functions = {"gluLookAt": GLU.gluLookAt, "gluPerspective": GLU.gluPerspective,
                     "glOrtho": gl.glOrtho, "glTranslated": gl.glTranslated,
                     "glRotated": gl.glRotated, "glScaled": gl.glScaled}
        gl.glMatrixMode(gl.GL_MODELVIEW)
        out = np.zeros((len(job.calls), 4, 4), dtype=np.float32)
        for k, calls in enumerate(job.calls):
            gl.glLoadIdentity()
            for name, arguments in calls:
                functions[name](*arguments)
            # glGetFloatv is column-major: its transpose is the numpy matrix.
            out[k] = np.asarray(gl.glGetFloatv(gl.GL_MODELVIEW_MATRIX),
                                dtype=np.float32).reshape(4, 4).T
        gl.glLoadIdentity()
        return out

    def _reset_state(self) -> None:
        """OpenGL's initial state for what a program may rely on (one context serves all jobs)."""
        gl = self.gl
        gl.glDisable(gl.GL_LIGHTING)
        for i in range(MAX_LIGHTS):
            gl.glDisable(gl.GL_LIGHT0 + i)
        gl.glDisable(gl.GL_NORMALIZE)
        gl.glDisable(gl.GL_DEPTH_TEST)
        gl.glDisable(gl.GL_CULL_FACE)
        gl.glDisable(gl.GL_BLEND)
        gl.glDisable(gl.GL_SCISSOR_TEST)
        gl.glDisable(gl.GL_COLOR_MATERIAL)
        gl.glProvokingVertex(gl.GL_LAST_VERTEX_CONVENTION)
        gl.glFrontFace(gl.GL_CCW)
        gl.glClearDepth(1.0)
        gl.glDepthFunc(gl.GL_LESS)
        gl.glDepthMask(gl.GL_TRUE)
        gl.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (0.2, 0.2, 0.2, 1.0))
        gl.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, 0)
        gl.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, 0)
        face = gl.GL_FRONT_AND_BACK
        gl.glMaterialfv(face, gl.GL_AMBIENT, (0.2, 0.2, 0.2, 1.0))
        gl.glMaterialfv(face, gl.GL_DIFFUSE, (0.8, 0.8, 0.8, 1.0))
        gl.glMaterialfv(face, gl.GL_SPECULAR, (0.0, 0.0, 0.0, 1.0))
        gl.glMaterialfv(face, gl.GL_EMISSION, (0.0, 0.0, 0.0, 1.0))
        gl.glMaterialf(face, gl.GL_SHININESS, 0.0)
        # GL_LIGHT0's defaults (glLight's manual page): the others are disabled.
        gl.glMatrixMode(gl.GL_MODELVIEW)
        gl.glLoadIdentity()
        gl.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0.0, 0.0, 1.0, 0.0))
        gl.glLightfv(gl.GL_LIGHT0, gl.GL_AMBIENT, (0.0, 0.0, 0.0, 1.0))
        gl.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, (1.0, 1.0, 1.0, 1.0))
        gl.glLightfv(gl.GL_LIGHT0, gl.GL_SPECULAR, (1.0, 1.0, 1.0, 1.0))
        gl.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 180.0)
        gl.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_EXPONENT, 0.0)
        gl.glLightf(gl.GL_LIGHT0, gl.GL_CONSTANT_ATTENUATION, 1.0)
        gl.glLightf(gl.GL_LIGHT0, gl.GL_LINEAR_ATTENUATION, 0.0)
        gl.glLightf(gl.GL_LIGHT0, gl.GL_QUADRATIC_ATTENUATION, 0.0)
        gl.glShadeModel(gl.GL_SMOOTH)

    def _read(self, width: int, height: int) -> np.ndarray:
        gl = self.gl
        gl.glFinish()
        error = gl.glGetError()
        if error != gl.GL_NO_ERROR:
            raise RuntimeError(f"GL error 0x{error:x}")
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
        raw = gl.glReadPixels(0, 0, width, height, gl.GL_RGB, gl.GL_UNSIGNED_BYTE)
        image = np.frombuffer(raw, dtype=np.uint8).reshape(height, width, 3)
        return image[::-1].copy()  # GL's rows run bottom to top; images top to bottom

    def _lights(self, scene: Scene) -> None:
        gl = self.gl
        lights = _gl_lights(scene)
        for i in range(MAX_LIGHTS):
            gl.glDisable(gl.GL_LIGHT0 + i)
        for i, light in enumerate(lights):
            gl_light = gl.GL_LIGHT0 + i
            if light.type is LightType.DIRECTIONAL:
                x, y, z = light.direction
                gl.glLightfv(gl_light, gl.GL_POSITION, (-x, -y, -z, 0.0))
                gl.glLightf(gl_light, gl.GL_SPOT_CUTOFF, 180.0)
            else:
                gl.glLightfv(gl_light, gl.GL_POSITION, (*light.position, 1.0))
                if light.type is LightType.SPOT:
                    gl.glLightfv(gl_light, gl.GL_SPOT_DIRECTION, light.direction)
                    gl.glLightf(gl_light, gl.GL_SPOT_EXPONENT, light.spot_exponent)
                    gl.glLightf(gl_light, gl.GL_SPOT_CUTOFF, light.spot_cutoff)
                else:
                    gl.glLightf(gl_light, gl.GL_SPOT_CUTOFF, 180.0)
                    gl.glLightf(gl_light, gl.GL_SPOT_EXPONENT, 0.0)
            gl.glLightfv(gl_light, gl.GL_AMBIENT, (*light.ambient_rgb(), 1.0))
            gl.glLightfv(gl_light, gl.GL_DIFFUSE, (*light.diffuse_rgb(), 1.0))
            gl.glLightfv(gl_light, gl.GL_SPECULAR, (*light.specular_rgb(), 1.0))
            kc, kl, kq = light.attenuation
            if light.type is LightType.DIRECTIONAL:
                kc, kl, kq = 1.0, 0.0, 0.0  # unused by GL for w = 0; stated anyway
            gl.glLightf(gl_light, gl.GL_CONSTANT_ATTENUATION, kc)
            gl.glLightf(gl_light, gl.GL_LINEAR_ATTENUATION, kl)
            gl.glLightf(gl_light, gl.GL_QUADRATIC_ATTENUATION, kq)
            gl.glEnable(gl_light)

    def _light_model(self, scene: Scene) -> None:
        gl = self.gl
        shading = scene.shading
        gl.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (*scene.ambient_intensity(), 1.0))
        gl.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, int(shading.local_viewer))
        gl.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, int(shading.sides is Sides.TWO))
        gl.glLightModeli(gl.GL_LIGHT_MODEL_COLOR_CONTROL, gl.GL_SINGLE_COLOR)

    def _material(self, material: Material) -> None:
        gl = self.gl
        face = gl.GL_FRONT_AND_BACK
        gl.glMaterialfv(face, gl.GL_AMBIENT, (*material.ka, 1.0))
        gl.glMaterialfv(face, gl.GL_DIFFUSE, (*material.kd, 1.0))
        gl.glMaterialfv(face, gl.GL_SPECULAR, (*material.ks, 1.0))
        gl.glMaterialfv(face, gl.GL_EMISSION, (*material.emission, 1.0))
        gl.glMaterialf(face, gl.GL_SHININESS, material.shininess)


def _load_matrix(gl: Any, matrix: np.ndarray) -> None:
    # glLoadMatrix reads column-major: the transpose of a numpy matrix, in C order.
    gl.glLoadMatrixd(np.ascontiguousarray(np.asarray(matrix, dtype=np.float64).T))


def _child_main(folder: Path) -> None:
    with (folder / _JOBS).open("rb") as f:
        jobs: list[Job] = pickle.load(f)
    gl = _FixedFunction()
    # The jobs' Program and Feedback unpickle as tests.fixed_function's, not __main__'s.
    from tests import fixed_function as this

    for i, job in enumerate(jobs):
        if isinstance(job[0], this.Matrices):
            image = gl.matrices(job[0])
        elif isinstance(job[0], this.Feedback):
            image = gl.feedback(job[0])
        elif isinstance(job[0], this.Program):
            image = gl.render_program(job[0].library, job[1], job[2])
        else:
            extra = job[3] if len(job) == 4 else None
            library = extra if isinstance(extra, str) else None
            change = extra if isinstance(extra, this.MesaChange) else None
            image = gl.render(job[0], job[1], job[2], library, change)  # type: ignore[arg-type]
        np.save(folder / _image_name(i), image)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m tests.fixed_function JOB_FOLDER")
    _child_main(Path(sys.argv[1]))
