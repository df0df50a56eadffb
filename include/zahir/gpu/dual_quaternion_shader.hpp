#pragma once
// The GPU dual quaternion blend: surface/skinning/dual_quaternion.hpp's skin_range as GLSL (the pivot's
// hemisphere, the linear pre-pass of scale and shear when a joint is not rigid, the rotation and translation of
// the normalised blend), and its joint data as the shader reads it.

#include <span>
#include <string>
#include <vector>

#include "zahir/gpu/skinning_method.hpp"
#include "zahir/surface/skinning/dual_quaternion.hpp"

namespace zahir::gpu {

template <>
struct GpuSkinningMethod<DualQuaternion> {
    static constexpr const char* name = "gpu dual quaternion";
    /// vec4s a joint takes: q0 (w x y z), qe, then S's three rows.
    static constexpr std::size_t vec4s_per_joint = 5;

    /// The joints as the shader reads them; returns the flags uniform: 1 when every joint is rigid (the CPU then
    /// skips the pre-pass for the whole mesh, and so does the shader).
    static int pack(std::span<const DualQuaternion::JointData> joints, std::vector<float>& out) {
        out.clear();
        bool rigid = true;
        for (const auto& j : joints) {
            out.insert(out.end(), j.q0, j.q0 + 4);
            out.insert(out.end(), j.qe, j.qe + 4);
            out.insert(out.end(), j.s, j.s + 12);
            rigid = rigid && j.rigid;
        }
        return rigid ? 1 : 0;
    }

    /// main(), reading skinning.hpp's buffers.
    static std::string source() {
        return R"(
void main() {
    uint v = zahir_index();
    if (v >= uint(vertices)) return;
    uint K = uint(influences);
    bool rigid = flags != 0;
    vec4 b0 = vec4(0.0), be = vec4(0.0), s0 = vec4(0.0), s1 = vec4(0.0), s2 = vec4(0.0);
    vec4 pivot = K > 0u ? row_[5u * joint_[v * K]] : vec4(0.0);
    for (uint k = 0u; k < K; ++k) {
        uint j = 5u * joint_[v * K + k];
        float w = weight_[v * K + k];
        vec4 q0 = row_[j];
        float sw = (k > 0u && dot(q0, pivot) < 0.0) ? -w : w;
        b0 += sw * q0;
        be += sw * row_[j + 1u];
        if (!rigid) {
            s0 += w * row_[j + 2u];
            s1 += w * row_[j + 3u];
            s2 += w * row_[j + 4u];
        }
    }
    uint b = 6u * v;
    vec3 p = vec3(bind_[b], bind_[b + 1u], bind_[b + 2u]);
    vec3 u = vec3(bind_[b + 3u], bind_[b + 4u], bind_[b + 5u]);
    if (!rigid) {
        p = vec3(dot(s0.xyz, p), dot(s1.xyz, p), dot(s2.xyz, p));
        vec3 c0 = vec3(s0.x, s1.x, s2.x), c1 = vec3(s0.y, s1.y, s2.y), c2 = vec3(s0.z, s1.z, s2.z);
        vec3 k0 = cross(c1, c2), k1 = cross(c2, c0), k2 = cross(c0, c1);
        float sg = dot(c0, k0) < 0.0 ? -1.0 : 1.0;
        u = sg * (k0 * u.x + k1 * u.y + k2 * u.z);
    }
    // n = |b0|^2; all-zero weights (n = 0) leave the vertex where it is (b0 taken as the identity).
    float bw = b0.x, bx = b0.y, by = b0.z, bz = b0.w, ew = be.x, ex = be.y, ey = be.z, ez = be.w;
    float n = dot(b0, b0);
    if (!(n > 0.0)) { bw = 1.0; n = 1.0; }
    float x2 = bx + bx, y2 = by + by, z2 = bz + bz;
    float xx = bx * x2, yy = by * y2, zz = bz * z2, xy = bx * y2, xz = bx * z2, yz = by * z2;
    float wx = bw * x2, wy = bw * y2, wz = bw * z2;
    mat3 r = transpose(mat3(n - (yy + zz), xy - wz, xz + wy,
                            xy + wz, n - (xx + zz), yz - wx,
                            xz - wy, yz + wx, n - (xx + yy)));
    vec3 t = 2.0 * vec3(bw * ex - ew * bx + (by * ez - bz * ey), bw * ey - ew * by + (bz * ex - bx * ez),
                        bw * ez - ew * bz + (bx * ey - by * ex));
    vec3 q = (r * p + t) * (1.0 / n);
    pos_[3u * v] = q.x;
    pos_[3u * v + 1u] = q.y;
    pos_[3u * v + 2u] = q.z;
    vec3 m = r * u;
    float len2 = dot(m, m);
    vec3 nn = (len2 > 0.0 && !isinf(len2)) ? m * (1.0 / sqrt(len2)) : vec3(0.0, 0.0, 1.0);
    nrm_[3u * v] = nn.x;
    nrm_[3u * v + 1u] = nn.y;
    nrm_[3u * v + 2u] = nn.z;
}
)";
    }
};

}  // namespace zahir::gpu
