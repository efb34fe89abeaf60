"""The one place that knows GL: draws a Scene into a framebuffer.

The CLI, the tests, the benchmark and the GUI all draw through
`Renderer.draw(scene, framebuffer)`, so a screenshot is the very image that
`lightlab render` writes.

By default each scene is drawn with a program specialised to its Variant.
`Renderer(ctx, specialise=False)` draws every scene with the all-features
baseline instead (one program per shading frequency, options read from
uniforms): the benchmark's comparison, and a fallback where compiling a
program per scene is not wanted.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import moderngl
import numpy as np

from app.arrays import unit3
from app.geometry import meshes
from app.model.colourmaps import COOLWARM
from app.model.scene import (
    Camera,
    FlatNormal,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Transform,
    Vec3,
)
from app.model.transforms import (
    model_matrix,
    normal_matrix,
    projection_matrix,
    view_direction,
    view_matrix,
)
from app.model.transmission import drawing_order, is_transmissive
from app.model.variants import Output, Variant, variant_for
from app.render.blending import GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_COLOR, set_blend_color
from app.render.programs import CompiledProgram, ProgramCache
from app.render.targets import Offscreen, PixelType
from app.render.uniforms import UniformWriter

# meshes.mesh_key(obj) and whether the mesh is unwelded for face-normal flat shading.
_MeshKey = tuple[str, int, int, int, bool]
# Hands the renderer the mesh to draw for an object instead of the generated
# one: (the object, whether face-normal flat shading will draw it) -> its mesh,
# welded (the renderer unwelds it for flat). app.measure.check draws broken
# meshes through it.
MeshSource = Callable[[SceneObject, bool], meshes.MeshData]

# The caches are bounded, so a long session holds what it uses now and not
# everything it ever drew (the soak in app/measure/soak.py checks the memory):
# meshes by count, least recently used out (a scene has at most 64 objects,
# a session rarely more than a handful of mesh kinds and resolutions), and
# offscreen targets by count and by bytes: a 3840x2160 screenshot's target
# (66 MB with its depth buffer) is released right after its read instead of
# being pinned for the rest of the session.
MAX_MESHES = 32
MAX_TARGETS = 4
MAX_TARGET_BYTES = 48 << 20


@dataclass(frozen=True)
class TermView:
    """One of the GUI's term views (docs/instruments.md): N·L, R·V or N·H of
    `light` in false colour, or the lit image with the clipped pixels painted
    `marker`. Always per pixel, at each pixel's own point, as
    app.teaching.termviews.dot_images computes them."""

    output: Output
    light: Light | None = None  # directional, point or spot (not for OVEREXPOSURE)
    marker: Vec3 = (1.0, 0.0, 1.0)


@dataclass(frozen=True)
class DrawStats:
    variant: Variant  # the program drawn with: the scene's, or the baseline
    triangles: int
    compile_seconds: float


@dataclass
class _GpuMesh:
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer | None
    triangles: int
    # A mesh_source's data, held while cached: its id() is in the cache key.
    source: meshes.MeshData | None = None


class Renderer:
    def __init__(self, ctx: moderngl.Context, *, specialise: bool = True,
                 mesh_source: MeshSource | None = None) -> None:
        self.ctx = ctx
        self.specialise = specialise
        self.mesh_source = mesh_source
        self.programs = ProgramCache(ctx, on_release=self._forget_vaos)
        self._meshes: dict[_MeshKey, _GpuMesh] = {}
        self._vaos: dict[tuple[int, _MeshKey], moderngl.VertexArray] = {}
        self._targets: dict[tuple[int, int, PixelType, int], Offscreen] = {}

    # ------------------------------------------------------------ drawing

    def draw(self, scene: Scene, framebuffer: moderngl.Framebuffer, *,
             clamp: bool = True, term: TermView | None = None) -> DrawStats:
        ctx = self.ctx
        # What the scene uses decides the uniforms either way; the program is
        # built for it, or is the baseline that reads it from uniforms.
        used = variant_for(scene, clamp=clamp)
        if term is not None and term.output is Output.OVEREXPOSURE:
            # Where the scene's own sums clipped: per vertex for flat and Gouraud.
            used = replace(used, output=term.output)
        elif term is not None and term.output is not Output.TOTAL:
            # A dot-product view is evaluated at each pixel's own point,
            # whatever the scene's frequency (the face normal for flat), and
            # R·V / N·H need the scene's own viewer even where no specular
            # term would use it.
            used = replace(used, frequency=Frequency.PHONG, output=term.output,
                           local_viewer=scene.shading.local_viewer)
        variant = used if self.specialise else replace(Variant.baseline(used.frequency),
                                                       output=used.output)
        compiled = self.programs.get(variant)
        prog = compiled.uniforms
        framebuffer.use()
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.scissor = None
        # OpenGL's default, stated because flat shading depends on it: the
        # triangle takes the colour of its last vertex.
        ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
        framebuffer.clear(*scene.background, 1.0, depth=1.0)

        width, height = framebuffer.size
        prog.write_matrix("u_view_proj", _view_proj(scene.camera, width / height))
        if variant.all_features:
            write_options(prog, used)
        if used.local_viewer:
            prog.write("u_eye", scene.camera.eye)
        else:
            prog.write("u_view_dir", _view_direction(scene.camera))
        lights = _LightUniforms(used, scene.active_lights())
        lights.upload_geometry(prog)
        if term is not None and used.output is not Output.TOTAL:
            _upload_term_view(prog, term, scene)
        ia = scene.ambient_intensity() if used.term_ambient else None

        triangles = 0
        # Flat shading with the face normal draws each triangle's own three
        # vertices carrying it; with the vertex normal (GL_FLAT) the mesh as it
        # is, its last vertex's colour held over the triangle.
        flat = (variant.frequency is Frequency.FLAT
                and scene.shading.flat_normal is FlatNormal.FACE)
        for index in drawing_order(scene):
            obj = scene.objects[index]
            _upload_object(prog, obj, used, lights, ia)
            vao, count = self._vao(compiled, obj, flat)
            if is_transmissive(obj.material):
                _draw_transmissive(ctx, framebuffer, vao, obj.material.transmission)
            else:
                vao.render(moderngl.TRIANGLES)
            triangles += count
        return DrawStats(variant, triangles, compiled.compile_seconds)

    def render_image(self, scene: Scene, width: int, height: int, *,
                     dtype: PixelType = "u8", samples: int = 0,
                     clamp: bool = True, term: TermView | None = None) -> np.ndarray:
        """Draw offscreen and read back (height, width, 3), top row first:
        uint8 for "u8", float32 (unclamped if clamp=False) for "f32"."""
        target = self.offscreen(width, height, dtype, samples)
        self.draw(scene, target.framebuffer, clamp=clamp, term=term)
        pixels = target.read()
        self._trim_targets()
        return pixels

    def reload_shaders(self) -> str | None:
        """Re-read the shader files and recompile the programs in use (the
        GUI's F5): None when every one compiled and now draws, else the
        compiler's log by file and line, with the last good programs kept."""
        return self.programs.reload()

    # ------------------------------------------------------------ resources

    def _vao(self, compiled: CompiledProgram, obj: SceneObject,
             flat: bool) -> tuple[moderngl.VertexArray, int]:
        given = self.mesh_source(obj, flat) if self.mesh_source is not None else None
        key = ("source", id(given), 0, 0, flat) if given is not None \
            else (*meshes.mesh_key(obj), flat)
        mesh = self._meshes.pop(key, None)
        if mesh is None and given is not None:
            mesh = self._upload_data(given, flat)
            mesh.source = given
        elif mesh is None and obj.mesh == "file":  # a mesh from a file (app.geometry.mesh_files)
            mesh = self._upload_data(meshes.object_mesh(obj), flat)
        elif mesh is None:
            kind, resolution, slices, stacks = meshes.mesh_key(obj)
            if slices:
                mesh = self._upload_mesh(obj.mesh, 0, flat, glu=(slices, stacks))
            else:
                mesh = self._upload_mesh(kind, resolution, flat)
        self._meshes[key] = mesh  # (re)inserted last: the dict's order is the LRU order
        if len(self._meshes) > MAX_MESHES:
            self._evict_mesh(next(iter(self._meshes)))
        vao_key = (compiled.program.glo, key)
        vao = self._vaos.get(vao_key)
        if vao is None:
            vao = self._vaos[vao_key] = self.ctx.vertex_array(
                compiled.program, [(mesh.vbo, "3f 3f", "in_position", "in_normal")],
                index_buffer=mesh.ibo, index_element_size=4,
                skip_errors=True,  # a variant without lighting terms drops in_normal
            )
        return vao, mesh.triangles

    def _upload_mesh(self, kind: str, resolution: int, flat: bool,
                     glu: tuple[int, int] | None = None) -> _GpuMesh:
        """``glu``: GLU's sphere with these (slices, stacks) instead of ``kind``."""
        data = (meshes.glu_sphere_mesh(*glu) if glu is not None
                else meshes.build_mesh(kind, resolution))
        return self._upload_data(data, flat)

    def _upload_data(self, data: meshes.MeshData, flat: bool) -> _GpuMesh:
        if flat:
            # Each triangle its own three vertices carrying the face normal
            # (a degenerate one's is 0/0: NaN, as app.measure.check wants to see).
            with np.errstate(invalid="ignore", divide="ignore"):
                data = data.unwelded()
        interleaved = np.hstack([data.positions, data.normals]).astype("f4")
        vbo = self.ctx.buffer(interleaved.tobytes())
        ibo = self.ctx.buffer(data.triangles.astype("u4").tobytes())
        return _GpuMesh(vbo, ibo, len(data.triangles))

    def offscreen(self, width: int, height: int, dtype: PixelType = "u8",
                  samples: int = 0) -> Offscreen:
        """A cached offscreen target of this size and type (kept for the next
        frame, the caches' budget permitting; see MAX_TARGETS)."""
        key = (width, height, dtype, samples)
        target = self._targets.pop(key, None)
        if target is None:
            target = Offscreen(self.ctx, width, height, dtype=dtype, samples=samples)
        self._targets[key] = target  # last: the most recently used
        return target

    def _trim_targets(self) -> None:
        """Least recently used out, down to MAX_TARGETS and MAX_TARGET_BYTES;
        a target alone over the byte budget goes too (drawn again when asked)."""
        while self._targets and (len(self._targets) > MAX_TARGETS or sum(
                t.nbytes for t in self._targets.values()) > MAX_TARGET_BYTES):
            self._targets.pop(next(iter(self._targets))).release()

    def _evict_mesh(self, key: _MeshKey) -> None:
        mesh = self._meshes.pop(key)
        for vao_key in [k for k in self._vaos if k[1] == key]:
            self._vaos.pop(vao_key).release()
        mesh.vbo.release()
        if mesh.ibo is not None:
            mesh.ibo.release()

    def _forget_vaos(self, compiled: CompiledProgram) -> None:
        """The program is about to be released (evicted, reloaded): its
        vertex arrays go with it, before its GL name can be reused."""
        glo = compiled.program.glo
        for vao_key in [k for k in self._vaos if k[0] == glo]:
            self._vaos.pop(vao_key).release()

    def gl_objects(self) -> dict[str, int]:
        """What the caches hold now (the soak reports it)."""
        return {"programs": len(self.programs), "vertex_arrays": len(self._vaos),
                "meshes": len(self._meshes), "targets": len(self._targets),
                "target_bytes": sum(t.nbytes for t in self._targets.values())}

    def forget_programs(self) -> None:
        """Release every compiled program (and the vertex arrays bound to
        them), keeping the meshes: the next draw of each variant compiles it
        afresh, as the benchmark's first-compile figure needs."""
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        self.programs.release()

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        for mesh in self._meshes.values():
            mesh.vbo.release()
            if mesh.ibo is not None:
                mesh.ibo.release()
        for target in self._targets.values():
            target.release()
        self.programs.release()
        self._vaos.clear()
        self._meshes.clear()
        self._targets.clear()


# ---------------------------------------------------------------- uniforms


def write_options(prog: UniformWriter, used: Variant) -> None:
    """The baseline's run-time options: each #define a specialised build
    would compile in, written to the int uniform of the same name."""
    for name, value in used.runtime_options().items():
        prog.write_int(f"u_{name.lower()}", value)


def _draw_transmissive(ctx: moderngl.Context, framebuffer: moderngl.Framebuffer,
                       vao: moderngl.VertexArray, t: tuple[float, float, float]) -> None:
    """The object's nearest surface over what is behind: (1 - t) I + t dst."""
    # Depth only first, so that of this object only its nearest surface is
    # blended (its back faces would otherwise blend in triangle order).
    # (moderngl applies a framebuffer's colour mask when it is bound: rebind.)
    framebuffer.color_mask = (False, False, False, False)
    framebuffer.use()
    vao.render(moderngl.TRIANGLES)
    framebuffer.color_mask = (True, True, True, True)
    framebuffer.use()
    # The same program gives the same depths: <= passes exactly that surface.
    ctx.depth_func = "<="
    ctx.enable(moderngl.BLEND)
    ctx.blend_func = (GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_COLOR)
    set_blend_color(t[0], t[1], t[2], 1.0)
    vao.render(moderngl.TRIANGLES)
    ctx.disable(moderngl.BLEND)
    ctx.depth_func = "<"


class _LightUniforms:
    """The scene's light arrays, grouped by type, formed once per draw; the
    per-object products with the material are formed in `upload_products`.
    Only what the variant uses is formed at all: a term that is off, or a
    feature no light has, costs no CPU work per frame."""

    def __init__(self, variant: Variant, lights: tuple[Light, ...]) -> None:
        self.variant = variant
        self.groups: dict[str, list[Light]] = {
            "dir": [light for light in lights if light.type is LightType.DIRECTIONAL],
            "point": [light for light in lights if light.type is LightType.POINT],
            "spot": [light for light in lights if light.type is LightType.SPOT],
        }
        # (uniform suffix, the light's colour, the material's factor) per term used.
        terms: list[tuple[str, Callable[[Light], Vec3], Callable[[Material], Vec3]]] = []
        if variant.light_ambient:
            terms.append(("ka_La", Light.ambient_rgb, lambda m: m.ka))
        if variant.term_diffuse:
            terms.append(("kd_Ld", Light.diffuse_rgb, lambda m: m.kd))
        if variant.term_specular:
            terms.append(("ks_Ls", Light.specular_rgb, lambda m: m.ks))
        self.colours = [
            (f"u_{prefix}_{suffix}", np.array([colour(light) for light in group]), factor)
            for prefix, group in self.groups.items() if group
            for suffix, colour, factor in terms
        ]

    def upload_geometry(self, prog: UniformWriter) -> None:
        """Positions, directions, cones: the same for every object."""
        for prefix, group in self.groups.items():
            if not group:
                continue
            if prefix == "dir":
                prog.write("u_dir_L", [unit3(light.direction, -1.0) for light in group])
                continue
            prog.write(f"u_{prefix}_position", [light.position for light in group])
            if self.variant.attenuation:
                prog.write(f"u_{prefix}_attenuation",
                              [light.attenuation for light in group])
            if prefix == "spot":
                prog.write("u_spot_axis", [unit3(light.direction, 1.0) for light in group])
                prog.write("u_spot_cos_cutoff",
                              [math.cos(math.radians(light.spot_cutoff)) for light in group])
                prog.write("u_spot_exponent", [light.spot_exponent for light in group])

    def upload_products(self, prog: UniformWriter, m: Material) -> None:
        """ka La, kd Ld, ks Ls for one object's material: the terms used only."""
        for name, colours, factor in self.colours:
            prog.write(name, colours * factor(m))


def _upload_term_view(prog: UniformWriter, term: TermView, scene: Scene) -> None:
    # Which of these a program declares depends on its frequency and view
    # (mesh.frag's #if): the overexposure view of a Gouraud scene has only
    # the marker.
    # 0: the interpolated normal; 1: the face's; 2: the provoking vertex's (GL_FLAT).
    is_flat = scene.shading.frequency is Frequency.FLAT
    light = term.light
    if light is None or light.type is LightType.AMBIENT:
        term_light: tuple[float, ...] = (0.0, 0.0, 1.0, 0.0)
    elif light.type is LightType.DIRECTIONAL:
        term_light = (*unit3(light.direction, -1.0), 0.0)
    else:
        term_light = (*light.position, 1.0)
    prog.write_declared({
        # The table itself, not a copy in GLSL: the GPU's false colour and
        # app.teaching.termviews' CPU one cannot drift apart.
        "u_coolwarm": COOLWARM,
        "u_marker": term.marker,
        "u_term_flat": 0 if not is_flat else 2
        if scene.shading.flat_normal is FlatNormal.VERTEX else 1,
        "u_term_eye": scene.camera.eye,
        "u_term_light": term_light,
    })


def _upload_object(prog: UniformWriter, obj: SceneObject, used: Variant,
                   lights: _LightUniforms, ia: Vec3 | None) -> None:
    model, normals = _object_matrices(obj.transform)
    prog.write_matrix("u_model", model)
    prog.write_matrix("u_normal_matrix", normals)
    m = obj.material
    if ia is not None:
        prog.write("u_ambient_term", np.multiply(m.ka, ia))
    if used.emission:
        prog.write("u_ke", m.emission)
    if used.term_specular:
        prog.write("u_shininess", m.shininess)
    lights.upload_products(prog, m)


# Per-frame CPU work should not be spent recomputing what has not moved: the
# camera and the transforms are frozen (hashable) dataclasses, so their
# matrices are kept for the next frame. The cached arrays are never written to.


@functools.lru_cache(maxsize=16)
def _view_proj(camera: Camera, aspect: float) -> np.ndarray:
    view_proj: np.ndarray = projection_matrix(camera, aspect) @ view_matrix(camera)
    return view_proj


@functools.lru_cache(maxsize=16)
def _view_direction(camera: Camera) -> np.ndarray:
    return view_direction(camera)


@functools.lru_cache(maxsize=256)
def _object_matrices(transform: Transform) -> tuple[np.ndarray, np.ndarray]:
    model = model_matrix(transform)
    return model, normal_matrix(model)


