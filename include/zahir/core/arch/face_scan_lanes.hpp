#pragma once
// What the face scan's wide loops share (contour/face_scan.hpp, core/arch/avx2 and avx512).

#include <cstdint>

namespace zahir::detail {

// The wide loops find the next group of faces where some corner's sign byte differs from another's in a bit of
// `any` (the families' bits), and leave the faces of that group to the scalar code. The 3n indices of n faces,
// read as a flat array w[0..3n), and their gathered sign words g[i] = 4 bytes at sign + w[i] (the sign byte in
// the low one): face j changes when (g[3j] ^ g[3j+1]) | (g[3j+1] ^ g[3j+2]) has a bit of `any`, i.e. the XOR
// of each word with the next, d[i] = g[i] ^ g[i+1], tested at the positions i with i % 3 != 2.

/// The lanes l of a vector of `width` words holding flat positions start + l with (start + l) % 3 != 2.
inline constexpr std::uint32_t corner_pair_lanes(unsigned start, unsigned width) {
    std::uint32_t m = 0;
    for (unsigned l = 0; l < width; ++l)
        if ((start + l) % 3 != 2) m |= 1u << l;
    return m;
}

}  // namespace zahir::detail
