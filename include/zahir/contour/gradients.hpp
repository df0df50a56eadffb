#pragma once
// Per-vertex gradients of a piecewise-linear function (for Hermite crossings).

#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir {

namespace detail {

/// Per-vertex gradients of a piecewise-linear function: the area-weighted mean of the gradients of the faces
/// around each vertex (exact for a linear function). Feeds Hermite crossings.
inline void vertex_gradients(std::span<const Vec3> p, std::span<const Triangle> tri, std::span<const float> f,
                             std::vector<Vec3>& out) {
    out.assign(p.size(), Vec3(0.0f));
    std::vector<float> area(p.size(), 0.0f);
    for (const Triangle& t : tri) {
        const Vec3 n = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
        const float a2 = glm::length(n);  // twice the area
        if (!(a2 > 0.0f)) continue;
        const Vec3 un = n / a2;
        // grad f = sum_i f_i (n x e_i) / 2A, e_i the edge opposite corner i, counter-clockwise; times A.
        Vec3 g(0.0f);
        for (int c = 0; c < 3; ++c) g += f[t[c]] * glm::cross(un, p[t[(c + 2) % 3]] - p[t[(c + 1) % 3]]);
        for (int c = 0; c < 3; ++c) out[t[c]] += 0.5f * g, area[t[c]] += 0.5f * a2;
    }
    for (std::size_t v = 0; v < p.size(); ++v)
        if (area[v] > 0.0f) out[v] /= area[v];
}

}  // namespace detail

}  // namespace zahir
