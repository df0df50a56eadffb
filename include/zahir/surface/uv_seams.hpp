#pragma once
// split_uv_seams: one vertex per distinct (vertex, UV) pair, for consumers that need a UV per vertex (GL arrays).

#include <algorithm>
#include <cstring>
#include <span>
#include <tuple>
#include <vector>

#include "zahir/core/concepts.hpp"

namespace zahir {

/// A surface's vertices duplicated where corners of one vertex carry different texture coordinates.
/// Split vertex i copies surface vertex `vertex[i]` and has texture coordinate `uv[i]`; `triangles[f]` is face f
/// of the surface in split vertices. Positions and normals at any time are gathered through `vertex`.
struct UvSeamSplit {
    std::vector<Index> vertex;
    std::vector<Vec2> uv;
    std::vector<Triangle> triangles;
};

/// Splits at UV seams; corners whose UVs are bitwise equal share a split vertex. Without UVs, one split vertex
/// per vertex (with UV (0, 0)).
template <TexturedSurface S>
UvSeamSplit split_uv_seams(const S& surface) {
    const std::span<const Triangle> tris = surface.triangles();
    const std::size_t nv = std::span<const Vec3>(surface.positions()).size();
    UvSeamSplit out;
    out.triangles.resize(tris.size());
    if (!surface.has_uvs()) {
        for (std::size_t v = 0; v < nv; ++v) out.vertex.push_back(static_cast<Index>(v)), out.uv.emplace_back(0.0f);
        std::copy(tris.begin(), tris.end(), out.triangles.begin());
        return out;
    }
    const std::span<const Vec2> uvs = surface.corner_uvs();
    // Sort corners by (vertex, uv bits), then number the distinct pairs: deterministic, no hashing of floats.
    struct Corner {
        Index vertex;
        std::uint32_t u, v;
        std::uint32_t corner;
    };
    std::vector<Corner> corners(3 * tris.size());
    for (std::size_t c = 0; c < corners.size(); ++c) {
        std::uint32_t u, v;
        std::memcpy(&u, &uvs[c].x, 4);
        std::memcpy(&v, &uvs[c].y, 4);
        corners[c] = {tris[c / 3][c % 3], u, v, static_cast<std::uint32_t>(c)};
    }
    std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
        return std::tie(a.vertex, a.u, a.v, a.corner) < std::tie(b.vertex, b.u, b.v, b.corner);
    });
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const Corner& c = corners[i];
        if (i == 0 || c.vertex != corners[i - 1].vertex || c.u != corners[i - 1].u || c.v != corners[i - 1].v) {
            out.vertex.push_back(c.vertex);
            out.uv.push_back(uvs[c.corner]);
        }
        out.triangles[c.corner / 3][c.corner % 3] = static_cast<Index>(out.vertex.size() - 1);
    }
    return out;
}

}  // namespace zahir
