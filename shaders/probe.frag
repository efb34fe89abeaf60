#version 330 core
// The grader's direct probes (app.grading.probes): one exercise function
// evaluated on chosen inputs, one fragment per case, so that an answer is
// checked where no picture can show it (N.L = 0 exactly, R.V < 0).

// GLSL leaves pow(x, n) undefined for x < 0, and a GPU's max(NaN, 0) is 0, so
// max(pow(R.V, n), 0) draws the right picture by luck. Here pow of a negative
// base gives a value no term can have, which no max hides. Declared before
// the library: the lab's own pow calls (pow_guarded's) never pass a negative.
float probe_pow(float x, float n) { return x < 0.0 ? 1e30 : pow(x, n); }
vec2 probe_pow(vec2 x, vec2 n) { return vec2(probe_pow(x.x, n.x), probe_pow(x.y, n.y)); }
vec3 probe_pow(vec3 x, vec3 n) { return vec3(probe_pow(x.xy, n.xy), probe_pow(x.z, n.z)); }
vec4 probe_pow(vec4 x, vec4 n) { return vec4(probe_pow(x.xyz, n.xyz), probe_pow(x.w, n.w)); }
#define pow(x, n) probe_pow(x, n)

#include "lighting.glsl"

#define PROBE 0  // which function (app.grading.probes.FUNCTIONS)

uniform sampler2D u_inputs;  // RGBA32F: column i is case i, row r its argument r
out vec4 f_value;

vec4 arg(int row) { return texelFetch(u_inputs, ivec2(int(gl_FragCoord.x), row), 0); }

void main() {
    // Each argument is one row; a float argument is its row's x.
    vec4 a = arg(0), b = arg(1), c = arg(2), d = arg(3), e = arg(4), f = arg(5);
    f_value = vec4(0.0);
#if PROBE == 1
    f_value.x = diffuse(a.xyz, b.xyz);
#elif PROBE == 2
    f_value.x = specular_phong(a.xyz, b.xyz, c.xyz, d.x);
#elif PROBE == 3
    f_value.x = specular_blinn(a.xyz, b.xyz, c.xyz, d.x);
#elif PROBE == 4 && HAS_ATTENUATION
    f_value.x = attenuation(a.xyz, b.x);
#elif PROBE == 5 && SLOTS_SPOT > 0
    f_value.x = spot_warn(a.xyz, b.xyz, c.x, d.x);
#elif PROBE == 6
    float dist;
    f_value.xyz = to_light(a.xyz, b.xyz, c.xyz, dist);
    f_value.w = dist;
#elif PROBE == 7
    f_value.xyz = light_terms(a.xyz, b.xyz, c.xyz, d.xyz, e.xyz, f.xyz);
#endif
}
