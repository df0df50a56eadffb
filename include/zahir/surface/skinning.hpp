#pragma once
// Skinning methods: linear blend skinning and dual-quaternion skinning (Kavan et al. 2007), as policies
// over flat structure-of-arrays float inputs, with a parallel driver templated on the method.

#include <cmath>
#include <concepts>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

/// The bind-pose mesh and its influences as flat arrays: what the hot loop reads. Vertex v has `influences`
/// slots, `joints[v * influences + k]` with weight `weights[...]`; weights of a vertex sum to 1 and are sorted
/// largest first (DQS takes the first as its pivot), unused slots have weight 0 and joint 0.
struct SkinningArrays {
    std::vector<float> px, py, pz;  // bind positions
    std::vector<float> nx, ny, nz;  // bind unit normals
    std::size_t influences = 0;
    std::vector<std::uint16_t> joints;
    std::vector<float> weights;

    std::size_t num_vertices() const { return px.size(); }

    /// Throws std::invalid_argument when sizes disagree or a joint index is not below `num_joints`.
    void validate(std::size_t num_joints) const {
        const std::size_t n = px.size();
        if (py.size() != n || pz.size() != n || nx.size() != n || ny.size() != n || nz.size() != n)
            throw std::invalid_argument("SkinningArrays: position and normal arrays differ in length");
        if (joints.size() != n * influences || weights.size() != n * influences)
            throw std::invalid_argument("SkinningArrays: joints/weights are not vertices x influences");
        for (std::size_t i = 0; i < joints.size(); ++i)
            if (joints[i] >= num_joints)
                throw std::invalid_argument("SkinningArrays: joint " + std::to_string(joints[i]) + " of vertex " +
                                            std::to_string(i / std::max<std::size_t>(1, influences)) +
                                            " is not below " + std::to_string(num_joints));
    }
};

/// A skinning method: per-frame joint data made from the joint matrices, then a loop over a vertex range.
template <class M>
concept SkinningMethod = requires(std::span<const glm::mat4> mats, std::vector<typename M::JointData>& data,
                                  const SkinningArrays& in, Vec3* p, Vec3* n) {
    M::prepare(mats, data);
    M::skin(in, std::span<const typename M::JointData>(data), std::size_t{0}, std::size_t{0}, p, n);
};

namespace detail {

/// Unit vector, or the documented placeholder (0, 0, 1) when the length is zero or not finite (never NaN).
inline Vec3 unit_or_placeholder(float x, float y, float z) {
    const float len2 = x * x + y * y + z * z;
    if (!(len2 > 0.0f) || !std::isfinite(len2)) return Vec3(0.0f, 0.0f, 1.0f);
    const float inv = 1.0f / std::sqrt(len2);
    return Vec3(x * inv, y * inv, z * inv);
}

}  // namespace detail

/// Linear blend skinning: v' = (sum_k w_k M_k) v (Magnenat-Thalmann et al. 1988; glTF 2.0 spec sec. 3.7.3).
/// Normals go through the cofactor of the blended 3x3, i.e. its inverse transpose up to a positive factor
/// (glTF's rule), then are normalised.
struct LinearBlend {
    /// A joint matrix as 4 columns of 4 floats; rows 3 are 0 so that sums of them stay clean.
    struct alignas(16) JointData {
        float m[16];
    };

    static void prepare(std::span<const glm::mat4> mats, std::vector<JointData>& out) {
        out.resize(mats.size());
        for (std::size_t j = 0; j < mats.size(); ++j)
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 3; ++r) out[j].m[4 * c + r] = mats[j][c][r];
                out[j].m[4 * c + 3] = 0.0f;
            }
    }

    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm) {
        const std::size_t K = in.influences;
        const std::uint16_t* __restrict J = in.joints.data();
        const float* __restrict W = in.weights.data();
        const JointData* __restrict D = joints.data();
        for (std::size_t v = begin; v < end; ++v) {
            // The 16-float accumulate is what vectorises (four SSE/two AVX multiply-adds per influence).
            float a[16] = {};
            for (std::size_t k = 0; k < K; ++k) {
                const float w = W[v * K + k];
                const float* __restrict m = D[J[v * K + k]].m;
                for (int i = 0; i < 16; ++i) a[i] += w * m[i];
            }
            const float x = in.px[v], y = in.py[v], z = in.pz[v];
            pos[v] = Vec3(a[0] * x + a[4] * y + a[8] * z + a[12], a[1] * x + a[5] * y + a[9] * z + a[13],
                          a[2] * x + a[6] * y + a[10] * z + a[14]);
            // cof(A) = [c1 x c2, c2 x c0, c0 x c1] = det(A) A^-T; the sign of det keeps mirrored joints outward.
            const Vec3 c0(a[0], a[1], a[2]), c1(a[4], a[5], a[6]), c2(a[8], a[9], a[10]);
            const Vec3 k0(c1.y * c2.z - c1.z * c2.y, c1.z * c2.x - c1.x * c2.z, c1.x * c2.y - c1.y * c2.x);
            const Vec3 k1(c2.y * c0.z - c2.z * c0.y, c2.z * c0.x - c2.x * c0.z, c2.x * c0.y - c2.y * c0.x);
            const Vec3 k2(c0.y * c1.z - c0.z * c1.y, c0.z * c1.x - c0.x * c1.z, c0.x * c1.y - c0.y * c1.x);
            const float det = c0.x * k0.x + c0.y * k0.y + c0.z * k0.z;
            const float s = det < 0.0f ? -1.0f : 1.0f;
            const float ux = in.nx[v], uy = in.ny[v], uz = in.nz[v];
            nrm[v] = detail::unit_or_placeholder(s * (k0.x * ux + k1.x * uy + k2.x * uz),
                                                 s * (k0.y * ux + k1.y * uy + k2.y * uz),
                                                 s * (k0.z * ux + k1.z * uy + k2.z * uz));
        }
    }
};

/// Dual-quaternion skinning (Kavan, Collins, Zara, O'Sullivan, "Skinning with Dual Quaternions", I3D 2007;
/// TOG 2008). Each joint matrix is split as M = [R S | t] with R a rotation (Gram-Schmidt on M's columns) and S
/// the residual scale/shear; the rigid part (R, t) becomes a unit dual quaternion q0 + e qe with
/// qe = 1/2 (0, t) q0. Per vertex the dual quaternions are blended with each one's sign chosen to lie in the
/// hemisphere of the pivot (the largest weight, slot 0), since q and -q are the same rotation (antipodality),
/// then divided by |b0|. Scale and shear, which DQS cannot blend, go through a linear pre-pass
/// p_s = (sum w_k S_k) p (Kavan 2008, sec. 4; as Blender does); when every S is the identity (the usual rigid
/// skeleton) that pass is skipped.
struct DualQuaternion {
    struct alignas(16) JointData {
        float q0[4];  // real part, (w, x, y, z)
        float qe[4];  // dual part, (w, x, y, z)
        float s[12];  // scale/shear S, 3 columns of 4 (row 3 = 0)
        bool rigid;   // S is the identity to float precision
    };

    /// |S - I| below this counts as rigid: products of float matrices carry errors of a few 1e-7.
    static constexpr float rigid_tolerance = 1e-6f;

    static JointData from_matrix(const glm::mat4& m) {
        JointData d{};
        glm::vec3 c[3] = {glm::vec3(m[0]), glm::vec3(m[1]), glm::vec3(m[2])};
        // Gram-Schmidt: R's columns; then S = R^T L, so that L = R S exactly.
        // A zero scale (used by animators to hide parts) leaves a column empty: any unit vector completes R then,
        // and S (zero there) still reproduces M.
        const auto unit_or = [](glm::vec3 a, glm::vec3 fallback) {
            const float len = glm::length(a);
            return len > 1e-20f && std::isfinite(len) ? a / len : fallback;
        };
        const glm::vec3 r0 = unit_or(c[0], glm::vec3(1.0f, 0.0f, 0.0f));
        const glm::vec3 other = std::abs(r0.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
        const glm::vec3 r1 = unit_or(c[1] - glm::dot(c[1], r0) * r0, glm::normalize(glm::cross(r0, other)));
        const glm::vec3 r2 = glm::cross(r0, r1);  // proper rotation; a mirror stays in S (det S < 0)
        const glm::mat3 r(r0, r1, r2);
        const glm::mat3 s = glm::transpose(r) * glm::mat3(c[0], c[1], c[2]);
        const glm::quat q = glm::normalize(glm::quat_cast(r));
        const glm::vec3 t(m[3]);
        // qe = 1/2 (0, t) q0
        const glm::quat qe = 0.5f * (glm::quat(0.0f, t.x, t.y, t.z) * q);
        d.q0[0] = q.w, d.q0[1] = q.x, d.q0[2] = q.y, d.q0[3] = q.z;
        d.qe[0] = qe.w, d.qe[1] = qe.x, d.qe[2] = qe.y, d.qe[3] = qe.z;
        d.rigid = true;
        for (int col = 0; col < 3; ++col)
            for (int row = 0; row < 3; ++row) {
                d.s[4 * col + row] = s[col][row];
                if (std::abs(s[col][row] - (col == row ? 1.0f : 0.0f)) > rigid_tolerance) d.rigid = false;
            }
        return d;
    }

    static void prepare(std::span<const glm::mat4> mats, std::vector<JointData>& out) {
        out.resize(mats.size());
        for (std::size_t j = 0; j < mats.size(); ++j) out[j] = from_matrix(mats[j]);
    }

    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm) {
        bool rigid = true;
        for (const auto& j : joints) rigid = rigid && j.rigid;
        if (rigid) skin_range<true>(in, joints.data(), begin, end, pos, nrm);
        else skin_range<false>(in, joints.data(), begin, end, pos, nrm);
    }

private:
    template <bool Rigid>
    static void skin_range(const SkinningArrays& in, const JointData* __restrict D, std::size_t begin,
                           std::size_t end, Vec3* __restrict pos, Vec3* __restrict nrm) {
        const std::size_t K = in.influences;
        const std::uint16_t* __restrict J = in.joints.data();
        const float* __restrict W = in.weights.data();
        for (std::size_t v = begin; v < end; ++v) {
            const float* pivot = D[J[v * K]].q0;
            float b[8] = {};
            float s[12] = {};
            for (std::size_t k = 0; k < K; ++k) {
                const JointData& d = D[J[v * K + k]];
                const float w = W[v * K + k];
                const float dot = d.q0[0] * pivot[0] + d.q0[1] * pivot[1] + d.q0[2] * pivot[2] + d.q0[3] * pivot[3];
                const float sw = dot < 0.0f ? -w : w;
                for (int i = 0; i < 4; ++i) b[i] += sw * d.q0[i];
                for (int i = 0; i < 4; ++i) b[4 + i] += sw * d.qe[i];
                if constexpr (!Rigid)
                    for (int i = 0; i < 12; ++i) s[i] += w * d.s[i];
            }
            float x = in.px[v], y = in.py[v], z = in.pz[v];
            float ux = in.nx[v], uy = in.ny[v], uz = in.nz[v];
            if constexpr (!Rigid) {
                const float x2 = s[0] * x + s[4] * y + s[8] * z, y2 = s[1] * x + s[5] * y + s[9] * z,
                            z2 = s[2] * x + s[6] * y + s[10] * z;
                x = x2, y = y2, z = z2;
                // Normals through the cofactor of the blended S (its inverse transpose up to a factor).
                const Vec3 c0(s[0], s[1], s[2]), c1(s[4], s[5], s[6]), c2(s[8], s[9], s[10]);
                const Vec3 k0 = glm::cross(c1, c2), k1 = glm::cross(c2, c0), k2 = glm::cross(c0, c1);
                const float sg = glm::dot(c0, k0) < 0.0f ? -1.0f : 1.0f;
                const Vec3 n2 = sg * (k0 * ux + k1 * uy + k2 * uz);
                ux = n2.x, uy = n2.y, uz = n2.z;
            }
            const float len2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
            const float inv = len2 > 0.0f ? 1.0f / std::sqrt(len2) : 0.0f;  // 0 only for all-zero weights
            const float w0 = b[0] * inv, x0 = b[1] * inv, y0 = b[2] * inv, z0 = b[3] * inv;
            const float we = b[4] * inv, xe = b[5] * inv, ye = b[6] * inv, ze = b[7] * inv;
            // Rotation of p by the unit quaternion c0: t = 2 v0 x p, p' = p + w0 t + v0 x t.
            const auto rotate = [&](float px, float py, float pz, float& ox, float& oy, float& oz) {
                const float tx = 2.0f * (y0 * pz - z0 * py), ty = 2.0f * (z0 * px - x0 * pz),
                            tz = 2.0f * (x0 * py - y0 * px);
                ox = px + w0 * tx + (y0 * tz - z0 * ty);
                oy = py + w0 * ty + (z0 * tx - x0 * tz);
                oz = pz + w0 * tz + (x0 * ty - y0 * tx);
            };
            float ox, oy, oz;
            rotate(x, y, z, ox, oy, oz);
            // Translation 2 vec(ce c0*) = 2 (w0 ve - we v0 + v0 x ve) (Kavan 2007, sec. 3.2).
            ox += 2.0f * (w0 * xe - we * x0 + (y0 * ze - z0 * ye));
            oy += 2.0f * (w0 * ye - we * y0 + (z0 * xe - x0 * ze));
            oz += 2.0f * (w0 * ze - we * z0 + (x0 * ye - y0 * xe));
            pos[v] = Vec3(ox, oy, oz);
            float nx2, ny2, nz2;
            rotate(ux, uy, uz, nx2, ny2, nz2);
            nrm[v] = detail::unit_or_placeholder(nx2, ny2, nz2);
        }
    }
};

static_assert(SkinningMethod<LinearBlend>);
static_assert(SkinningMethod<DualQuaternion>);

/// Deforms every vertex of `in` with the per-joint data of method M, on `threads` threads (0: all), writing
/// positions and normals. Vertices are split into contiguous ranges, so the result does not depend on threads.
template <SkinningMethod M>
void skin_vertices(const SkinningArrays& in, std::span<const typename M::JointData> joints, std::span<Vec3> positions,
                   std::span<Vec3> normals, unsigned threads = 0) {
    const std::size_t n = in.num_vertices();
    if (positions.size() != n || normals.size() != n)
        throw std::invalid_argument("skin_vertices: output size differs from the vertex count");
    // Below ~16k vertices per thread, a thread's start-up (tens of microseconds) costs more than it saves.
    parallel_for(
        n, threads, [&](std::size_t b, std::size_t e) { M::skin(in, joints, b, e, positions.data(), normals.data()); },
        2 * 16384);
}

}  // namespace zahir
