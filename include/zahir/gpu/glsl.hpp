#pragma once
// GLSL text the GPU passes share: the version line, the workgroup size and a packed-array reader. The per-vertex
// terms (n.v, kr, D_w kr), written so that they are the CPU's floats bit for bit, are gpu/view_terms_glsl.hpp's.

#include <string>
#include <string_view>

namespace zahir::gpu::glsl {

/// Invocations per workgroup of every pass (a multiple of the 32 or 64 lanes GPUs schedule together).
inline constexpr unsigned group_size = 64;

/// The most workgroups a dispatch may have along x (GL_MAX_COMPUTE_WORK_GROUP_COUNT's guaranteed minimum):
/// larger passes are dispatched as a grid of rows of this many groups (buffers.hpp's grid()).
inline constexpr unsigned max_groups_x = 65535;

/// The first lines of every compute shader, with uint zahir_index(): the invocation's item number across the
/// rows of a grid dispatch (gl_GlobalInvocationID.x for a dispatch of one row).
inline std::string header() {
    return "#version 450 core\nlayout(local_size_x = " + std::to_string(group_size) + R"() in;
uint zahir_index() {
    return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
}
)";
}

/// vec3 zahir_vec3(buffer array, i): element i of a packed float array of xyz triples (declared by the pass).
inline std::string packed_vec3_reader(std::string_view function, std::string_view array) {
    const std::string a(array);
    return "vec3 " + std::string(function) + "(uint i) { return vec3(" + a + "[3u * i], " + a + "[3u * i + 1u], " + a +
           "[3u * i + 2u]); }\n";
}

}  // namespace zahir::gpu::glsl
