#version 450 core
// An image pass for zahir run (spot_paper.toml): the picture on tinted paper with a grain and a vignette.
// Input: the finished picture as u_input0 (straight RGBA); the uniforms come from the pipeline file.
uniform sampler2D u_input0;
uniform vec3 u_paper;     // the paper's colour, 0-1
uniform float u_grain;    // how strong the grain is, 0-1
uniform float u_vignette; // how dark the corners get, 0-1
layout(location = 0) out vec4 o_color;

float hash(vec2 p) { return fract(sin(dot(p, vec2(12.9898, 78.233))) * 43758.5453); }

void main() {
    ivec2 size = textureSize(u_input0, 0);
    vec4 c = texelFetch(u_input0, ivec2(gl_FragCoord.xy), 0);
    vec3 under = u_paper * (1.0 - u_grain * hash(floor(gl_FragCoord.xy / 2.0)));
    vec3 rgb = mix(under, c.rgb * u_paper, c.a);
    vec2 q = gl_FragCoord.xy / vec2(size) - 0.5;
    rgb *= 1.0 - u_vignette * dot(q, q) * 2.0;
    o_color = vec4(rgb, 1.0);
}
