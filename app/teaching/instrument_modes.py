"""The names of the teaching instruments' modes: what the Split and term views
panel offers, and what a lecture's step may ask for (app/content/lectures.py).
The GUI draws them (app/state/instruments.py); here they are only words."""

from __future__ import annotations

from enum import StrEnum


class SplitMode(StrEnum):
    OFF = "off"
    GOURAUD_PHONG = "gouraud | phong"
    PHONG_BLINN = "phong | blinn"
    ONE_TWO = "one-sided | two-sided"
    SCENE_PRESET = "scene | preset"


class TermMode(StrEnum):
    OFF = "lit colour"
    N_DOT_L = "N.L"
    R_DOT_V = "R.V"
    N_DOT_H = "N.H"
    OVEREXPOSURE = "overexposure"
