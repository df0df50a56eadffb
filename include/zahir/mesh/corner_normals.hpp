#pragma once
// Max 1999 vertex normals summed per vertex over its corners, in face order: the same operations in the same
// order as surface/normals.hpp's compute_vertex_normals (which scatters face by face), so the same bits, but
// reading a vertex's corners where they lie together (build_mesh's corner table) instead of writing a sum per
// corner all over a vertex array.

#include <cmath>
#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir::mesh::detail {

/// Adds corner `corner`'s (0, 1 or 2) Max 1999 term of the triangle (p0, p1, p2) to `sum`, as
/// compute_vertex_normals does: nothing where one of the corner's edges has no length (adding a zero instead
/// would turn a -0 of the sum into +0).
inline void add_max1999_corner(const DVec3& p0, const DVec3& p1, const DVec3& p2, Index corner, DVec3& sum) {
    const DVec3 e01 = p1 - p0, e12 = p2 - p1, e20 = p0 - p2;
    const DVec3 n = glm::cross(e01, -e20);
    const double l01 = glm::dot(e01, e01), l12 = glm::dot(e12, e12), l20 = glm::dot(e20, e20);
    switch (corner) {
        case 0:
            if (l01 > 0.0 && l20 > 0.0) sum += n / (l01 * l20);
            break;
        case 1:
            if (l01 > 0.0 && l12 > 0.0) sum += n / (l01 * l12);
            break;
        default:
            if (l12 > 0.0 && l20 > 0.0) sum += n / (l12 * l20);
            break;
    }
}

/// The unit normal of a sum, or the placeholder (0, 0, 1), as compute_vertex_normals finishes it.
inline Vec3 finish_max1999(const DVec3& sum) {
    const double len = glm::length(sum);
    return (len > 0.0 && std::isfinite(len)) ? Vec3(sum / len) : Vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace zahir::mesh::detail
