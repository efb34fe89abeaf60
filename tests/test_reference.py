"""The float64 reference's equation against values worked out by hand from
docs/lighting-model.md: each term, then the terms summed over lights at given
points (shade_terms). Its images are tests/test_reference_images.py. Pure numpy:
no GL."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.model.scene import (
    Light,
    LightType,
    Material,
    Scene,
    Sides,
    SpecularModel,
    Terms,
)
from app.reference.render import (
    TermImages,
    ambient,
    attenuation,
    diffuse,
    pow_guarded,
    safe_normalize,
    shade_terms,
    specular_blinn,
    specular_phong,
    spot_warn,
)
from tests.reference_scenes import (
    C60,
    S60,
    Z,
    at,
    scene,
)

# ---------------------------------------------------------------- the terms


def test_diffuse_is_the_cosine_and_one_sided() -> None:
    assert diffuse(Z, at(60)) == pytest.approx(0.5)
    assert diffuse(Z, Z) == pytest.approx(1.0)
    assert diffuse(Z, at(120)) == 0.0
    batch = np.broadcast_to(Z, (4, 5, 3))
    assert diffuse(batch, at(60)).shape == (4, 5)


def test_phong_specular_is_one_in_the_mirror_direction() -> None:
    mirror = np.array([-S60, 0.0, C60])  # L at +60 degrees, V at -60
    for n in (1.0, 10.0, 1000.0):
        assert specular_phong(Z, at(60), mirror, n) == pytest.approx(1.0)


def test_phong_specular_off_the_mirror() -> None:
    # V = N, L at 60 degrees: R is at -60, R.V = cos 60 = 0.5.
    assert specular_phong(Z, at(60), Z, 3.0) == pytest.approx(0.125)


def test_blinn_measures_half_the_angle_phong_does() -> None:
    # V = L at 30 degrees: R.V = cos 60, N.H = cos 30; they agree (= 1) only at the mirror.
    assert specular_phong(Z, at(30), at(30), 4.0) == pytest.approx(0.5**4)
    assert specular_blinn(Z, at(30), at(30), 4.0) == pytest.approx(math.cos(math.radians(30)) ** 4)
    assert specular_blinn(Z, at(30), at(-30), 7.0) == pytest.approx(1.0)
    # V = L = N: both 1.
    assert specular_blinn(Z, Z, Z, 50.0) == pytest.approx(specular_phong(Z, Z, Z, 50.0))


def test_no_highlight_from_a_light_behind_the_surface() -> None:
    behind = np.array([0.0, 0.6, -0.8])
    mirror = np.array([0.0, -0.6, -0.8])  # where R points
    for spec in (specular_phong, specular_blinn):
        assert spec(Z, behind, mirror, 5.0) == 0.0
        assert spec(Z, behind, mirror, 0.0) == 0.0  # not x^0 = 1: the N.L guard comes first
        assert spec(Z, np.array([1.0, 0.0, 0.0]), Z, 0.0) == 0.0  # grazing, N.L = 0


def test_pow_guarded_edge_cases() -> None:
    assert pow_guarded(0.0, 0.0) == 1.0
    assert pow_guarded(0.7, 0.0) == 1.0
    assert pow_guarded(0.0, 2.0) == 0.0
    assert pow_guarded(0.0, 0.5) == 0.0
    assert pow_guarded(0.5, 2.0) == pytest.approx(0.25)
    assert pow_guarded(0.9, 1e5) == 0.0  # underflows quietly
    with np.errstate(all="raise"):
        got = pow_guarded(np.array([0.0, 0.25, 1.0]), np.array([0.0, 0.5, 7.0]))
    np.testing.assert_allclose(got, [1.0, 0.5, 1.0])


def test_attenuation() -> None:
    assert attenuation((1.0, 0.5, 0.25), 2.0) == pytest.approx(1.0 / 3.0)
    assert attenuation((2.0, 1.0, 1.0), 0.0) == pytest.approx(0.5)
    assert attenuation((1.0, 0.0, 0.0), 1e6) == pytest.approx(1.0)
    np.testing.assert_allclose(attenuation((0.0, 0.0, 1.0), np.array([1.0, 2.0])), [1.0, 0.25])


def test_spot_inside_outside_and_at_p_zero() -> None:
    down = (0.0, 0.0, -1.0)  # the spot shines down -z; L points back up at it
    cos30 = math.cos(math.radians(30))
    assert spot_warn(down, at(0), cos30, 5.0) == pytest.approx(1.0)
    assert spot_warn(down, at(20), cos30, 2.0) == pytest.approx(math.cos(math.radians(20)) ** 2)
    assert spot_warn(down, at(40), cos30, 2.0) == 0.0
    assert spot_warn(down, at(20), cos30, 0.0) == 1.0
    assert spot_warn(down, at(40), cos30, 0.0) == 0.0
    # On the cone itself counts as inside (c >= cos cutoff); the axis need not be unit.
    assert spot_warn((0.0, 0.0, -5.0), np.array([0.8, 0.0, 0.6]), 0.6, 2.0) == pytest.approx(0.36)


def test_safe_normalize_and_ambient() -> None:
    np.testing.assert_allclose(safe_normalize([3.0, 4.0, 0.0]), [0.6, 0.8, 0.0])
    got = safe_normalize(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]]))
    np.testing.assert_array_equal(got, [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(ambient((0.5, 0.2, 1.0), (0.2, 0.5, 0.3)), [0.1, 0.1, 0.3])


# ---------------------------------------------------------------- shade_terms

KA, KD, KS, KE = np.array([0.1, 0.2, 0.3]), np.array([0.5, 0.4, 0.3]), 0.2, np.array([0.05, 0, 0])
POINT_MATERIAL = Material(
    ka=tuple(KA), kd=tuple(KD), ks=(KS, KS, KS), shininess=8.0, emission=tuple(KE)  # type: ignore[arg-type]
)
BULB = Light(
    type=LightType.POINT,
    position=(0.0, 0.0, 2.0),
    color=(1.0, 0.8, 0.6),
    intensity=1.5,
    ambient=(0.1, 0.1, 0.1),
    attenuation=(1.0, 0.5, 0.25),
)
ROOM = Light(type=LightType.AMBIENT, color=(0.1, 0.1, 0.1))
SUN_60 = Light(direction=(-S60, 0.0, -C60))  # L at 60 degrees from +z


def point_terms(sc: Scene, front: bool = True, p: np.ndarray | None = None) -> TermImages:
    p = np.zeros(3) if p is None else p
    return shade_terms(sc, POINT_MATERIAL, p, Z, Z, front)


def test_a_point_light_with_attenuation_by_hand() -> None:
    sc = scene(lights=(BULB, ROOM))
    got = point_terms(sc)
    att = 1.0 / (1.0 + 0.5 * 2.0 + 0.25 * 4.0)  # d = 2
    ld = 1.5 * np.array([1.0, 0.8, 0.6])
    ia = 0.2 + 0.1
    assert got.emission.shape == (3,)
    np.testing.assert_allclose(got.emission, KE)
    np.testing.assert_allclose(got.ambient, KA * ia + att * KA * 0.1 * 1.5)
    np.testing.assert_allclose(got.diffuse, att * KD * ld)  # N.L = 1
    np.testing.assert_allclose(got.specular, att * KS * ld)  # N.H = 1
    np.testing.assert_allclose(got.total(), KE + KA * ia + att * (0.15 * KA + KD * ld + KS * ld))


def test_two_lights_sum() -> None:
    one = point_terms(scene(lights=(BULB,)))
    both = point_terms(scene(lights=(BULB, SUN_60)))
    np.testing.assert_allclose(both.diffuse - one.diffuse, KD * 0.5)
    blinn = math.cos(math.radians(30)) ** 8  # H halfway between L (60) and V (0)
    np.testing.assert_allclose(both.specular - one.specular, KS * blinn)
    phong = point_terms(scene(lights=(BULB, SUN_60), specular=SpecularModel.PHONG))
    np.testing.assert_allclose(phong.specular - one.specular, KS * 0.5**8)  # R.V = cos 60


def test_a_spot_light_by_hand() -> None:
    spot = Light(
        type=LightType.SPOT, position=(0.0, 0.0, 2.0), direction=(0.0, 0.0, -1.0),
        spot_cutoff=45.0, spot_exponent=2.0, ambient=(1.0, 1.0, 1.0),
    )
    sc = scene(lights=(spot,), terms=Terms(emission=False, specular=False))
    inside = point_terms(sc, p=np.array([1.0, 0.0, 0.0]))
    c = 2.0 / math.sqrt(5.0)  # cos of the angle off the axis, and N.L too
    np.testing.assert_allclose(inside.diffuse, KD * c**2 * c)
    np.testing.assert_allclose(inside.ambient, KA * 0.2 + KA * c**2)
    outside = point_terms(sc, p=np.array([3.0, 0.0, 0.0]))  # cos = 2/sqrt(13) < cos 45
    np.testing.assert_allclose(outside.diffuse, 0.0)
    np.testing.assert_allclose(outside.ambient, KA * 0.2)  # the light's ambient is cut off too


def test_a_light_on_the_surface_is_straight_above() -> None:
    on_it = Light(type=LightType.POINT, position=(0.0, 0.0, 0.0), attenuation=(2.0, 1.0, 1.0))
    got = point_terms(scene(lights=(on_it,)))
    np.testing.assert_allclose(got.diffuse, KD * 0.5)
    assert np.isfinite(got.total()).all()


@pytest.mark.parametrize(
    ("sides", "front", "lit"),
    [
        (Sides.ONE, True, False),
        (Sides.ONE, False, False),
        (Sides.TWO, True, False),
        (Sides.TWO, False, True),
        (Sides.ABS, True, True),
        (Sides.ABS, False, True),
    ],
)
def test_sides_with_a_light_behind(sides: Sides, front: bool, lit: bool) -> None:
    behind = Light(direction=(0.0, 0.0, 1.0))  # L = -z, N = +z
    got = point_terms(scene(lights=(behind,), sides=sides), front)
    np.testing.assert_allclose(got.diffuse, KD if lit else 0.0)
    np.testing.assert_allclose(got.ambient, KA * 0.2)
    np.testing.assert_allclose(got.emission, KE)
    # Seen from the front with the light behind: L + V = 0, H is the zero
    # vector, and only n = 0 makes a (guarded) highlight of 1 from it.
    np.testing.assert_allclose(got.specular, 0.0)
    flat_shine = Material(ks=(1.0, 1.0, 1.0), shininess=0.0)
    sc = scene(lights=(behind,), sides=sides)
    spec0 = shade_terms(sc, flat_shine, np.zeros(3), Z, Z, front).specular
    np.testing.assert_allclose(spec0, 1.0 if lit else 0.0)


def test_term_switches_and_broadcasting() -> None:
    sc = scene(lights=(BULB, SUN_60), terms=Terms(diffuse=False, emission=False))
    p = np.array([[0.0, 0.0, 0.0], [0.1, 0.2, 0.0]])
    got = shade_terms(sc, POINT_MATERIAL, p, Z, Z, True)
    assert got.diffuse.shape == (2, 3)
    np.testing.assert_array_equal(got.diffuse, 0.0)
    np.testing.assert_array_equal(got.emission, 0.0)
    full = shade_terms(scene(lights=(BULB, SUN_60)), POINT_MATERIAL, p, Z, Z, True)
    np.testing.assert_allclose(got.specular, full.specular)
    np.testing.assert_allclose(got.ambient, full.ambient)
