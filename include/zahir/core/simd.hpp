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
    const F4 lo = __builtin_shufflevector(x, y, 0, 4, 1, 5);  // x0 y0 x1 y1
    const F4 hi = __builtin_shufflevector(x, y, 2, 6, 3, 7);  // x2 y2 x3 y3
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
