"""A scene as the fixed-function OpenGL program the course teaches.

`fixed_function_c(scene)` writes C in the shape of the OpenGL Programming
Guide's light.c, the course's first lighting program: init() sets what
differs from OpenGL's defaults (glMaterialfv, glLightfv, glLightModel*,
glShadeModel, glEnable), display() clears and draws, reshape(w, h) sets the
viewport and the lens. For presets/course-init.toml that is light.c itself:
glutSolidSphere(1.0, 20, 16) under glOrtho(-1.5, 1.5, -1.5 h/w, 1.5 h/w, ...).

What fixed function cannot express (per-pixel shading, the R.V highlight,
abs(N.L), exponents over 128, switched-off terms, transmission) is said in a
comment at the top, and the closest fixed-function setting is used. A mesh
other than GLU's sphere is drawn by `lab_draw_mesh(object)`, which the
program supplies (its triangles through glNormal3f / glVertex3f). The tests
compile the code and run it through Mesa to check it draws the lab's image
(tests/test_codegen.py).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from app.geometry.meshes import is_glu_sphere
from app.model.scene import (
    Camera,
    FlatNormal,
    Frequency,
    Light,
    LightType,
    Material,
    OrthoFit,
    Projection,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
    Transform,
)
from app.model.transforms import view_matrix

GL_MAX_EXPONENT = 128.0  # glMaterial GL_SHININESS and glLight GL_SPOT_EXPONENT
_DEFAULT_MATERIAL = Material()
_BLACK = (0.0, 0.0, 0.0)
_WHITE = (1.0, 1.0, 1.0)
_MATERIAL_FIELD = {"ambient": "ka", "diffuse": "kd", "specular": "ks", "emission": "emission"}


def fixed_function_c(scene: Scene) -> str:
    lights = [light for light in scene.active_lights() if light.type is not LightType.AMBIENT]
    glu = any(is_glu_sphere(o) for o in scene.objects)
    own_meshes = any(_drawn_by_program(o, scene) for o in scene.objects)
    out: list[str] = [
        f"/* Lighting Lab: {_comment(scene.title)}",
        " * as fixed-function OpenGL, in the shape of the course's light.c: call",
        " * init() once, reshape(w, h) when the window's size changes, display() to draw.",
        " * Everything init() does not set is OpenGL's default. */",
        "#include <GL/gl.h>",
        "#include <GL/glu.h>",
    ]
    if glu:
        out.append("#include <GL/glut.h>  /* glutSolidSphere: the original GLUT's is gluSphere */")
    out.append("")
    out += _notes(scene)
    if own_meshes:
        out += ["/* Draws object N's triangles, each vertex's glNormal3f before its glVertex3f",
                " * (the lab's mesh of that object): the program supplies it. */",
                "void (*lab_draw_mesh)(int object);", ""]
    single = len(scene.objects) == 1
    for i, obj in enumerate(scene.objects):
        if not single:
            out += _object_function(i, obj, scene)
    if any(obj.mesh == "file" for obj in scene.objects):
        from app.teaching.mesh_code import draw_arrays_c, vertex_array_c  # meshes from files

        out += draw_arrays_c()
        out += [line for i, obj in enumerate(scene.objects) if obj.mesh == "file"
                for line in vertex_array_c(i, obj)]
    out += _init(scene, lights, single)
    out += _display(scene)
    out += _reshape(scene.camera, _folded_depth(scene))
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- what cannot be said


def _notes(scene: Scene) -> list[str]:
    s = scene.shading
    notes = []
    if s.frequency is Frequency.PHONG:
        notes.append("The lab shades this scene per pixel (Phong shading); fixed function "
                     "lights only vertices, so GL_SMOOTH (Gouraud) is the closest it can do.")
    if s.frequency is Frequency.FLAT and s.flat_normal is FlatNormal.FACE:
        notes.append("The lab lights each flat triangle with its face normal (the textbook's "
                     "flat shading). GL_FLAT lights the triangle's last vertex with that "
                     "vertex's own normal, so each triangle's three vertices must carry the "
                     "face normal (lab_draw_mesh gives them so).")
    if s.specular is SpecularModel.PHONG:
        notes.append("The lab uses the course's (R.V)^n highlight; fixed function always "
                     "uses Blinn's (N.H)^n, which is wider for the same n.")
    if s.sides is Sides.ABS:
        notes.append("The lab lights both sides with abs(N.L); OpenGL's nearest is "
                     "GL_LIGHT_MODEL_TWO_SIDE, which flips the normal of back faces only.")
    if any(any(o.material.transmission) for o in scene.objects):
        notes.append("Some objects transmit light; OpenGL materials cannot say so. The lab "
                     "draws them last, far to near, each with glBlendColor(t) and "
                     "glBlendFunc(GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_COLOR).")
    off = [name for name in ("ambient", "diffuse", "specular", "emission")
           if not getattr(s.terms, name)]
    if off:
        notes.append(f"The {', '.join(off)} term(s) are switched off: their colours are "
                     "written as zero below.")
    if not notes:
        return []
    return ["/* Where this differs from the lab's picture:", *[f" * - {n}" for n in notes],
            " */", ""]


# ---------------------------------------------------------------- init()


def _init(scene: Scene, lights: Sequence[Light], single: bool) -> list[str]:
    s = scene.shading
    arrays: list[str] = []
    calls: list[str] = []
    if single:
        face = "GL_FRONT_AND_BACK" if s.sides is not Sides.ONE else "GL_FRONT"
        _material(scene, scene.objects[0].material, face, arrays, calls)
    view = None if _folded_depth(scene) is not None else scene.camera
    for i, light in enumerate(lights):
        _light(i, light, arrays, calls)
    r, g, b = scene.background
    body = [*arrays, ""] if arrays else []
    body += [f"   glClearColor ({_f(r)}, {_f(g)}, {_f(b)}, 0.0);",
             f"   glShadeModel ({'GL_FLAT' if s.frequency is Frequency.FLAT else 'GL_SMOOTH'});",
             ""]
    body += _light_model(scene)
    materials = [c for c in calls if c.startswith("   glMaterial")]
    light_calls = [c for c in calls if not c.startswith("   glMaterial")]
    body += materials
    if view is not None and light_calls:
        body += ["   /* GL_POSITION and GL_SPOT_DIRECTION are taken through the modelview",
                 "    * matrix current when they are set: the viewing transform. */",
                 "   glMatrixMode (GL_MODELVIEW);",
                 "   glLoadIdentity ();",
                 f"   {_look_at(view)}"]
    body += light_calls
    body += ["", "   glEnable(GL_LIGHTING);"]
    body += [f"   glEnable(GL_LIGHT{i});" for i in range(len(lights))]
    body.append("   glEnable(GL_DEPTH_TEST);")
    if any(o.transform.scale != (1.0, 1.0, 1.0) for o in scene.objects):
        body.append("   glEnable(GL_NORMALIZE);  /* scaled normals, made unit again as the lab "
                    "does */")
    return ["/*  Initialize material property, light source, lighting model,",
            " *  and depth buffer.", " */", "void init(void)", "{", *body, "}", ""]


def _material(scene: Scene, m: Material, face: str, arrays: list[str],
              calls: list[str], defaults: Material | None = _DEFAULT_MATERIAL) -> None:
    """glMaterialfv for what differs from ``defaults`` (None: every value)."""
    t = scene.shading.terms
    values = {
        "GL_AMBIENT": (m.ka if t.ambient else _BLACK, "ambient"),
        "GL_DIFFUSE": (m.kd if t.diffuse else _BLACK, "diffuse"),
        "GL_SPECULAR": (m.ks if t.specular else _BLACK, "specular"),
        "GL_EMISSION": (m.emission if t.emission else _BLACK, "emission"),
    }
    prefix = "mat"
    for gl, (value, name) in values.items():
        default = None if defaults is None else getattr(defaults, _MATERIAL_FIELD[name])
        if value != default:
            arrays.append(_array(f"{prefix}_{name}", (*value, 1.0)))
            calls.append(f"   glMaterialfv({face}, {gl}, {prefix}_{name});")
    shininess = m.shininess
    if shininess > GL_MAX_EXPONENT:
        arrays.append(f"   /* The lab's n = {shininess:g} exceeds OpenGL's limit of 128. */")
        shininess = GL_MAX_EXPONENT
    if defaults is None or shininess != defaults.shininess:
        arrays.append(_array(f"{prefix}_shininess", (shininess,)))
        calls.append(f"   glMaterialfv({face}, GL_SHININESS, {prefix}_shininess);")


def _light(i: int, light: Light, arrays: list[str], calls: list[str]) -> None:
    gl = f"GL_LIGHT{i}"
    name = "light" if i == 0 else f"light{i}"
    if light.type is LightType.DIRECTIONAL:
        x, y, z = light.direction
        position = (-x, -y, -z, 0.0)  # w = 0: the direction towards the light
    else:
        position = (*light.position, 1.0)  # w = 1: a position
    arrays.append(_array(f"{name}_position", position))
    calls.append(f"   glLightfv({gl}, GL_POSITION, {name}_position);")
    # GL_LIGHT0 is white by default, the others black.
    default = _WHITE if i == 0 else _BLACK
    for gl_name, value, fallback in (("GL_AMBIENT", light.ambient_rgb(), _BLACK),
                                     ("GL_DIFFUSE", light.diffuse_rgb(), default),
                                     ("GL_SPECULAR", light.specular_rgb(), default)):
        if value != fallback:
            array = f"{name}_{gl_name[3:].lower()}"
            arrays.append(_array(array, (*value, 1.0)))
            calls.append(f"   glLightfv({gl}, {gl_name}, {array});")
    if light.type is LightType.SPOT:
        exponent = light.spot_exponent
        if exponent > GL_MAX_EXPONENT:
            arrays.append(f"   /* Warn's p = {exponent:g} exceeds OpenGL's limit of 128. */")
            exponent = GL_MAX_EXPONENT
        arrays.append(_array(f"{name}_spot_direction", light.direction))
        calls += [f"   glLightfv({gl}, GL_SPOT_DIRECTION, {name}_spot_direction);",
                  f"   glLightf({gl}, GL_SPOT_EXPONENT, {_f(exponent)});",
                  f"   glLightf({gl}, GL_SPOT_CUTOFF, {_f(light.spot_cutoff)});"]
    if light.type is not LightType.DIRECTIONAL:
        for term, k, k_default in zip(
                ("GL_CONSTANT_ATTENUATION", "GL_LINEAR_ATTENUATION", "GL_QUADRATIC_ATTENUATION"),
                light.attenuation, (1.0, 0.0, 0.0), strict=True):
            if k != k_default:
                calls.append(f"   glLightf({gl}, {term}, {_f(k)});")


def _light_model(scene: Scene) -> list[str]:
    s = scene.shading
    ia = scene.ambient_intensity() if s.terms.ambient else _BLACK
    lines = []
    if ia != (0.2, 0.2, 0.2):
        lines += ["   /* Ia: the global ambient plus the scene's ambient lights. */",
                  _array("model_ambient", (*ia, 1.0)),
                  "   glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);"]
    if s.local_viewer:
        lines.append("   glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);")
    if s.sides is not Sides.ONE:
        lines.append("   glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);")
    return lines


# ---------------------------------------------------------------- display()


def _drawn_by_program(obj: SceneObject, scene: Scene) -> bool:
    """Not GLU's sphere as glutSolidSphere draws it: the program supplies the triangles."""
    face_flat = (scene.shading.frequency is Frequency.FLAT
                 and scene.shading.flat_normal is FlatNormal.FACE)
    return not is_glu_sphere(obj) or face_flat


def _draw(i: int, obj: SceneObject, scene: Scene) -> str:
    if obj.mesh == "file":
        return f"lab_draw_object_{i}();  /* from vertex arrays (app.teaching.mesh_code) */"
    if _drawn_by_program(obj, scene):
        return f"lab_draw_mesh({i});  /* a {obj.mesh} */"
    return f"glutSolidSphere (1.0, {obj.slices}, {obj.stacks});"


def _transform_calls(t: Transform) -> list[str]:
    """p' = T Rz Ry Rx S p: each call multiplies the modelview on the right."""
    rx, ry, rz = t.rotation
    calls = []
    if t.position != (0.0, 0.0, 0.0):
        calls.append(f"glTranslatef({', '.join(_f(v) for v in t.position)});")
    for angle, axis in ((rz, "0.0f, 0.0f, 1.0f"), (ry, "0.0f, 1.0f, 0.0f"),
                        (rx, "1.0f, 0.0f, 0.0f")):
        if angle:
            calls.append(f"glRotatef({_f(angle)}, {axis});")
    if t.scale != (1.0, 1.0, 1.0):
        calls.append(f"glScalef({', '.join(_f(v) for v in t.scale)});")
    return calls


def _object_function(i: int, obj: SceneObject, scene: Scene) -> list[str]:
    face = "GL_FRONT_AND_BACK" if scene.shading.sides is not Sides.ONE else "GL_FRONT"
    arrays: list[str] = []
    calls: list[str] = []
    # Every material value is stated: the previous object's are still current.
    _material(scene, obj.material, face, arrays, calls, defaults=None)
    body = [*arrays, *calls, *[f"   {c}" for c in _transform_calls(obj.transform)]]
    return [f"/* Object {i}: a {obj.mesh}; its material, then its model transform. */",
            f"void lab_object_{i}(void)", "{", *body, "}", ""]


def _display(scene: Scene) -> list[str]:
    lines = ["void display(void)", "{",
             "   glClear (GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);"]
    if _folded_depth(scene) is None:
        lines += ["   glMatrixMode (GL_MODELVIEW);", "   glLoadIdentity ();",
                  f"   {_look_at(scene.camera)}"]
    single = len(scene.objects) == 1
    for i, obj in enumerate(scene.objects):
        transform = _transform_calls(obj.transform)
        if single and not transform:
            lines.append(f"   {_draw(i, obj, scene)}")
            continue
        lines.append("   glPushMatrix ();")
        if single:
            lines += [f"   {c}" for c in transform]
        else:
            lines.append(f"   lab_object_{i}();")
        lines += [f"   {_draw(i, obj, scene)}", "   glPopMatrix ();"]
    lines += ["   glFlush ();", "}", ""]
    return lines


# ---------------------------------------------------------------- reshape()


def _folded_depth(scene: Scene) -> float | None:
    """For an orthographic camera looking down -z from the z axis (light.c's):
    the shift that moves its eye into glOrtho's near and far, leaving the
    modelview the identity as light.c does. None: the camera needs gluLookAt."""
    cam = scene.camera
    if cam.projection is not Projection.ORTHOGRAPHIC or scene.shading.local_viewer:
        return None
    view = view_matrix(cam)
    if not ((view[:3, :3] == np.eye(3)).all() and view[0, 3] == view[1, 3] == 0.0):
        return None
    return float(view[2, 3])


def _reshape(cam: Camera, shift: float | None) -> list[str]:
    near, far = cam.near, cam.far
    if shift is not None:
        # -z_eye in [near, far] with z_eye = z + shift: -z in [near + shift, far + shift].
        near, far = near + shift, far + shift
    n, f = _d(near), _d(far)
    lines = ["void reshape (int w, int h)", "{",
             "   glViewport (0, 0, (GLsizei) w, (GLsizei) h);",
             "   glMatrixMode (GL_PROJECTION);",
             "   glLoadIdentity();"]
    if cam.projection is Projection.PERSPECTIVE:
        lines.append(f"   gluPerspective({_d(cam.fov_y)}, (GLdouble) w / (GLdouble) h, {n}, {f});")
    elif cam.ortho_fit is OrthoFit.SMALLER:
        half = _d(cam.ortho_height / 2.0)
        lines += ["   if (w <= h)",
                  f"      glOrtho (-{half}, {half}, -{half}*(GLfloat)h/(GLfloat)w,",
                  f"         {half}*(GLfloat)h/(GLfloat)w, {n}, {f});",
                  "   else",
                  f"      glOrtho (-{half}*(GLfloat)w/(GLfloat)h,",
                  f"         {half}*(GLfloat)w/(GLfloat)h, -{half}, {half}, {n}, {f});"]
    else:
        half = _d(cam.ortho_height / 2.0)
        lines += [f"   glOrtho (-{half}*(GLfloat)w/(GLfloat)h, {half}*(GLfloat)w/(GLfloat)h,",
                  f"      -{half}, {half}, {n}, {f});"]
    lines += ["   glMatrixMode(GL_MODELVIEW);", "   glLoadIdentity();", "}"]
    return lines


def _look_at(cam: Camera) -> str:
    values = ", ".join(_d(v) for v in (*cam.eye, *cam.target, *cam.up))
    return f"gluLookAt ({values});"


# ---------------------------------------------------------------- literals


def _array(name: str, values: Iterable[float], ctype: str = "GLfloat") -> str:
    return f"   {ctype} {name}[] = {{ {', '.join(_f(v) for v in values)} }};"


def _d(x: float) -> str:
    return repr(float(x))  # the shortest form that reads back the same double


def _f(x: float) -> str:
    """A literal as light.c writes them (1.0, 50.0), no digit of the value lost."""
    text = repr(float(x))
    if "e" not in text and "." not in text and "n" not in text:
        text += ".0"
    return text


def _comment(text: str) -> str:
    return text.replace("*/", "* /")
