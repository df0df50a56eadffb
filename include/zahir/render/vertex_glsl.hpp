#pragma once
// The surface vertex shader every mesh program shares (surface renderers, lapped textures, hatching), built
// from one source: the GpuMesh attributes at locations 0-2 (position, normal, uv) transformed to eye space,
// plus any extra per-corner attributes a policy passes through unchanged (a_NAME in, v_NAME out).

#include <initializer_list>
#include <string>
#include <string_view>

namespace zahir::render {

/// An extra vertex attribute passed through to the fragment stage: `layout(location) in TYPE a_NAME` becomes
/// `out TYPE v_NAME`. GpuMesh's CornerAttribute locations start at 3.
struct PassThroughAttribute {
    int location = 3;
    std::string_view type;  // "float", "vec2", "vec3" or "vec4"
    std::string_view name;  // without the a_ / v_ prefix
};

/// The vertex shader: v_position, v_normal (eye space), v_uv and the pass-through attributes.
/// `invariant_position` makes gl_Position invariant, for programs whose passes must produce the same depth bit
/// for bit from the same positions (lapped textures draw a base pass and then patches with GL_LEQUAL).
inline std::string surface_vertex_glsl(std::initializer_list<PassThroughAttribute> extra = {},
                                       bool invariant_position = false) {
    std::string s =
        "#version 450 core\n"
        "layout(location = 0) in vec3 a_position;\n"
        "layout(location = 1) in vec3 a_normal;\n"
        "layout(location = 2) in vec2 a_uv;\n";
    for (const auto& a : extra)
        s += "layout(location = " + std::to_string(a.location) + ") in " + std::string(a.type) + " a_" +
             std::string(a.name) + ";\n";
    s += "uniform mat4 u_model_view;\n"
         "uniform mat4 u_projection;\n"
         "uniform mat3 u_normal_matrix;\n"
         "out vec3 v_position;\n"
         "out vec3 v_normal;\n"
         "out vec2 v_uv;\n";
    for (const auto& a : extra) s += "out " + std::string(a.type) + " v_" + std::string(a.name) + ";\n";
    if (invariant_position) s += "invariant gl_Position;\n";
    s += "void main() {\n"
         "    vec4 p = u_model_view * vec4(a_position, 1.0);\n"
         "    v_position = p.xyz;\n"
         "    v_normal = u_normal_matrix * a_normal;\n"
         "    v_uv = a_uv;\n";
    for (const auto& a : extra) s += "    v_" + std::string(a.name) + " = a_" + std::string(a.name) + ";\n";
    s += "    gl_Position = u_projection * p;\n"
         "}\n";
    return s;
}

}  // namespace zahir::render
