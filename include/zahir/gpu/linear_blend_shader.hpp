#pragma once
// The GPU linear blend: surface/skinning/linear_blend.hpp's blend, transform, cofactor normal and
// normalisation as GLSL, and its joint data as the shader reads it.

#include <span>
#include <string>
#include <vector>

#include "zahir/gpu/skinning_method.hpp"
#include "zahir/surface/skinning/linear_blend.hpp"

namespace zahir::gpu {

template <>
struct GpuSkinningMethod<LinearBlend> {
    static constexpr const char* name = "gpu linear blend";
    /// vec4s a joint takes in the joint buffer: LinearBlend::JointData's rows 0-2 and its padding row.
    static constexpr std::size_t vec4s_per_joint = 4;

    /// The joints as the shader reads them; returns the flags uniform (none).
    static int pack(std::span<const LinearBlend::JointData> joints, std::vector<float>& out) {
        out.clear();
        for (const auto& j : joints) out.insert(out.end(), j.r, j.r + 16);
        return 0;
    }

    /// main(), reading skinning.hpp's buffers.
    static std::string source() {
        return R"(
void main() {
    uint v = zahir_index();
    if (v >= uint(vertices)) return;
    uint K = uint(influences);
    vec4 a0 = vec4(0.0), a1 = vec4(0.0), a2 = vec4(0.0);
    for (uint k = 0u; k < K; ++k) {
        float w = weight_[v * K + k];
        uint j = 4u * joint_[v * K + k];  // 4 vec4 a joint: rows 0-2 and padding
        a0 += w * row_[j];
        a1 += w * row_[j + 1u];
        a2 += w * row_[j + 2u];
    }
    uint b = 6u * v;
    float x = bind_[b], y = bind_[b + 1u], z = bind_[b + 2u];
    pos_[3u * v] = a0.x * x + a0.y * y + a0.z * z + a0.w;
    pos_[3u * v + 1u] = a1.x * x + a1.y * y + a1.z * z + a1.w;
    pos_[3u * v + 2u] = a2.x * x + a2.y * y + a2.z * z + a2.w;
    // Columns c0, c1, c2 of the blended 3x3; cof = [c1 x c2, c2 x c0, c0 x c1] = det A^-T (linear_blend.hpp).
    vec3 c0 = vec3(a0.x, a1.x, a2.x), c1 = vec3(a0.y, a1.y, a2.y), c2 = vec3(a0.z, a1.z, a2.z);
    vec3 k0 = cross(c1, c2), k1 = cross(c2, c0), k2 = cross(c0, c1);
    float det = dot(c0, k0);
    float s = det < 0.0 ? -1.0 : 1.0;
    vec3 m = s * (k0 * bind_[b + 3u] + k1 * bind_[b + 4u] + k2 * bind_[b + 5u]);
    float len2 = dot(m, m);
    vec3 n = (len2 > 0.0 && !isinf(len2)) ? m * (1.0 / sqrt(len2)) : vec3(0.0, 0.0, 1.0);
    nrm_[3u * v] = n.x;
    nrm_[3u * v + 1u] = n.y;
    nrm_[3u * v + 2u] = n.z;
}
)";
    }
};

}  // namespace zahir::gpu
