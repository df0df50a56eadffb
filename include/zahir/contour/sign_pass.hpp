#pragma once
// The frame extractor's per-vertex sign pass: for one eye, the signs of n.v and of kr sin^2 theta at every
// vertex as one byte (contour/extractor.hpp's sign_bits), from position, normal, d1, k1 and k2 alone.

#include <cstdint>
#include <cstring>
#include <span>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir {

/// Bits of the per-vertex sign byte the face scan reads (one byte per vertex for every family of a frame).
namespace sign_bits {
inline constexpr std::uint8_t ndotv_nonnegative = 1;    // n.v >= 0: the silhouettes' value
inline constexpr std::uint8_t front = 2;                // n.v > 0: a face with no such corner is culled
inline constexpr std::uint8_t kr_sin2_nonnegative = 4;  // kr sin^2 theta >= 0: the suggestive lines' value
inline constexpr std::uint8_t value = 1;                // the generic path's bit: the family's value >= 0
}  // namespace sign_bits

/// What the sign pass reads. Without curvature only the n.v bits are made, from contour/view.hpp's n.v;
/// with it, n.v and kr are those of surface/curvature.hpp's vertex_view_terms (what surface.view_terms(eye)
/// gives), so the bits are those of the generic path's values for the same view terms.
struct SignPassInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    const PrincipalCurvatures* curvature = nullptr;
    const CurvatureDerivatives* derivatives = nullptr;  // read only at the rare vertices decided exactly
    Vec3 eye{0.0f};
};

namespace detail {

/// The sign byte of vertex i from the exact per-vertex terms (what the generic path's values give).
inline std::uint8_t exact_sign_byte(const SignPassInput& in, std::size_t i) {
    VertexViewTerms t;
    if (in.curvature) t = vertex_view_terms(i, in.positions, in.normals, *in.curvature, *in.derivatives, in.eye);
    else t.ndotv = vertex_ndotv(in.positions[i], in.normals[i], in.eye);
    std::uint8_t b = 0;
    if (t.ndotv >= 0.0f) b |= sign_bits::ndotv_nonnegative;
    if (t.ndotv > 0.0f) b |= sign_bits::front;
    if (in.curvature && kr_sin2(t) >= 0.0f) b |= sign_bits::kr_sin2_nonnegative;
    return b;
}

// With d = eye - p (not normalised), N = n.d, A = d1.d and L = d.d, the signs need no division or root:
//   sign n.v = sign N, and sign kr sin^2 theta = sign (kr |d|^2 sin^2 theta) = sign ((k1 - k2) A^2 + k2 (L - N^2)),
// since kr sin^2 theta |d|^2 = k1 A^2 + k2 B^2 (B = d2.d) and A^2 + B^2 = L - N^2 for the orthonormal frame
// (d1, d2, n). These agree in sign with the generic path's rounded values except within rounding of zero: a
// vertex whose N or kr term is within a relative 1e-4 of zero (thousands of times the float rounding of either
// computation, about 1e-7 relative), whose sin^2 theta is under 1e-4 (where the generic path's kr falls back
// to the mean curvature and 1 - (n.v)^2 is ill-conditioned), or whose inputs are not finite, is decided by
// exact_sign_byte instead: a few vertices per frame.
#if ZAHIR_HAS_AVX2_PATH
/// Eight xyz triples from p (24 floats) as three 8-float vectors.
ZAHIR_TARGET_AVX2_FMA inline void load_xyz8(const float* p, simd::F8& x, simd::F8& y, simd::F8& z) {
    simd::F4 x0, y0, z0, x1, y1, z1;
    simd::load_xyz4(p, x0, y0, z0);
    simd::load_xyz4(p + 12, x1, y1, z1);
    x = simd::concat(x0, x1), y = simd::concat(y0, y1), z = simd::concat(z0, z1);
}

/// sign_block's vector loop 8 vertices at a time with AVX2 + FMA (the 4-wide loop is bound by its instruction
/// count, not by memory): the same expressions, so the same signs outside the near-zero band (FMA moves the
/// rounding by an ulp or so, far inside the band's relative 1e-4). Returns where it stopped.
template <bool Kr>
ZAHIR_TARGET_AVX2_FMA std::size_t sign_block8(const SignPassInput& in, std::uint8_t* bits, std::size_t begin,
                                              std::size_t end) {
    using simd::F8;
    using simd::I8;
    typedef std::uint8_t Bytes8 __attribute__((vector_size(8)));
    const float* p = &in.positions[0].x;
    const float* n = &in.normals[0].x;
    const float* d1 = Kr ? &in.curvature->d1[0].x : nullptr;
    const float* k1 = Kr ? in.curvature->k1.data() : nullptr;
    const float* k2 = Kr ? in.curvature->k2.data() : nullptr;
    const F8 ex = simd::splat8(in.eye.x), ey = simd::splat8(in.eye.y), ez = simd::splat8(in.eye.z);
    const F8 zero{};
    const I8 bit_ge = I8{} + sign_bits::ndotv_nonnegative, bit_gt = I8{} + sign_bits::front;
    const I8 bit_kr = I8{} + sign_bits::kr_sin2_nonnegative;
    std::size_t i = begin;
    for (; i + 8 <= end; i += 8) {
        F8 px, py, pz, nx, ny, nz;
        load_xyz8(p + 3 * i, px, py, pz);
        load_xyz8(n + 3 * i, nx, ny, nz);
        const F8 dx = ex - px, dy = ey - py, dz = ez - pz;
        const F8 nd = nx * dx + ny * dy + nz * dz;
        const F8 len2 = dx * dx + dy * dy + dz * dz;
        I8 b = ((nd >= zero) & bit_ge) | ((nd > zero) & bit_gt);
        I8 ok = nd * nd > simd::splat8(1e-8f) * len2;
        if constexpr (Kr) {
            F8 ax, ay, az;
            load_xyz8(d1 + 3 * i, ax, ay, az);
            const F8 a = ax * dx + ay * dy + az * dz;
            const F8 c1 = simd::load8(k1 + i), c2 = simd::load8(k2 + i);
            const F8 tangential = len2 - nd * nd;
            const F8 q = (c1 - c2) * a * a + c2 * tangential;
            const I8 abs_mask = I8{} + 0x7fffffff;
            const F8 abs_q = __builtin_bit_cast(F8, __builtin_bit_cast(I8, q) & abs_mask);
            const F8 abs_k = __builtin_bit_cast(F8, __builtin_bit_cast(I8, c1) & abs_mask) +
                             __builtin_bit_cast(F8, __builtin_bit_cast(I8, c2) & abs_mask);
            b |= (q >= zero) & bit_kr;
            ok &= (abs_q > simd::splat8(1e-4f) * abs_k * len2) & (tangential > simd::splat8(1e-4f) * len2);
        }
        const Bytes8 bytes = __builtin_convertvector(b, Bytes8);
        std::memcpy(bits + i, &bytes, 8);
        if (_mm256_movemask_ps(__builtin_bit_cast(__m256, ok)) != 0xff) [[unlikely]] {
            for (std::size_t k = 0; k < 8; ++k)
                if (!ok[k]) bits[i + k] = exact_sign_byte(in, i + k);
        }
    }
    return i;
}
#endif

/// The sign bytes of vertices [begin, end): the 8-wide AVX2 loop where the CPU has it and `wide` allows it, then
/// the 4-wide loop, then the exact terms for the last few.
template <bool Kr>
void sign_block(const SignPassInput& in, std::uint8_t* bits, std::size_t begin, std::size_t end, bool wide = true) {
    std::size_t i = begin;
#if ZAHIR_HAS_AVX2_PATH
    if (wide && simd::cpu_has_avx2_fma()) i = sign_block8<Kr>(in, bits, begin, end);
#else
    (void)wide;
#endif
#if ZAHIR_HAS_SIMD
    using simd::F4;
    using simd::I4;
    static_assert(sizeof(Vec3) == 3 * sizeof(float));
    const float* p = &in.positions[0].x;
    const float* n = &in.normals[0].x;
    const float* d1 = Kr ? &in.curvature->d1[0].x : nullptr;
    const float* k1 = Kr ? in.curvature->k1.data() : nullptr;
    const float* k2 = Kr ? in.curvature->k2.data() : nullptr;
    const F4 ex = simd::splat(in.eye.x), ey = simd::splat(in.eye.y), ez = simd::splat(in.eye.z);
    const F4 zero{};
    const I4 bit_ge = I4{} + sign_bits::ndotv_nonnegative, bit_gt = I4{} + sign_bits::front;
    const I4 bit_kr = I4{} + sign_bits::kr_sin2_nonnegative;
    for (; i + 4 <= end; i += 4) {
        F4 px, py, pz, nx, ny, nz;
        simd::load_xyz4(p + 3 * i, px, py, pz);
        simd::load_xyz4(n + 3 * i, nx, ny, nz);
        const F4 dx = ex - px, dy = ey - py, dz = ez - pz;
        const F4 nd = nx * dx + ny * dy + nz * dz;
        const F4 len2 = dx * dx + dy * dy + dz * dz;
        I4 b = ((nd >= zero) & bit_ge) | ((nd > zero) & bit_gt);
        I4 ok = nd * nd > simd::splat(1e-8f) * len2;
        if constexpr (Kr) {
            F4 ax, ay, az;
            simd::load_xyz4(d1 + 3 * i, ax, ay, az);
            const F4 a = ax * dx + ay * dy + az * dz;
            const F4 c1 = simd::load(k1 + i), c2 = simd::load(k2 + i);
            const F4 tangential = len2 - nd * nd;
            const F4 q = (c1 - c2) * a * a + c2 * tangential;
            b |= (q >= zero) & bit_kr;
            ok &= (simd::abs(q) > simd::splat(1e-4f) * (simd::abs(c1) + simd::abs(c2)) * len2) &
                  (tangential > simd::splat(1e-4f) * len2);
        }
        for (int k = 0; k < 4; ++k) bits[i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(b[k]);
        if (simd::any(~ok)) [[unlikely]] {
            for (int k = 0; k < 4; ++k)
                if (!ok[k]) bits[i + static_cast<std::size_t>(k)] = exact_sign_byte(in, i + static_cast<std::size_t>(k));
        }
    }
#endif
    for (; i < end; ++i) bits[i] = exact_sign_byte(in, i);
}

}  // namespace detail

/// The sign byte of every vertex into `bits` (size of positions), split over `threads` (0: default_threads()).
inline void sign_pass(const SignPassInput& in, std::span<std::uint8_t> bits, unsigned threads = 0) {
    parallel_for(in.positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        if (in.curvature) detail::sign_block<true>(in, bits.data(), begin, end);
        else detail::sign_block<false>(in, bits.data(), begin, end);
    }, 32768);
}

}  // namespace zahir
