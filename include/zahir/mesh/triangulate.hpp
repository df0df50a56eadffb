#pragma once
// Polygon triangulation by ear clipping in the polygon's Newell plane; fans only as a last resort.

#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir::mesh {

/// Splits the polygon whose corners are `corners` (indices into `positions`) into triangles, written to `out`
/// as positions into `corners` (0..n-1), so the caller can carry per-corner data along.
/// Ear clipping handles concave planar polygons; a polygon that has no valid ear (self-intersecting,
/// badly non-planar) is finished as a fan so that no face is lost.
inline void triangulate_polygon(std::span<const Vec3> positions, std::span<const Index> corners,
                                std::vector<std::array<Index, 3>>& out) {
    const std::size_t n = corners.size();
    if (n < 3) return;
    if (n == 3) {
        out.push_back({0, 1, 2});
        return;
    }
    std::vector<Index> ring(n);
    for (std::size_t i = 0; i < n; ++i) ring[i] = static_cast<Index>(i);
    // Ear clipping is quadratic per ear; past this size (never seen in real meshes, common in hostile ones)
    // a fan keeps the load linear.
    constexpr std::size_t ear_clip_limit = 64;
    if (n > ear_clip_limit) {
        for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({0, static_cast<Index>(i), static_cast<Index>(i + 1)});
        return;
    }
    // Newell's normal is robust for non-planar and concave polygons.
    DVec3 normal(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const DVec3 a(positions[corners[i]]);
        const DVec3 b(positions[corners[(i + 1) % n]]);
        normal += DVec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const double len = glm::length(normal);
    if (len > 0.0 && std::isfinite(len)) {
        normal /= len;
        const auto point = [&](Index r) { return DVec3(positions[corners[r]]); };
        const auto is_ear = [&](std::size_t i) {
            const std::size_t m = ring.size();
            const DVec3 a = point(ring[(i + m - 1) % m]), b = point(ring[i]), c = point(ring[(i + 1) % m]);
            if (glm::dot(glm::cross(b - a, c - b), normal) <= 0.0) return false;  // reflex or degenerate corner
            for (std::size_t j = 0; j < m; ++j) {
                if (j == i || j == (i + 1) % m || j == (i + m - 1) % m) continue;
                const DVec3 p = point(ring[j]);
                if (glm::dot(glm::cross(b - a, p - a), normal) >= 0.0 &&
                    glm::dot(glm::cross(c - b, p - b), normal) >= 0.0 &&
                    glm::dot(glm::cross(a - c, p - c), normal) >= 0.0)
                    return false;
            }
            return true;
        };
        while (ring.size() > 3) {
            std::size_t ear = ring.size();
            for (std::size_t i = 0; i < ring.size(); ++i) {
                if (is_ear(i)) {
                    ear = i;
                    break;
                }
            }
            if (ear == ring.size()) break;  // no ear: fall through to the fan
            const std::size_t m = ring.size();
            out.push_back({ring[(ear + m - 1) % m], ring[ear], ring[(ear + 1) % m]});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
        }
    }
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
}

}  // namespace zahir::mesh
