#version 330 core
// Per-pixel lighting (Phong shading), or the interpolated per-vertex colour.
#include "lighting.glsl"

#if SHADING == SHADING_PHONG
#if NEEDS_POSITION
in vec3 v_position;
#else
const vec3 v_position = vec3(0.0);  // unused: no light or viewer here needs it
#endif
in vec3 v_normal;
#else
INTERP in vec4 v_front;
#if HAS_SIDES_TWO
INTERP in vec4 v_back;
#endif
#if OUTPUT == OUTPUT_OVEREXPOSURE
// The vertices' sums before clamping, interpolated as the colour is: where a
// channel exceeds 1 a vertex that contributes was clamped (app.teaching.termviews).
INTERP in vec3 v_sum_front;
#if HAS_SIDES_TWO
INTERP in vec3 v_sum_back;
#endif
uniform vec3 u_marker;  // the overexposure marker's colour
#endif
#endif

out vec4 f_color;

#if SHADING == SHADING_PHONG && OUTPUT != OUTPUT_TOTAL
// Term views (the GUI's teaching views): one part of the equation in false
// colour, or the lit colour with the pixels that clipped marked. The CPU
// versions are app.teaching.termviews' dot_images, signed_false_colour and
// overexposure_mask; the tests compare the two.
uniform vec4 u_term_light;   // xyz: position (w = 1), or unit direction towards the light (w = 0)
uniform vec3 u_coolwarm[9];  // app.model.colourmaps.COOLWARM, uploaded from Python: one table
uniform vec3 u_marker;       // the overexposure marker's colour
uniform int u_term_flat;     // flat-shaded: 1 the triangle's own normal, 2 its last vertex's
flat in vec3 v_provoking_normal;  // the provoking (last) vertex's normal
uniform vec3 u_term_eye;     // the camera's position, to orient that normal

// The face normal from the triangle's plane (screen-space derivatives of the
// position), turned to the side the triangle shows, as the winding's would be.
vec3 face_normal(vec3 P) {
    vec3 F = safe_normalize(cross(dFdx(P), dFdy(P)));
    if ((dot(F, u_term_eye - P) > 0.0) != gl_FrontFacing) F = -F;
    return F;
}

// app.teaching.termviews.signed_false_colour: [-1, 1] onto the table, linear between anchors.
vec3 signed_false_colour(float v) {
    float s = clamp((v + 1.0) * 0.5, 0.0, 1.0) * 8.0;
    int i = min(int(floor(s)), 7);
    return mix(u_coolwarm[i], u_coolwarm[i + 1], s - float(i));
}

vec3 term_view(vec3 P, vec3 N, vec3 V) {
#if OUTPUT == OUTPUT_OVEREXPOSURE
    // The sum before clamping: any channel above 1 is light the display lost.
    vec3 I = shade(P, N, V);
    return any(greaterThan(I, vec3(1.0))) ? u_marker : clamp(I, 0.0, 1.0);
#else
    // The chosen light's L, as app.teaching.probe.light_vectors forms it.
    vec3 L = u_term_light.w > 0.5 ? safe_normalize(u_term_light.xyz - P) : u_term_light.xyz;
    // `abs` sides: the light sees the face turned towards it.
    if (USE_SIDES_ABS && dot(N, L) < 0.0) N = -N;
    float n_dot_l = dot(N, L);
#if OUTPUT == OUTPUT_N_DOT_L
    return signed_false_colour(n_dot_l);
#elif OUTPUT == OUTPUT_R_DOT_V
    // R: L mirrored about N; signed, before the max with 0.
    return signed_false_colour(dot(2.0 * n_dot_l * N - L, V));
#else
    // Blinn's half vector H between L and V.
    return signed_false_colour(dot(N, safe_normalize(L + V)));
#endif
#endif
}
#endif

void main() {
#if SHADING == SHADING_PHONG
    // Interpolation shortens the normal between vertices: renormalise.
    vec3 N = safe_normalize(v_normal);
#if OUTPUT != OUTPUT_TOTAL
    // A flat scene's term view: the normal flat shading lights the face with.
    if (u_term_flat == 1) N = face_normal(v_position);
    // GL_FLAT lights the whole triangle with its provoking vertex's normal.
    if (u_term_flat == 2) N = safe_normalize(v_provoking_normal);
#endif
#if HAS_SIDES_TWO
    // OpenGL's two-sided lighting: a back face is lit as seen from behind.
    if (USE_SIDES_TWO && !gl_FrontFacing) N = -N;
#endif
#if OUTPUT != OUTPUT_TOTAL
    f_color = vec4(term_view(v_position, N, view_vector(v_position)), 1.0);
#else
    f_color = vec4(finish(shade(v_position, N, view_vector(v_position))), 1.0);
#endif
#elif HAS_SIDES_TWO
    f_color = (USE_SIDES_TWO && !gl_FrontFacing) ? v_back : v_front;
#else
    f_color = v_front;
#endif
#if SHADING != SHADING_PHONG && OUTPUT == OUTPUT_OVEREXPOSURE
    // Mark the pixel where the side it shows summed above 1 in some channel.
    vec3 sum = v_sum_front;
#if HAS_SIDES_TWO
    if (USE_SIDES_TWO && !gl_FrontFacing) sum = v_sum_back;
#endif
    if (any(greaterThan(sum, vec3(1.0)))) f_color = vec4(u_marker, 1.0);
#endif
}
