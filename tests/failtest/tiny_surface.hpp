#pragma once
// The smallest TopologicalSurface, so the contour failtests compile without OpenMesh (each failtest is built
// twice in every test run; a light one keeps that cheap). One triangle facing +z.

#include <span>

#include "zahir/core/concepts.hpp"

struct TinySurface {
    zahir::Vec3 p[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    zahir::Vec3 n[3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    zahir::Triangle t[1] = {{0, 1, 2}};
    zahir::FaceNeighbors nb[1] = {{{zahir::invalid_index, zahir::invalid_index, zahir::invalid_index}}};
    std::span<const zahir::Vec3> positions() const { return p; }
    std::span<const zahir::Vec3> normals() const { return n; }
    std::span<const zahir::Triangle> triangles() const { return t; }
    std::span<const zahir::FaceNeighbors> face_neighbors() const { return nb; }
};
static_assert(zahir::TopologicalSurface<TinySurface>);
