#pragma once
// Linear blend skinning: its scalar reference and its 4-, 8- and 16-wide loops.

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

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/arch/isa.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/blocks.hpp"

namespace zahir {

/// Linear blend skinning: v' = (sum_k w_k M_k) v (Magnenat-Thalmann et al. 1988; glTF 2.0 spec sec. 3.7.3).
/// Normals go through the cofactor of the blended 3x3, i.e. its inverse transpose up to a positive factor
/// (glTF's rule), then are normalised.
///
/// The loops (Kavan 2007 and every GPU skinner blend the same way) run a block of vertices at a time: each
/// vertex's blended 3 x 4 matrix is summed row-wise in vectors (4-float rows in the baseline loop; rows 0-1 as one
/// 8-float vector and row 2 as a 4-float one, with FMA, in the AVX2 loop; the whole padded 3 x 4 in one 16-float
/// vector in the AVX-512 loop, 16 vertices a block), the block's matrices are transposed so that lane l holds
/// vertex l, and the transform, cofactor and normalisation then run on whole vectors.
/// `skin_scalar` is the baseline loop's arithmetic one vertex at a time (the reference the tests compare with, and
/// the loop where vector extensions are missing).
struct LinearBlend {
    /// A joint matrix M as its three rows (M[0][r], M[1][r], M[2][r], t_r): what the blend sums. Padded with
    /// four zeros to one aligned 64-byte line, so that the AVX-512 loop reads a matrix in one load.
    struct alignas(64) JointData {
        float r[16];
    };

    static void prepare(std::span<const glm::mat4> mats, std::vector<JointData>& out) {
        out.resize(mats.size());
        for (std::size_t j = 0; j < mats.size(); ++j) {
            for (int row = 0; row < 3; ++row)
                for (int c = 0; c < 4; ++c) out[j].r[4 * row + c] = mats[j][c][row];
            std::fill(out[j].r + 12, out[j].r + 16, 0.0f);
        }
    }

    /// Vertices [begin, end) on default_skin_path().
    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm) {
        skin(in, joints, begin, end, pos, nrm, default_skin_path());
    }

    /// Vertices [begin, end) on the given path.
    static void skin(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin, std::size_t end,
                     Vec3* __restrict pos, Vec3* __restrict nrm, SkinPath path) {
#if ZAHIR_HAS_SIMD
        const JointData* D = joints.data();
        const bool stream = path.stores == SkinStores::streaming;
        detail::with_influences(in.influences, [&](auto kc) {
            constexpr std::size_t KC = decltype(kc)::value;
            const std::size_t K = KC ? KC : in.influences;
            [[maybe_unused]] const SkinIsa isa = runnable_isa(path.isa);  // unused without the x86 loops
#if ZAHIR_HAS_AVX512_PATH
            if (isa == SkinIsa::avx512) {
                detail::run_blocks<16>(in, begin, end, pos, nrm, stream,
                                       [&](detail::BlockInput b, std::size_t count, float* p, float* n) {
                                           blocks16<KC>(K, D, b, count, p, n);
                                       });
                return;
            }
#endif
#if ZAHIR_HAS_AVX2_PATH
            if (isa == SkinIsa::avx2) {
                detail::run_blocks<8>(in, begin, end, pos, nrm, stream,
                                      [&](detail::BlockInput b, std::size_t count, float* p, float* n) {
                                          blocks8<KC>(K, D, b, count, p, n);
                                      });
                return;
            }
#endif
            detail::run_blocks<4>(in, begin, end, pos, nrm, stream,
                                  [&](detail::BlockInput b, std::size_t count, float* p, float* n) {
                                      blocks4<KC>(K, D, b, count, p, n);
                                  });
        });
#else
        (void)path;
        skin_scalar(in, joints, begin, end, pos, nrm);
#endif
    }

    /// One vertex at a time, the same operations in the same order as the baseline loop.
    static void skin_scalar(const SkinningArrays& in, std::span<const JointData> joints, std::size_t begin,
                            std::size_t end, Vec3* __restrict pos, Vec3* __restrict nrm) {
        const std::size_t K = in.influences;
        for (std::size_t v = begin; v < end; ++v) {
            float a[12];
            for (std::size_t k = 0; k < K; ++k) {
                const float w = in.weights[v * K + k];
                const float* m = joints[in.joints[v * K + k]].r;
                for (int i = 0; i < 12; ++i) a[i] = k == 0 ? w * m[i] : a[i] + w * m[i];
            }
            if (K == 0) std::fill(a, a + 12, 0.0f);
            const float x = in.px[v], y = in.py[v], z = in.pz[v];
            pos[v] = Vec3(a[0] * x + a[1] * y + a[2] * z + a[3], a[4] * x + a[5] * y + a[6] * z + a[7],
                          a[8] * x + a[9] * y + a[10] * z + a[11]);
            // cof(A) = [c1 x c2, c2 x c0, c0 x c1] = det(A) A^-T; the sign of det keeps mirrored joints outward.
            const Vec3 c0(a[0], a[4], a[8]), c1(a[1], a[5], a[9]), c2(a[2], a[6], a[10]);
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

private:
#if ZAHIR_HAS_SIMD
    template <std::size_t KC>
    static void blocks4(std::size_t K, const JointData* __restrict D, detail::BlockInput in, std::size_t count,
                        float* __restrict pos, float* __restrict nrm) {
        if constexpr (KC != 0) K = KC;
        for (std::size_t b = 0; b < count; ++b) {
            const std::size_t o = 4 * b;
            skin4<KC>(K, D, in.px + o, in.py + o, in.pz + o, in.nx + o, in.ny + o, in.nz + o, in.joints + o * K,
                      in.weights + o * K, pos + 3 * o, nrm + 3 * o);
        }
    }

    /// Four vertices: inputs at their first vertex, outputs 12 floats each (x0 y0 z0 x1 ...).
    template <std::size_t KC>
    static void skin4(std::size_t K, const JointData* __restrict D, const float* px, const float* py, const float* pz,
                      const float* nx, const float* ny, const float* nz, const std::uint16_t* __restrict J,
                      const float* __restrict W, float* __restrict pos, float* __restrict nrm) {
        using simd::F4;
        if constexpr (KC != 0) K = KC;
        F4 r[3][4];  // r[row][lane]: row `row` of lane's blended matrix
        for (std::size_t l = 0; l < 4; ++l) {
            F4 a0{}, a1{}, a2{};
            for (std::size_t k = 0; k < K; ++k) {
                const F4 w = simd::splat(W[l * K + k]);
                const float* m = D[J[l * K + k]].r;
                if (k == 0) a0 = w * simd::load(m), a1 = w * simd::load(m + 4), a2 = w * simd::load(m + 8);
                else a0 += w * simd::load(m), a1 += w * simd::load(m + 4), a2 += w * simd::load(m + 8);
            }
            r[0][l] = a0, r[1][l] = a1, r[2][l] = a2;
        }
        // After the transposes, aRC holds entry (R, C) of the four blended matrices, tR the translation.
        F4 a00 = r[0][0], a01 = r[0][1], a02 = r[0][2], t0 = r[0][3];
        F4 a10 = r[1][0], a11 = r[1][1], a12 = r[1][2], t1 = r[1][3];
        F4 a20 = r[2][0], a21 = r[2][1], a22 = r[2][2], t2 = r[2][3];
        simd::transpose(a00, a01, a02, t0);
        simd::transpose(a10, a11, a12, t1);
        simd::transpose(a20, a21, a22, t2);
        const F4 x = simd::load(px), y = simd::load(py), z = simd::load(pz);
        simd::store_xyz4(pos, a00 * x + a01 * y + a02 * z + t0, a10 * x + a11 * y + a12 * z + t1,
                         a20 * x + a21 * y + a22 * z + t2);
        // Columns c0 = (a00, a10, a20), c1, c2; cofactor columns k0 = c1 x c2, k1 = c2 x c0, k2 = c0 x c1.
        const F4 k0x = a11 * a22 - a21 * a12, k0y = a21 * a02 - a01 * a22, k0z = a01 * a12 - a11 * a02;
        const F4 k1x = a12 * a20 - a22 * a10, k1y = a22 * a00 - a02 * a20, k1z = a02 * a10 - a12 * a00;
        const F4 k2x = a10 * a21 - a20 * a11, k2y = a20 * a01 - a00 * a21, k2z = a00 * a11 - a10 * a01;
        const F4 det = a00 * k0x + a10 * k0y + a20 * k0z;
        const simd::I4 flip = (det < 0.0f) & simd::sign_bit();
        const F4 ux = simd::load(nx), uy = simd::load(ny), uz = simd::load(nz);
        const F4 mx = simd::flip_sign(k0x * ux + k1x * uy + k2x * uz, flip);
        const F4 my = simd::flip_sign(k0y * ux + k1y * uy + k2y * uz, flip);
        const F4 mz = simd::flip_sign(k0z * ux + k1z * uy + k2z * uz, flip);
        detail::store_unit_or_placeholder4(nrm, mx, my, mz);
    }

#if ZAHIR_HAS_AVX2_PATH
    /// Blocks of eight vertices with AVX2 + FMA: per vertex, rows 0-1 of the blend in one 8-float vector and row 2
    /// in a 4-float one; an 8 x 8 and an 8 x 4 transpose put vertex l in lane l.
    template <std::size_t KC>
    ZAHIR_TARGET_AVX2_FMA static void blocks8(std::size_t K, const JointData* __restrict D, detail::BlockInput in,
                                              std::size_t count, float* __restrict pos, float* __restrict nrm) {
        using simd::F4;
        using simd::F8;
        if constexpr (KC != 0) K = KC;
        for (std::size_t b = 0; b < count; ++b) {
            const std::size_t o = 8 * b;
            const std::uint16_t* __restrict J = in.joints + o * K;
            const float* __restrict W = in.weights + o * K;
            F8 r[8];
            F4 row2[8];
#pragma GCC unroll 8  // whole, as in the AVX-512 loop (measured: ~10% less time)
            for (std::size_t l = 0; l < 8; ++l) {
                F8 a{};
                F4 a2{};
                for (std::size_t k = 0; k < K; ++k) {
                    const float* m = D[J[l * K + k]].r;
                    // One broadcast for both (splat8, F8{} + w, costs an add: 0 + w is not w when w is -0).
                    const F8 w = _mm256_set1_ps(W[l * K + k]);
                    const F4 w4 = simd::low(w);
                    if (k == 0) a = w * simd::load8(m), a2 = w4 * simd::load(m + 8);
                    else a = simd::fma(w, simd::load8(m), a), a2 = simd::fma(w4, simd::load(m + 8), a2);
                }
                r[l] = a, row2[l] = a2;
            }
            F8 c[4] = {simd::concat(row2[0], row2[4]), simd::concat(row2[1], row2[5]), simd::concat(row2[2], row2[6]),
                       simd::concat(row2[3], row2[7])};
            simd::transpose8(r);    // a00 a01 a02 t0 a10 a11 a12 t1, lane = vertex
            simd::transpose8x4(c);  // a20 a21 a22 t2
            const F8 a00 = r[0], a01 = r[1], a02 = r[2], t0 = r[3], a10 = r[4], a11 = r[5], a12 = r[6], t1 = r[7];
            const F8 a20 = c[0], a21 = c[1], a22 = c[2], t2 = c[3];
            const F8 x = simd::load8(in.px + o), y = simd::load8(in.py + o), z = simd::load8(in.pz + o);
            simd::store_xyz8(pos + 3 * o, simd::fma(a00, x, simd::fma(a01, y, simd::fma(a02, z, t0))),
                             simd::fma(a10, x, simd::fma(a11, y, simd::fma(a12, z, t1))),
                             simd::fma(a20, x, simd::fma(a21, y, simd::fma(a22, z, t2))));
            const F8 k0x = simd::fms(a11, a22, a21 * a12), k0y = simd::fms(a21, a02, a01 * a22),
                     k0z = simd::fms(a01, a12, a11 * a02);
            const F8 k1x = simd::fms(a12, a20, a22 * a10), k1y = simd::fms(a22, a00, a02 * a20),
                     k1z = simd::fms(a02, a10, a12 * a00);
            const F8 k2x = simd::fms(a10, a21, a20 * a11), k2y = simd::fms(a20, a01, a00 * a21),
                     k2z = simd::fms(a00, a11, a10 * a01);
            const F8 det = simd::fma(a00, k0x, simd::fma(a10, k0y, a20 * k0z));
            const simd::I8 flip = (det < 0.0f) & detail::sign_bit8();
            const F8 ux = simd::load8(in.nx + o), uy = simd::load8(in.ny + o), uz = simd::load8(in.nz + o);
            detail::store_unit_or_placeholder8(nrm + 3 * o,
                                               simd::flip_sign(simd::fma(k0x, ux, simd::fma(k1x, uy, k2x * uz)), flip),
                                               simd::flip_sign(simd::fma(k0y, ux, simd::fma(k1y, uy, k2y * uz)), flip),
                                               simd::flip_sign(simd::fma(k0z, ux, simd::fma(k1z, uy, k2z * uz)), flip));
        }
    }
#endif

#if ZAHIR_HAS_AVX512_PATH
    /// Blocks of sixteen vertices with AVX-512: per vertex, the whole blended 3 x 4 (plus its zero padding) in one
    /// 16-float register, one FMA per influence; a 16 x 12 transpose puts vertex l in lane l; the normal's sign
    /// and the placeholder go through mask registers; two-source permutes write the AoS outputs.
    template <std::size_t KC>
    ZAHIR_TARGET_AVX512 static void blocks16(std::size_t K, const JointData* __restrict D, detail::BlockInput in,
                                             std::size_t count, float* __restrict pos, float* __restrict nrm) {
        if constexpr (KC != 0) K = KC;
        const __m512 one = _mm512_set1_ps(1.0f), zero = _mm512_setzero_ps();
        const __m512 sign = _mm512_set1_ps(-0.0f), inf = _mm512_set1_ps(std::numeric_limits<float>::infinity());
        for (std::size_t b = 0; b < count; ++b) {
            const std::size_t o = 16 * b;
            const std::uint16_t* __restrict J = in.joints + o * K;
            const float* __restrict W = in.weights + o * K;
            __m512 r[16];
#pragma GCC unroll 16  // whole: the 16 sums stay in registers, no loop counter (measured: ~30% less time)
            for (std::size_t l = 0; l < 16; ++l) {
                __m512 a = zero;
                for (std::size_t k = 0; k < K; ++k) {
                    const __m512 m = _mm512_load_ps(D[J[l * K + k]].r);
                    const __m512 w = _mm512_set1_ps(W[l * K + k]);
                    a = k == 0 ? _mm512_mul_ps(w, m) : _mm512_fmadd_ps(w, m, a);
                }
                r[l] = a;
            }
            simd::transpose16x12(r);  // a00 a01 a02 t0 a10 a11 a12 t1 a20 a21 a22 t2, lane = vertex
            const __m512 a00 = r[0], a01 = r[1], a02 = r[2], t0 = r[3], a10 = r[4], a11 = r[5], a12 = r[6], t1 = r[7];
            const __m512 a20 = r[8], a21 = r[9], a22 = r[10], t2 = r[11];
            const __m512 x = _mm512_loadu_ps(in.px + o), y = _mm512_loadu_ps(in.py + o), z = _mm512_loadu_ps(in.pz + o);
            simd::store_xyz16(pos + 3 * o,
                              _mm512_fmadd_ps(a00, x, _mm512_fmadd_ps(a01, y, _mm512_fmadd_ps(a02, z, t0))),
                              _mm512_fmadd_ps(a10, x, _mm512_fmadd_ps(a11, y, _mm512_fmadd_ps(a12, z, t1))),
                              _mm512_fmadd_ps(a20, x, _mm512_fmadd_ps(a21, y, _mm512_fmadd_ps(a22, z, t2))));
            const __m512 k0x = _mm512_fmsub_ps(a11, a22, _mm512_mul_ps(a21, a12));
            const __m512 k0y = _mm512_fmsub_ps(a21, a02, _mm512_mul_ps(a01, a22));
            const __m512 k0z = _mm512_fmsub_ps(a01, a12, _mm512_mul_ps(a11, a02));
            const __m512 k1x = _mm512_fmsub_ps(a12, a20, _mm512_mul_ps(a22, a10));
            const __m512 k1y = _mm512_fmsub_ps(a22, a00, _mm512_mul_ps(a02, a20));
            const __m512 k1z = _mm512_fmsub_ps(a02, a10, _mm512_mul_ps(a12, a00));
            const __m512 k2x = _mm512_fmsub_ps(a10, a21, _mm512_mul_ps(a20, a11));
            const __m512 k2y = _mm512_fmsub_ps(a20, a01, _mm512_mul_ps(a00, a21));
            const __m512 k2z = _mm512_fmsub_ps(a00, a11, _mm512_mul_ps(a10, a01));
            const __m512 det = _mm512_fmadd_ps(a00, k0x, _mm512_fmadd_ps(a10, k0y, _mm512_mul_ps(a20, k0z)));
            const __m512 ux = _mm512_loadu_ps(in.nx + o), uy = _mm512_loadu_ps(in.ny + o),
                         uz = _mm512_loadu_ps(in.nz + o);
            const __m512 mx = _mm512_fmadd_ps(k0x, ux, _mm512_fmadd_ps(k1x, uy, _mm512_mul_ps(k2x, uz)));
            const __m512 my = _mm512_fmadd_ps(k0y, ux, _mm512_fmadd_ps(k1y, uy, _mm512_mul_ps(k2y, uz)));
            const __m512 mz = _mm512_fmadd_ps(k0z, ux, _mm512_fmadd_ps(k1z, uy, _mm512_mul_ps(k2z, uz)));
            // unit_or_placeholder: (s m) / |m| = s (m / |m|) exactly, so the sign s goes on 1 / |m| (one op,
            // not three); lanes with |m|^2 zero or not finite get (0, 0, 1).
            const __m512 len2 = _mm512_fmadd_ps(mx, mx, _mm512_fmadd_ps(my, my, _mm512_mul_ps(mz, mz)));
            const __mmask16 ok =
                _mm512_mask_cmp_ps_mask(_mm512_cmp_ps_mask(len2, zero, _CMP_GT_OQ), len2, inf, _CMP_LT_OQ);
            __m512 inv = _mm512_div_ps(one, simd::sqrt16(len2));
            inv = _mm512_mask_xor_ps(inv, _mm512_cmp_ps_mask(det, zero, _CMP_LT_OQ), inv, sign);
            simd::store_xyz16(nrm + 3 * o, _mm512_maskz_mul_ps(ok, mx, inv), _mm512_maskz_mul_ps(ok, my, inv),
                              _mm512_mask_mul_ps(one, ok, mz, inv));
        }
    }
#endif
#endif
};

}  // namespace zahir
