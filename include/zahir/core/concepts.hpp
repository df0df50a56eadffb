#pragma once
// The contracts generic code may rely on: Surface and its refinements.
//
// A Surface is a triangle mesh seen as flat, read-only arrays at one instant. Algorithms (bounding sphere,
// feature size, curvature, contours) are constrained on these concepts and use nothing else, so any mesh type
// that offers the arrays can be adapted from outside (tests/unit/test_archetype.cpp proves this with a minimal
// archetype). Each model carries a static_assert beside its definition.

#include <concepts>
#include <span>

#include "zahir/core/material.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

/// Vertex positions and unit normals (same length), and triangles indexing them.
template <class S>
concept Surface = requires(const S& s) {
    { s.positions() } -> std::convertible_to<std::span<const Vec3>>;
    { s.normals() } -> std::convertible_to<std::span<const Vec3>>;
    { s.triangles() } -> std::convertible_to<std::span<const Triangle>>;
};

/// A Surface that also knows, for each face edge, the face on its other side: what chaining and patch growing walk.
template <class S>
concept TopologicalSurface = Surface<S> && requires(const S& s) {
    { s.face_neighbors() } -> std::convertible_to<std::span<const FaceNeighbors>>;
};

/// A Surface with a material table and one material index per face.
template <class S>
concept MaterialSurface = Surface<S> && requires(const S& s) {
    { s.materials() } -> std::convertible_to<std::span<const Material>>;
    { s.face_materials() } -> std::convertible_to<std::span<const Index>>;
};

/// A Surface that may carry texture coordinates, three per face (one per corner, so seams need no duplicate vertex).
template <class S>
concept TexturedSurface = Surface<S> && requires(const S& s) {
    { s.has_uvs() } -> std::convertible_to<bool>;
    { s.corner_uvs() } -> std::convertible_to<std::span<const Vec2>>;
};

/// A Surface whose positions change with time; every algorithm sees the mesh at the current time.
template <class S>
concept AnimatedSurface = Surface<S> && requires(S& s, const S& cs, double t) {
    s.set_time(t);
    { cs.time() } -> std::convertible_to<double>;
};

template <Surface S>
std::size_t num_vertices(const S& s) {
    return std::span<const Vec3>(s.positions()).size();
}

template <Surface S>
std::size_t num_faces(const S& s) {
    return std::span<const Triangle>(s.triangles()).size();
}

}  // namespace zahir
