#pragma once
// Per-vertex normals from faces. The default weighting is Max 1999, exact for vertices on a sphere.

#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/huge_pages.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

/// How face normals are weighted at a vertex.
enum class NormalWeighting {
    max1999,  // (e_a x e_b) / (|e_a|^2 |e_b|^2): exact on a sphere (Max 1999, "Weights for computing vertex normals")
    area,     // e_a x e_b: area-weighted
    angle,    // corner angle times the unit face normal (Thuermer and Wuethrich 1998)
};

/// Writes unit normals into `out` (size = positions). A vertex with no usable face gets (0, 0, 1), as a
/// documented placeholder, never NaN. Faces with a zero-length edge are skipped under max1999 weighting.
inline void compute_vertex_normals(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                   std::span<Vec3> out, NormalWeighting weighting = NormalWeighting::max1999) {
    std::vector<DVec3> sum;
    reserve_huge(sum, positions.size());
    sum.assign(positions.size(), DVec3(0.0));
    if (weighting == NormalWeighting::max1999) {
        // The three corners share one cross product (twice the face's area vector); each corner divides it by
        // the squared lengths of its two edges.
        for (const Triangle& t : triangles) {
            const DVec3 p0(positions[t[0]]), p1(positions[t[1]]), p2(positions[t[2]]);
            const DVec3 e01 = p1 - p0, e12 = p2 - p1, e20 = p0 - p2;
            const DVec3 n = glm::cross(e01, -e20);
            const double l01 = glm::dot(e01, e01), l12 = glm::dot(e12, e12), l20 = glm::dot(e20, e20);
            if (!(l01 > 0.0 && l12 > 0.0 && l20 > 0.0)) {
                // A zero-length edge: only the corners whose two edges have length take part.
                if (l01 > 0.0 && l20 > 0.0) sum[t[0]] += n / (l01 * l20);
                if (l01 > 0.0 && l12 > 0.0) sum[t[1]] += n / (l01 * l12);
                if (l12 > 0.0 && l20 > 0.0) sum[t[2]] += n / (l12 * l20);
                continue;
            }
            sum[t[0]] += n / (l01 * l20);
            sum[t[1]] += n / (l01 * l12);
            sum[t[2]] += n / (l12 * l20);
        }
    }
    for (const Triangle& t : weighting == NormalWeighting::max1999 ? std::span<const Triangle>{} : triangles) {
        const DVec3 p[3] = {DVec3(positions[t[0]]), DVec3(positions[t[1]]), DVec3(positions[t[2]])};
        for (int c = 0; c < 3; ++c) {
            const DVec3 a = p[(c + 1) % 3] - p[c];
            const DVec3 b = p[(c + 2) % 3] - p[c];
            const DVec3 n = glm::cross(a, b);
            switch (weighting) {
                case NormalWeighting::max1999: break;
                case NormalWeighting::area: sum[t[c]] += n; break;
                case NormalWeighting::angle: {
                    const double len = glm::length(n);
                    if (len > 0.0) sum[t[c]] += n / len * std::atan2(len, glm::dot(a, b));
                    break;
                }
            }
        }
    }
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const double len = glm::length(sum[v]);
        out[v] = (len > 0.0 && std::isfinite(len)) ? Vec3(sum[v] / len) : Vec3(0.0f, 0.0f, 1.0f);
    }
}

}  // namespace zahir
