"""The false-colour tables: small tables of RGB anchors, interpolated
linearly (app.teaching.termviews.false_colour on the CPU, the term-view shader on the
GPU, from this same table).

- VIRIDIS: matplotlib's viridis (CC0, by van der Walt and Smith), 17 samples
  at t = 0, 1/16, ..., 1: perceptually uniform, readable in grey and by
  most colour-blind viewers. For values in [0, 1].
- COOLWARM: Moreland's diverging cool-warm map (matplotlib's "coolwarm"), 9
  samples: blue below the middle, grey at it, red above. For signed values
  in [-1, 1].
"""

from __future__ import annotations

import numpy as np

from app.arrays import FloatArray

VIRIDIS: FloatArray = np.array(
    [
        (0.267004, 0.004874, 0.329415),
        (0.282327, 0.094955, 0.417331),
        (0.278826, 0.175490, 0.483397),
        (0.258965, 0.251537, 0.524736),
        (0.229739, 0.322361, 0.545706),
        (0.199430, 0.387607, 0.554642),
        (0.172719, 0.448791, 0.557885),
        (0.149039, 0.508051, 0.557250),
        (0.127568, 0.566949, 0.550556),
        (0.120638, 0.625828, 0.533488),
        (0.157851, 0.683765, 0.501686),
        (0.246070, 0.738910, 0.452024),
        (0.369214, 0.788888, 0.382914),
        (0.515992, 0.831158, 0.294279),
        (0.678489, 0.863742, 0.189503),
        (0.845561, 0.887322, 0.099702),
        (0.993248, 0.906157, 0.143936),
    ]
)
VIRIDIS.flags.writeable = False

COOLWARM: FloatArray = np.array(
    [
        (0.229806, 0.298718, 0.753683),
        (0.383662, 0.510183, 0.917831),
        (0.554312, 0.690097, 0.995516),
        (0.724041, 0.814910, 0.975651),
        (0.867428, 0.864377, 0.862602),
        (0.959518, 0.766973, 0.674145),
        (0.956653, 0.598034, 0.477302),
        (0.865391, 0.371128, 0.295769),
        (0.705673, 0.015556, 0.150233),
    ]
)
COOLWARM.flags.writeable = False
