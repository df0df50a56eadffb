#pragma once
// What the skinning loops share: the block driver (whole blocks of W vertices, a padded copy for the last),
// the influence-count dispatch and the normalisation with its placeholder.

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

#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/skinning/arrays.hpp"

namespace zahir {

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
        return BlockInput{in.px.data() + v, in.py.data() + v, in.pz.data() + v,         in.nx.data() + v,
                          in.ny.data() + v, in.nz.data() + v, in.joints.data() + v * K, in.weights.data() + v * K};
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
            for (std::size_t k = 0; k < K; ++k)
                J[l * K + k] = in.joints[s * K + k], Wt[l * K + k] = in.weights[s * K + k];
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

}  // namespace zahir
