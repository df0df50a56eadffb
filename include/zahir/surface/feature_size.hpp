#pragma once
// Feature size: the length scale that line-drawing thresholds are expressed in.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"

namespace zahir {

/// Median edge length over the triangles' edges (an interior edge counts once per face it bounds, so the
/// median is over face corners). The length scale for smoothing widths; no longer the feature size (below).
/// Returns 0 for a surface with no triangles.
template <Surface S>
float median_edge_length(const S& surface) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Triangle> t = surface.triangles();
    std::vector<float> lengths;
    lengths.reserve(3 * t.size());
    for (const Triangle& tri : t)
        for (int i = 0; i < 3; ++i) lengths.push_back(glm::distance(p[tri[i]], p[tri[(i + 1) % 3]]));
    if (lengths.empty()) return 0.0f;
    const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
    std::nth_element(lengths.begin(), mid, lengths.end());
    return *mid;
}

/// RTSC's feature size from curvature: min(0.01 / s, 0.05 * bounding_radius), where s is the 10th percentile
/// of |k1| and |k2| over min(n, 500) vertices drawn by the LCG x <- 1664525 x + 1013904223 (mod 2^32).
/// Unlike RTSC, whose generator state is static and so depends on earlier calls, the generator restarts at 0
/// on every call: the value is a function of the mesh alone. s = 0 (a flat mesh) gives the cap.
/// Returns 0 for a surface with no vertices.
inline float curvature_feature_size(std::span<const float> k1, std::span<const float> k2, float bounding_radius) {
    const std::size_t n = k1.size();
    if (n == 0) return 0.0f;
    const std::size_t samples = std::min<std::size_t>(n, 500);
    std::vector<float> k;
    k.reserve(2 * samples);
    std::uint32_t x = 0;
    for (std::size_t i = 0; i < samples; ++i) {
        x = 1664525u * x + 1013904223u;
        const std::size_t v = x % n;
        k.push_back(std::abs(k1[v]));
        k.push_back(std::abs(k2[v]));
    }
    const auto rank = k.begin() + static_cast<std::ptrdiff_t>(0.1 * 2.0 * static_cast<double>(samples));
    std::nth_element(k.begin(), rank, k.end());
    const float cap = 0.05f * bounding_radius;
    const float s = *rank;
    return s > 0.0f ? std::min(0.01f / s, cap) : cap;
}

}  // namespace zahir
