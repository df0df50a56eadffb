#pragma once
// PolygonSoup: what a mesh file says, before triangulation and topology. Every loader fills one.

#include <span>
#include <string>
#include <vector>

#include "zahir/core/material.hpp"
#include "zahir/core/types.hpp"

namespace zahir::mesh {

/// Polygons as compressed rows: polygon k owns corners [offsets[k], offsets[k + 1]).
/// Texture coordinates are indexed per corner (OBJ's `f v/vt`); a per-vertex format (PLY) writes the vertex
/// index there. Indices are validated by the loader that filled the soup.
struct PolygonSoup {
    std::vector<Vec3> positions;
    std::vector<Vec2> uvs;                // the pool `corner_uv` indexes; may be empty
    std::vector<Index> offsets{0};        // size = polygons + 1
    std::vector<Index> corner_vertex;     // size = offsets.back()
    std::vector<Index> corner_uv;         // empty, or size = offsets.back(); invalid_index where a corner has none
    std::vector<Index> polygon_material;  // empty, or one per polygon, indexing `materials`
    std::vector<Material> materials;
    std::vector<std::string> warnings;  // problems that did not stop the load (missing .mtl, unused data...)

    std::size_t num_polygons() const { return offsets.size() - 1; }
    std::size_t polygon_size(std::size_t k) const { return offsets[k + 1] - offsets[k]; }

    void add_polygon(std::span<const Index> vertices) {
        corner_vertex.insert(corner_vertex.end(), vertices.begin(), vertices.end());
        offsets.push_back(static_cast<Index>(corner_vertex.size()));
    }
};

}  // namespace zahir::mesh
