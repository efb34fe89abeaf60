"""Invalid input is rejected at load with one clear line naming file and key;
the extreme but valid values the stability catalogue draws are accepted."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.model.limits import MIN_NEAR, MIN_SCALE
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from tests.test_presets import assert_one_line_error

SPOT = "[[lights]]\ntype = 'spot'\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\n"
POINT = "[[lights]]\ntype = 'point'\n"

BAD = [
    # negative coefficients
    ("[[objects]]\nmaterial = { ka = [0.1, -0.2, 0.1] }",
     "objects[0].material.ka[1]: expected a number in [0, 1], got -0.2"),
    ("[[objects]]\nmaterial = { ks = -1 }",
     "objects[0].material.ks[0]: expected a number in [0, 1]"),
    ("[[objects]]\nmaterial = { shininess = -1 }",
     "objects[0].material.shininess: expected a number in [0, 100000], got -1"),
    ("[[objects]]\nmaterial = { emission = -0.1 }", "objects[0].material.emission[0]: expected"),
    (POINT + "attenuation = [1, -0.5, 0]",
     "lights[0].attenuation[1]: expected a number in [0, 1e+06], got -0.5"),
    ("[[lights]]\nintensity = -2", "lights[0].intensity: expected a number in [0, 1e+06], got -2"),
    ("[[lights]]\ncolor = [1, -1, 1]", "lights[0].color[1]: expected a number in [0, 1e+06]"),
    (SPOT + "spot_exponent = -3", "lights[0].spot_exponent: expected a number in [0, 10000]"),
    ("[shading]\nglobal_ambient = -0.2", "shading.global_ambient[0]: expected a number in [0"),
    # NaN and infinity, wherever a number goes
    ("[[objects]]\nmaterial = { kd = [0.5, nan, 0.5] }",
     "objects[0].material.kd[1]: expected a finite number, got nan"),
    (POINT + "position = [0, nan, 0]", "lights[0].position[1]: expected a finite number, got nan"),
    (POINT + "attenuation = [inf, 0, 0]", "lights[0].attenuation[0]: expected a finite number"),
    ("[camera]\neye = [0, 0, -inf]", "camera.eye[2]: expected a finite number, got -inf"),
    (SPOT + "spot_cutoff = nan", "lights[0].spot_cutoff: expected a finite number, got nan"),
    # zero directions
    (SPOT.replace("[0, -1, 0]", "[0, 0, 0]"),
     "lights[0].direction: expected a non-zero vector, got [0, 0, 0]"),
    ("[[lights]]\ndirection = [1e-13, 0, 0]", "lights[0].direction: expected a non-zero vector"),
    ("[camera]\nup = [0, 0, 0]", "camera.up: expected a non-zero vector, got [0, 0, 0]"),
    ("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]", "camera.target: expected a point other"),
    # the cone: [0, 90] (GL's 180, "no cone", is a point light here)
    (SPOT + "spot_cutoff = -1", "lights[0].spot_cutoff: expected a number in [0, 90], got -1"),
    (SPOT + "spot_cutoff = 90.5", "lights[0].spot_cutoff: expected a number in [0, 90], got 90.5"),
    (SPOT + "spot_cutoff = 180", "lights[0].spot_cutoff: expected a number in [0, 90], got 180"),
    # attenuation that is zero everywhere: 1/0 at every distance
    (SPOT + "attenuation = [0, 0, 0]",
     "lights[0].attenuation: expected at least one of kc, kl, kq to be positive"),
    # depth and the normal matrix
    ("[camera]\nnear = 0.0", "camera.near: expected a number in [0.0001, 1e+06], got 0"),
    ("[camera]\nnear = 1e-5", "camera.near: expected a number in [0.0001, 1e+06], got 1e-05"),
    ("[[objects]]\ntransform = { scale = [1, 1e-9, 1] }",
     "objects[0].transform.scale[1]: expected at least 1e-06 (the normal matrix divides by it)"),
]


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m.split(":")[0] + " " + m[-12:]
                                                         for _, m in BAD])
def test_invalid_input_is_one_clear_line(tmp_path: Path, text: str, message: str) -> None:
    assert_one_line_error(tmp_path, text, message)


@pytest.mark.parametrize(("assignment", "message"), [
    ("material.shininess=nan", "--set: objects[0].material.shininess: expected a finite number"),
    ("light.direction=[0, 0, 0]", "--set: lights[0].direction: expected a non-zero vector"),
    ("light.spot_cutoff=91", "--set: lights[0].spot_cutoff: expected a number in [0, 90]"),
    ("material.kd=-0.1", "--set: objects[0].material.kd[0]: expected a number in [0, 1]"),
])
def test_overrides_are_validated_too(assignment: str, message: str) -> None:
    with pytest.raises(PresetError) as err:
        presets.apply_override(presets.from_dict({}), assignment)
    assert message in str(err.value), str(err.value)


GOOD = [
    SPOT + "spot_cutoff = 0",
    SPOT + "spot_cutoff = 90\nspot_exponent = 1e3",
    "[[objects]]\nmaterial = { shininess = 1e5, kd = 1, ks = 1 }",
    "[[objects]]\nmaterial = { shininess = 1e-6 }",
    POINT + "attenuation = [0, 0, 1]\nintensity = 1e6",
    POINT + "attenuation = [1e6, 1e6, 1e6]\nintensity = 1e-8",
    f"[camera]\nnear = {MIN_NEAR}\nfar = 1e6",
    f"[[objects]]\ntransform = {{ scale = [1000, 1, {MIN_SCALE}] }}",
    "\n".join(["[[lights]]\nintensity = 1e6"] * 8),
]


@pytest.mark.parametrize("text", GOOD, ids=range(len(GOOD)))
def test_extreme_valid_values_load(text: str) -> None:
    presets.loads(text, "good.toml")
