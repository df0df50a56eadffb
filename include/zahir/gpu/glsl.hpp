#pragma once
// GLSL text the GPU passes share: the version line, the workgroup size, and n.v at a vertex written as
// contour/view.hpp's vertex_ndotv computes it.
//
// The rule that keeps the GPU's signs bitwise the CPU's: every product and sum is written in the CPU's order
// (glm::dot(a, b) is (a.x b.x + a.y b.y) + a.z b.z, d = eye - p component by component) into `precise`
// variables, so the compiler may neither reorder them nor contract a product and a sum into an fma (the CPU
// build has no FMA in vertex_ndotv: the baseline x86-64 targets have none). The division and the square root
// that follow may round differently on a GPU (GLSL allows 2.5 ulp for a / b), which moves n.v by an ulp or so but
// never its sign: d.d > 0 makes the root positive, and a quotient of a normal float by a positive one is zero only
// by underflow (|n.d| below 1.2e-38 |eye - p|, where a GPU that flushes denormals may also differ).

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

/// float zahir_ndotv(vec3 p, vec3 n, vec3 eye): vertex_ndotv's arithmetic.
inline constexpr std::string_view ndotv = R"(
float zahir_ndotv(vec3 p, vec3 n, vec3 eye) {
    precise float dx = eye.x - p.x;
    precise float dy = eye.y - p.y;
    precise float dz = eye.z - p.z;
    precise float len2 = (dx * dx + dy * dy) + dz * dz;
    precise float nd = (n.x * dx + n.y * dy) + n.z * dz;
    return len2 > 0.0 ? nd / sqrt(len2) : 0.0;
}
)";

/// vec3 zahir_vec3(buffer array, i): element i of a packed float array of xyz triples (declared by the pass).
inline std::string packed_vec3_reader(std::string_view function, std::string_view array) {
    const std::string a(array);
    return "vec3 " + std::string(function) + "(uint i) { return vec3(" + a + "[3u * i], " + a + "[3u * i + 1u], " + a +
           "[3u * i + 2u]); }\n";
}

}  // namespace zahir::gpu::glsl
