#pragma once
// Analytic test surfaces with exactly known geometry: icosphere, torus. Returned as polygon soups, ready
// for StaticSurface.

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::mesh {

/// Icosahedron subdivided `levels` times (4^levels * 20 faces), every vertex projected onto the sphere of
/// radius r about the origin; faces counter-clockwise about the outward normal.
inline PolygonSoup icosphere(int levels, float r = 1.0f) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<DVec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                            {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    std::vector<Triangle> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    const auto unit = [](DVec3 q) { return q / std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z); };
    for (auto& q : p) q = unit(q);
    for (int l = 0; l < levels; ++l) {
        std::vector<Triangle> next;
        next.reserve(4 * f.size());
        std::map<std::pair<Index, Index>, Index> mid;
        const auto midpoint = [&](Index a, Index b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(unit(0.5 * (p[a] + p[b])));
            return mid[key] = static_cast<Index>(p.size() - 1);
        };
        for (const auto& tri : f) {
            const Index a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
            next.push_back({tri[0], a, c});
            next.push_back({tri[1], b, a});
            next.push_back({tri[2], c, b});
            next.push_back({a, b, c});
        }
        f = std::move(next);
    }
    PolygonSoup soup;
    soup.positions.reserve(p.size());
    for (const auto& q : p) soup.positions.push_back(Vec3(q * static_cast<double>(r)));
    for (const auto& tri : f) soup.add_polygon(tri);
    return soup;
}

/// Torus of tube radius r about a circle of radius R in the xy plane: vertex (i, j) at angles
/// u = 2 pi i / nu around the axis and v = 2 pi j / nv around the tube; each grid quad split into two triangles.
inline PolygonSoup torus(int nu, int nv, double R = 1.0, double r = 0.4) {
    PolygonSoup soup;
    soup.positions.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
    for (int i = 0; i < nu; ++i) {
        const double u = 2.0 * std::numbers::pi * i / nu;
        for (int j = 0; j < nv; ++j) {
            const double v = 2.0 * std::numbers::pi * j / nv;
            soup.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                        r * std::sin(v));
        }
    }
    const auto id = [&](int i, int j) { return static_cast<Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            const Index t1[3] = {a, b, c}, t2[3] = {a, c, d};
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    return soup;
}

}  // namespace zahir::mesh
