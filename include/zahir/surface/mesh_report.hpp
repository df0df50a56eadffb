#pragma once
// MeshReport: what is dirty about a mesh that loaded (degenerate faces, duplicates, boundaries, components).

#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"
#include "zahir/core/huge_pages.hpp"
#include "zahir/mesh/weld.hpp"

namespace zahir {

struct MeshReport {
    std::size_t vertices = 0;
    std::size_t faces = 0;
    std::size_t boundary_edges = 0;      // face edges with no face on the other side
    std::size_t components = 0;          // edge-connected components of faces
    std::size_t isolated_vertices = 0;   // vertices no face uses
    std::size_t degenerate_faces = 0;    // zero area in floating point
    std::size_t duplicate_vertices = 0;  // vertices at the position of an earlier one
    Vec3 bbox_min{0.0f}, bbox_max{0.0f};
};

namespace detail {

inline Index find_root(std::vector<Index>& parent, Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

}  // namespace detail

/// analyze's `known_components` when the caller does not know them.
inline constexpr std::size_t unknown_components = static_cast<std::size_t>(-1);

/// Counts of a report that the caller already has (the load: the orientation's components and degenerate faces,
/// build_mesh's boundary edges and isolated vertices, the duplicates counted beside the orientation), each
/// unknown_components when it has not.
struct KnownCounts {
    std::size_t components = unknown_components;
    std::size_t boundary_edges = unknown_components;
    std::size_t isolated_vertices = unknown_components;
    std::size_t degenerate_faces = unknown_components;
    std::size_t duplicate_vertices = unknown_components;  // mesh::count_duplicate_vertices of the positions
};

/// The report of `surface`; each count `known` gives is taken as it is, not counted again: the components are
/// those of orientation(surface) (the same ones), the degenerate faces those orientation counts, the boundary
/// edges and isolated vertices those build_mesh counts (mesh::BuildReport).
template <TopologicalSurface S>
MeshReport analyze(const S& surface, const KnownCounts& known) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Triangle> t = surface.triangles();
    const std::span<const FaceNeighbors> nb = surface.face_neighbors();
    MeshReport r;
    r.vertices = p.size();
    r.faces = t.size();
    if (!p.empty()) {
        r.bbox_min = r.bbox_max = p[0];
        for (const Vec3& q : p) r.bbox_min = glm::min(r.bbox_min, q), r.bbox_max = glm::max(r.bbox_max, q);
    }
    const bool count_components = known.components == unknown_components;
    const bool count_boundary = known.boundary_edges == unknown_components;
    const bool count_isolated = known.isolated_vertices == unknown_components;
    const bool count_degenerate = known.degenerate_faces == unknown_components;
    std::vector<char> used;
    if (count_isolated) used = huge_vector<char>(p.size(), 0);
    std::vector<Index> parent;
    if (count_components) {
        reserve_huge(parent, t.size());
        parent.resize(t.size());
        std::iota(parent.begin(), parent.end(), Index{0});
    }
    for (std::size_t f = 0; (count_components || count_boundary || count_isolated || count_degenerate) && f < t.size();
         ++f) {
        for (int i = 0; i < 3; ++i) {
            if (count_isolated) used[t[f][i]] = 1;
            if (nb[f][i] == invalid_index) {
                ++r.boundary_edges;
            } else if (count_components) {
                const Index a = detail::find_root(parent, static_cast<Index>(f));
                const Index b = detail::find_root(parent, nb[f][i]);
                if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
        }
        if (count_degenerate) {
            const Vec3 n = glm::cross(p[t[f][1]] - p[t[f][0]], p[t[f][2]] - p[t[f][0]]);
            if (glm::dot(n, n) == 0.0f) ++r.degenerate_faces;
        }
    }
    if (!count_components) r.components = known.components;
    else
        for (std::size_t f = 0; f < t.size(); ++f)
            r.components += detail::find_root(parent, static_cast<Index>(f)) == f;
    if (!count_boundary) r.boundary_edges = known.boundary_edges;
    if (!count_degenerate) r.degenerate_faces = known.degenerate_faces;
    if (count_isolated)
        for (char u : used) r.isolated_vertices += !u;
    else r.isolated_vertices = known.isolated_vertices;
    r.duplicate_vertices =
        known.duplicate_vertices == unknown_components ? mesh::count_duplicate_vertices(p) : known.duplicate_vertices;
    return r;
}

/// The report of `surface`; `known_components`, when given, is its number of edge-connected components (the
/// size of orientation(surface).components, which finds the same ones), and is then not counted again.
template <TopologicalSurface S>
MeshReport analyze(const S& surface, std::size_t known_components = unknown_components) {
    return analyze(surface, KnownCounts{.components = known_components});
}

}  // namespace zahir

namespace zahir {

/// One human-readable line per dirty property of `r` (none for a clean, closed, single-component mesh).
inline std::vector<std::string> describe_problems(const MeshReport& r) {
    std::vector<std::string> out;
    const auto add = [&](std::size_t n, const std::string& what) {
        if (n) out.push_back(std::to_string(n) + " " + what);
    };
    add(r.degenerate_faces, "degenerate (zero-area) faces");
    add(r.duplicate_vertices, "duplicate vertices (same position as an earlier vertex; `--weld` merges them)");
    add(r.isolated_vertices, "isolated vertices (used by no face)");
    add(r.boundary_edges, "boundary edges (the surface is open)");
    if (r.components > 1) out.push_back(std::to_string(r.components) + " connected components");
    return out;
}

}  // namespace zahir
