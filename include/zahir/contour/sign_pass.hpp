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
#include "zahir/surface/compact_geometry.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir {

/// Bits of the per-vertex sign byte the face scan reads (one byte per vertex for every family of a frame).
namespace sign_bits {
inline constexpr std::uint8_t ndotv_nonnegative = 1;    // n.v >= 0: the silhouettes' value
inline constexpr std::uint8_t front = 2;                // n.v > 0: a face with no such corner is culled
inline constexpr std::uint8_t kr_sin2_nonnegative = 4;  // kr sin^2 theta >= 0: the suggestive lines' value
inline constexpr std::uint8_t value = 1;                // the generic path's bit: the family's value >= 0
// The frame path's bits for families with SignSource::value (value_at >= 0), one each, from this one up.
inline constexpr std::uint8_t first_value = 8;
inline constexpr unsigned value_bit_count = 5;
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
    /// A compact copy of the same inputs (made from them), read instead of them where the CPU has AVX2 + FMA:
    /// the signs are the same (see sign_block_compact8). nullptr: the float inputs.
    const CompactViewGeometry* compact = nullptr;
};

namespace detail {

/// The sign byte of vertex i from the exact per-vertex terms (what the generic path's values give).
/// Never inlined: the vector loops below call it for the few vertices they cannot decide, and they are compiled
/// for AVX2 + FMA (ZAHIR_TARGET_AVX2_FMA). Inlined there, GCC contracts its products and sums into FMAs at -O2 and
/// above (-ffp-contract=fast, GCC's default), which rounds differently from the same terms compiled anywhere
/// else: a vertex within rounding of zero then gets another sign than the generic path gives it (thousands of
/// vertices in the near-zero test at -O3). One out-of-line copy, compiled with the caller's own flags, gives
/// every caller the same bytes.
[[gnu::noinline]] inline std::uint8_t exact_sign_byte(const SignPassInput& in, std::size_t i) {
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

/// |x| lane by lane.
ZAHIR_TARGET_AVX2_FMA inline simd::F8 abs8(simd::F8 x) {
    return __builtin_bit_cast(simd::F8, __builtin_bit_cast(simd::I8, x) & 0x7fffffff);
}

/// Stores the 8 sign bytes `b` of vertices i..i+7 and replaces those not `ok` by the exact terms' bytes.
ZAHIR_TARGET_AVX2_FMA inline void store_signs8(const SignPassInput& in, std::uint8_t* bits, std::size_t i, simd::I8 b,
                                               simd::I8 ok) {
    typedef std::uint8_t Bytes8 __attribute__((vector_size(8)));
    const Bytes8 bytes = __builtin_convertvector(b, Bytes8);
    std::memcpy(bits + i, &bytes, 8);
    if (_mm256_movemask_ps(__builtin_bit_cast(__m256, ok)) != 0xff) [[unlikely]] {
        for (std::size_t k = 0; k < 8; ++k)
            if (!ok[k]) bits[i + k] = exact_sign_byte(in, i + k);
    }
}

/// sign_block's vector loop 8 vertices at a time with AVX2 + FMA (the 4-wide loop is bound by its instruction
/// count, not by memory): the same expressions, so the same signs outside the near-zero band (FMA moves the
/// rounding by an ulp or so, far inside the band's relative 1e-4). Returns where it stopped.
template <bool Kr>
ZAHIR_TARGET_AVX2_FMA std::size_t sign_block8(const SignPassInput& in, std::uint8_t* bits, std::size_t begin,
                                              std::size_t end) {
    using simd::F8;
    using simd::I8;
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
            b |= (q >= zero) & bit_kr;
            ok &= (abs8(q) > simd::splat8(1e-4f) * (abs8(c1) + abs8(c2)) * len2) &
                  (tangential > simd::splat8(1e-4f) * len2);
        }
        store_signs8(in, bits, i, b, ok);
    }
    return i;
}
#endif

// The compact copy's loop. In grid units (a position step; d = E - q with E the eye on the grid and q the stored
// position), with N = n.d and A = d1.d from the stored unit vectors (/ 32767) and L = d.d, it takes the signs
// of N and of q = (k1 - k2) A^2 + k2 (L - N^2) as sign_block8 does, and decides a vertex only where the signs
// cannot differ from those of the float inputs' exact values. The stored values differ from the floats by at
// most half a step per coordinate and 0.5 / 32767 per unit-vector component (2.7e-5 in length); with D = |d|
// and this loop's own float rounding (~1e-7 relative) added, the computed N~, A~, L~ are within
//   e = 2.8e-5 D + 0.9 of N and A, and within 1.8 D + 0.8 (+ 1e-6 L) of L, so
//   |N~^2 - N^2| <= 2 |N~| e + 3 e^2 (A the same), and |q~ - q| <= |k1 - k2| |A~^2 - A^2| + |k2| |T~ - T|
// with T = L - N^2. A vertex is decided here only where |N~| > e + 1e-5 D, |q~| exceeds its bound by
// 1e-5 (|k1| + |k2|) L and T~ exceeds its bound by 1e-4 L: then the exact N and q are at least 1e-5 of their
// scale away from zero (ten times the rounding of the generic path's n.v and kr sin^2 theta, which then have
// the same signs) and sin^2 theta > 1e-4 (where sign_block8 also decides). Everything else (about as many
// vertices as sign_block8's band, more when the eye is within a few hundred steps of the surface; every vertex
// stored with a zero normal) is decided by exact_sign_byte from the floats.
#if ZAHIR_HAS_AVX2_PATH
ZAHIR_TARGET_AVX2_FMA inline simd::F8 load_fixed8(const std::int16_t* p) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    return __builtin_bit_cast(simd::F8, _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(v)));
}

/// The eye in in.compact's grid units (what the compact loops subtract the stored positions from).
inline Vec3 eye_on_grid(const SignPassInput& in) {
    const CompactViewGeometry& g = *in.compact;
    const double inv_step = 1.0 / static_cast<double>(g.step);
    Vec3 e;
    for (int c = 0; c < 3; ++c)
        e[c] = static_cast<float>((static_cast<double>(in.eye[c]) - static_cast<double>(g.origin[c])) * inv_step);
    return e;
}

typedef float F16 __attribute__((vector_size(64)));
typedef int I16 __attribute__((vector_size(64)));
ZAHIR_TARGET_AVX512 inline F16 load_fixed16(const std::int16_t* p) {
    const __m256i v = _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
    // The masked forms with every lane set: GCC 12's unmasked ones start from an undefined vector, which
    // -Wmaybe-uninitialized reports (as in the face scan's gathers).
    constexpr auto all = static_cast<__mmask16>(0xffff);
    return __builtin_bit_cast(F16, _mm512_maskz_cvtepi32_ps(all, _mm512_maskz_cvtepi16_epi32(all, v)));
}
ZAHIR_TARGET_AVX512 inline F16 splat16(float x) { return F16{} + x; }
ZAHIR_TARGET_AVX512 inline F16 abs16(F16 x) { return __builtin_bit_cast(F16, __builtin_bit_cast(I16, x) & 0x7fffffff); }

/// sign_block_compact8's loop 16 vertices (one block) at a time with AVX-512: the same expressions, so the same
/// bytes, in half the instructions. Returns where it stopped.
template <bool Kr>
ZAHIR_TARGET_AVX512 std::size_t sign_block_compact16(const SignPassInput& in, std::uint8_t* bits, std::size_t begin,
                                                     std::size_t end) {
    typedef std::uint8_t Bytes16 __attribute__((vector_size(16)));
    using G = CompactViewGeometry;
    const G& g = *in.compact;
    const Vec3 eye = eye_on_grid(in);
    const F16 ex = splat16(eye.x), ey = splat16(eye.y), ez = splat16(eye.z);
    const F16 inv_unit = splat16(1.0f / G::unit), zero{};
    const I16 bit_n = I16{} + (sign_bits::ndotv_nonnegative | sign_bits::front);
    const I16 bit_kr = I16{} + sign_bits::kr_sin2_nonnegative;
    std::size_t i = begin;
    for (; i + 16 <= end; i += 16) {
        const G::GeometryBlock& b = g.geometry[i / G::block];
        const F16 dx = ex - load_fixed16(b.px), dy = ey - load_fixed16(b.py), dz = ez - load_fixed16(b.pz);
        const F16 nd = (load_fixed16(b.nx) * dx + load_fixed16(b.ny) * dy + load_fixed16(b.nz) * dz) * inv_unit;
        const F16 len2 = dx * dx + dy * dy + dz * dz;
        const F16 dist = __builtin_bit_cast(F16, simd::sqrt16(__builtin_bit_cast(__m512, len2)));
        const F16 e = splat16(2.8e-5f) * dist + splat16(0.9f);
        const F16 abs_nd = abs16(nd);
        I16 out = (nd > zero) & bit_n;
        I16 ok = abs_nd > e + splat16(1e-5f) * dist;
        if constexpr (Kr) {
            const G::CurvatureBlock& c = g.curvature[i / G::block];
            const F16 a = (load_fixed16(c.ax) * dx + load_fixed16(c.ay) * dy + load_fixed16(c.az) * dz) * inv_unit;
            F16 c1, c2;
            std::memcpy(&c1, c.k1, sizeof c1);
            std::memcpy(&c2, c.k2, sizeof c2);
            const F16 tangential = len2 - nd * nd;
            const F16 q = (c1 - c2) * a * a + c2 * tangential;
            const F16 e3 = splat16(3.0f) * e * e;
            const F16 err_n2 = splat16(2.0f) * abs_nd * e + e3, err_a2 = splat16(2.0f) * abs16(a) * e + e3;
            const F16 err_t = err_n2 + splat16(1.8f) * dist + splat16(0.8f);
            const F16 err_q =
                abs16(c1 - c2) * err_a2 + abs16(c2) * err_t + splat16(1e-5f) * (abs16(c1) + abs16(c2)) * len2;
            out |= (q >= zero) & bit_kr;
            ok &= (abs16(q) > err_q) & (tangential > splat16(1e-4f) * len2 + err_t);
        }
        const Bytes16 bytes = __builtin_convertvector(out, Bytes16);
        std::memcpy(bits + i, &bytes, 16);
        if (_mm512_movepi32_mask(__builtin_bit_cast(__m512i, ok)) != 0xffff) [[unlikely]] {
            for (std::size_t k = 0; k < 16; ++k)
                if (!ok[k]) bits[i + k] = exact_sign_byte(in, i + k);
        }
    }
    return i;
}

/// sign_block8 on in.compact, 8 vertices at a time from `begin` (a multiple of 8). Returns where it stopped.
template <bool Kr>
ZAHIR_TARGET_AVX2_FMA std::size_t sign_block_compact8(const SignPassInput& in, std::uint8_t* bits, std::size_t begin,
                                                      std::size_t end) {
    using simd::F8;
    using simd::I8;
    using G = CompactViewGeometry;
    const G& g = *in.compact;
    const Vec3 eye = eye_on_grid(in);
    const F8 ex = simd::splat8(eye.x), ey = simd::splat8(eye.y), ez = simd::splat8(eye.z);
    const F8 inv_unit = simd::splat8(1.0f / G::unit), zero{};
    const I8 bit_n = I8{} + (sign_bits::ndotv_nonnegative | sign_bits::front);
    const I8 bit_kr = I8{} + sign_bits::kr_sin2_nonnegative;
    std::size_t i = begin;
    for (; i + 8 <= end; i += 8) {
        const G::GeometryBlock& b = g.geometry[i / G::block];
        const std::size_t h = i % G::block;
        const F8 dx = ex - load_fixed8(b.px + h), dy = ey - load_fixed8(b.py + h), dz = ez - load_fixed8(b.pz + h);
        const F8 nd = (load_fixed8(b.nx + h) * dx + load_fixed8(b.ny + h) * dy + load_fixed8(b.nz + h) * dz) * inv_unit;
        const F8 len2 = dx * dx + dy * dy + dz * dz;
        const F8 dist = __builtin_bit_cast(F8, _mm256_sqrt_ps(__builtin_bit_cast(__m256, len2)));
        const F8 e = simd::splat8(2.8e-5f) * dist + simd::splat8(0.9f);
        const F8 abs_nd = abs8(nd);
        I8 out = (nd > zero) & bit_n;
        I8 ok = abs_nd > e + simd::splat8(1e-5f) * dist;
        if constexpr (Kr) {
            const G::CurvatureBlock& c = g.curvature[i / G::block];
            const F8 a =
                (load_fixed8(c.ax + h) * dx + load_fixed8(c.ay + h) * dy + load_fixed8(c.az + h) * dz) * inv_unit;
            const F8 c1 = simd::load8(c.k1 + h), c2 = simd::load8(c.k2 + h);
            const F8 tangential = len2 - nd * nd;
            const F8 q = (c1 - c2) * a * a + c2 * tangential;
            const F8 e3 = simd::splat8(3.0f) * e * e;
            const F8 err_n2 = simd::splat8(2.0f) * abs_nd * e + e3, err_a2 = simd::splat8(2.0f) * abs8(a) * e + e3;
            const F8 err_t = err_n2 + simd::splat8(1.8f) * dist + simd::splat8(0.8f);
            const F8 err_q =
                abs8(c1 - c2) * err_a2 + abs8(c2) * err_t + simd::splat8(1e-5f) * (abs8(c1) + abs8(c2)) * len2;
            out |= (q >= zero) & bit_kr;
            ok &= (abs8(q) > err_q) & (tangential > simd::splat8(1e-4f) * len2 + err_t);
        }
        store_signs8(in, bits, i, out, ok);
    }
    return i;
}
#endif

/// Whether the compact loops may read in.compact for this eye: it is there, with curvature when `kr`, and the
/// float path's own arithmetic neither overflows nor underflows at any vertex (the compact loops' bounds compare
/// with exact values, which the float terms are then within rounding of): every |eye - p| under 1e18 and a grid
/// step of at least 1e-15 (closer than a step to a vertex, the compact loops defer to the floats anyway).
inline bool compact_applies(const SignPassInput& in, bool kr) {
    const CompactViewGeometry* g = in.compact;
    if (!g || g->vertices != in.positions.size() || (kr && !g->has_curvature())) return false;
    const double reach =
        static_cast<double>(glm::length(in.eye - g->origin)) + 32767.0 * 1.8 * static_cast<double>(g->step);
    return g->step >= 1e-15f && reach < 1e18;
}

/// The sign bytes of vertices [begin, end): where the CPU has AVX2 + FMA and `wide` allows it, the compact loops
/// (16-wide where it has AVX-512, then 8-wide) when compact_applies, else the 8-wide float loop; then the
/// 4-wide loop, then the exact terms for the last few.
template <bool Kr>
void sign_block(const SignPassInput& in, std::uint8_t* bits, std::size_t begin, std::size_t end, bool wide = true) {
    using G = CompactViewGeometry;
    std::size_t i = begin;
#if ZAHIR_HAS_AVX2_PATH
    if (wide && simd::cpu_has_avx2_fma()) {
        if (compact_applies(in, Kr)) {
            for (; i < end && i % G::block != 0; ++i) bits[i] = exact_sign_byte(in, i);
            if (simd::cpu_has_avx512()) i = sign_block_compact16<Kr>(in, bits, i, end);
            i = sign_block_compact8<Kr>(in, bits, i, end);
        } else {
            i = sign_block8<Kr>(in, bits, begin, end);
        }
    }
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
                if (!ok[k])
                    bits[i + static_cast<std::size_t>(k)] = exact_sign_byte(in, i + static_cast<std::size_t>(k));
        }
    }
#endif
    for (; i < end; ++i) bits[i] = exact_sign_byte(in, i);
}

}  // namespace detail

/// The sign byte of every vertex into `bits` (size of positions), split over `threads` (0: default_threads()).
inline void sign_pass(const SignPassInput& in, std::span<std::uint8_t> bits, unsigned threads = 0) {
    parallel_for(
        in.positions.size(), threads,
        [&](std::size_t begin, std::size_t end) {
            if (in.curvature) detail::sign_block<true>(in, bits.data(), begin, end);
            else detail::sign_block<false>(in, bits.data(), begin, end);
        },
        32768);
}

}  // namespace zahir
