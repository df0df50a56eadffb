#pragma once
// Edge-based line families: mesh boundaries and creases, chained through vertices into polylines.

#include <cmath>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/polyline.hpp"
#include "zahir/contour/view.hpp"

namespace zahir {

namespace detail {

/// Chains undirected edges (vertex pairs) into polylines: chains between vertices where other than two
/// marked edges meet come first (open), then the remaining loops (closed).
inline std::vector<Polyline> chain_edges(std::span<const std::pair<Index, Index>> edges, std::span<const Vec3> p,
                                         std::span<const Vec3> n, const ViewTerms& terms, LineFamily family) {
    const std::size_t nv = p.size();
    std::vector<Index> start(nv + 1, 0), adj(2 * edges.size());
    for (const auto& [a, b] : edges) ++start[a + 1], ++start[b + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (std::size_t e = 0; e < edges.size(); ++e) {
        adj[fill[edges[e].first]++] = static_cast<Index>(e);
        adj[fill[edges[e].second]++] = static_cast<Index>(e);
    }
    const auto degree = [&](Index v) { return start[v + 1] - start[v]; };
    std::vector<std::uint8_t> used(edges.size(), 0);
    const auto point = [&](Index v) {
        LinePoint q;
        q.position = p[v];
        q.normal = n[v];
        q.edge = {v, v};
        q.ndotv = terms.ndotv.empty() ? 0.0f : terms.ndotv[v];
        q.depth = terms.ndotv.empty() ? 0.0f : glm::distance(terms.eye, p[v]);
        return q;
    };
    std::vector<Polyline> out;
    const auto trace = [&](Index v, Index e) {
        Polyline line{family, false, {point(v)}};
        for (;;) {
            used[e] = 1;
            const Index w = edges[e].first == v ? edges[e].second : edges[e].first;
            line.points.push_back(point(w));
            v = w;
            if (degree(v) != 2) break;
            Index next = invalid_index;
            for (Index k = start[v]; k < start[v + 1]; ++k)
                if (!used[adj[k]]) next = adj[k];
            if (next == invalid_index) {  // back at the loop's first vertex
                line.closed = true;
                line.points.pop_back();
                break;
            }
            e = next;
        }
        out.push_back(std::move(line));
    };
    for (Index v = 0; v < nv; ++v)
        if (degree(v) != 2)
            for (Index k = start[v]; k < start[v + 1]; ++k)
                if (!used[adj[k]]) trace(v, adj[k]);
    for (std::size_t e = 0; e < edges.size(); ++e)
        if (!used[e]) trace(edges[e].first, static_cast<Index>(e));
    return out;
}

}  // namespace detail

/// Mesh boundaries: edges with a face on one side only.
template <TopologicalSurface S>
std::vector<Polyline> boundary_lines(const S& surface, const ViewTerms& terms) {
    const std::span<const Triangle> t = surface.triangles();
    const std::span<const FaceNeighbors> nb = surface.face_neighbors();
    std::vector<std::pair<Index, Index>> edges;
    for (std::size_t f = 0; f < t.size(); ++f)
        for (int i = 0; i < 3; ++i)
            if (nb[f][i] == invalid_index) edges.emplace_back(t[f][i], t[f][(i + 1) % 3]);
    return detail::chain_edges(edges, surface.positions(), surface.normals(), terms, LineFamily::boundary);
}

/// Creases: interior edges whose faces' normals differ by more than `angle_deg` (the dihedral angle's
/// supplement: 0 for a flat edge).
template <TopologicalSurface S>
std::vector<Polyline> crease_lines(const S& surface, const ViewTerms& terms, float angle_deg = 30.0f) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Triangle> t = surface.triangles();
    const std::span<const FaceNeighbors> nb = surface.face_neighbors();
    std::vector<Vec3> fn(t.size());
    for (std::size_t f = 0; f < t.size(); ++f) {
        const Vec3 c = glm::cross(p[t[f][1]] - p[t[f][0]], p[t[f][2]] - p[t[f][0]]);
        const float len = glm::length(c);
        fn[f] = len > 0.0f ? c / len : Vec3(0.0f);
    }
    const float cos_limit = std::cos(angle_deg * std::numbers::pi_v<float> / 180.0f);
    std::vector<std::pair<Index, Index>> edges;
    for (std::size_t f = 0; f < t.size(); ++f)
        for (int i = 0; i < 3; ++i) {
            const Index g = nb[f][i];
            if (g == invalid_index || g < f) continue;                 // each interior edge once
            if (fn[f] == Vec3(0.0f) || fn[g] == Vec3(0.0f)) continue;  // degenerate face: no defined angle
            if (glm::dot(fn[f], fn[g]) < cos_limit) edges.emplace_back(t[f][i], t[f][(i + 1) % 3]);
        }
    return detail::chain_edges(edges, p, surface.normals(), terms, LineFamily::crease);
}

}  // namespace zahir
