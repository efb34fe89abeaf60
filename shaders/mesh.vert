#version 330 core
// Transforms a vertex to world and clip space; for flat and Gouraud shading it
// also evaluates the lighting equation here, once per vertex.
#include "lighting.glsl"

uniform mat4 u_model;
uniform mat3 u_normal_matrix;  // inverse transpose of the model's upper 3x3
uniform mat4 u_view_proj;

in vec3 in_position;
in vec3 in_normal;

#if SHADING == SHADING_PHONG
#if NEEDS_POSITION
out vec3 v_position;
#endif
out vec3 v_normal;
#if OUTPUT != OUTPUT_TOTAL
flat out vec3 v_provoking_normal;  // a GL_FLAT scene's term view: the last vertex's N
#endif
#else
INTERP out vec4 v_front;
#if HAS_SIDES_TWO
INTERP out vec4 v_back;  // the colour a back face shows: lit with -N
#endif
#if OUTPUT == OUTPUT_OVEREXPOSURE
INTERP out vec3 v_sum_front;  // the sums before clamping, for the overexposure marker
#if HAS_SIDES_TWO
INTERP out vec3 v_sum_back;
#endif
#endif
#endif

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    // A normal is a covector: the inverse transpose keeps it perpendicular to
    // the surface under non-uniform scale.
    vec3 N = safe_normalize(u_normal_matrix * in_normal);
    gl_Position = u_view_proj * world;
#if SHADING == SHADING_PHONG
#if NEEDS_POSITION
    v_position = world.xyz;
#endif
    v_normal = N;
#if OUTPUT != OUTPUT_TOTAL
    v_provoking_normal = N;
#endif
#else
    vec3 V = view_vector(world.xyz);
    vec3 I = shade(world.xyz, N, V);
    v_front = vec4(finish(I), 1.0);
#if OUTPUT == OUTPUT_OVEREXPOSURE
    v_sum_front = I;
#endif
#if HAS_SIDES_TWO
    // Two-sided lighting lights the vertex twice; the baseline does so only
    // when the scene asks for it.
    vec3 I_back = USE_SIDES_TWO ? shade(world.xyz, -N, V) : I;
    v_back = vec4(finish(I_back), 1.0);
#if OUTPUT == OUTPUT_OVEREXPOSURE
    v_sum_back = I_back;
#endif
#endif
#endif
}
