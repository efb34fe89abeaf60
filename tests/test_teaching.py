"""The teaching plots' curves and tables (app.teaching.curves) against closed forms and
against the reference's own term functions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.model.scene import Material, SpecularModel
from app.reference import render as reference
from app.teaching import curves as teaching

ANGLES = np.linspace(0.0, 90.0, 1801)


def _in_plane(angle_deg: float) -> np.ndarray:
    """A unit vector in the xz plane at `angle_deg` from +z (the normal) towards +x."""
    a = math.radians(angle_deg)
    return np.array([math.sin(a), 0.0, math.cos(a)])


# ---------------------------------------------------------------- lobes


@pytest.mark.parametrize("n", [0.0, 1.0, 7.5, 50.0])
def test_phong_lobe_is_cos_to_the_n(n: float) -> None:
    angles = np.array([0.0, 10.0, 45.0, 80.0, 90.0, 120.0])
    expected = [math.cos(math.radians(a)) ** n if a < 90.0 else (1.0 if n == 0 else 0.0)
                for a in angles]
    np.testing.assert_allclose(teaching.specular_lobe(n, angles, "phong"), expected, atol=1e-15)


def test_blinn_lobe_against_its_own_angle_and_against_the_mirror_angle() -> None:
    n = 20.0
    own = teaching.specular_lobe(n, ANGLES, SpecularModel.BLINN)
    np.testing.assert_allclose(own, np.cos(np.radians(ANGLES)) ** n, atol=1e-15)
    mirror = teaching.specular_lobe(n, ANGLES, "blinn", axis="mirror")
    np.testing.assert_allclose(mirror, np.cos(np.radians(ANGLES / 2.0)) ** n, atol=1e-15)
    # Phong against the half angle is the same curve as against 2x the mirror angle.
    half = teaching.specular_lobe(n, ANGLES / 2.0, "phong", axis="half")
    np.testing.assert_allclose(half, teaching.specular_lobe(n, ANGLES, "phong"), atol=1e-15)


@pytest.mark.parametrize("model", list(SpecularModel))
def test_lobe_against_the_mirror_angle_is_the_reference_in_the_plane_of_incidence(
    model: SpecularModel,
) -> None:
    # L 35 degrees from N, R mirrored at -35; V rotated alpha from R in the same plane.
    n_exp = 12.0
    normal = np.array([0.0, 0.0, 1.0])
    light = _in_plane(35.0)
    spec = reference.specular_blinn if model is SpecularModel.BLINN else reference.specular_phong
    for alpha in (0.0, 5.0, 20.0, 40.0, 70.0, 100.0):
        for sign in (1.0, -1.0):
            view = _in_plane(-35.0 + sign * alpha)
            expected = float(spec(normal, light, view, n_exp))
            lobe = float(teaching.specular_lobe(n_exp, alpha, model, axis="mirror"))
            assert lobe == pytest.approx(expected, abs=1e-12), (alpha, sign)


# ---------------------------------------------------------------- exponent matching


@pytest.mark.parametrize(("n", "tolerance"), [(1.0, 0.19), (5.0, 0.022), (10.0, 0.011),
                                               (50.0, 0.002), (500.0, 2e-4)])
def test_hwhm_matched_blinn_lobe_agrees_with_phong_closely(n: float, tolerance: float) -> None:
    m = teaching.blinn_exponent_matching_phong(n)
    phong = teaching.specular_lobe(n, ANGLES, "phong")
    blinn = teaching.specular_lobe(m, ANGLES, "blinn", axis="mirror")
    classic = teaching.specular_lobe(4.0 * n, ANGLES, "blinn", axis="mirror")
    worst = np.abs(phong - blinn).max()
    assert worst < tolerance
    # Better than the rule of thumb everywhere along n.
    assert worst < np.abs(phong - classic).max()
    # Same half width at half maximum, by construction.
    alpha_h = teaching.lobe_half_width_deg(n, "phong")
    assert float(teaching.specular_lobe(n, alpha_h, "phong")) == pytest.approx(0.5, abs=1e-12)
    assert float(teaching.specular_lobe(m, alpha_h, "blinn", axis="mirror")) == pytest.approx(
        0.5, abs=1e-12)
    assert teaching.lobe_half_width_deg(m, "blinn") == pytest.approx(alpha_h, abs=1e-9)


def test_matching_tends_to_four_n_plus_ln_two_and_has_an_inverse() -> None:
    for n in (1e3, 1e4, 1e5):
        m = teaching.blinn_exponent_matching_phong(n)
        assert m - 4.0 * n == pytest.approx(math.log(2.0), abs=1e-3)
    for n in (0.3, 1.0, 8.0, 64.0, 2000.0):
        m = teaching.blinn_exponent_matching_phong(n)
        assert teaching.phong_exponent_matching_blinn(m) == pytest.approx(n, rel=1e-9)
    assert teaching.blinn_exponent_matching_phong(0.0) == 0.0
    assert teaching.phong_exponent_matching_blinn(0.0) == 0.0
    # A Blinn lobe this wide is wider than any Phong lobe.
    assert teaching.phong_exponent_matching_blinn(2.0) == 0.0
    assert teaching.blinn_exponent_matching_phong(10.0, "classic") == 40.0
    assert teaching.phong_exponent_matching_blinn(40.0, "classic") == 10.0
    with pytest.raises(ValueError):
        teaching.blinn_exponent_matching_phong(-1.0)


# ---------------------------------------------------------------- the other curves


def test_lambert_is_the_clamped_cosine() -> None:
    angles = np.array([0.0, 30.0, 60.0, 90.0, 135.0, 180.0])
    np.testing.assert_allclose(teaching.lambert(angles),
                               [1.0, math.sqrt(3) / 2, 0.5, 0.0, 0.0, 0.0], atol=1e-15)


def test_attenuation_curve_is_the_inverse_quadratic() -> None:
    d = np.array([0.0, 0.5, 2.0, 10.0])
    k = (1.0, 0.3, 0.2)
    np.testing.assert_allclose(teaching.attenuation_curve(k, d),
                               1.0 / (1.0 + 0.3 * d + 0.2 * d * d), rtol=1e-15)
    np.testing.assert_allclose(teaching.attenuation_curve((1.0, 0.0, 0.0), d), 1.0, atol=0)


def test_warn_falloff_against_closed_form_and_the_reference() -> None:
    p, cutoff = 6.0, 30.0
    angles = np.array([0.0, 10.0, 29.0, 31.0, 60.0])
    expected = [math.cos(math.radians(a)) ** p if a < cutoff else 0.0 for a in angles]
    np.testing.assert_allclose(teaching.warn_falloff(p, cutoff, angles), expected, atol=1e-15)
    axis = np.array([0.0, 0.0, -1.0])
    for gamma in angles:
        # L points from the point back to the light: the ray light -> point is -L.
        ray = np.array([math.sin(math.radians(gamma)), 0.0, -math.cos(math.radians(gamma))])
        ref = float(reference.spot_warn(axis, -ray, math.cos(math.radians(cutoff)), p))
        assert float(teaching.warn_falloff(p, cutoff, gamma)) == pytest.approx(ref, abs=1e-15)
    # p = 0: a hard-edged cone of 1.
    np.testing.assert_allclose(teaching.warn_falloff(0.0, cutoff, angles), [1, 1, 1, 0, 0])


# ---------------------------------------------------------------- the range table


def test_attenuation_range_table_is_ogres() -> None:
    rows = teaching.ATTENUATION_RANGES
    assert [r.range for r in rows] == [7, 13, 20, 32, 50, 65, 100, 160, 200, 325, 600, 3250]
    assert rows[0].k == (1.0, 0.7, 1.8) and rows[-1].k == (1.0, 0.0014, 0.000007)
    assert all(r.kc == 1.0 for r in rows)
    # Each row is a light that has faded to about 1 % at its range.
    for r in rows:
        at_range = float(teaching.attenuation_curve(r.k, r.range))
        assert 1.0 / 100.0 < at_range < 1.0 / 75.0, r
    assert "ogre3d" in teaching.ATTENUATION_RANGES_SOURCE.lower()
    assert teaching.attenuation_for_range(40.0).range == 50.0
    assert teaching.attenuation_for_range(7.0).range == 7.0
    assert teaching.attenuation_for_range(1e6).range == 3250.0


# ---------------------------------------------------------------- energy budget


def test_energy_budget_divides_the_light_and_flags_excess() -> None:
    budget = teaching.energy_budget(Material(kd=(0.6, 0.8, 0.2), ks=(0.3, 0.5, 0.1)))
    assert budget.transmission == (0.0, 0.0, 0.0)
    assert "transmission" in budget.note.lower()
    np.testing.assert_allclose(budget.absorption, (0.1, 0.0, 0.7), atol=1e-15)
    assert budget.over == (False, True, False) and budget.any_over
    np.testing.assert_allclose(budget.excess, (0.0, 0.3, 0.0), atol=1e-15)
    parts = np.sum([budget.diffuse, budget.specular, budget.transmission, budget.absorption],
                   axis=0)
    np.testing.assert_allclose(parts, (1.0, 1.3, 1.0), atol=1e-15)  # the whole, or more


def test_energy_budget_with_a_transmission_counts_it() -> None:
    budget = teaching.energy_budget(Material(kd=(0.5, 0.5, 0.5), ks=(0.2, 0.2, 0.2)),
                                    transmission=(0.2, 0.4, 0.0))
    np.testing.assert_allclose(budget.absorption, (0.1, 0.0, 0.3), atol=1e-15)
    assert budget.over == (False, True, False)
    assert not teaching.energy_budget(Material()).any_over  # OpenGL's default material


def test_energy_budget_reads_the_materials_own_transmission() -> None:
    m = Material(kd=(0.5, 0.2, 0.1), ks=(0.1, 0.1, 0.1), transmission=(0.3, 0.5, 0.95))
    budget = teaching.energy_budget(m)
    assert budget.transmission == (0.3, 0.5, 0.95)
    assert budget.absorption == pytest.approx((0.1, 0.2, 0.0))
    assert budget.over == (False, False, True)
