#version 330 core
// The split view: setting A left of the line, setting B right of it; or the
// difference view, clip(gain |A - B|) as app.teaching.termviews.amplified_difference.

uniform sampler2D u_a;
uniform sampler2D u_b;
uniform float u_split;  // the line's x, in pixels from the view's left edge
uniform float u_gain;   // the difference view's amplification
uniform int u_difference;

in vec2 v_uv;
out vec4 f_color;

void main() {
    // Both images are the view's size: texel = pixel, no filtering involved.
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 a = texelFetch(u_a, texel, 0).rgb;
    vec3 b = texelFetch(u_b, texel, 0).rgb;
    if (u_difference != 0) {
        // Small differences made visible: 1/255 at gain 8 reads as 8/255.
        f_color = vec4(clamp(u_gain * abs(a - b), 0.0, 1.0), 1.0);
    } else {
        // Pixel centres left of the line show A, the rest B.
        f_color = vec4(gl_FragCoord.x < u_split ? a : b, 1.0);
    }
}
