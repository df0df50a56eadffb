#pragma once
// Feature size: the length scale that line-drawing thresholds are expressed in.

#include <algorithm>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"

namespace zahir {

/// Median edge length over the triangles' edges (an interior edge counts once per face it bounds, so the
/// median is over face corners). This is Zahir's feature size until curvature is available; RTSC's
/// curvature-based definition, min(0.01 / (10th-percentile |k|), 0.05 * bounding radius), replaces it then.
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

}  // namespace zahir
