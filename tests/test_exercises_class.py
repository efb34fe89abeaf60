"""A class's submissions to specular-phong, right and wrong mixed, and what each must get.

`make_class(folder, count)` writes them; the test grades ten as the teacher
would. By hand, the whole class of forty (an endless loop among them):

    python tests/test_exercises_class.py submissions 40
    lightlab grade submissions/*.glsl --exercise specular-phong --report class.csv
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

from app.cli import main

SIGNATURE = "float specular_phong(vec3 N, vec3 L, vec3 V, float n) {{\n{}\n}}\n"
RIGHT = [
    "    float nl = dot(N, L);\n    if (nl <= 0.0) return 0.0;\n"
    "    vec3 R = 2.0 * nl * N - L;\n    return pow(max(dot(R, V), 0.0), n);",
    "    if (dot(N, L) <= 0.0) { return 0.0; }\n    vec3 R = reflect(-L, N);\n"
    "    return pow(max(dot(R, V), 0.0), n);",
    "    float nl = max(dot(N, L), 0.0);\n    if (nl == 0.0) return 0.0;\n"
    "    vec3 R = normalize(2.0 * nl * N - L);\n    return pow(max(dot(R, V), 0.0), n);",
    "    // the lab's helper for the power\n    if (dot(N, L) <= 0.0) return 0.0;\n"
    "    return pow_guarded(max(dot(2.0 * dot(N, L) * N - L, V), 0.0), n);",
]
GUARD = "    if (dot(N, L) <= 0.0) return 0.0;\n"
WRONG = {  # the mistake -> (status, body)
    "specular on for N.L <= 0": ("fail", "    vec3 R = 2.0 * dot(N, L) * N - L;\n"
                                 "    return pow(max(dot(R, V), 0.0), n);"),
    "R built from V": ("fail", GUARD + "    vec3 R = reflect(-V, N);\n"
                       "    return pow(max(dot(R, V), 0.0), n);"),
    "pow of a negative cosine": ("fail", GUARD + "    vec3 R = reflect(-L, N);\n"
                                 "    return pow(dot(R, V), n);"),
    "R not normalised": ("fail", GUARD + "    vec3 R = 2.0 * N - L;\n"
                         "    return pow(max(dot(R, V), 0.0), n);"),
    "reflect's sign": ("fail", GUARD + "    vec3 R = reflect(L, N);\n"
                       "    return pow(max(dot(R, V), 0.0), n);"),
    "no exponent": ("fail", GUARD + "    vec3 R = reflect(-L, N);\n"
                    "    return max(dot(R, V), 0.0);"),
    "Blinn instead": ("fail", GUARD + "    return pow(max(dot(N, normalize(L + V)), 0.0), n);"),
    "a missing ;": ("compile error", "    vec3 R = reflect(-L, N)\n"
                    "    return pow(max(dot(R, V), 0.0), n);"),
    "R undeclared": ("compile error", "    return pow(max(dot(R, V), 0.0), n);"),
}
FORBIDDEN = {
    "a uniform": "uniform float boost;\n" + SIGNATURE.format("    return boost;"),
    "a main": SIGNATURE.format("    return 0.0;") + "void main() {}\n",
    "an #extension": "#extension GL_ARB_gpu_shader5 : enable\n"
                     + SIGNATURE.format("    return 0.0;"),
    "a helper": "float helper(float x) { return x; }\n"
                + SIGNATURE.format("    return helper(0.0);"),
}
# Endless for a grader: llvmpipe caps a loop at 65535 rounds, so each round is heavy.
ENDLESS = SIGNATURE.format("    float x = dot(N, L);\n    for (int i = 0; i < 1000000000; ++i) { "
                           + "x = x + sin(x) * cos(x + N.x); " * 40 + "}\n    return x;")


def make_class(folder: Path, count: int) -> dict[str, tuple[str, str]]:
    """`count` submissions in `folder`; file name -> (the status it must get, what it is).
    Four in ten are right; the last of forty loops for ever."""
    expected: dict[str, tuple[str, str]] = {}
    folder.mkdir(parents=True, exist_ok=True)
    wrong, forbidden = list(WRONG), list(FORBIDDEN)
    for i in range(count):
        kind = i % 10
        data: bytes
        if kind < 4:
            status, label = "pass", "right"
            data = SIGNATURE.format(RIGHT[(i // 10 + kind) % len(RIGHT)]).encode()
        elif kind < 8:
            label = wrong[(i * 7 + kind) % len(wrong)]
            status, body = WRONG[label]
            data = SIGNATURE.format(body).encode()
        elif kind == 8:
            label, status = forbidden[(i // 10) % len(forbidden)], "refused"
            data = FORBIDDEN[label].encode()
        elif i == 39:
            label, status, data = "an endless loop", "timed out", ENDLESS.encode()
        else:
            label, status, data = "not text", "refused", b"\x00\xff\xfe"
        name = f"student-{i + 1:02d}.glsl"
        (folder / name).write_bytes(data)
        expected[name] = (status, label)
    return expected


def test_a_class_of_ten_gets_the_right_rows(tmp_path: Path) -> None:
    expected = make_class(tmp_path / "submissions", 10)
    out = tmp_path / "class.csv"
    files = sorted(str(p) for p in (tmp_path / "submissions").iterdir())
    assert main(["grade", *files, "--exercise", "specular-phong", "--report", str(out),
                 "--jobs", "2"]) == 1
    rows = list(csv.DictReader(out.open()))
    assert [Path(r["file"]).name for r in rows] == sorted(expected)  # in order, all of them
    for row in rows:
        status, label = expected[Path(row["file"]).name]
        assert row["status"] == status, (label, row)
        if status == "fail":
            assert row["failing"] == "specular", (label, row)


if __name__ == "__main__":
    folder, count = Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 40
    made = make_class(folder, count)
    (folder / "expected.json").write_text(json.dumps(made, indent=1))
    print(f"{len(made)} submissions in {folder}, what each must get in {folder}/expected.json")
