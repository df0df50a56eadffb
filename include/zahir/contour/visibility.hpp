#pragma once
// Visibility policies for extracted lines. RayCastVisibility counts occluders between each point and the eye
// (quantitative invisibility, Appel 1967) with a BVH; the depth-buffer policy, which needs a GL context,
// lives with the renderers (render/depth_visibility.hpp).

#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/bvh.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/surface/feature_size.hpp"
#include "zahir/surface/orientation.hpp"

namespace zahir {

namespace detail {

/// A point part-way from a to b; it keeps a's edge (whose 1-rings ray casting skips) when nearer a, else b's,
/// and at the midpoint the edge that sorts first, so that a line and the same line run backwards (as chaining
/// runs it on a mesh whose faces are reversed) test the same points.
inline LinePoint between(const LinePoint& a, const LinePoint& b, float s) {
    LinePoint m = s < 0.5f || (s == 0.5f && a.edge <= b.edge) ? a : b;
    m.position = a.position + s * (b.position - a.position);
    const Vec3 n = a.normal + s * (b.normal - a.normal);
    const float len = glm::length(n);
    m.normal = len > 0.0f ? n / len : a.normal;
    m.value = a.value + s * (b.value - a.value);
    m.test = a.test + s * (b.test - a.test);
    m.ndotv = a.ndotv + s * (b.ndotv - a.ndotv);
    m.depth = a.depth + s * (b.depth - a.depth);
    return m;
}

/// Runs `mark` (which sets a point's visible and invisibility) on every point, then refines each change of
/// visibility between neighbours by bisection (8 steps), inserting the transition twice (hidden and visible),
/// so hidden-line gaps end where the occluder is. Shared by every visibility policy.
template <class Mark>
void mark_and_refine(std::vector<Polyline>& lines, Mark&& mark) {
    for (auto& line : lines) {
        for (auto& p : line.points) mark(p);
        const std::size_t n = line.points.size();
        const std::size_t pairs = line.closed ? n : (n > 0 ? n - 1 : 0);
        bool changes = false;
        for (std::size_t i = 0; i < pairs && !changes; ++i)
            changes = line.points[i].visible != line.points[(i + 1) % n].visible;
        if (!changes) continue;
        std::vector<LinePoint> refined;
        refined.reserve(n + 8);
        for (std::size_t i = 0; i < n; ++i) {
            refined.push_back(line.points[i]);
            if (i >= pairs) continue;
            const LinePoint& a = line.points[i];
            const LinePoint& b = line.points[(i + 1) % n];
            if (a.visible == b.visible) continue;
            float lo = 0.0f, hi = 1.0f;  // a's state at lo, b's at hi
            for (int step = 0; step < 8; ++step) {
                const float mid = 0.5f * (lo + hi);
                LinePoint m = between(a, b, mid);
                mark(m);
                (m.visible == a.visible ? lo : hi) = mid;
            }
            LinePoint end_a = between(a, b, lo), start_b = between(a, b, hi);
            end_a.visible = a.visible, end_a.invisibility = a.invisibility;
            start_b.visible = b.visible, start_b.invisibility = b.invisibility;
            refined.push_back(end_a);
            refined.push_back(start_b);
        }
        line.points = std::move(refined);
    }
}

}  // namespace detail

/// Casts a ray from every line point to the eye and counts the faces it crosses. A ray that grazes the smooth
/// surface at a contour would cross the facets of its polyhedral approximation near the point, so: the faces
/// around the point's edge (the 1-rings of both its vertices) are skipped, the ray starts `normal_offset`
/// median edge lengths (default 0.25) off the surface on the outside of the point's component, and hits
/// closer than `offset` bounding radii (default 1e-4) do not count.
///
/// The outside is the side the component's normals point to when it is wound outward, the other side when
/// inward (the sign of its enclosed volume, surface/orientation.hpp): a start along an inward normal would lie
/// inside the body, and a ray from there grazing a silhouette leaves the body through the faces next to it,
/// which is how an inward mesh's silhouettes came out as fragments. With the sign the start is the same
/// point for a mesh and its reversed copy, so both get the same visible set.
class RayCastVisibility {
public:
    RayCastVisibility() = default;
    /// The BVH is built once for a geometry; rebuild (construct anew) when positions change.
    template <TopologicalSurface S>
    explicit RayCastVisibility(const S& surface, float offset = 1e-4f, float normal_offset = 0.25f)
        : bvh_(surface.positions(), surface.triangles()), normal_offset_(normal_offset * median_edge_length(surface)) {
        const auto p = surface.positions();
        const auto t = surface.triangles();
        ring_start_.assign(p.size() + 1, 0);
        for (const auto& tri : t)
            for (Index v : tri) ++ring_start_[v + 1];
        for (std::size_t v = 0; v < p.size(); ++v) ring_start_[v + 1] += ring_start_[v];
        ring_.resize(ring_start_.back());
        std::vector<Index> fill(ring_start_.begin(), ring_start_.end() - 1);
        for (std::size_t f = 0; f < t.size(); ++f)
            for (Index v : t[f]) ring_[fill[v]++] = static_cast<Index>(f);
        const std::vector<std::int8_t> face_sign = orientation(surface).face_signs();
        vertex_sign_.assign(p.size(), 1);
        for (std::size_t v = 0; v < p.size(); ++v)
            if (ring_start_[v] < ring_start_[v + 1]) vertex_sign_[v] = face_sign[ring_[ring_start_[v]]];
        Vec3 lo = p.empty() ? Vec3(0.0f) : p[0], hi = lo;
        for (const Vec3& q : p) lo = glm::min(lo, q), hi = glm::max(hi, q);
        offset_ = offset * 0.5f * glm::length(hi - lo);
    }

    /// Marks every point, then refines each change of visibility between neighbours by bisection (8 steps),
    /// inserting the transition twice (hidden and visible), so hidden-line gaps end where the occluder is.
    template <class S>
    void apply(const S&, const LineView& view, std::vector<Polyline>& lines) const {
        detail::mark_and_refine(lines, [&](LinePoint& p) { mark(p, view.eye); });
    }

    /// The same for an orthographic view: each ray leaves its point along `towards_viewer` (unit) for `reach`
    /// model units, which must take it out of the model (every face it could cross lies within that reach).
    template <class S>
    void apply_parallel(const S&, Vec3 towards_viewer, float reach, std::vector<Polyline>& lines) const {
        const Vec3 ray = reach * towards_viewer;
        detail::mark_and_refine(lines, [&](LinePoint& p) { mark(p, Vec3(0.0f), &ray); });
    }

private:
    /// `along`: the ray itself (orthographic), instead of the way to `eye`.
    void mark(LinePoint& p, Vec3 eye, const Vec3* along = nullptr) const {
        const Index corner = p.edge[0] != invalid_index ? p.edge[0] : p.edge[1];
        const float side = corner < vertex_sign_.size() ? vertex_sign_[corner] : 1.0f;
        const Vec3 origin = p.position + (side * normal_offset_) * p.normal;
        const Vec3 to_eye = along ? *along : eye - origin;
        const float dist = glm::length(to_eye);
        unsigned hits = 0;
        if (dist > offset_) {
            const auto in_ring = [&](Index f, Index v) {
                if (v == invalid_index || v + 1 >= ring_start_.size()) return false;
                for (Index k = ring_start_[v]; k < ring_start_[v + 1]; ++k)
                    if (ring_[k] == f) return true;
                return false;
            };
            const auto skip = [&](Index f) { return in_ring(f, p.edge[0]) || in_ring(f, p.edge[1]); };
            hits = bvh_.count_hits(origin, to_eye / dist, offset_, dist, 255, skip);
        }
        p.invisibility = static_cast<unsigned char>(hits);
        p.visible = hits == 0;
    }

    TriangleBvh bvh_;
    std::vector<Index> ring_start_, ring_;  // faces around each vertex, compressed rows
    std::vector<std::int8_t> vertex_sign_;  // outward sign of each vertex's component (+1 for an unused one)
    float offset_ = 0.0f;
    float normal_offset_ = 0.0f;
};

/// Splits polylines where visibility changes, keeping the visible runs (or the hidden ones).
inline std::vector<Polyline> visible_runs(const std::vector<Polyline>& lines, bool want_visible = true) {
    std::vector<Polyline> out;
    for (const auto& line : lines) {
        Polyline run{line.family, false, {}};
        const auto flush = [&] {
            if (run.points.size() >= 2) out.push_back(run);
            run.points.clear();
        };
        bool all = true;
        for (const auto& p : line.points) all &= p.visible == want_visible;
        if (all) {
            out.push_back(line);
            continue;
        }
        for (const auto& p : line.points) {
            if (p.visible == want_visible) run.points.push_back(p);
            else flush();
        }
        flush();
    }
    return out;
}

}  // namespace zahir
