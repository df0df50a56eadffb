#pragma once
// Mixed Voronoi corner areas and their per-vertex sums (Meyer et al. 2003).

#include <span>

#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/face_math.hpp"
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

/// Corner areas (per face, parallel) and their per-vertex sums (per vertex, parallel).
inline void compute_point_areas(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                const VertexCorners& vc, PointAreas& out, unsigned threads = 0) {
    out.corner.resize(3 * triangles.size());
    out.vertex.resize(positions.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) {
            const Triangle& t = triangles[f];
            const auto a = detail::corner_areas(positions[t[0]], positions[t[1]], positions[t[2]]);
            out.corner[3 * f] = a[0], out.corner[3 * f + 1] = a[1], out.corner[3 * f + 2] = a[2];
        }
    });
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            float sum = 0.0f;
            for (Index c : vc.of(v)) sum += out.corner[c];
            out.vertex[v] = sum;
        }
    });
}

}  // namespace zahir
