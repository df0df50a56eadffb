#pragma once
// split_non_manifold: duplicates the vertices a triangle list needs so that OpenMesh's half-edge mesh accepts every
// triangle (an edge shared by three faces, faces meeting at a vertex in ways a half-edge ring cannot hold, or
// neighbours with opposite orientation), keeping the map from each vertex to the one it copies.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "zahir/mesh/openmesh_adapter.hpp"

namespace zahir::mesh {

/// What split_non_manifold did: the triangles on the new vertex numbering, and for each new vertex the input
/// vertex it copies (the first `num_vertices` are the input's own, in order).
struct ManifoldSplit {
    std::vector<Triangle> triangles;
    std::vector<Index> source;  // size = vertex count after the split; source[v] = v for v < num_input
    std::size_t num_input = 0;
    std::size_t triangles_changed = 0;  // triangles that use a copy

    std::size_t added_vertices() const { return source.size() - num_input; }
};

/// Inserts the triangles into a half-edge mesh in order, as build_mesh does. A triangle OpenMesh refuses is tried
/// again with one corner, then two, then all three replaced by a copy of their vertex: first a copy made for an
/// earlier triangle (so a fan of refused triangles stays connected through its copies), else a new one; all three
/// new copies always fit (an isolated triangle). Triangles naming a vertex twice are left as they are (build_mesh
/// drops them: they have no area). Building a mesh from the result refuses no triangle.
inline ManifoldSplit split_non_manifold(std::span<const Triangle> triangles, std::size_t num_vertices) {
    ManifoldSplit out;
    out.num_input = num_vertices;
    out.triangles.assign(triangles.begin(), triangles.end());
    // Vertices of the trial mesh: the input's, then copies; a copy tried in a refused triangle stays isolated
    // and is handed out again as the next new copy (spares), and one never used is dropped at the end.
    std::vector<Index> source(num_vertices);
    for (std::size_t v = 0; v < num_vertices; ++v) source[v] = static_cast<Index>(v);
    std::vector<bool> used(num_vertices, true);
    TriMesh m;
    for (std::size_t v = 0; v < num_vertices; ++v) m.add_vertex(TriMesh::Point(0, 0, 0));
    std::vector<std::vector<Index>> copies(num_vertices);  // copies made of each input vertex
    std::vector<Index> spares;
    const bool was_enabled = omerr().is_enabled();
    omerr().disable();
    const auto add = [&](const Triangle& t) {
        return m
            .add_face(m.vertex_handle(static_cast<int>(t[0])), m.vertex_handle(static_cast<int>(t[1])),
                      m.vertex_handle(static_cast<int>(t[2])))
            .is_valid();
    };
    const auto new_copy = [&] {
        if (!spares.empty()) {
            const Index v = spares.back();
            spares.pop_back();
            return v;
        }
        source.push_back(invalid_index);
        used.push_back(false);
        return static_cast<Index>(m.add_vertex(TriMesh::Point(0, 0, 0)).idx());
    };
    // Corner subsets by size: {0}, {1}, {2}, {0,1}, {0,2}, {1,2}, {0,1,2} as bit masks.
    static constexpr std::array<int, 7> subsets = {1, 2, 4, 3, 5, 6, 7};
    const auto try_subset = [&](Triangle& t, int mask) {
        // Every combination of existing copies for the chosen corners, then new copies where none fits.
        std::array<std::vector<Index>, 3> options;
        for (std::size_t c = 0; c < 3; ++c)
            if (mask >> c & 1) {
                options[c] = copies[t[c]];
                options[c].push_back(invalid_index);  // stands for a new copy
            } else {
                options[c] = {t[c]};
            }
        for (const Index a : options[0])
            for (const Index b : options[1])
                for (const Index c : options[2]) {
                    Triangle trial{a, b, c};
                    std::array<bool, 3> fresh{};
                    for (std::size_t k = 0; k < 3; ++k)
                        if (trial[k] == invalid_index) fresh[k] = true, trial[k] = new_copy();
                    if (add(trial)) {
                        for (std::size_t k = 0; k < 3; ++k)
                            if (fresh[k]) {
                                source[trial[k]] = t[k];
                                used[trial[k]] = true;
                                copies[t[k]].push_back(trial[k]);
                            }
                        t = trial;
                        return true;
                    }
                    for (std::size_t k = 3; k-- > 0;)
                        if (fresh[k]) spares.push_back(trial[k]);
                }
        return false;
    };
    for (Triangle& t : out.triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        if (add(t)) continue;
        for (const int mask : subsets)
            if (try_subset(t, mask)) {
                ++out.triangles_changed;
                break;
            }
    }
    if (was_enabled) omerr().enable();
    // Drop the spares never used; copies keep their order of creation after the input's vertices.
    std::vector<Index> renumber(source.size(), invalid_index);
    for (std::size_t v = 0; v < source.size(); ++v)
        if (used[v]) {
            renumber[v] = static_cast<Index>(out.source.size());
            out.source.push_back(source[v]);
        }
    for (Triangle& t : out.triangles)
        for (Index& v : t) v = renumber[v];
    return out;
}

}  // namespace zahir::mesh
