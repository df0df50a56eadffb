#pragma once
// The view a line drawing is made for, and the per-vertex view-dependent terms several families share.

#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/surface/view_terms.hpp"

namespace zahir {

/// A perspective eye point (the view vector at p is normalize(eye - p)) and an optional light direction.
struct LineView {
    Vec3 eye{0.0f, 0.0f, 3.0f};
    std::optional<Vec3> light;  // unit direction towards the light, for isophotes and highlights
};

/// n.v at one vertex as compute_view_terms below computes it (0 at the eye itself).
inline float vertex_ndotv(const Vec3& p, const Vec3& n, const Vec3& eye) {
    const Vec3 d = eye - p;
    const float len2 = glm::dot(d, d);
    return len2 > 0.0f ? glm::dot(n, d) / std::sqrt(len2) : 0.0f;
}

/// n.v alone for every vertex (no curvature needed; kr and dwkr stay empty), into `terms` (its buffers are reused
/// from frame to frame): one pass over flat arrays, split over `threads` (0: default_threads()).
template <Surface S>
void compute_view_terms(const S& surface, const LineView& view, ViewTerms& terms, unsigned threads = 0) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Vec3> n = surface.normals();
    terms.eye = view.eye;
    terms.kr.clear();
    terms.dwkr.clear();
    terms.ndotv.resize(p.size());
    float* out = terms.ndotv.data();
    parallel_for(
        p.size(), threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t v = begin; v < end; ++v) out[v] = vertex_ndotv(p[v], n[v], view.eye);
        },
        16384);
}

/// n.v alone for an orthographic view, v = `towards_viewer` (unit) at every vertex; `eye` (the camera's
/// position) is kept in `terms` for what measures depth from it.
template <Surface S>
void compute_view_terms_along(const S& surface, const Vec3& towards_viewer, const Vec3& eye, ViewTerms& terms) {
    const std::span<const Vec3> n = surface.normals();
    terms.eye = eye;
    terms.kr.clear();
    terms.dwkr.clear();
    terms.ndotv.resize(n.size());
    for (std::size_t v = 0; v < n.size(); ++v) terms.ndotv[v] = glm::dot(n[v], towards_viewer);
}

template <Surface S>
ViewTerms compute_view_terms(const S& surface, const LineView& view) {
    ViewTerms terms;
    compute_view_terms(surface, view, terms);
    return terms;
}

}  // namespace zahir
