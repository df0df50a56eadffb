#pragma once
// The plain zero-set core: every vertex's value given, the sign bytes, the face scan and the chaining.

#include <span>
#include <vector>

#include "zahir/contour/chaining.hpp"
#include "zahir/contour/face_scan.hpp"
#include "zahir/contour/zero_set_input.hpp"
#include "zahir/core/parallel.hpp"

namespace zahir {

/// Buffers an extraction reuses from frame to frame.
struct ZeroSetScratch {
    std::vector<std::uint8_t> signs;
    detail::CrossedFaces crossed;
    detail::ChainScratch chain;
};

/// The plain core: the zero set of `in.values` (every vertex's value given), found on edges and chained face
/// to face. The frame extractor (contour/frame.hpp) shares its face scan and chaining but computes only signs
/// for every vertex.
template <ZeroCrossing Z>
std::vector<Polyline> extract_zero_set(const ZeroSetInput& in, const Z& crossing, ZeroSetScratch& scratch) {
    auto& signs = scratch.signs;
    // The sign bytes make the face scan read a quarter of what the values would take.
    signs.resize(in.values.size() + detail::sign_padding);
    const bool cull = in.cull_back_faces;
    parallel_for(
        in.values.size(), 0,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t v = begin; v < end; ++v)
                signs[v] = static_cast<std::uint8_t>((in.values[v] >= 0.0f ? sign_bits::value : 0) |
                                                     (cull && in.ndotv[v] > 0.0f ? sign_bits::front : 0));
        },
        32768);
    const SignSelect sel{sign_bits::value, cull};
    detail::CrossedFaces* crossed[1] = {&scratch.crossed};
    detail::scan_faces(in.triangles, signs.data(), std::span<const SignSelect>(&sel, 1), crossed);
    const bool has_test = !in.tests.empty();
    const auto sample = [&](Index v) {
        return detail::VertexSample{in.values[v], has_test ? in.tests[v] : 0.0f, in.ndotv[v]};
    };
    return detail::chain_crossed_faces(in, crossing, sample, has_test, scratch.crossed, scratch.chain);
}

}  // namespace zahir
