"""A scene as the fixed-function OpenGL code the course teaches.

`fixed_function_c(scene)` writes C in the shape of the course notes' init():
glLightfv, glLightModelfv, glMaterialfv, glShadeModel and glEnable calls that
make OpenGL's own lighting draw the lab's image. What fixed function cannot
express (per-pixel shading, the R.V highlight, abs(N.L), exponents over 128,
switched-off terms) is said in a comment at the place it matters, and the
closest fixed-function setting is used. A test compiles the code with a C
compiler and runs it through Mesa to check it draws what the lab draws.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from app.scene import (
    Frequency,
    Light,
    LightType,
    Projection,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
)
from app.transforms import model_matrix, view_matrix

GL_MAX_EXPONENT = 128.0  # glMaterial GL_SHININESS and glLight GL_SPOT_EXPONENT


def fixed_function_c(scene: Scene) -> str:
    lights = [light for light in scene.active_lights() if light.type is not LightType.AMBIENT]
    out: list[str] = [
        f"/* Lighting Lab: {_comment(scene.title)}",
        " * as fixed-function OpenGL, in the shape of the course's init().",
        " * Call lab_reshape(width, height) when the window's size changes and",
        " * init() once; then, for each object N, glPushMatrix(); lab_object_N();",
        " * draw its triangles with glNormal3f / glVertex3f; glPopMatrix(). */",
        "#include <GL/gl.h>",
        "",
    ]
    out += _notes(scene)
    out += ["void lab_lights(void)", "{"]
    for i, light in enumerate(lights):
        out += _light(i, light)
    for i in range(len(lights), 8):
        out.append(f"    glDisable(GL_LIGHT{i});")
    out += ["}", ""]
    out += _light_model(scene)
    out += _reshape(scene)
    for i, obj in enumerate(scene.objects):
        out += _material(i, obj, scene)
    if any(obj.mesh == "file" for obj in scene.objects):
        from app.mesh_code import draw_arrays_c, vertex_array_c  # meshes from files

        out += draw_arrays_c()
        out += [line for i, obj in enumerate(scene.objects) if obj.mesh == "file"
                for line in vertex_array_c(i, obj)]
    out += _init(scene)
    return "\n".join(out) + "\n"


def _notes(scene: Scene) -> list[str]:
    s = scene.shading
    notes = []
    if s.frequency is Frequency.PHONG:
        notes.append("The lab shades this scene per pixel (Phong shading); fixed function "
                     "lights only vertices, so GL_SMOOTH (Gouraud) is the closest it can do.")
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
    terms = s.terms
    off = [name for name in ("ambient", "diffuse", "specular", "emission")
           if not getattr(terms, name)]
    if off:
        notes.append(f"The {', '.join(off)} term(s) are switched off: their colours are "
                     "written as zero below.")
    if not notes:
        return []
    return ["/* Where this differs from the lab's picture:", *[f" * - {n}" for n in notes],
            " */", ""]


def _light(i: int, light: Light) -> list[str]:
    gl = f"GL_LIGHT{i}"
    name = f"light{i}"
    if light.type is LightType.DIRECTIONAL:
        x, y, z = light.direction
        position = (-x, -y, -z, 0.0)
        kind = "directional: w = 0, the direction towards the light"
    else:
        position = (*light.position, 1.0)
        kind = f"{light.type.value}: w = 1, a position"
    lines = [f"    /* Light {i}, {kind}. */",
             _array(f"{name}_position", position),
             _array(f"{name}_ambient", (*light.ambient_rgb(), 1.0)),
             _array(f"{name}_diffuse", (*light.diffuse_rgb(), 1.0)),
             _array(f"{name}_specular", (*light.specular_rgb(), 1.0)),
             f"    glLightfv({gl}, GL_POSITION, {name}_position);",
             f"    glLightfv({gl}, GL_AMBIENT, {name}_ambient);",
             f"    glLightfv({gl}, GL_DIFFUSE, {name}_diffuse);",
             f"    glLightfv({gl}, GL_SPECULAR, {name}_specular);"]
    if light.type is LightType.SPOT:
        exponent = light.spot_exponent
        if exponent > GL_MAX_EXPONENT:
            lines.append(f"    /* Warn's p = {exponent:g} exceeds OpenGL's limit of 128. */")
            exponent = GL_MAX_EXPONENT
        lines += [_array(f"{name}_spot_direction", light.direction),
                  f"    glLightfv({gl}, GL_SPOT_DIRECTION, {name}_spot_direction);",
                  f"    glLightf({gl}, GL_SPOT_EXPONENT, {_f(exponent)});",
                  f"    glLightf({gl}, GL_SPOT_CUTOFF, {_f(light.spot_cutoff)});"]
    else:
        lines += [f"    glLightf({gl}, GL_SPOT_CUTOFF, 180.0f);",
                  f"    glLightf({gl}, GL_SPOT_EXPONENT, 0.0f);"]
    kc, kl, kq = light.attenuation if light.type is not LightType.DIRECTIONAL else (1.0, 0.0, 0.0)
    lines += [f"    glLightf({gl}, GL_CONSTANT_ATTENUATION, {_f(kc)});",
              f"    glLightf({gl}, GL_LINEAR_ATTENUATION, {_f(kl)});",
              f"    glLightf({gl}, GL_QUADRATIC_ATTENUATION, {_f(kq)});",
              f"    glEnable({gl});", ""]
    return lines


def _light_model(scene: Scene) -> list[str]:
    s = scene.shading
    ia = scene.ambient_intensity() if s.terms.ambient else (0.0, 0.0, 0.0)
    two_side = s.sides is not Sides.ONE
    return ["void lab_light_model(void)", "{",
            "    /* Ia: the global ambient plus the scene's ambient lights. */",
            _array("model_ambient", (*ia, 1.0)),
            "    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);",
            f"    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, {_bool(s.local_viewer)});",
            f"    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, {_bool(two_side)});",
            "}", ""]


def _reshape(scene: Scene) -> list[str]:
    cam = scene.camera
    lines = ["/* The camera's lens: glFrustum / glOrtho for the window's aspect. */",
             "void lab_reshape(int width, int height)", "{",
             "    GLdouble aspect = (GLdouble)width / (GLdouble)height;",
             "    glViewport(0, 0, width, height);",
             "    glMatrixMode(GL_PROJECTION);",
             "    glLoadIdentity();"]
    near, far = _d(cam.near), _d(cam.far)
    if cam.projection is Projection.ORTHOGRAPHIC:
        half = _d(cam.ortho_height / 2.0)
        lines.append(f"    glOrtho(-{half} * aspect, {half} * aspect, -{half}, {half}, "
                     f"{near}, {far});")
    else:
        # gluPerspective(fov_y, aspect, near, far) without GLU: the frustum's
        # half height at the near plane is near * tan(fov_y / 2).
        half = _d(cam.near * math.tan(math.radians(cam.fov_y) / 2.0))
        lines.append(f"    /* vertical field of view {cam.fov_y:g} degrees */")
        lines.append(f"    glFrustum(-{half} * aspect, {half} * aspect, -{half}, {half}, "
                     f"{near}, {far});")
    lines += ["    glMatrixMode(GL_MODELVIEW);", "}", ""]
    return lines


def _material(i: int, obj: SceneObject, scene: Scene) -> list[str]:
    m = obj.material
    mesh = obj.mesh
    t = scene.shading.terms
    zero = (0.0, 0.0, 0.0)
    ka = m.ka if t.ambient else zero
    kd = m.kd if t.diffuse else zero
    ks = m.ks if t.specular else zero
    ke = m.emission if t.emission else zero
    lines = [f"/* Object {i}: a {mesh}; its model transform, then its material. */",
             f"void lab_object_{i}(void)", "{",
             _array("model", model_matrix(obj.transform).T.ravel(), "GLfloat"),
             "    glMultMatrixf(model);  /* column-major, as OpenGL stores matrices */",
             _array("mat_ambient", (*ka, 1.0)), _array("mat_diffuse", (*kd, 1.0)),
             _array("mat_specular", (*ks, 1.0)), _array("mat_emission", (*ke, 1.0))]
    shininess = m.shininess
    if shininess > GL_MAX_EXPONENT:
        lines.append(f"    /* The lab's n = {shininess:g} exceeds OpenGL's limit of 128. */")
        shininess = GL_MAX_EXPONENT
    lines += [_array("mat_shininess", (shininess,)),
              "    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, mat_ambient);",
              "    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, mat_diffuse);",
              "    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_specular);",
              "    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, mat_emission);",
              "    glMaterialfv(GL_FRONT_AND_BACK, GL_SHININESS, mat_shininess);",
              "}", ""]
    return lines


def _init(scene: Scene) -> list[str]:
    shade = "GL_FLAT" if scene.shading.frequency is Frequency.FLAT else "GL_SMOOTH"
    r, g, b = scene.background
    return ["void init(void)", "{",
            f"    glClearColor({_f(r)}, {_f(g)}, {_f(b)}, 0.0f);",
            f"    glShadeModel({shade});",
            "    lab_light_model();",
            "    /* The viewing transform, then the lights: OpenGL transforms GL_POSITION",
            "     * by the modelview matrix current when it is set. */",
            "    glMatrixMode(GL_MODELVIEW);",
            _array("view", view_matrix(scene.camera).T.ravel(), "GLfloat"),
            "    glLoadMatrixf(view);",
            "    lab_lights();",
            "    glEnable(GL_LIGHTING);",
            "    glEnable(GL_DEPTH_TEST);",
            "    /* The lab normalises N after the model transform, as GL_NORMALIZE does. */",
            "    glEnable(GL_NORMALIZE);",
            "}"]


def _array(name: str, values: Iterable[float], ctype: str = "GLfloat") -> str:
    return f"    {ctype} {name}[] = {{{', '.join(_f(v) for v in values)}}};"


def _d(x: float) -> str:
    return repr(float(x))


def _f(x: float) -> str:
    text = repr(float(x))  # shortest round-trip form: no digits lost
    if "e" not in text and "." not in text:
        text += ".0"
    return f"{text}f"


def _bool(x: bool) -> str:
    return "GL_TRUE" if x else "GL_FALSE"


def _comment(text: str) -> str:
    return text.replace("*/", "* /")
