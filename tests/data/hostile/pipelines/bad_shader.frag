#version 450 core
uniform sampler2D u_input0;
layout(location = 0) out vec4 o_color;
void main() {
    o_color = texelFetch(u_input0, ivec2(gl_FragCoord.xy), 0) * u_undeclared;
}
