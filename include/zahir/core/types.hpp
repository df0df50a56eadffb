#pragma once
// Basic value types shared by every module: vectors, indices, triangles.

#include <array>
#include <cstdint>
#include <limits>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace zahir {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;

/// Vertex, face and material indices are 32-bit: every hot loop runs over flat uint32_t arrays.
using Index = std::uint32_t;
inline constexpr Index invalid_index = std::numeric_limits<Index>::max();

/// Three vertex indices, counter-clockwise about the outward normal.
using Triangle = std::array<Index, 3>;

/// For face f, `neighbors[f][i]` is the face across the edge (v_i, v_{i+1}), or invalid_index at a boundary.
using FaceNeighbors = std::array<Index, 3>;

}  // namespace zahir
