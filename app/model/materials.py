"""The classic material library: OpenGL's "teapots" table.

The numbers are the table in Tom McReynolds and David Blythe, "Advanced Graphics
Programming Using OpenGL" (Morgan Kaufmann, 2005), its table of material
parameters, as collected by Frederic Devernay ("OpenGL/VRML Materials",
http://devernay.free.fr/cours/opengl/materials.html), which lists the same
values as SGI's teapots.c sample. The shininess column there is a fraction of
128 (glMaterialf takes 0 ... 128), so the exponent n is that fraction * 128.

Many of these have kd + ks > 1 in some channel (chrome, pearl, silver...): the
table was tuned by eye for one white light, not for energy conservation; the
Material panel points this out.
"""

from __future__ import annotations

from dataclasses import dataclass

from app.model.scene import Material, Vec3


@dataclass(frozen=True)
class LibraryMaterial:
    name: str
    ka: Vec3
    kd: Vec3
    ks: Vec3
    shininess_fraction: float  # the table's column: exponent / 128

    def material(self, emission: Vec3 = (0.0, 0.0, 0.0),
                 transmission: Vec3 = (0.0, 0.0, 0.0)) -> Material:
        return Material(ka=self.ka, kd=self.kd, ks=self.ks,
                        shininess=round(self.shininess_fraction * 128.0, 4), emission=emission,
                        transmission=transmission)


def _m(name: str, a: Vec3, d: Vec3, s: Vec3, shine: float) -> LibraryMaterial:
    return LibraryMaterial(name, a, d, s, shine)


LIBRARY: tuple[LibraryMaterial, ...] = (
    _m("emerald", (0.0215, 0.1745, 0.0215), (0.07568, 0.61424, 0.07568),
       (0.633, 0.727811, 0.633), 0.6),
    _m("jade", (0.135, 0.2225, 0.1575), (0.54, 0.89, 0.63),
       (0.316228, 0.316228, 0.316228), 0.1),
    _m("obsidian", (0.05375, 0.05, 0.06625), (0.18275, 0.17, 0.22525),
       (0.332741, 0.328634, 0.346435), 0.3),
    _m("pearl", (0.25, 0.20725, 0.20725), (1.0, 0.829, 0.829),
       (0.296648, 0.296648, 0.296648), 0.088),
    _m("ruby", (0.1745, 0.01175, 0.01175), (0.61424, 0.04136, 0.04136),
       (0.727811, 0.626959, 0.626959), 0.6),
    _m("turquoise", (0.1, 0.18725, 0.1745), (0.396, 0.74151, 0.69102),
       (0.297254, 0.30829, 0.306678), 0.1),
    _m("brass", (0.329412, 0.223529, 0.027451), (0.780392, 0.568627, 0.113725),
       (0.992157, 0.941176, 0.807843), 0.21794872),
    _m("bronze", (0.2125, 0.1275, 0.054), (0.714, 0.4284, 0.18144),
       (0.393548, 0.271906, 0.166721), 0.2),
    _m("chrome", (0.25, 0.25, 0.25), (0.4, 0.4, 0.4),
       (0.774597, 0.774597, 0.774597), 0.6),
    _m("copper", (0.19125, 0.0735, 0.0225), (0.7038, 0.27048, 0.0828),
       (0.256777, 0.137622, 0.086014), 0.1),
    _m("gold", (0.24725, 0.1995, 0.0745), (0.75164, 0.60648, 0.22648),
       (0.628281, 0.555802, 0.366065), 0.4),
    _m("silver", (0.19225, 0.19225, 0.19225), (0.50754, 0.50754, 0.50754),
       (0.508273, 0.508273, 0.508273), 0.4),
    _m("black plastic", (0.0, 0.0, 0.0), (0.01, 0.01, 0.01), (0.5, 0.5, 0.5), 0.25),
    _m("cyan plastic", (0.0, 0.1, 0.06), (0.0, 0.50980392, 0.50980392),
       (0.50196078, 0.50196078, 0.50196078), 0.25),
    _m("green plastic", (0.0, 0.0, 0.0), (0.1, 0.35, 0.1), (0.45, 0.55, 0.45), 0.25),
    _m("red plastic", (0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (0.7, 0.6, 0.6), 0.25),
    _m("white plastic", (0.0, 0.0, 0.0), (0.55, 0.55, 0.55), (0.7, 0.7, 0.7), 0.25),
    _m("yellow plastic", (0.0, 0.0, 0.0), (0.5, 0.5, 0.0), (0.6, 0.6, 0.5), 0.25),
    _m("black rubber", (0.02, 0.02, 0.02), (0.01, 0.01, 0.01), (0.4, 0.4, 0.4), 0.078125),
    _m("cyan rubber", (0.0, 0.05, 0.05), (0.4, 0.5, 0.5), (0.04, 0.7, 0.7), 0.078125),
    _m("green rubber", (0.0, 0.05, 0.0), (0.4, 0.5, 0.4), (0.04, 0.7, 0.04), 0.078125),
    _m("red rubber", (0.05, 0.0, 0.0), (0.5, 0.4, 0.4), (0.7, 0.04, 0.04), 0.078125),
    _m("white rubber", (0.05, 0.05, 0.05), (0.5, 0.5, 0.5), (0.7, 0.7, 0.7), 0.078125),
    _m("yellow rubber", (0.05, 0.05, 0.0), (0.5, 0.5, 0.4), (0.7, 0.7, 0.04), 0.078125),
)

BY_NAME: dict[str, LibraryMaterial] = {m.name: m for m in LIBRARY}


def energy_excess(material: Material) -> tuple[str, ...]:
    """The channels ("R", "G", "B") where kd + ks > 1: more light can leave than arrives."""
    return tuple(c for c, d, s in zip("RGB", material.kd, material.ks, strict=True) if d + s > 1.0)
