"""The pixel probe's equation as text: the course notes' form with the
numbers put in (app.teaching.probe's records are the numbers; this is only how
they read, so this module reads the probe and the probe knows nothing of it)."""

from __future__ import annotations

import math
from collections.abc import Callable

from app.model.scene import Frequency, Material, SpecularModel
from app.teaching.probe import CHANNEL_NAMES, Probe, ShadedPoint

__all__ = ["CHANNEL_NAMES", "blend_text", "equation_symbols", "equation_text",
           "point_equation", "vertex_equation_text"]


def equation_text(probe: Probe, channel: int | None = None, digits: int = 2) -> str:
    """The equation with the numbers put in, in the course notes' form, e.g.
    ``I = 0.20·0.20 + 1.00·0.80·0.71 + 1.00·1.00·0.93^50 = 0.89``.

    One line per channel (R, G, B), or a single line when all three read the
    same (a grey material under white light), or only `channel`. For Gouraud
    and flat shading a last line says how the vertices' colours make the
    pixel's, since the equation at P is then not what is shown."""
    lines = point_equation(probe.at_pixel, probe.material, probe.specular_model,
                           channel=channel, digits=digits)
    if probe.frequency is Frequency.FLAT:
        lines += "\nflat: the pixel shows the provoking vertex's colour:\n"
        lines += point_equation(probe.vertices[0], probe.material, probe.specular_model,
                                channel=channel, digits=digits)
    elif probe.frequency is Frequency.GOURAUD:
        lines += "\ngouraud: the pixel blends the vertices' clamped colours:\n"
        lines += blend_text(probe, channel, digits)
    return lines


def vertex_equation_text(probe: Probe, k: int, channel: int | None = None,
                         digits: int = 2) -> str:
    """The equation at `probe.vertices[k]` (Gouraud's corners, flat's provoking vertex)."""
    return point_equation(probe.vertices[k], probe.material, probe.specular_model,
                          channel=channel, digits=digits)


def equation_symbols(model: SpecularModel) -> str:
    """The equation in symbols, for the line above `equation_text`."""
    spec = "(R·V)^n" if model is SpecularModel.PHONG else "(N·H)^n"
    return f"I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·(N·L) + Ls·ks·{spec})"


def blend_text(probe: Probe, channel: int | None, digits: int) -> str:
    """Gouraud: the pixel as the barycentric blend of its vertices' clamped colours."""
    def one(c: int) -> str:
        parts = " + ".join(
            f"{w:.{digits}f}·{vertex.clamped[c]:.{digits}f}"
            for w, vertex in zip(probe.weights, probe.vertices, strict=True)
        )
        return f"I = {parts} = {probe.reference[c]:.{digits}f}"

    return _per_channel(one, channel)


def point_equation(
    point: ShadedPoint,
    material: Material,
    model: SpecularModel,
    *,
    channel: int | None = None,
    digits: int = 2,
) -> str:
    """`point`'s equation with its numbers, one line per channel (or one line
    when the channels read alike, or only `channel`).

    Readability rules: a term that is switched off is left out (and named at
    the end); emission and a light's ambient part appear only when non-zero;
    att·spot is written in front of a light's bracket only when it is not 1;
    the bracket is dropped for a lone light with att·spot = 1. Diffuse shows
    max(N·L, 0); specular shows max(R·V, 0)^n (or N·H), its base with one more
    digit per decade of n, and 0 where N·L <= 0."""
    terms = point.switches
    # A base near 1 raised to a large n: 0.9985^50 = 0.93, but "1.00^50" would
    # read as 1. One more digit per decade of n keeps the power legible.
    decades = math.ceil(math.log10(material.shininess)) if material.shininess > 1.0 else 0
    base_digits = digits + decades

    def one(c: int) -> str:
        f = f".{digits}f"
        parts: list[str] = []
        if terms.emission and material.emission[c] != 0.0:
            parts.append(f"{material.emission[c]:{f}}")
        if terms.ambient:
            parts.append(f"{point.ia[c]:{f}}·{material.ka[c]:{f}}")
        lone = len(point.lights) == 1
        for light in point.lights:
            inner: list[str] = []
            if terms.ambient and light.la[c] != 0.0:
                inner.append(f"{light.la[c]:{f}}·{material.ka[c]:{f}}")
            if terms.diffuse:
                inner.append(f"{light.ld[c]:{f}}·{material.kd[c]:{f}}·{light.diffuse_factor:{f}}")
            if terms.specular:
                if light.n_dot_l > 0.0:
                    power = f"{light.specular_base:.{base_digits}f}^{material.shininess:g}"
                else:
                    power = "0"  # behind the surface as this light sees it: no highlight
                inner.append(f"{light.ls[c]:{f}}·{material.ks[c]:{f}}·{power}")
            if not inner:
                continue
            body = " + ".join(inner)
            if light.weight != 1.0:
                parts.append(f"{light.weight:{f}}·({body})")
            elif lone:
                parts.append(body)
            else:
                parts.append(f"({body})")
        total = point.total[c]
        text = f"I = {' + '.join(parts) or '0'} = {total:{f}}"
        if total > 1.0 or total < 0.0:
            text += f" → {point.clamped[c]:{f}} (clipped)"
        return text

    text = _per_channel(one, channel)
    off = [name for name in ("emission", "ambient", "diffuse", "specular")
           if not getattr(terms, name)]
    return f"{text}\n({', '.join(off)} switched off)" if off else text


def _per_channel(one: Callable[[int], str], channel: int | None) -> str:
    if channel is not None:
        return f"{CHANNEL_NAMES[channel]}: {one(channel)}"
    lines = [one(c) for c in range(3)]
    if lines[0] == lines[1] == lines[2]:
        return lines[0]
    return "\n".join(f"{name}: {line}" for name, line in zip(CHANNEL_NAMES, lines, strict=True))
