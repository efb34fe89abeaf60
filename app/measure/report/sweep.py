"""The report's sweep: its two configurations, its points, and the scene at each."""

from __future__ import annotations

from dataclasses import dataclass

from app.model.scene import (
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    SpecularModel,
    Transform,
)


@dataclass(frozen=True)
class SweepConfig:
    name: str
    sizes: tuple[tuple[int, int], ...]
    frequencies: tuple[Frequency, ...]
    models: tuple[SpecularModel, ...]
    exponents: tuple[float, ...]
    msaa: tuple[int, ...]
    # mesh kind -> the resolutions swept; the sphere's against exact geometry,
    # the others against REFERENCE_LEVEL of the same kind (MSAA off only:
    # a same-geometry reference costs a full render per exponent and model).
    meshes: dict[str, tuple[int, ...]]
    reference_level: dict[str, int]
    warmup: int  # rounds drawn and timed before the N that count
    rounds: int  # N: interleaved rounds, one timed frame of every point in each
    check_pixels: int  # pixels per reference checked in long double
    baseline_resolution: int  # the sphere the all-features shader is timed on


QUICK = SweepConfig(
    name="quick",
    sizes=((512, 512),),
    frequencies=tuple(Frequency),
    models=(SpecularModel.PHONG, SpecularModel.BLINN),
    exponents=(10.0, 200.0),
    msaa=(0, 4),
    meshes={"sphere": (8, 16, 32, 64), "torus": (8, 16)},
    reference_level={"torus": 64},
    warmup=1,
    rounds=5,
    check_pixels=200,
    baseline_resolution=32,
)

FULL = SweepConfig(
    name="full",
    sizes=((512, 512), (1280, 720)),
    frequencies=tuple(Frequency),
    models=(SpecularModel.PHONG, SpecularModel.BLINN),
    exponents=(10.0, 200.0, 5000.0),
    msaa=(0, 4),
    meshes={
        "sphere": (8, 16, 32, 64, 128, 256, 512),
        "torus": (8, 16, 32, 64, 128),
        "teapot": (2, 4, 8, 16),
    },
    # At least 4x the finest level swept, so that the reference mesh's own
    # error is small beside the finest swept mesh's.
    reference_level={"torus": 512, "teapot": 64},
    warmup=1,
    rounds=11,
    check_pixels=1000,
    baseline_resolution=64,
)


@dataclass(frozen=True)
class Point:
    mesh: str
    resolution: int
    frequency: Frequency
    model: SpecularModel
    exponent: float
    width: int
    height: int
    msaa: int
    shader: str = "specialised"  # or "all-features"


# The sweep's transforms: the sphere as it is; the torus tipped towards the
# camera so its hole shows; the teapot turned so spout and handle both show.
_TRANSFORMS = {
    "sphere": Transform(),
    "torus": Transform(rotation=(55.0, 0.0, 0.0)),
    "teapot": Transform(rotation=(15.0, -30.0, 0.0)),
}


def sweep_scene(mesh: str, resolution: int, frequency: Frequency, model: SpecularModel,
                exponent: float) -> Scene:
    """One directional light from the upper right, an infinite viewer (as
    OpenGL's default), so the colour depends on the normal alone. The material
    keeps the highlight's peak below 1 (no clamping to hide errors) and its
    ambient above 0 (so that a covered pixel is never the background)."""
    material = Material(ka=(0.3, 0.3, 0.3), kd=(0.5, 0.35, 0.2), ks=(0.45, 0.45, 0.45),
                        shininess=exponent)
    return Scene(
        title=f"report: {mesh} {resolution}",
        shading=Shading(frequency=frequency, specular=model),
        lights=(Light(type=LightType.DIRECTIONAL, direction=(-1.0, -1.0, -1.0)),),
        objects=(SceneObject(mesh=mesh, resolution=resolution, transform=_TRANSFORMS[mesh],
                             material=material),),
    )


def point_scene(p: Point) -> Scene:
    return sweep_scene(p.mesh, p.resolution, p.frequency, p.model, p.exponent)


def sweep_points(config: SweepConfig, baseline: bool) -> list[Point]:
    """Every point, ordered so that each reference (size, mesh, model,
    exponent) is needed by one run of consecutive points."""
    points: list[Point] = []
    for width, height in config.sizes:
        for mesh, resolutions in config.meshes.items():
            msaa = config.msaa if mesh == "sphere" else (0,)
            for model in config.models:
                for exponent in config.exponents:
                    for frequency in config.frequencies:
                        for resolution in resolutions:
                            for samples in msaa:
                                points.append(Point(mesh, resolution, frequency, model,
                                                    exponent, width, height, samples))
                        if baseline and mesh == "sphere":
                            points.append(Point(mesh, config.baseline_resolution, frequency,
                                                model, exponent, width, height, 0,
                                                shader="all-features"))
    return points
