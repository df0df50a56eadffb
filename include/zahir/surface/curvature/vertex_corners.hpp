#pragma once
// The vertex-to-corner table the curvature passes gather through.

#include <cstddef>
#include <span>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

/// Vertex-to-corner table by counting sort, corners in face order.
inline VertexCorners build_vertex_corners(std::size_t num_vertices, std::span<const Triangle> triangles) {
    VertexCorners vc;
    vc.offsets.assign(num_vertices + 1, 0);
    for (const Triangle& t : triangles)
        for (Index v : t) ++vc.offsets[v + 1];
    for (std::size_t v = 0; v < num_vertices; ++v) vc.offsets[v + 1] += vc.offsets[v];
    vc.corners.resize(3 * triangles.size());
    std::vector<Index> fill(vc.offsets.begin(), vc.offsets.end() - 1);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int j = 0; j < 3; ++j) vc.corners[fill[triangles[f][j]]++] = static_cast<Index>(3 * f + j);
    return vc;
}

}  // namespace zahir
