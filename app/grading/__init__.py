"""Grading exercises: a student writes terms of the lighting equation in GLSL, the lab
grades them against its float64 reference (docs/exercises.md).

catalogue: the exercises (exercises/*.toml) and their scenes; submission: what
a student's file may contain; grading: one submission rendered and measured
(in a child process, worker); runner: the time-limited child, the batch and
the reports; commands: `lightlab exercise ...` and `lightlab grade ...`.
"""
