#pragma once
// Four-float vectors for hot loops, through GCC/Clang vector extensions: portable (SSE on x86-64, NEON on
// ARM, wider registers split as the target allows), no intrinsics, and every operation is the IEEE one
// lane by lane, so a vector loop gives bitwise what the same scalar expressions give (no FMA is formed
// unless the compiler is allowed to contract, which it then does in both). ZAHIR_HAS_SIMD is 0 where the
// extensions are missing; callers then keep a scalar loop.

#include <bit>
#include <cstring>

#include "zahir/core/types.hpp"

// __builtin_shufflevector needs GCC 12 (Clang has long had it).
#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
#define ZAHIR_HAS_SIMD 1
#else
#define ZAHIR_HAS_SIMD 0
#endif

#if ZAHIR_HAS_SIMD
namespace zahir::simd {

using F4 = float __attribute__((vector_size(16)));
using I4 = int __attribute__((vector_size(16)));

/// Unaligned load and store of four floats.
inline F4 load(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 splat(float x) { return F4{x, x, x, x}; }
/// The float sign bit in every lane, and a lane-wise negation where `mask` has it set.
inline I4 sign_bit() { return I4{} + static_cast<int>(0x80000000u); }
inline F4 flip_sign(F4 x, I4 mask) { return std::bit_cast<F4>(std::bit_cast<I4>(x) ^ mask); }

/// Lane-wise a where mask is set (all ones), b where it is clear (mask from a vector comparison).
inline F4 select(I4 mask, F4 a, F4 b) {
    return std::bit_cast<F4>((mask & std::bit_cast<I4>(a)) | (~mask & std::bit_cast<I4>(b)));
}

/// Lane-wise square root, correctly rounded as std::sqrt (one packed instruction on SSE; elsewhere per lane).
inline F4 sqrt(F4 x) {
#if defined(__SSE__) && !defined(__clang__)
    return __builtin_ia32_sqrtps(x);
#else
    return F4{__builtin_sqrtf(x[0]), __builtin_sqrtf(x[1]), __builtin_sqrtf(x[2]), __builtin_sqrtf(x[3])};
#endif
}

/// In-place transpose of the 4 x 4 matrix whose rows are r0..r3.
inline void transpose(F4& r0, F4& r1, F4& r2, F4& r3) {
    const F4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 1, 5), t1 = __builtin_shufflevector(r0, r1, 2, 6, 3, 7);
    const F4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 1, 5), t3 = __builtin_shufflevector(r2, r3, 2, 6, 3, 7);
    r0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), r1 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    r2 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5), r3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// Gathers a Vec3 attribute at four indices into coordinate vectors (x, y, z over the lanes).
inline void gather3(const Vec3* a, const Index* id, F4& x, F4& y, F4& z) {
    x = F4{a[id[0]].x, a[id[1]].x, a[id[2]].x, a[id[3]].x};
    y = F4{a[id[0]].y, a[id[1]].y, a[id[2]].y, a[id[3]].y};
    z = F4{a[id[0]].z, a[id[1]].z, a[id[2]].z, a[id[3]].z};
}

/// Writes four points given as coordinate vectors (x, y, z over four lanes) to 12 consecutive floats
/// (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3): three stores, six shuffles.
inline void store_xyz4(float* p, F4 x, F4 y, F4 z) {
    const F4 lo = __builtin_shufflevector(x, y, 0, 4, 1, 5);    // x0 y0 x1 y1
    const F4 hi = __builtin_shufflevector(x, y, 2, 6, 3, 7);    // x2 y2 x3 y3
    const F4 yz1 = __builtin_shufflevector(lo, z, 3, 5, 3, 5);  // y1 z1 . .
    store(p, __builtin_shufflevector(lo, z, 0, 1, 4, 2));
    store(p + 4, __builtin_shufflevector(yz1, hi, 0, 1, 4, 5));
    store(p + 8, __builtin_shufflevector(z, hi, 2, 6, 7, 3));
}

/// Reads four points stored as 12 consecutive floats (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3) into coordinate
/// vectors: three loads, six shuffles (store_xyz4's inverse).
inline void load_xyz4(const float* p, F4& x, F4& y, F4& z) {
    const F4 a = load(p), b = load(p + 4), c = load(p + 8);
    x = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 0), c, 0, 1, 2, 5);
    y = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 0), c, 0, 1, 2, 6);
    z = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 0, 0), c, 0, 1, 4, 7);
}

/// Lane-wise |x|.
inline F4 abs(F4 x) { return std::bit_cast<F4>(std::bit_cast<I4>(x) & (I4{} + 0x7fffffff)); }

/// Whether any lane of a comparison mask is set.
inline bool any(I4 mask) {
    unsigned long long h[2];
    std::memcpy(h, &mask, sizeof h);
    return (h[0] | h[1]) != 0;
}

}  // namespace zahir::simd
#endif

// ---- Streaming stores and the 8-wide AVX2 + FMA path (skinning; issue 8) ----
// Everything above is portable vector extensions for the baseline target. This block adds what the skinning
// loop needs beyond it: non-temporal stores (an output line goes to memory without first being read for
// ownership, so a loop that only writes it moves what it writes, not twice that), and 8-float vectors with FMA
// in functions compiled for AVX2 + FMA alone (`ZAHIR_TARGET_AVX2_FMA`), which a caller runs only when
// cpu_has_avx2_fma() says so. The rest of the program stays at the baseline target (x86-64-v2 in the release
// preset): a function with the attribute works in a header, and choosing it is a plain branch on a flag read once.

#if ZAHIR_HAS_SIMD && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define ZAHIR_HAS_AVX2_PATH 1
#define ZAHIR_TARGET_AVX2_FMA __attribute__((target("avx2,fma")))
#else
#define ZAHIR_HAS_AVX2_PATH 0
#define ZAHIR_TARGET_AVX2_FMA
#endif

#if ZAHIR_HAS_SIMD
namespace zahir::simd {

/// Non-temporal store of four floats to a 16-byte-aligned address; a plain store where SSE is missing.
/// Callers end a run of them with stream_fence() (streaming stores are weakly ordered).
inline void stream(float* p, F4 v) {
#if defined(__SSE__)
    _mm_stream_ps(p, v);
#else
    store(p, v);
#endif
}
inline void stream_fence() {
#if defined(__SSE__)
    _mm_sfence();
#endif
}

#if ZAHIR_HAS_AVX2_PATH
/// Whether this CPU runs AVX2 and FMA instructions (asked once).
inline bool cpu_has_avx2_fma() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    }();
    return yes;
}

using F8 = float __attribute__((vector_size(32)));
using I8 = int __attribute__((vector_size(32)));

ZAHIR_TARGET_AVX2_FMA inline F8 load8(const float* p) {
    F8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
ZAHIR_TARGET_AVX2_FMA inline F8 splat8(float x) { return F8{} + x; }
/// a * b + c with one rounding.
ZAHIR_TARGET_AVX2_FMA inline F8 fma(F8 a, F8 b, F8 c) { return _mm256_fmadd_ps(a, b, c); }
ZAHIR_TARGET_AVX2_FMA inline F4 fma(F4 a, F4 b, F4 c) { return _mm_fmadd_ps(a, b, c); }
/// a * b - c with one rounding.
ZAHIR_TARGET_AVX2_FMA inline F8 fms(F8 a, F8 b, F8 c) { return _mm256_fmsub_ps(a, b, c); }
ZAHIR_TARGET_AVX2_FMA inline F8 sqrt(F8 x) { return _mm256_sqrt_ps(x); }
// __builtin_bit_cast, not std::bit_cast: a library template would be compiled for the baseline target, where
// passing 32-byte vectors changes the ABI.
ZAHIR_TARGET_AVX2_FMA inline F8 select(I8 mask, F8 a, F8 b) {
    return __builtin_bit_cast(F8, (mask & __builtin_bit_cast(I8, a)) | (~mask & __builtin_bit_cast(I8, b)));
}
ZAHIR_TARGET_AVX2_FMA inline F8 flip_sign(F8 x, I8 mask) {
    return __builtin_bit_cast(F8, __builtin_bit_cast(I8, x) ^ mask);
}
ZAHIR_TARGET_AVX2_FMA inline F4 low(F8 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
ZAHIR_TARGET_AVX2_FMA inline F4 high(F8 v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
ZAHIR_TARGET_AVX2_FMA inline F8 concat(F4 a, F4 b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7); }

/// In-place transpose of the 8 x 8 matrix whose rows are r[0..7] (unpack, in-lane shuffle, lane swap: 24
/// shuffles).
ZAHIR_TARGET_AVX2_FMA inline void transpose8(F8 (&r)[8]) {
    F8 t[8], u[8];
    for (int i = 0; i < 4; ++i) {
        t[2 * i] = __builtin_shufflevector(r[2 * i], r[2 * i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[2 * i + 1] = __builtin_shufflevector(r[2 * i], r[2 * i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    for (int h = 0; h < 2; ++h) {  // rows 0-3, then 4-7
        F8* a = t + 4 * h;
        u[4 * h + 0] = __builtin_shufflevector(a[0], a[2], 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * h + 1] = __builtin_shufflevector(a[0], a[2], 2, 3, 10, 11, 6, 7, 14, 15);
        u[4 * h + 2] = __builtin_shufflevector(a[1], a[3], 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * h + 3] = __builtin_shufflevector(a[1], a[3], 2, 3, 10, 11, 6, 7, 14, 15);
    }
    for (int i = 0; i < 4; ++i) {
        r[i] = __builtin_shufflevector(u[i], u[4 + i], 0, 1, 2, 3, 8, 9, 10, 11);
        r[4 + i] = __builtin_shufflevector(u[i], u[4 + i], 4, 5, 6, 7, 12, 13, 14, 15);
    }
}

/// Given c[l] = (row l | row l + 4) of an 8 x 4 matrix, overwrites c[j] with its column j (lane = row).
ZAHIR_TARGET_AVX2_FMA inline void transpose8x4(F8 (&c)[4]) {
    const F8 t0 = __builtin_shufflevector(c[0], c[1], 0, 8, 1, 9, 4, 12, 5, 13);
    const F8 t1 = __builtin_shufflevector(c[0], c[1], 2, 10, 3, 11, 6, 14, 7, 15);
    const F8 t2 = __builtin_shufflevector(c[2], c[3], 0, 8, 1, 9, 4, 12, 5, 13);
    const F8 t3 = __builtin_shufflevector(c[2], c[3], 2, 10, 3, 11, 6, 14, 7, 15);
    c[0] = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
    c[1] = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
    c[2] = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
    c[3] = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
}

/// Eight points as coordinate vectors to 24 consecutive floats, as two store_xyz4.
ZAHIR_TARGET_AVX2_FMA inline void store_xyz8(float* p, F8 x, F8 y, F8 z) {
    store_xyz4(p, low(x), low(y), low(z));
    store_xyz4(p + 12, high(x), high(y), high(z));
}
#endif  // ZAHIR_HAS_AVX2_PATH

}  // namespace zahir::simd
#endif  // ZAHIR_HAS_SIMD

// ---- The 16-wide AVX-512 path (skinning; issue 8) ----
// 16-float vectors in functions compiled for AVX-512 F/DQ/VL/BW with FMA (`ZAHIR_TARGET_AVX512`), run only when
// cpu_has_avx512() says so, like the AVX2 block above. What it buys over AVX2 is fewer instructions (a 3 x 4
// matrix in one register, two-source permutes, mask registers), not wider arithmetic: Zen 4 runs a 512-bit
// operation as two 256-bit halves.

#if ZAHIR_HAS_AVX2_PATH
#define ZAHIR_HAS_AVX512_PATH 1
#define ZAHIR_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")))
#else
#define ZAHIR_HAS_AVX512_PATH 0
#define ZAHIR_TARGET_AVX512
#endif

#if ZAHIR_HAS_AVX512_PATH
namespace zahir::simd {

/// Whether this CPU (and the OS, which must save the 512-bit registers; libgcc's check includes that) runs
/// AVX-512 F/DQ/VL/BW and FMA instructions (asked once).
inline bool cpu_has_avx512() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
               __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    }();
    return yes;
}

/// In place: r[l] holds row l (l < 16) of a 16 x 16 matrix of which only columns 0-11 matter (three 4-float
/// chunks); afterwards r[j] (j < 12) holds column j, lane l = row l (r[12..15] are left undefined). Two 4 x 4
/// transposes, one of 128-bit chunks (vshuff32x4, 7 per four rows) and one of floats within chunks (unpacks,
/// 8 per chunk): 52 permutes instead of the 64 of a whole 16 x 16 transpose.
ZAHIR_TARGET_AVX512 inline void transpose16x12(__m512 (&r)[16]) {
    __m512 s[4][3];  // s[g][c]: chunk i = chunk c of row g + 4 i
    // Shuffles written as __builtin_shufflevector (vshuff32x4 for these): GCC 12's _mm512_shuffle_f32x4 and unpack
    // intrinsics trip -Wmaybe-uninitialized in its own header.
    for (int g = 0; g < 4; ++g) {
        const __m512 a = r[g], b = r[g + 4], c = r[g + 8], e = r[g + 12];
        const __m512 ab01 = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        const __m512 ab2 = __builtin_shufflevector(a, b, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
        const __m512 ce01 = __builtin_shufflevector(c, e, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        const __m512 ce2 = __builtin_shufflevector(c, e, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
        // chunks 0 and 2 of each source, then chunks 1 and 3; ab2 / ce2 hold chunk 2 of a, b / c, e at 0 and 2
        s[g][0] = __builtin_shufflevector(ab01, ce01, 0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27);
        s[g][1] = __builtin_shufflevector(ab01, ce01, 4, 5, 6, 7, 12, 13, 14, 15, 20, 21, 22, 23, 28, 29, 30, 31);
        s[g][2] = __builtin_shufflevector(ab2, ce2, 0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27);
    }
    for (int c = 0; c < 3; ++c) {  // within chunk i, float j of s[g][c] is entry 4 c + j of row g + 4 i
        // unpacklo_ps / unpackhi_ps, then unpacklo_pd / unpackhi_pd (in-chunk shuffles)
        const __m512 s0 = s[0][c], s1 = s[1][c], s2 = s[2][c], s3 = s[3][c];
        const __m512 u0 = __builtin_shufflevector(s0, s1, 0, 16, 1, 17, 4, 20, 5, 21, 8, 24, 9, 25, 12, 28, 13, 29);
        const __m512 u1 = __builtin_shufflevector(s0, s1, 2, 18, 3, 19, 6, 22, 7, 23, 10, 26, 11, 27, 14, 30, 15, 31);
        const __m512 u2 = __builtin_shufflevector(s2, s3, 0, 16, 1, 17, 4, 20, 5, 21, 8, 24, 9, 25, 12, 28, 13, 29);
        const __m512 u3 = __builtin_shufflevector(s2, s3, 2, 18, 3, 19, 6, 22, 7, 23, 10, 26, 11, 27, 14, 30, 15, 31);
        r[4 * c + 0] = __builtin_shufflevector(u0, u2, 0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29);
        r[4 * c + 1] = __builtin_shufflevector(u0, u2, 2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31);
        r[4 * c + 2] = __builtin_shufflevector(u1, u3, 0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29);
        r[4 * c + 3] = __builtin_shufflevector(u1, u3, 2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31);
    }
}

/// Lane-wise square root, correctly rounded (vsqrtps; _mm512_sqrt_ps trips GCC 12's -Wmaybe-uninitialized).
ZAHIR_TARGET_AVX512 inline __m512 sqrt16(__m512 x) { return _mm512_mask_sqrt_ps(x, static_cast<__mmask16>(0xffff), x); }

/// Permute indices for store_xyz16: for output vector q, lane m is float 16 q + m of x0 y0 z0 x1 ...; `xy`
/// picks x (index v) or y (16 + v) of vertex v = (16 q + m) / 3 (z lanes: anything), `z` keeps that lane (m) or
/// takes z (16 + v).
struct Xyz16Index {
    alignas(64) int xy[3][16];
    alignas(64) int z[3][16];
};
inline constexpr Xyz16Index xyz16_index = [] {
    Xyz16Index t{};
    for (int q = 0; q < 3; ++q)
        for (int m = 0; m < 16; ++m) {
            const int f = 16 * q + m, v = f / 3, c = f % 3;
            t.xy[q][m] = c == 1 ? 16 + v : v;
            t.z[q][m] = c == 2 ? 16 + v : m;
        }
    return t;
}();

/// Sixteen points as coordinate vectors to 48 consecutive floats: six two-source permutes, three stores.
ZAHIR_TARGET_AVX512 inline void store_xyz16(float* p, __m512 x, __m512 y, __m512 z) {
    for (int q = 0; q < 3; ++q) {
        const __m512 xy = _mm512_permutex2var_ps(x, _mm512_load_si512(xyz16_index.xy[q]), y);
        _mm512_storeu_ps(p + 16 * q, _mm512_permutex2var_ps(xy, _mm512_load_si512(xyz16_index.z[q]), z));
    }
}

}  // namespace zahir::simd
#endif  // ZAHIR_HAS_AVX512_PATH
