"""A class's worth of submissions to every exercise, written for issue 25: right
ones written differently from the solutions, and wrong ones with the mistakes
a student makes. tests/test_submissions.py grades each and holds it to what
it must get: "pass", or a failure that names one of the given terms.

A body is wrapped in the exercise's signature; a text that starts with a
function's header (other qualifiers, or several functions) is the whole file.
"""

from __future__ import annotations

PASS = "pass"
Expect = str | frozenset[str]


def fails(*names: str) -> frozenset[str]:
    return frozenset(names)


DIFFUSE = fails("diffuse", "diffuse()")
SPECULAR_PHONG = fails("specular", "specular_phong()")
SPECULAR_BLINN = fails("specular", "specular_blinn()")

SUBMISSIONS: dict[str, list[tuple[str, str, Expect]]] = {
    "diffuse": [
        ("max", "return max(dot(N, L), 0.0);", PASS),
        ("ternary", "float c = dot(N, L);\nreturn c > 0.0 ? c : 0.0;", PASS),
        ("clamp", "return clamp(dot(N, L), 0.0, 1.0);", PASS),
        ("if", "float c = dot(L, N);\nif (c < 0.0) { c = 0.0; }\nreturn c;", PASS),
        ("by hand", "return max(0.0, N.x * L.x + N.y * L.y + N.z * L.z);", PASS),
        ("qualifiers", "float diffuse(const in vec3 N, in vec3 L) {\n"
                       "    return max(dot(N, L), 0.0);\n}", PASS),
        ("half-sum", "float c = dot(N, L);\nreturn 0.5 * (c + abs(c));", PASS),
        ("no max", "return dot(N, L);", DIFFUSE),
        ("two-sided abs", "return abs(dot(N, L));", DIFFUSE),
        ("a floor of 0.1", "return max(dot(N, L), 0.1);", DIFFUSE),
        ("L reversed", "return max(dot(N, -L), 0.0);", DIFFUSE),
        ("the half vector", "return max(dot(N, normalize(L + vec3(0.0, 0.0, 1.0))), 0.0);",
         DIFFUSE),
        ("squared", "return pow(max(dot(N, L), 0.0), 2.0);", DIFFUSE),
        ("scaled", "return 0.9 * max(dot(N, L), 0.0);", DIFFUSE),
        ("a step", "return dot(N, L) > 0.0 ? 1.0 : 0.0;", DIFFUSE),
        ("cos of the cosine", "return max(cos(dot(N, L)), 0.0);", DIFFUSE),
    ],
    "specular-phong": [
        ("reflect", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 R = reflect(-L, N);\n"
                    "return pow(max(dot(R, V), 0.0), n);", PASS),
        ("by hand", "float nl = dot(N, L);\nif (nl <= 0.0) { return 0.0; }\n"
                    "vec3 R = 2.0 * nl * N - L;\nreturn pow(max(dot(R, V), 0.0), n);", PASS),
        ("exp2 of log2", "if (dot(N, L) <= 0.0) return 0.0;\n"
                         "float rv = max(dot(reflect(-L, N), V), 0.0);\n"
                         "return rv > 0.0 ? exp2(n * log2(rv)) : 0.0;", PASS),
        ("the lab's guard", "if (dot(N, L) <= 0.0) return 0.0;\n"
                            "return pow_guarded(max(dot(2.0 * dot(N, L) * N - L, V), 0.0), n);",
         PASS),
        ("both tests first", "float nl = dot(N, L);\nvec3 R = normalize(2.0 * nl * N - L);\n"
                             "float rv = dot(R, V);\nif (nl <= 0.0 || rv <= 0.0) return 0.0;\n"
                             "return pow(rv, n);", PASS),
        ("qualifiers", "float specular_phong(in vec3 N, in vec3 L, in vec3 V, in float n) {\n"
                       "    if (dot(N, L) <= 0.0) return 0.0;\n"
                       "    return pow(max(dot(reflect(-L, N), V), 0.0), n);\n}", PASS),
        ("clamp", "if (dot(N, L) > 0.0) {\n    vec3 R = reflect(-L, N);\n"
                  "    return pow(clamp(dot(R, V), 0.0, 1.0), n);\n}\nreturn 0.0;", PASS),
        ("no N·L guard", "vec3 R = reflect(-L, N);\nreturn pow(max(dot(R, V), 0.0), n);",
         SPECULAR_PHONG),
        ("max after pow", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 R = reflect(-L, N);\n"
                          "return max(pow(dot(R, V), n), 0.0);", SPECULAR_PHONG),
        ("V on the z axis", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 R = reflect(-L, N);\n"
                            "return pow(max(dot(R, vec3(0.0, 0.0, 1.0)), 0.0), n);",
         SPECULAR_PHONG),
        ("Blinn's instead", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 H = normalize(L + V);\n"
                            "return pow(max(dot(N, H), 0.0), n);", SPECULAR_PHONG),
        ("R the wrong way", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 R = reflect(L, N);\n"
                            "return pow(max(dot(R, V), 0.0), n);", SPECULAR_PHONG),
        ("n ignored", "if (dot(N, L) <= 0.0) return 0.0;\n"
                      "return pow(max(dot(reflect(-L, N), V), 0.0), 10.0);", SPECULAR_PHONG),
        ("n doubled", "if (dot(N, L) <= 0.0) return 0.0;\n"
                      "return pow(max(dot(reflect(-L, N), V), 0.0), 2.0 * n);", SPECULAR_PHONG),
        ("no clamp", "if (dot(N, L) <= 0.0) return 0.0;\nreturn pow(dot(reflect(-L, N), V), n);",
         SPECULAR_PHONG),
        ("R·L", "if (dot(N, L) <= 0.0) return 0.0;\n"
                "return pow(max(dot(reflect(-L, N), L), 0.0), n);", SPECULAR_PHONG),
    ],
    "blinn": [
        ("normalize", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 H = normalize(L + V);\n"
                      "return pow(max(dot(N, H), 0.0), n);", PASS),
        ("divide by the length", "if (dot(N, L) <= 0.0) return 0.0;\n"
                                 "vec3 H = (L + V) / length(L + V);\n"
                                 "return pow(max(dot(N, H), 0.0), n);", PASS),
        ("qualifiers", "float specular_blinn(const vec3 N, in vec3 L, in vec3 V, const float n) {\n"
                       "    if (dot(N, L) <= 0.0) return 0.0;\n"
                       "    return pow(max(dot(N, safe_normalize(L + V)), 0.0), n);\n}", PASS),
        ("one line", "float nh = dot(N, normalize(L + V));\n"
                     "return dot(N, L) > 0.0 && nh > 0.0 ? pow(nh, n) : 0.0;", PASS),
        ("the lab's guard", "if (dot(N, L) <= 0.0) return 0.0;\n"
                            "return pow_guarded(max(dot(N, safe_normalize(L + V)), 0.0), n);",
         PASS),
        ("inversesqrt", "if (dot(N, L) <= 0.0) { return 0.0; }\nvec3 H = L + V;\n"
                        "H *= inversesqrt(dot(H, H));\nreturn pow(max(0.0, dot(H, N)), n);", PASS),
        ("no N·L guard", "vec3 H = normalize(L + V);\nreturn pow(max(dot(N, H), 0.0), n);",
         SPECULAR_BLINN),
        ("Phong's R·V", "if (dot(N, L) <= 0.0) return 0.0;\n"
                        "return pow(max(dot(reflect(-L, N), V), 0.0), n);", SPECULAR_BLINN),
        ("L - V", "if (dot(N, L) <= 0.0) return 0.0;\nvec3 H = normalize(L - V);\n"
                  "return pow(max(dot(N, H), 0.0), n);", SPECULAR_BLINN),
        ("H not normalised", "if (dot(N, L) <= 0.0) return 0.0;\n"
                             "return pow(max(dot(N, L + V), 0.0), n);", SPECULAR_BLINN),
        ("V on the z axis", "if (dot(N, L) <= 0.0) return 0.0;\n"
                            "vec3 H = normalize(L + vec3(0.0, 0.0, 1.0));\n"
                            "return pow(max(dot(N, H), 0.0), n);", SPECULAR_BLINN),
        ("a quarter of n", "if (dot(N, L) <= 0.0) return 0.0;\n"
                           "return pow(max(dot(N, normalize(L + V)), 0.0), 0.25 * n);",
         SPECULAR_BLINN),
        ("max after pow", "if (dot(N, L) <= 0.0) return 0.0;\n"
                          "return max(pow(dot(N, normalize(L + V)), n), 0.0);", SPECULAR_BLINN),
        ("N·V", "if (dot(N, L) <= 0.0) return 0.0;\nreturn pow(max(dot(N, V), 0.0), n);",
         SPECULAR_BLINN),
        ("the guard on V", "if (dot(N, V) <= 0.0) return 0.0;\n"
                           "return pow(max(dot(N, normalize(L + V)), 0.0), n);", SPECULAR_BLINN),
    ],
    "ambient": [
        ("one line", "return ka_La + kd_Ld * diffuse(N, L)\n"
                     "       + ks_Ls * specular(N, L, V, u_shininess);", PASS),
        ("max by hand", "return ka_La + kd_Ld * max(dot(N, L), 0.0)\n"
                        "       + ks_Ls * specular(N, L, V, u_shininess);", PASS),
        ("step by step", "vec3 c = vec3(0.0);\nc += ka_La;\nc += diffuse(N, L) * kd_Ld;\n"
                         "c += specular(N, L, V, u_shininess) * ks_Ls;\nreturn c;", PASS),
        ("qualifiers", "vec3 light_terms(in vec3 N, in vec3 L, in vec3 V, const vec3 ka_La,\n"
                       "                 const vec3 kd_Ld, const vec3 ks_Ls) {\n"
                       "    return ka_La + kd_Ld * diffuse(N, L) + ks_Ls * specular(N, L, V, "
                       "u_shininess);\n}", PASS),
        ("Blinn by hand", "float s = dot(N, L) > 0.0\n"
                          "    ? pow(max(dot(N, normalize(L + V)), 0.0), u_shininess) : 0.0;\n"
                          "return ka_La + kd_Ld * diffuse(N, L) + ks_Ls * s;", PASS),
        ("names of their own", "vec3 ambient = ka_La;\nvec3 diff = kd_Ld * diffuse(N, L);\n"
                               "vec3 spec = ks_Ls * specular(N, L, V, u_shininess);\n"
                               "return spec + diff + ambient;", PASS),
        ("no ambient", "return kd_Ld * diffuse(N, L) + ks_Ls * specular(N, L, V, u_shininess);",
         fails("ambient", "light_terms()")),
        ("ambient times N·L", "return ka_La * diffuse(N, L) + kd_Ld * diffuse(N, L)\n"
                              "       + ks_Ls * specular(N, L, V, u_shininess);",
         fails("ambient", "light_terms()")),
        ("L and V swapped", "return ka_La + kd_Ld * diffuse(N, L) + ks_Ls * specular(N, V, L, "
                            "u_shininess);", fails("specular", "light_terms()")),
        ("the share clamped", "return clamp(ka_La + kd_Ld * diffuse(N, L)\n"
                              "             + ks_Ls * specular(N, L, V, u_shininess), 0.0, 1.0);",
         fails("ambient", "diffuse", "specular", "light_terms()")),
        ("specular times N·L", "return ka_La + kd_Ld * diffuse(N, L)\n"
                               "       + ks_Ls * specular(N, L, V, u_shininess) * diffuse(N, L);",
         fails("specular", "light_terms()")),
        ("ambient twice", "return 2.0 * ka_La + kd_Ld * diffuse(N, L)\n"
                          "       + ks_Ls * specular(N, L, V, u_shininess);",
         fails("ambient", "light_terms()")),
        ("two-sided diffuse", "return ka_La + kd_Ld * abs(dot(N, L))\n"
                              "       + ks_Ls * specular(N, L, V, u_shininess);",
         fails("diffuse", "light_terms()")),
        ("no specular", "return ka_La + kd_Ld * diffuse(N, L);",
         fails("specular", "light_terms()")),
        ("a fixed exponent", "return ka_La + kd_Ld * diffuse(N, L)\n"
                             "       + ks_Ls * specular(N, L, V, 10.0);",
         fails("specular", "light_terms()")),
    ],
}

_TO_LIGHT = ("vec3 to_light(vec3 light_position, vec3 P, vec3 N, out float d) {\n"
             "    vec3 D = light_position - P;\n    d = length(D);\n"
             "    return d > 0.0 ? D / d : N;\n}\n")
_ATTENUATION = ("float attenuation(vec3 k, float d) {\n"
                "    return 1.0 / (k.x + k.y * d + k.z * d * d);\n}\n")
_SPOT = ("float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
         "    float c = dot(-L, axis);\n    if (c < cos_cutoff) return 0.0;\n"
         "    return pow(max(c, 0.0), p);\n}\n")


def _spot(to_light: str = _TO_LIGHT, attenuation: str = _ATTENUATION, spot: str = _SPOT) -> str:
    return to_light + attenuation + spot


SPOT_FAIL = fails("point light", "spot light", "ambient", "to_light()", "attenuation()",
                  "spot_warn()")
SUBMISSIONS["spotlight"] = [
    ("as the solution, laid out differently", _spot(), PASS),
    ("normalize and distance", _spot(to_light=(
        "vec3 to_light(vec3 light_position, vec3 P, vec3 N, out float d) {\n"
        "    d = distance(light_position, P);\n"
        "    return d > 0.0 ? normalize(light_position - P) : N;\n}\n")), PASS),
    ("Horner's attenuation", _spot(attenuation=(
        "float attenuation(vec3 k, float d) {\n"
        "    return 1.0 / (k.x + d * (k.y + d * k.z));\n}\n")), PASS),
    ("a dot for the quadratic", _spot(attenuation=(
        "float attenuation(vec3 k, float d) {\n"
        "    return 1.0 / dot(k, vec3(1.0, d, d * d));\n}\n")), PASS),
    ("the cone by angle", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    float c = dot(-L, axis);\n"
        "    if (acos(clamp(c, -1.0, 1.0)) > acos(cos_cutoff)) return 0.0;\n"
        "    return pow(max(c, 0.0), p);\n}\n")), PASS),
    ("qualifiers", _spot(spot=(
        "float spot_warn(const in vec3 axis, in vec3 L, in float cos_cutoff, const float p) {\n"
        "    float c = -dot(L, axis);\n"
        "    return c >= cos_cutoff ? pow(max(c, 0.0), p) : 0.0;\n}\n")),
     PASS),
    ("to the surface, not the light", _spot(to_light=(
        "vec3 to_light(vec3 light_position, vec3 P, vec3 N, out float d) {\n"
        "    vec3 D = P - light_position;\n    d = length(D);\n"
        "    return d > 0.0 ? D / d : N;\n}\n")), SPOT_FAIL),
    ("kq times d, not d²", _spot(attenuation=(
        "float attenuation(vec3 k, float d) {\n"
        "    return 1.0 / (k.x + k.y * d + k.z * d);\n}\n")), SPOT_FAIL),
    ("multiplied, not divided", _spot(attenuation=(
        "float attenuation(vec3 k, float d) {\n"
        "    return k.x + k.y * d + k.z * d * d;\n}\n")), SPOT_FAIL),
    ("no cutoff", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    return pow(max(dot(-L, axis), 0.0), p);\n}\n")), SPOT_FAIL),
    ("L along the axis", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    float c = dot(L, axis);\n    if (c < cos_cutoff) return 0.0;\n"
        "    return pow(max(c, 0.0), p);\n}\n")), SPOT_FAIL),
    ("the cutoff the wrong way", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    float c = dot(-L, axis);\n    if (c > cos_cutoff) return 0.0;\n"
        "    return pow(max(c, 0.0), p);\n}\n")), SPOT_FAIL),
    ("p ignored", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    float c = dot(-L, axis);\n    if (c < cos_cutoff) return 0.0;\n"
        "    return max(c, 0.0);\n}\n")), SPOT_FAIL),
    ("d never set", _spot(to_light=(
        "vec3 to_light(vec3 light_position, vec3 P, vec3 N, out float d) {\n"
        "    d = 1.0;\n    return normalize(light_position - P);\n}\n")), SPOT_FAIL),
    ("the cutoff in degrees", _spot(spot=(
        "float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {\n"
        "    float c = dot(-L, axis);\n    if (degrees(acos(c)) > cos_cutoff) return 0.0;\n"
        "    return pow(max(c, 0.0), p);\n}\n")), SPOT_FAIL),
]

_SHADE_RIGHT = """
vec3 I = u_ambient_term;
float d;
vec3 L = to_light(u_point_position[0], P, N, d);
I += attenuation(u_point_attenuation[0], d) * (u_point_ka_La[0] + u_point_kd_Ld[0] * diffuse(N, L)
     + u_point_ks_Ls[0] * specular(N, L, V, u_shininess));
L = to_light(u_spot_position[0], P, N, d);
I += attenuation(u_spot_attenuation[0], d)
     * spot_warn(u_spot_axis[0], L, u_spot_cos_cutoff[0], u_spot_exponent[0])
     * (u_spot_ka_La[0] + u_spot_kd_Ld[0] * diffuse(N, L)
        + u_spot_ks_Ls[0] * specular(N, L, V, u_shininess));
return I;
"""


def _shade(old: str, new: str) -> str:
    assert old in _SHADE_RIGHT, old
    return _SHADE_RIGHT.replace(old, new)


WHOLE_FAIL = fails("ambient", "point light", "spot light")
SUBMISSIONS["whole-light"] = [
    ("one sum", _SHADE_RIGHT, PASS),
    ("the spot first", """
float d1, d2;
vec3 Ls = to_light(u_spot_position[0], P, N, d1);
vec3 Lp = to_light(u_point_position[0], P, N, d2);
float spot = attenuation(u_spot_attenuation[0], d1)
             * spot_warn(u_spot_axis[0], Ls, u_spot_cos_cutoff[0], u_spot_exponent[0]);
float point = attenuation(u_point_attenuation[0], d2);
vec3 s = u_spot_ka_La[0] + u_spot_kd_Ld[0] * diffuse(N, Ls)
         + u_spot_ks_Ls[0] * specular(N, Ls, V, u_shininess);
vec3 p = u_point_ka_La[0] + u_point_kd_Ld[0] * diffuse(N, Lp)
         + u_point_ks_Ls[0] * specular(N, Lp, V, u_shininess);
return u_ambient_term + spot * s + point * p;
""", PASS),
    ("attenuation by hand", _shade("I += attenuation(u_point_attenuation[0], d) *",
                                   "vec3 k = u_point_attenuation[0];\n"
                                   "I += 1.0 / (k.x + k.y * d + k.z * d * d) *"), PASS),
    ("diffuse by hand", _shade("u_point_kd_Ld[0] * diffuse(N, L)",
                               "u_point_kd_Ld[0] * max(dot(N, L), 0.0)"), PASS),
    ("qualifiers", "vec3 shade(in vec3 P, in vec3 N, const vec3 V) {" + _SHADE_RIGHT + "}", PASS),
    ("parts named", """
vec3 total = vec3(0.0);
total += u_ambient_term;
float dist;
vec3 toPoint = to_light(u_point_position[0], P, N, dist);
float attP = attenuation(u_point_attenuation[0], dist);
total += attP * u_point_ka_La[0];
total += attP * u_point_kd_Ld[0] * diffuse(N, toPoint);
total += attP * u_point_ks_Ls[0] * specular(N, toPoint, V, u_shininess);
vec3 toSpot = to_light(u_spot_position[0], P, N, dist);
float attS = attenuation(u_spot_attenuation[0], dist)
             * spot_warn(u_spot_axis[0], toSpot, u_spot_cos_cutoff[0], u_spot_exponent[0]);
total += attS * (u_spot_ka_La[0] + u_spot_kd_Ld[0] * diffuse(N, toSpot));
total += attS * u_spot_ks_Ls[0] * specular(N, toSpot, V, u_shininess);
return total;
""", PASS),
    ("the global ambient attenuated", _shade("vec3 I = u_ambient_term;\nfloat d;\n"
                                             "vec3 L = to_light(u_point_position[0], P, N, d);",
                                             "vec3 I = vec3(0.0);\nfloat d;\n"
                                             "vec3 L = to_light(u_point_position[0], P, N, d);\n"
                                             "I += attenuation(u_point_attenuation[0], d) "
                                             "* u_ambient_term;"), fails("ambient")),
    ("the light's ambient not attenuated", _shade(
        "I += attenuation(u_point_attenuation[0], d) * (u_point_ka_La[0] +",
        "I += u_point_ka_La[0];\nI += attenuation(u_point_attenuation[0], d) * ("),
     fails("ambient")),
    ("no spot factor", _shade("* spot_warn(u_spot_axis[0], L, u_spot_cos_cutoff[0], "
                              "u_spot_exponent[0])\n", ""), fails("spot light", "ambient")),
    ("the point light not attenuated", _shade("I += attenuation(u_point_attenuation[0], d) *",
                                              "I += 1.0 *"), fails("point light", "ambient")),
    ("the spot at the point's place", _shade("L = to_light(u_spot_position[0], P, N, d);",
                                             "L = to_light(u_point_position[0], P, N, d);"),
     fails("spot light", "ambient")),
    ("no max on N·L", _shade("u_point_kd_Ld[0] * diffuse(N, L)", "u_point_kd_Ld[0] * dot(N, L)"),
     fails("point light")),
    ("no global ambient", _shade("vec3 I = u_ambient_term;", "vec3 I = vec3(0.0);"),
     fails("ambient")),
    ("twice the exponent", _shade("u_point_ks_Ls[0] * specular(N, L, V, u_shininess)",
                                  "u_point_ks_Ls[0] * specular(N, L, V, 2.0 * u_shininess)"),
     fails("point light")),
    ("the point light twice", _shade("return I;",
                                     "L = to_light(u_point_position[0], P, N, d);\n"
                                     "I += attenuation(u_point_attenuation[0], d) "
                                     "* u_point_kd_Ld[0] * diffuse(N, L);\nreturn I;"),
     fails("point light")),
]
