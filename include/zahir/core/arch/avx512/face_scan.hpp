#pragma once
// The face scan's AVX-512 loop (contour/face_scan.hpp): 16 faces a step, the sign bytes gathered.

#include <cstddef>
#include <cstdint>

#include "zahir/core/arch/face_scan_lanes.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"

#if ZAHIR_HAS_AVX512_PATH
namespace zahir::detail {

/// next_changed_scalar with 16 faces a step, the sign bytes gathered.
ZAHIR_TARGET_AVX512 inline std::size_t next_changed_avx512(const Triangle* tri, const std::uint8_t* sign,
                                                           std::uint8_t any, std::size_t f, std::size_t end) {
    const __m512i bits = _mm512_set1_epi32(any), zero = _mm512_setzero_si512();
    constexpr auto all = static_cast<__mmask16>(0xffff);
    constexpr auto ka = static_cast<__mmask16>(corner_pair_lanes(0, 16)),
                   kb = static_cast<__mmask16>(corner_pair_lanes(16, 16)),
                   kc = static_cast<__mmask16>(corner_pair_lanes(32, 16));
    for (; f + 16 <= end; f += 16) {
        const auto* w = reinterpret_cast<const char*>(tri + f);
        // The masked forms with every lane set: GCC 12's unmasked ones start from an undefined vector, which
        // -Wmaybe-uninitialized reports.
        const __m512i ga = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w), sign, 1);
        const __m512i gb = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w + 64), sign, 1);
        const __m512i gc = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w + 128), sign, 1);
        // valignd: the 16 words after each (the last lane of gc is position 47, never tested).
        const __m512i da = _mm512_xor_si512(ga, _mm512_maskz_alignr_epi32(all, gb, ga, 1));
        const __m512i db = _mm512_xor_si512(gb, _mm512_maskz_alignr_epi32(all, gc, gb, 1));
        const __m512i dc = _mm512_xor_si512(gc, _mm512_maskz_alignr_epi32(all, gc, gc, 1));
        if (_mm512_mask_test_epi32_mask(ka, da, bits) | _mm512_mask_test_epi32_mask(kb, db, bits) |
            _mm512_mask_test_epi32_mask(kc, dc, bits))
            return f;
    }
    return f;
}

}  // namespace zahir::detail
#endif
