// The lab's lighting equation, one function per term (docs/lighting-model.md).
// app/reference/terms.py is the same equation in float64 numpy with the same names.
//
// Options: every #define a scene sets (SHADING, SPECULAR, NUM_POINT, ...) is
// declared once, as a field of app.model.variants.Variant, and arrives here in
// the generated header below, with its default, its enum codes and its form in
// code: OPT_X (COUNT_X and SLOTS_X for a light count), a compile-time constant
// in a specialised build and the uniform u_x in the all-features baseline
// (UBER, docs/variants.md). What each option means is written here: HAS_X, USE_X.
// FROM_PYTHON: a constant only Python sets (app/render/features.py), each with
// one home there.
#define MAX_LIGHTS FROM_PYTHON  // app.model.scene.MAX_LIGHTS
#define ATTENUATION_MIN_DENOMINATOR FROM_PYTHON  // app.model.floors
#include "generated/options.glsl"

// OUTPUT is what the fragment stage writes: the lit colour, or a teaching view
// of one part of the equation (the GUI's term views, app.teaching.termviews for
// the CPU side). Like SHADING it is compile-time even in the baseline: a view,
// not a value. Shading frequency stays compile-time too: `flat` and `smooth`
// are qualifiers, not values.

// ---------------------------------------------------------------- features
//
// Each feature is written once, as `if (USE_X)`. In a specialised build USE_X
// is a compile-time constant, so the compiler folds the test away; in the
// baseline it reads a uniform. Code and uniforms that only a feature needs sit
// inside `#if HAS_X` as well (HAS_X: compiled at all), so a scene that does
// not use the feature hands the compiler none of its text (the assembler
// drops inactive #if branches). Rule: HAS_ in #if, USE_ in code.

// Compiled at all (for #if): always in the baseline, else when the scene uses it.
#define HAS_SIDES_TWO (UBER || SIDES == SIDES_TWO)
#define HAS_LOCAL_VIEWER (UBER || LOCAL_VIEWER)
#define HAS_ATTENUATION (UBER || ATTENUATION)
#define HAS_LIGHT_AMBIENT (UBER || (TERM_AMBIENT && LIGHT_AMBIENT))
#define HAS_EMISSION (UBER || (TERM_EMISSION && EMISSION))
#define HAS_AMBIENT (UBER || TERM_AMBIENT)
#define HAS_DIFFUSE (UBER || TERM_DIFFUSE)
#define HAS_SPECULAR (UBER || TERM_SPECULAR)

// On at this point (for code): constants in a specialised build.
#define USE_BLINN (OPT_SPECULAR == SPECULAR_BLINN)
#define USE_SIDES_TWO (OPT_SIDES == SIDES_TWO)
#define USE_SIDES_ABS (OPT_SIDES == SIDES_ABS)
#define USE_LOCAL_VIEWER (OPT_LOCAL_VIEWER != 0)
#define USE_ATTENUATION (OPT_ATTENUATION != 0)
#define USE_LIGHT_AMBIENT (OPT_TERM_AMBIENT != 0 && OPT_LIGHT_AMBIENT != 0)
#define USE_EMISSION (OPT_TERM_EMISSION != 0 && OPT_EMISSION != 0)
#define USE_AMBIENT (OPT_TERM_AMBIENT != 0)
#define USE_DIFFUSE (OPT_TERM_DIFFUSE != 0)
#define USE_SPECULAR (OPT_TERM_SPECULAR != 0)
#define USE_CLAMP (OPT_CLAMP != 0)

// Only point and spot lights and a local viewer need the surface position.
// A term view of a point or spot light needs it too.
#define NEEDS_POSITION (HAS_LOCAL_VIEWER || SLOTS_POINT > 0 || SLOTS_SPOT > 0 || OUTPUT != OUTPUT_TOTAL)

// Flat shading hands the provoking vertex's colour to the whole triangle.
#if SHADING == SHADING_FLAT
#define INTERP flat
#else
#define INTERP smooth
#endif

// ---------------------------------------------------------------- uniforms
//
// A product of a material colour and a light colour (ka Ia, kd Ld, ks Ls) is
// the same at every point of an object, so the renderer forms it once per
// object and each pixel multiplies only by the geometric factors.

#if HAS_LOCAL_VIEWER
uniform vec3 u_eye;       // camera position (local viewer)
#endif
uniform vec3 u_view_dir;  // unit, scene towards camera (infinite viewer)
#if HAS_AMBIENT
uniform vec3 u_ambient_term;  // ka Ia: Ia is the global ambient plus ambient lights
#endif
#if HAS_EMISSION
uniform vec3 u_ke;            // emission
#endif
#if HAS_SPECULAR
uniform float u_shininess;    // the specular exponent n
#endif

#if SLOTS_DIRECTIONAL > 0
uniform vec3 u_dir_L[SLOTS_DIRECTIONAL];  // unit, towards the light: -direction
uniform vec3 u_dir_kd_Ld[SLOTS_DIRECTIONAL];
uniform vec3 u_dir_ks_Ls[SLOTS_DIRECTIONAL];
#if HAS_LIGHT_AMBIENT
uniform vec3 u_dir_ka_La[SLOTS_DIRECTIONAL];
#endif
#endif

#if SLOTS_POINT > 0
uniform vec3 u_point_position[SLOTS_POINT];
uniform vec3 u_point_kd_Ld[SLOTS_POINT];
uniform vec3 u_point_ks_Ls[SLOTS_POINT];
#if HAS_LIGHT_AMBIENT
uniform vec3 u_point_ka_La[SLOTS_POINT];
#endif
#if HAS_ATTENUATION
uniform vec3 u_point_attenuation[SLOTS_POINT];  // kc, kl, kq
#endif
#endif

#if SLOTS_SPOT > 0
uniform vec3 u_spot_position[SLOTS_SPOT];
uniform vec3 u_spot_axis[SLOTS_SPOT];  // unit
uniform float u_spot_cos_cutoff[SLOTS_SPOT];
uniform float u_spot_exponent[SLOTS_SPOT];  // Warn's p
uniform vec3 u_spot_kd_Ld[SLOTS_SPOT];
uniform vec3 u_spot_ks_Ls[SLOTS_SPOT];
#if HAS_LIGHT_AMBIENT
uniform vec3 u_spot_ka_La[SLOTS_SPOT];
#endif
#if HAS_ATTENUATION
uniform vec3 u_spot_attenuation[SLOTS_SPOT];
#endif
#endif

// ---------------------------------------------------------------- terms

// normalize() of a zero vector is undefined (NaN on most GPUs): return zero,
// so the terms using it vanish instead of poisoning the sum.
vec3 safe_normalize(vec3 v) {
    float len2 = dot(v, v);
    return len2 > 0.0 ? v * inversesqrt(len2) : vec3(0.0);
}

// x^n with OpenGL's 0^0 = 1; GLSL leaves pow(0, y) undefined for y <= 0.
float pow_guarded(float x, float n) {
    if (n == 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    // Every x here is a cosine: rounding may put it a few ulps above 1, which
    // x^n would blow up with n (1.0000001^1e5 = 1.01). Cap it where it belongs.
    return pow(min(x, 1.0), n);
}

// Lambert's cosine law: the light a surface catches falls with the angle of
// incidence; one-sided, so a light behind the surface gives nothing.
float diffuse(vec3 N, vec3 L) {
    return max(dot(N, L), 0.0);
}

// The course notes' (R.V)^n: how close the viewer is to the mirror direction.
float specular_phong(vec3 N, vec3 L, vec3 V, float n) {
    float n_dot_l = dot(N, L);
    if (n_dot_l <= 0.0) return 0.0;  // a light behind the surface leaves no highlight
    vec3 R = 2.0 * n_dot_l * N - L;  // L mirrored about N
    return pow_guarded(max(dot(R, V), 0.0), n);
}

// Blinn's (N.H)^n, as fixed-function OpenGL computes it: H halfway between L and V.
float specular_blinn(vec3 N, vec3 L, vec3 V, float n) {
    if (dot(N, L) <= 0.0) return 0.0;  // a light behind the surface leaves no highlight
    vec3 H = safe_normalize(L + V);
    return pow_guarded(max(dot(N, H), 0.0), n);
}

// The model the scene chose; a specialised build folds the choice away.
float specular(vec3 N, vec3 L, vec3 V, float n) {
    return USE_BLINN ? specular_blinn(N, L, V, n) : specular_phong(N, L, V, n);
}

#if HAS_ATTENUATION
// Distance attenuation of a point or spot light: 1 / (kc + kl d + kq d^2).
float attenuation(vec3 k, float d) {
    // kc = 0 and d = 0 (the light on the surface) make the denominator 0, and
    // 1/0 = inf times a zero colour channel is NaN. Floor it at 1e-24: the
    // factor stays <= 1e24, and 1e24 times the largest light (1e12) times 8
    // lights is still far below float32's 3.4e38.
    float denominator = k.x + d * (k.y + d * k.z);
    return 1.0 / max(denominator, ATTENUATION_MIN_DENOMINATOR);
}
#endif

#if SLOTS_SPOT > 0
// Warn's spotlight: cos^p of the angle between the axis and the ray from the
// light to the point, and nothing outside the cutoff cone.
float spot_warn(vec3 axis, vec3 L, float cos_cutoff, float p) {
    float c = dot(-L, axis);
    if (c < cos_cutoff) return 0.0;
    // A cutoff of 0 is a cone of no width: it lights nothing. Tested apart,
    // because float32 rounds cos(gamma) to exactly 1 within 2.4e-4 rad of the
    // axis, which would light a spurious dot there (any cutoff below 0.014
    // degrees has a float32 cosine of 1 and lights nothing too).
    if (cos_cutoff >= 1.0) return 0.0;
    return pow_guarded(max(c, 0.0), p);
}
#endif

// ---------------------------------------------------------------- the sum

// The viewer direction: towards the eye, or one direction for the frame.
vec3 view_vector(vec3 P) {
#if HAS_LOCAL_VIEWER
    if (USE_LOCAL_VIEWER) return safe_normalize(u_eye - P);
#endif
    return u_view_dir;
}

// One light's share before attenuation and spot: its ambient, diffuse and
// specular parts (the colour products come premultiplied). `abs` sides: the
// light sees the face turned towards it.
vec3 light_terms(vec3 N, vec3 L, vec3 V, vec3 ka_La, vec3 kd_Ld, vec3 ks_Ls) {
    if (USE_SIDES_ABS && dot(N, L) < 0.0) N = -N;
    vec3 c = vec3(0.0);
#if HAS_LIGHT_AMBIENT
    if (USE_LIGHT_AMBIENT) c += ka_La;  // the light's own GL_AMBIENT share
#endif
#if HAS_DIFFUSE
    if (USE_DIFFUSE) c += kd_Ld * diffuse(N, L);
#endif
#if HAS_SPECULAR
    if (USE_SPECULAR) c += ks_Ls * specular(N, L, V, u_shininess);
#endif
    return c;
}

// Direction and distance to a positional light; on the light itself (d = 0)
// the direction is undefined and the light is taken as straight above.
vec3 to_light(vec3 light_position, vec3 P, vec3 N, out float d) {
    vec3 D = light_position - P;
    d = length(D);
    return d > 0.0 ? D / d : N;
}

// I = ke + ka Ia + sum over lights of att * spot * (ka La + kd Ld max(N.L,0) + ks Ls spec).
vec3 shade(vec3 P, vec3 N, vec3 V) {
    vec3 I = vec3(0.0);
#if HAS_EMISSION
    if (USE_EMISSION) I += u_ke;  // emission: the surface's own light
#endif
#if HAS_AMBIENT
    // ambient: Ia ka, light that has bounced around the room
    if (USE_AMBIENT) I += u_ambient_term;
#endif
    vec3 La = vec3(0.0);  // stays black unless some light carries GL_AMBIENT
#if SLOTS_DIRECTIONAL > 0
    for (int i = 0; i < COUNT_DIRECTIONAL; ++i) {
#if HAS_LIGHT_AMBIENT
        La = u_dir_ka_La[i];
#endif
        I += light_terms(N, u_dir_L[i], V, La, u_dir_kd_Ld[i], u_dir_ks_Ls[i]);
    }
#endif
#if SLOTS_POINT > 0
    for (int i = 0; i < COUNT_POINT; ++i) {
        float d;
        vec3 L = to_light(u_point_position[i], P, N, d);
        float att = 1.0;  // kc = 1, kl = kq = 0: OpenGL's default, no fall-off
#if HAS_ATTENUATION
        if (USE_ATTENUATION) att = attenuation(u_point_attenuation[i], d);
#endif
#if HAS_LIGHT_AMBIENT
        La = u_point_ka_La[i];
#endif
        I += att * light_terms(N, L, V, La, u_point_kd_Ld[i], u_point_ks_Ls[i]);
    }
#endif
#if SLOTS_SPOT > 0
    for (int i = 0; i < COUNT_SPOT; ++i) {
        float d;
        vec3 L = to_light(u_spot_position[i], P, N, d);
        float att = spot_warn(u_spot_axis[i], L, u_spot_cos_cutoff[i], u_spot_exponent[i]);
#if HAS_ATTENUATION
        if (USE_ATTENUATION) att *= attenuation(u_spot_attenuation[i], d);
#endif
#if HAS_LIGHT_AMBIENT
        La = u_spot_ka_La[i];
#endif
        I += att * light_terms(N, L, V, La, u_spot_kd_Ld[i], u_spot_ks_Ls[i]);
    }
#endif
    return I;
}

// What leaves the equation for the framebuffer: clamped to [0, 1] where it is
// evaluated (per vertex for flat and Gouraud, as OpenGL does).
vec3 finish(vec3 I) {
    return USE_CLAMP ? clamp(I, 0.0, 1.0) : I;
}
