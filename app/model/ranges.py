"""A number's valid interval (app.model.fields declares one per field)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    low: float
    high: float
    low_open: bool = False  # the low end itself is not allowed (e.g. a scale of 0)

    def contains(self, x: float) -> bool:
        above = x > self.low if self.low_open else x >= self.low
        return above and x <= self.high

    def describe(self) -> str:
        left = "(" if self.low_open else "["
        return f"a number in {left}{self.low:g}, {self.high:g}]"
