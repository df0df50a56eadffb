#pragma once
// The face scan's AVX2 loop (contour/face_scan.hpp): 8 faces a step, the sign bytes gathered.

#include <cstddef>
#include <cstdint>

#include "zahir/core/arch/face_scan_lanes.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"

#if ZAHIR_HAS_AVX2_PATH
namespace zahir::detail {

/// next_changed_scalar with the sign bytes gathered, in AVX2 alone.
ZAHIR_TARGET_AVX2_FMA inline std::size_t next_changed_avx2(const Triangle* tri, const std::uint8_t* sign,
                                                           std::uint8_t any, std::size_t f, std::size_t end) {
    // `any` in the tested lanes of each vector, 0 in the others.
    std::int32_t lanes[3][8];
    for (unsigned v = 0; v < 3; ++v)
        for (unsigned l = 0; l < 8; ++l) lanes[v][l] = corner_pair_lanes(8 * v, 8) >> l & 1u ? any : 0;
    const __m256i ba = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[0])),
                  bb = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[1])),
                  bc = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[2]));
    const __m256i rotate = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 0);
    const auto* s = reinterpret_cast<const int*>(sign);
    for (; f + 8 <= end; f += 8) {
        const auto* w = reinterpret_cast<const __m256i*>(tri + f);
        const __m256i ga = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w), 1);
        const __m256i gb = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w + 1), 1);
        const __m256i gc = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w + 2), 1);
        const __m256i ra = _mm256_permutevar8x32_epi32(ga, rotate), rb = _mm256_permutevar8x32_epi32(gb, rotate),
                      rc = _mm256_permutevar8x32_epi32(gc, rotate);
        const __m256i da = _mm256_xor_si256(ga, _mm256_blend_epi32(ra, rb, 0x80));
        const __m256i db = _mm256_xor_si256(gb, _mm256_blend_epi32(rb, rc, 0x80));
        const __m256i dc = _mm256_xor_si256(gc, rc);
        const __m256i t = _mm256_or_si256(_mm256_and_si256(da, ba),
                                          _mm256_or_si256(_mm256_and_si256(db, bb), _mm256_and_si256(dc, bc)));
        if (!_mm256_testz_si256(t, t)) return f;
    }
    return f;
}

}  // namespace zahir::detail
#endif
