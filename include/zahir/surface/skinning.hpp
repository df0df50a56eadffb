#pragma once
// Skinning methods: linear blend skinning and dual-quaternion skinning (Kavan et al. 2007), as policies
// over flat structure-of-arrays float inputs, with a parallel driver templated on the method.

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/simd.hpp"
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

/// Which vector loop a skinning method runs: the baseline target's 4-wide loop (SSE without FMA at the release
/// preset's x86-64-v2; the one-vertex loop where vector extensions are missing), an 8-wide loop with FMA,
/// compiled for AVX2 + FMA alone and run only where the CPU has them (elsewhere the baseline loop runs), or a
/// 16-wide one compiled for AVX-512 (F/DQ/VL/BW) + FMA, run only where the CPU has those (elsewhere the AVX2 loop,
/// or the baseline one). DualQuaternion has no 16-wide loop: `avx512` runs its AVX2 loop.
enum class SkinIsa { baseline, avx2_fma, avx512 };

/// How the loop writes positions and normals: plain stores, or non-temporal ones, which send each output line to
/// memory without reading it first (a plain store to a line that is not cached reads it for ownership: 48 B of
/// traffic for the 24 B a vertex writes). Streaming is not the default: on this project's machine kind it measured
/// slower than plain stores at 1M vertices (benchmarks/README.md, Skinning), since plain stores leave the outputs
/// in the large last-level cache for the next frame and for the passes that read them; it is there for outputs far
/// beyond the caches that nothing reads soon.
enum class SkinStores { plain, streaming };

struct SkinPath {
    SkinIsa isa = SkinIsa::baseline;
    SkinStores stores = SkinStores::plain;
};

/// Whether the AVX2 + FMA loop can run here (compiled in, and the CPU has both).
inline bool skin_avx2_available() {
#if ZAHIR_HAS_AVX2_PATH
    return simd::cpu_has_avx2_fma();
#else
    return false;
#endif
}

/// Whether the AVX-512 loop can run here (compiled in, and the CPU has AVX-512 F/DQ/VL/BW and FMA).
inline bool skin_avx512_available() {
#if ZAHIR_HAS_AVX512_PATH
    return simd::cpu_has_avx512();
#else
    return false;
#endif
}

/// The widest of `isa` and below that can run here (what a SkinPath asking for `isa` actually runs).
inline SkinIsa runnable_isa(SkinIsa isa) {
    if (isa == SkinIsa::avx512 && !skin_avx512_available()) isa = SkinIsa::avx2_fma;
    if (isa == SkinIsa::avx2_fma && !skin_avx2_available()) isa = SkinIsa::baseline;
    return isa;
}

/// What skin() runs: the widest loop the CPU has (AVX-512, else AVX2 + FMA, else the baseline), plain stores.
/// The same for every call in a process, so every thread of a frame takes the same path.
inline SkinPath default_skin_path() { return {runnable_isa(SkinIsa::avx512), SkinStores::plain}; }

namespace detail {

/// Calls f(std::integral_constant<std::size_t, K>) for the common influence counts 4 and 8 (so the slot
/// loop unrolls) and f(std::integral_constant<std::size_t, 0>) (count known at run time) otherwise.
template <class F>
void with_influences(std::size_t k, F&& f) {
    if (k == 4) f(std::integral_constant<std::size_t, 4>{});
    else if (k == 8) f(std::integral_constant<std::size_t, 8>{});
    else f(std::integral_constant<std::size_t, 0>{});
}

/// The dot product DQS's hemisphere test uses, in one fixed order (every loop makes the same choices).
inline float dot4(const float* a, const float* b) { return (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]); }

/// w, negated when `negative` (the sign bit flipped: exact).
inline float with_sign(float w, bool negative) {
    return std::bit_cast<float>(std::bit_cast<std::uint32_t>(w) ^ (static_cast<std::uint32_t>(negative) << 31));
}

#if ZAHIR_HAS_SIMD
static_assert(sizeof(Vec3) == 12, "the block loops write Vec3 arrays as packed floats");

/// Pointers to the first vertex of a block in every input array.
struct BlockInput {
    const float *px, *py, *pz, *nx, *ny, *nz;
    const std::uint16_t* joints;
    const float* weights;
};

/// Runs blocks(input, count, pos, nrm) on the whole blocks of W vertices of [begin, end) and, for a partial
/// block, on a padded copy (count 1; the missing lanes repeat the block's last vertex and are not written back).
/// Every vertex thus goes through the same lane arithmetic whatever the range's bounds, so results do not depend on
/// the thread split or on the kind of store.
///
/// With `stream`, groups of 16 vertices (192 B of positions and of normals: three whole cache lines each) are
/// computed into an L1 buffer and copied out with streaming stores, line by line, from the first vertex at which
/// both outputs are 64-byte aligned (a Vec3 is 12 B: one of any 16 consecutive vertices is, when the two arrays
/// agree modulo 64 B; otherwise plain stores). Writing each line whole and at once is meant to keep the
/// write-combining buffers from flushing partial lines (which would cost a read at the memory controller); the
/// vertices before and after the groups take plain stores, and a fence ends the streaming.
template <std::size_t W, class Blocks>
void run_blocks(const SkinningArrays& in, std::size_t begin, std::size_t end, Vec3* pos, Vec3* nrm, bool stream,
                Blocks&& blocks) {
    const std::size_t K = in.influences;
    const auto at = [&](std::size_t v) {
        return BlockInput{in.px.data() + v, in.py.data() + v, in.pz.data() + v, in.nx.data() + v, in.ny.data() + v,
                          in.nz.data() + v, in.joints.data() + v * K, in.weights.data() + v * K};
    };
    const auto plain = [&](std::size_t b, std::size_t e) {
        const std::size_t count = (e - b) / W;
        if (count > 0) blocks(at(b), count, reinterpret_cast<float*>(pos + b), reinterpret_cast<float*>(nrm + b));
        b += count * W;
        if (b == e) return;
        const std::size_t rest = e - b;
        float c[6][W], op[3 * W], on[3 * W];
        std::vector<std::uint16_t> J(W * K);
        std::vector<float> Wt(W * K);
        for (std::size_t l = 0; l < W; ++l) {
            const std::size_t s = b + std::min(l, rest - 1);
            c[0][l] = in.px[s], c[1][l] = in.py[s], c[2][l] = in.pz[s];
            c[3][l] = in.nx[s], c[4][l] = in.ny[s], c[5][l] = in.nz[s];
            for (std::size_t k = 0; k < K; ++k) J[l * K + k] = in.joints[s * K + k], Wt[l * K + k] = in.weights[s * K + k];
        }
        blocks(BlockInput{c[0], c[1], c[2], c[3], c[4], c[5], J.data(), Wt.data()}, std::size_t{1}, op, on);
        std::memcpy(reinterpret_cast<float*>(pos + b), op, 3 * rest * sizeof(float));
        std::memcpy(reinterpret_cast<float*>(nrm + b), on, 3 * rest * sizeof(float));
    };
    constexpr std::size_t G = 16;  // vertices per group: 3 cache lines of each output
    static_assert(G % W == 0);
    std::size_t head = G;
    if (stream) {
        const auto misaligned = [](const Vec3* p, std::size_t i) {
            return (reinterpret_cast<std::uintptr_t>(p) + sizeof(Vec3) * i) % 64 != 0;
        };
        head = 0;
        while (head < G && (misaligned(pos, begin + head) || misaligned(nrm, begin + head))) ++head;
    }
    if (head == G || head + G > end - begin) return plain(begin, end);
    plain(begin, begin + head);
    std::size_t v = begin + head;
    alignas(64) float bp[3 * G], bn[3 * G];
    for (; v + G <= end; v += G) {
        blocks(at(v), G / W, bp, bn);
        float* dp = reinterpret_cast<float*>(pos + v);
        float* dn = reinterpret_cast<float*>(nrm + v);
        for (std::size_t i = 0; i < 3 * G; i += 4) simd::stream(dp + i, simd::load(bp + i));
        for (std::size_t i = 0; i < 3 * G; i += 4) simd::stream(dn + i, simd::load(bn + i));
    }
    simd::stream_fence();
    plain(v, end);
}

/// unit_or_placeholder on four vectors (x, y, z over lanes), stored as 12 floats.
inline void store_unit_or_placeholder4(float* out, simd::F4 x, simd::F4 y, simd::F4 z) {
    const simd::F4 len2 = x * x + y * y + z * z;
    const simd::I4 ok = (len2 > 0.0f) & (len2 < std::numeric_limits<float>::infinity());
    const simd::F4 inv = simd::splat(1.0f) / simd::sqrt(len2);
    simd::store_xyz4(out, simd::select(ok, x * inv, simd::F4{}), simd::select(ok, y * inv, simd::F4{}),
                           simd::select(ok, z * inv, simd::splat(1.0f)));
}

#if ZAHIR_HAS_AVX2_PATH
/// The same on eight vectors, stored as 24 floats.
ZAHIR_TARGET_AVX2_FMA inline void store_unit_or_placeholder8(float* out, simd::F8 x, simd::F8 y, simd::F8 z) {
    using simd::F8;
    const F8 len2 = simd::fma(x, x, simd::fma(y, y, z * z));
    const simd::I8 ok = (len2 > 0.0f) & (len2 < std::numeric_limits<float>::infinity());
    const F8 inv = simd::splat8(1.0f) / simd::sqrt(len2);
    simd::store_xyz8(out, simd::select(ok, x * inv, F8{}), simd::select(ok, y * inv, F8{}),
                           simd::select(ok, z * inv, simd::splat8(1.0f)));
}
ZAHIR_TARGET_AVX2_FMA inline simd::I8 sign_bit8() { return simd::I8{} + static_cast<int>(0x80000000u); }
#endif
#endif  // ZAHIR_HAS_SIMD

}  // namespace detail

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
            if (isa == SkinIsa::avx2_fma) {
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
            skin4<KC>(K, D, in.px + o, in.py + o, in.pz + o, in.nx + o, in.ny + o, in.nz + o,
                              in.joints + o * K, in.weights + o * K, pos + 3 * o, nrm + 3 * o);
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
            detail::store_unit_or_placeholder8(
                nrm + 3 * o, simd::flip_sign(simd::fma(k0x, ux, simd::fma(k1x, uy, k2x * uz)), flip),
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
            simd::store_xyz16(pos + 3 * o, _mm512_fmadd_ps(a00, x, _mm512_fmadd_ps(a01, y, _mm512_fmadd_ps(a02, z, t0))),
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
            const __m512 ux = _mm512_loadu_ps(in.nx + o), uy = _mm512_loadu_ps(in.ny + o), uz = _mm512_loadu_ps(in.nz + o);
            const __m512 mx = _mm512_fmadd_ps(k0x, ux, _mm512_fmadd_ps(k1x, uy, _mm512_mul_ps(k2x, uz)));
            const __m512 my = _mm512_fmadd_ps(k0y, ux, _mm512_fmadd_ps(k1y, uy, _mm512_mul_ps(k2y, uz)));
            const __m512 mz = _mm512_fmadd_ps(k0z, ux, _mm512_fmadd_ps(k1z, uy, _mm512_mul_ps(k2z, uz)));
            // unit_or_placeholder: (s m) / |m| = s (m / |m|) exactly, so the sign s goes on 1 / |m| (one op,
            // not three); lanes with |m|^2 zero or not finite get (0, 0, 1).
            const __m512 len2 = _mm512_fmadd_ps(mx, mx, _mm512_fmadd_ps(my, my, _mm512_mul_ps(mz, mz)));
            const __mmask16 ok = _mm512_mask_cmp_ps_mask(_mm512_cmp_ps_mask(len2, zero, _CMP_GT_OQ), len2, inf, _CMP_LT_OQ);
            __m512 inv = _mm512_div_ps(one, simd::sqrt16(len2));
            inv = _mm512_mask_xor_ps(inv, _mm512_cmp_ps_mask(det, zero, _CMP_LT_OQ), inv, sign);
            simd::store_xyz16(nrm + 3 * o, _mm512_maskz_mul_ps(ok, mx, inv), _mm512_maskz_mul_ps(ok, my, inv),
                              _mm512_mask_mul_ps(one, ok, mz, inv));
        }
    }
#endif
#endif
};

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
        [[maybe_unused]] const bool wide = runnable_isa(path.isa) != SkinIsa::baseline;  // avx512: the AVX2 loop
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
    static void skin_range(const SkinningArrays& in, const JointData* __restrict D, std::size_t begin,
                           std::size_t end, Vec3* __restrict pos, Vec3* __restrict nrm) {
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
                        if (k == 0) s0 = ws * simd::load(d.s), s1 = ws * simd::load(d.s + 4), s2 = ws * simd::load(d.s + 8);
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
            F8 q[8];      // per vertex [b0 | be], then (after the transpose) bw bx by bz ew ex ey ez
            F8 sa[8];     // rows 0-1 of the blended S (non-rigid only)
            F4 sb[8];     // row 2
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
                    else b = fma(_mm256_set1_ps(detail::with_sign(w, opposite_of<Table>(D, H, J[l * K], j))),
                                 simd::load8(d.q0), b);
                    if constexpr (!Rigid) {
                        if (k == 0) s01 = _mm256_set1_ps(w) * simd::load8(d.s), s2 = simd::low(_mm256_set1_ps(w)) * simd::load(d.s + 8);
                        else s01 = fma(_mm256_set1_ps(w), simd::load8(d.s), s01), s2 = fma(simd::low(_mm256_set1_ps(w)), simd::load(d.s + 8), s2);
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

static_assert(SkinningMethod<LinearBlend>);
static_assert(SkinningMethod<DualQuaternion>);

/// Deforms every vertex of `in` with the per-joint data of method M, on `threads` threads (0: all), writing
/// positions and normals. Vertices are split into contiguous ranges, so the result does not depend on threads.
/// Each range runs M::skin, i.e. for LinearBlend and DualQuaternion default_skin_path(): the result depends on
/// whether the CPU has AVX2 + FMA (rounding only; see the tests' tolerances; the AVX-512 LBS loop gives bitwise
/// the AVX2 one's results), not on threads.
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

/// The same on a chosen path (for methods whose skin() takes one, as LinearBlend and DualQuaternion do).
template <SkinningMethod M>
    requires requires(const SkinningArrays& in, std::span<const typename M::JointData> d, Vec3* p, SkinPath path) {
        M::skin(in, d, std::size_t{0}, std::size_t{0}, p, p, path);
    }
void skin_vertices(const SkinningArrays& in, std::span<const typename M::JointData> joints, std::span<Vec3> positions,
                   std::span<Vec3> normals, unsigned threads, SkinPath path) {
    const std::size_t n = in.num_vertices();
    if (positions.size() != n || normals.size() != n)
        throw std::invalid_argument("skin_vertices: output size differs from the vertex count");
    parallel_for(
        n, threads,
        [&](std::size_t b, std::size_t e) { M::skin(in, joints, b, e, positions.data(), normals.data(), path); },
        2 * 16384);
}

}  // namespace zahir
