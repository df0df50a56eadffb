#pragma once
// Dual-quaternion skinning (Kavan et al. 2007): its scalar reference and its 4- and 8-wide loops.

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/arch/isa.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/blocks.hpp"

namespace zahir {

/// Dual-quaternion skinning (Kavan, Collins, Zara, O'Sullivan, "Skinning with Dual Quaternions", I3D 2007;
/// TOG 2008). Each joint matrix is split as M = [R S | t] with R a rotation (Gram-Schmidt on M's columns) and S
/// the residual scale/shear; the rigid part (R, t) becomes a unit dual quaternion q0 + e qe with
/// qe = 1/2 (0, t) q0. Per vertex the dual quaternions are blended with each one's sign chosen to lie in the
/// hemisphere of the pivot (the largest weight, slot 0), since q and -q are the same rotation (antipodality).
/// The blend b0 + e be is then turned once into a 3 x 4 matrix: with n = |b0|^2, n R is quadratic in b0 and
/// n t = 2 (w0 ve - we v0 + v0 x ve) (Kavan 2007, sec. 3.2, for the unit dual quaternion (b0 + e be) / sqrt(n)), so
/// p' = (n R p + n t) / n takes one division and no square root, and the normal is n R u normalised. Scale and
/// shear, which DQS cannot blend, go through a linear pre-pass p_s = (sum w_k S_k) p (Kavan 2008, sec. 4; as
/// Blender does); when every S is the identity (the usual rigid skeleton) that pass is skipped.
///
/// The loops run a block of vertices at a time as LinearBlend's do: the blend of [q0 | qe] per vertex (one 8-float
/// vector with AVX2, two 4-float ones in the baseline loop), a transpose, then the matrix and the transform on whole
/// vectors. The hemisphere test needs q0_k . q0_pivot per influence; for skeletons of up to 64 joints the loops
/// look the sign up in a table of every pair made once per call (when that costs fewer dot products than it saves).
struct DualQuaternion {
    struct alignas(16) JointData {
        float q0[4];  // real part, (w, x, y, z)
        float qe[4];  // dual part, (w, x, y, z); follows q0, so [q0 | qe] loads as one 8-float vector
        float s[12];  // scale/shear S as its three rows (S[0][r], S[1][r], S[2][r], 0)
        bool rigid;   // S is the identity to float precision
    };
    static_assert(offsetof(JointData, qe) == offsetof(JointData, q0) + 4 * sizeof(float), "[q0 | qe] is one load");

    /// |S - I| below this counts as rigid: products of float matrices carry errors of a few 1e-7.
    static constexpr float rigid_tolerance = 1e-6f;

    /// Skeletons up to this many joints get the hemisphere table (one 64-bit mask per joint).
    static constexpr std::size_t table_joints = 64;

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
                d.s[4 * row + col] = s[col][row];
                if (std::abs(s[col][row] - (col == row ? 1.0f : 0.0f)) > rigid_tolerance) d.rigid = false;
            }
        return d;
    }

    static void prepare(std::span<const glm::mat4> mats, std::vector<JointData>& out) {
        out.resize(mats.size());
        for (std::size_t j = 0; j < mats.size(); ++j) out[j] = from_matrix(mats[j]);
    }

    /// Vertices [begin, end) on default_skin_path().
    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm) {
        skin(in, joints, begin, end, pos, nrm, default_skin_path());
    }

    /// Vertices [begin, end) on the given path.
    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm, SkinPath path) {
        bool rigid = true;
        for (const auto& j : joints) rigid = rigid && j.rigid;
#if ZAHIR_HAS_SIMD
        // The table costs N^2 dot products; the loop without it, (K - 1) per vertex. Decided on the whole mesh,
        // so that every thread of a frame decides alike.
        const std::size_t N = joints.size(), K = in.influences;
        const bool table = N <= table_joints && K > 1 && N * N <= in.num_vertices() * (K - 1);
        std::uint64_t opposite[table_joints];
        if (table)
            for (std::size_t j = 0; j < N; ++j) {
                opposite[j] = 0;
                for (std::size_t i = 0; i < N; ++i)
                    if (detail::dot4(joints[i].q0, joints[j].q0) < 0.0f) opposite[j] |= std::uint64_t{1} << i;
            }
        const bool stream = path.stores == SkinStores::streaming;
        [[maybe_unused]] const bool wide = runnable_isa(path.isa) != SkinIsa::scalar;  // avx512: the AVX2 loop
        // Every combination of influence count (4, 8, any), rigid, table, stores and width is its own loop.
        detail::with_influences(K, [&](auto kc) {
            constexpr std::size_t KC = decltype(kc)::value;
            const auto run = [&](auto rigid_c, auto table_c) {
                constexpr bool R = decltype(rigid_c)::value, T = decltype(table_c)::value;
                const JointData* D = joints.data();
                const std::uint64_t* H = T ? opposite : nullptr;
#if ZAHIR_HAS_AVX2_PATH
                if (wide) {
                    detail::run_blocks<8>(in, begin, end, pos, nrm, stream,
                                          [&](detail::BlockInput b, std::size_t count, float* p, float* n) {
                                              blocks8<KC, R, T>(K, D, H, b, count, p, n);
                                          });
                    return;
                }
#endif
                detail::run_blocks<4>(in, begin, end, pos, nrm, stream,
                                      [&](detail::BlockInput b, std::size_t count, float* p, float* n) {
                                          blocks4<KC, R, T>(K, D, H, b, count, p, n);
                                      });
            };
            using Yes = std::true_type;
            using No = std::false_type;
            if (rigid) table ? run(Yes{}, Yes{}) : run(Yes{}, No{});
            else table ? run(No{}, Yes{}) : run(No{}, No{});
        });
#else
        (void)path;
        if (rigid) skin_range<true>(in, joints.data(), begin, end, pos, nrm);
        else skin_range<false>(in, joints.data(), begin, end, pos, nrm);
#endif
    }

    /// One vertex at a time, the same operations in the same order as the baseline loop.
    static void skin_scalar(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin,
                            std::size_t end, Vec3* __restrict pos, Vec3* __restrict nrm) {
        bool rigid = true;
        for (const auto& j : joints) rigid = rigid && j.rigid;
        if (rigid) skin_range<true>(in, joints.data(), begin, end, pos, nrm);
        else skin_range<false>(in, joints.data(), begin, end, pos, nrm);
    }

private:
    template <bool Rigid>
    static void skin_range(const SkinningArrays& in, const JointData* __restrict D, std::size_t begin, std::size_t end,
                           Vec3* __restrict pos, Vec3* __restrict nrm) {
        const std::size_t K = in.influences;
        const std::uint16_t* __restrict J = in.joints.data();
        const float* __restrict W = in.weights.data();
        for (std::size_t v = begin; v < end; ++v) {
            float b[8] = {};
            float s[12] = {};
            for (std::size_t k = 0; k < K; ++k) {
                const JointData& d = D[J[v * K + k]];
                const float w = W[v * K + k];
                const float sw = detail::with_sign(w, k > 0 && detail::dot4(d.q0, D[J[v * K]].q0) < 0.0f);
                for (int i = 0; i < 4; ++i) b[i] = k == 0 ? sw * d.q0[i] : b[i] + sw * d.q0[i];
                for (int i = 0; i < 4; ++i) b[4 + i] = k == 0 ? sw * d.qe[i] : b[4 + i] + sw * d.qe[i];
                if constexpr (!Rigid)
                    for (int i = 0; i < 12; ++i) s[i] = k == 0 ? w * d.s[i] : s[i] + w * d.s[i];
            }
            float x = in.px[v], y = in.py[v], z = in.pz[v];
            float ux = in.nx[v], uy = in.ny[v], uz = in.nz[v];
            if constexpr (!Rigid) {
                const float x2 = s[0] * x + s[1] * y + s[2] * z, y2 = s[4] * x + s[5] * y + s[6] * z,
                            z2 = s[8] * x + s[9] * y + s[10] * z;
                x = x2, y = y2, z = z2;
                // Normals through the cofactor of the blended S (its inverse transpose up to a factor).
                const Vec3 c0(s[0], s[4], s[8]), c1(s[1], s[5], s[9]), c2(s[2], s[6], s[10]);
                const Vec3 k0 = glm::cross(c1, c2), k1 = glm::cross(c2, c0), k2 = glm::cross(c0, c1);
                const float sg = c0.x * k0.x + c0.y * k0.y + c0.z * k0.z < 0.0f ? -1.0f : 1.0f;
                const Vec3 n2 = sg * (k0 * ux + k1 * uy + k2 * uz);
                ux = n2.x, uy = n2.y, uz = n2.z;
            }
            // n = |b0|^2; all-zero weights (n = 0) leave the vertex where it is (b0 taken as the identity).
            float bw = b[0];
            const float bx = b[1], by = b[2], bz = b[3], ew = b[4], ex = b[5], ey = b[6], ez = b[7];
            float n = bw * bw + bx * bx + by * by + bz * bz;
            if (!(n > 0.0f)) bw = 1.0f, n = 1.0f;
            const float x2 = bx + bx, y2 = by + by, z2 = bz + bz;
            const float xx = bx * x2, yy = by * y2, zz = bz * z2, xy = bx * y2, xz = bx * z2, yz = by * z2;
            const float wx = bw * x2, wy = bw * y2, wz = bw * z2;
            const float r00 = n - (yy + zz), r01 = xy - wz, r02 = xz + wy;
            const float r10 = xy + wz, r11 = n - (xx + zz), r12 = yz - wx;
            const float r20 = xz - wy, r21 = yz + wx, r22 = n - (xx + yy);
            const float tx = 2.0f * (bw * ex - ew * bx + (by * ez - bz * ey));
            const float ty = 2.0f * (bw * ey - ew * by + (bz * ex - bx * ez));
            const float tz = 2.0f * (bw * ez - ew * bz + (bx * ey - by * ex));
            const float inv = 1.0f / n;
            pos[v] = Vec3((r00 * x + r01 * y + r02 * z + tx) * inv, (r10 * x + r11 * y + r12 * z + ty) * inv,
                          (r20 * x + r21 * y + r22 * z + tz) * inv);
            nrm[v] = detail::unit_or_placeholder(r00 * ux + r01 * uy + r02 * uz, r10 * ux + r11 * uy + r12 * uz,
                                                 r20 * ux + r21 * uy + r22 * uz);
        }
    }

#if ZAHIR_HAS_SIMD
    /// Whether influence k of a vertex (joint j, pivot joint p) is blended with a negated weight.
    template <bool Table>
    static bool opposite_of(const JointData* D, const std::uint64_t* H, std::uint16_t p, std::uint16_t j) {
        if constexpr (Table) return (H[p] >> j) & 1u;
        else return detail::dot4(D[j].q0, D[p].q0) < 0.0f;
    }

    template <std::size_t KC, bool Rigid, bool Table>
    static void blocks4(std::size_t K, const JointData* __restrict D, const std::uint64_t* H, detail::BlockInput in,
                        std::size_t count, float* __restrict pos, float* __restrict nrm) {
        using simd::F4;
        using simd::I4;
        if constexpr (KC != 0) K = KC;
        for (std::size_t blk = 0; blk < count; ++blk) {
            const std::size_t o = 4 * blk;
            const std::uint16_t* __restrict J = in.joints + o * K;
            const float* __restrict W = in.weights + o * K;
            F4 q[2][4];   // q[0][lane]: blended real part (w, x, y, z); q[1][lane]: dual part
            F4 sr[3][4];  // rows of the blended S (non-rigid only)
            for (std::size_t l = 0; l < 4; ++l) {
                F4 b0{}, be{}, s0{}, s1{}, s2{};
                for (std::size_t k = 0; k < K; ++k) {
                    const std::uint16_t j = J[l * K + k];
                    const JointData& d = D[j];
                    const float w = W[l * K + k];
                    if (k == 0) {
                        b0 = simd::splat(w) * simd::load(d.q0), be = simd::splat(w) * simd::load(d.qe);
                    } else {
                        const F4 sw = simd::splat(detail::with_sign(w, opposite_of<Table>(D, H, J[l * K], j)));
                        b0 += sw * simd::load(d.q0), be += sw * simd::load(d.qe);
                    }
                    if constexpr (!Rigid) {
                        const F4 ws = simd::splat(w);
                        if (k == 0)
                            s0 = ws * simd::load(d.s), s1 = ws * simd::load(d.s + 4), s2 = ws * simd::load(d.s + 8);
                        else s0 += ws * simd::load(d.s), s1 += ws * simd::load(d.s + 4), s2 += ws * simd::load(d.s + 8);
                    }
                }
                q[0][l] = b0, q[1][l] = be;
                if constexpr (!Rigid) sr[0][l] = s0, sr[1][l] = s1, sr[2][l] = s2;
            }
            F4 bw = q[0][0], bx = q[0][1], by = q[0][2], bz = q[0][3];
            F4 ew = q[1][0], ex = q[1][1], ey = q[1][2], ez = q[1][3];
            simd::transpose(bw, bx, by, bz);
            simd::transpose(ew, ex, ey, ez);
            F4 x = simd::load(in.px + o), y = simd::load(in.py + o), z = simd::load(in.pz + o);
            F4 ux = simd::load(in.nx + o), uy = simd::load(in.ny + o), uz = simd::load(in.nz + o);
            if constexpr (!Rigid) {
                F4 s00 = sr[0][0], s01 = sr[0][1], s02 = sr[0][2], s03 = sr[0][3];
                F4 s10 = sr[1][0], s11 = sr[1][1], s12 = sr[1][2], s13 = sr[1][3];
                F4 s20 = sr[2][0], s21 = sr[2][1], s22 = sr[2][2], s23 = sr[2][3];
                simd::transpose(s00, s01, s02, s03);
                simd::transpose(s10, s11, s12, s13);
                simd::transpose(s20, s21, s22, s23);
                const F4 x2 = s00 * x + s01 * y + s02 * z, y2 = s10 * x + s11 * y + s12 * z,
                         z2 = s20 * x + s21 * y + s22 * z;
                x = x2, y = y2, z = z2;
                const F4 k0x = s11 * s22 - s21 * s12, k0y = s21 * s02 - s01 * s22, k0z = s01 * s12 - s11 * s02;
                const F4 k1x = s12 * s20 - s22 * s10, k1y = s22 * s00 - s02 * s20, k1z = s02 * s10 - s12 * s00;
                const F4 k2x = s10 * s21 - s20 * s11, k2y = s20 * s01 - s00 * s21, k2z = s00 * s11 - s10 * s01;
                const I4 flip = (s00 * k0x + s10 * k0y + s20 * k0z < 0.0f) & simd::sign_bit();
                const F4 mx = simd::flip_sign(k0x * ux + k1x * uy + k2x * uz, flip);
                const F4 my = simd::flip_sign(k0y * ux + k1y * uy + k2y * uz, flip);
                const F4 mz = simd::flip_sign(k0z * ux + k1z * uy + k2z * uz, flip);
                ux = mx, uy = my, uz = mz;
            }
            F4 n = bw * bw + bx * bx + by * by + bz * bz;
            const I4 ok = n > 0.0f;
            bw = simd::select(ok, bw, simd::splat(1.0f)), n = simd::select(ok, n, simd::splat(1.0f));
            const F4 x2 = bx + bx, y2 = by + by, z2 = bz + bz;
            const F4 xx = bx * x2, yy = by * y2, zz = bz * z2, xy = bx * y2, xz = bx * z2, yz = by * z2;
            const F4 wx = bw * x2, wy = bw * y2, wz = bw * z2;
            const F4 r00 = n - (yy + zz), r01 = xy - wz, r02 = xz + wy;
            const F4 r10 = xy + wz, r11 = n - (xx + zz), r12 = yz - wx;
            const F4 r20 = xz - wy, r21 = yz + wx, r22 = n - (xx + yy);
            const F4 tx = 2.0f * (bw * ex - ew * bx + (by * ez - bz * ey));
            const F4 ty = 2.0f * (bw * ey - ew * by + (bz * ex - bx * ez));
            const F4 tz = 2.0f * (bw * ez - ew * bz + (bx * ey - by * ex));
            const F4 inv = simd::splat(1.0f) / n;
            simd::store_xyz4(pos + 3 * o, (r00 * x + r01 * y + r02 * z + tx) * inv,
                             (r10 * x + r11 * y + r12 * z + ty) * inv, (r20 * x + r21 * y + r22 * z + tz) * inv);
            detail::store_unit_or_placeholder4(nrm + 3 * o, r00 * ux + r01 * uy + r02 * uz,
                                               r10 * ux + r11 * uy + r12 * uz, r20 * ux + r21 * uy + r22 * uz);
        }
    }

#if ZAHIR_HAS_AVX2_PATH
    /// Blocks of eight vertices with AVX2 + FMA: [q0 | qe] blended in one 8-float vector per vertex, an 8 x 8
    /// transpose, then the baseline loop's matrix arithmetic on 8-float vectors with FMA.
    template <std::size_t KC, bool Rigid, bool Table>
    ZAHIR_TARGET_AVX2_FMA static void blocks8(std::size_t K, const JointData* __restrict D, const std::uint64_t* H,
                                              detail::BlockInput in, std::size_t count, float* __restrict pos,
                                              float* __restrict nrm) {
        using simd::F4;
        using simd::F8;
        using simd::fma;
        using simd::fms;
        if constexpr (KC != 0) K = KC;
        for (std::size_t blk = 0; blk < count; ++blk) {
            const std::size_t o = 8 * blk;
            const std::uint16_t* __restrict J = in.joints + o * K;
            const float* __restrict W = in.weights + o * K;
            F8 q[8];   // per vertex [b0 | be], then (after the transpose) bw bx by bz ew ex ey ez
            F8 sa[8];  // rows 0-1 of the blended S (non-rigid only)
            F4 sb[8];  // row 2
            // Weights broadcast with _mm256_set1_ps (splat8, F8{} + w, costs an add: 0 + w is not w when w is -0).
#pragma GCC unroll 8  // whole (measured: ~14% less time)
            for (std::size_t l = 0; l < 8; ++l) {
                F8 b{}, s01{};
                F4 s2{};
                for (std::size_t k = 0; k < K; ++k) {
                    const std::uint16_t j = J[l * K + k];
                    const JointData& d = D[j];
                    const float w = W[l * K + k];
                    if (k == 0) b = _mm256_set1_ps(w) * simd::load8(d.q0);
                    else
                        b = fma(_mm256_set1_ps(detail::with_sign(w, opposite_of<Table>(D, H, J[l * K], j))),
                                simd::load8(d.q0), b);
                    if constexpr (!Rigid) {
                        if (k == 0)
                            s01 = _mm256_set1_ps(w) * simd::load8(d.s),
                            s2 = simd::low(_mm256_set1_ps(w)) * simd::load(d.s + 8);
                        else
                            s01 = fma(_mm256_set1_ps(w), simd::load8(d.s), s01),
                            s2 = fma(simd::low(_mm256_set1_ps(w)), simd::load(d.s + 8), s2);
                    }
                }
                q[l] = b;
                if constexpr (!Rigid) sa[l] = s01, sb[l] = s2;
            }
            simd::transpose8(q);
            F8 bw = q[0];
            const F8 bx = q[1], by = q[2], bz = q[3], ew = q[4], ex = q[5], ey = q[6], ez = q[7];
            F8 x = simd::load8(in.px + o), y = simd::load8(in.py + o), z = simd::load8(in.pz + o);
            F8 ux = simd::load8(in.nx + o), uy = simd::load8(in.ny + o), uz = simd::load8(in.nz + o);
            if constexpr (!Rigid) {
                F8 c[4] = {simd::concat(sb[0], sb[4]), simd::concat(sb[1], sb[5]), simd::concat(sb[2], sb[6]),
                           simd::concat(sb[3], sb[7])};
                simd::transpose8(sa);
                simd::transpose8x4(c);
                const F8 s00 = sa[0], s01 = sa[1], s02 = sa[2], s10 = sa[4], s11 = sa[5], s12 = sa[6];
                const F8 s20 = c[0], s21 = c[1], s22 = c[2];
                const F8 x2 = fma(s00, x, fma(s01, y, s02 * z)), y2 = fma(s10, x, fma(s11, y, s12 * z)),
                         z2 = fma(s20, x, fma(s21, y, s22 * z));
                x = x2, y = y2, z = z2;
                const F8 k0x = fms(s11, s22, s21 * s12), k0y = fms(s21, s02, s01 * s22), k0z = fms(s01, s12, s11 * s02);
                const F8 k1x = fms(s12, s20, s22 * s10), k1y = fms(s22, s00, s02 * s20), k1z = fms(s02, s10, s12 * s00);
                const F8 k2x = fms(s10, s21, s20 * s11), k2y = fms(s20, s01, s00 * s21), k2z = fms(s00, s11, s10 * s01);
                const simd::I8 flip = (fma(s00, k0x, fma(s10, k0y, s20 * k0z)) < 0.0f) & detail::sign_bit8();
                const F8 mx = simd::flip_sign(fma(k0x, ux, fma(k1x, uy, k2x * uz)), flip);
                const F8 my = simd::flip_sign(fma(k0y, ux, fma(k1y, uy, k2y * uz)), flip);
                const F8 mz = simd::flip_sign(fma(k0z, ux, fma(k1z, uy, k2z * uz)), flip);
                ux = mx, uy = my, uz = mz;
            }
            F8 n = fma(bw, bw, fma(bx, bx, fma(by, by, bz * bz)));
            const simd::I8 ok = n > 0.0f;
            bw = simd::select(ok, bw, simd::splat8(1.0f)), n = simd::select(ok, n, simd::splat8(1.0f));
            const F8 x2 = bx + bx, y2 = by + by, z2 = bz + bz;
            const F8 xx = bx * x2, yy = by * y2, zz = bz * z2, xy = bx * y2, xz = bx * z2, yz = by * z2;
            const F8 wx = bw * x2, wy = bw * y2, wz = bw * z2;
            const F8 r00 = n - (yy + zz), r01 = xy - wz, r02 = xz + wy;
            const F8 r10 = xy + wz, r11 = n - (xx + zz), r12 = yz - wx;
            const F8 r20 = xz - wy, r21 = yz + wx, r22 = n - (xx + yy);
            const F8 tx = 2.0f * (fms(bw, ex, ew * bx) + fms(by, ez, bz * ey));
            const F8 ty = 2.0f * (fms(bw, ey, ew * by) + fms(bz, ex, bx * ez));
            const F8 tz = 2.0f * (fms(bw, ez, ew * bz) + fms(bx, ey, by * ex));
            const F8 inv = simd::splat8(1.0f) / n;
            simd::store_xyz8(pos + 3 * o, fma(r00, x, fma(r01, y, fma(r02, z, tx))) * inv,
                             fma(r10, x, fma(r11, y, fma(r12, z, ty))) * inv,
                             fma(r20, x, fma(r21, y, fma(r22, z, tz))) * inv);
            detail::store_unit_or_placeholder8(nrm + 3 * o, fma(r00, ux, fma(r01, uy, r02 * uz)),
                                               fma(r10, ux, fma(r11, uy, r12 * uz)),
                                               fma(r20, ux, fma(r21, uy, r22 * uz)));
        }
    }
#endif
#endif
};

}  // namespace zahir
