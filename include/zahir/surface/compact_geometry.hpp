#pragma once
// CompactViewGeometry: a copy of what a frame's sign pass reads (positions, normals, and d1, k1, k2), 26 bytes
// per vertex instead of 44, for a surface that stays still while the eye moves (contour/sign_pass.hpp).
//
// Positions are 16-bit fixed point on a grid over the bounding box (step = largest |coordinate - origin| / 32766),
// the unit vectors n and d1 16-bit fixed point (a component c is stored as round(32767 c)), k1 and k2 the
// floats themselves. Stored in blocks of 16 vertices, each array of a block contiguous, so that 8 or 16 vertices
// load as whole vectors. What this costs in accuracy, and how the sign pass keeps its signs exactly those of
// the float inputs anyway, is in contour/sign_pass.hpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir {

struct CompactViewGeometry {
    static constexpr std::size_t block = 16;
    /// A unit vector's component c is stored as round(c * unit).
    static constexpr float unit = 32767.0f;

    /// Positions (grid units) and normals of 16 vertices: 192 bytes, three cache lines.
    struct alignas(64) GeometryBlock {
        std::int16_t px[block], py[block], pz[block];
        std::int16_t nx[block], ny[block], nz[block];
    };
    /// d1 and k1, k2 of 16 vertices: 224 bytes.
    struct alignas(32) CurvatureBlock {
        std::int16_t ax[block], ay[block], az[block];
        float k1[block], k2[block];
    };

    Vec3 origin{0.0f};  // a position p is stored as round((p - origin) / step)
    float step = 1.0f;
    std::size_t vertices = 0;
    std::vector<GeometryBlock> geometry;    // ceil(vertices / 16) blocks, zeros past the last vertex
    std::vector<CurvatureBlock> curvature;  // as many, or none when made without curvature

    bool has_curvature() const { return !curvature.empty() || vertices == 0; }
};

namespace detail {

inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// round(c * unit) for a component of a unit vector (|c| <= 1, checked by the caller with near_unit).
inline std::int16_t unit_fixed(float c) {
    const float s = c * CompactViewGeometry::unit;
    return static_cast<std::int16_t>(std::lround(s));
}

/// Whether v is finite, of unit length within 1e-3 and has no component over 1 in magnitude (what the sign
/// pass's error bounds assume: then each stored component is within 0.5 / 32767 of the float; a vertex whose
/// normal or d1 is not is stored with a zero normal, which makes the sign pass decide it exactly).
inline bool near_unit(const Vec3& v) {
    const float l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    return std::isfinite(l2) && std::fabs(l2 - 1.0f) <= 1e-3f && std::fabs(v.x) <= 1.0f && std::fabs(v.y) <= 1.0f &&
           std::fabs(v.z) <= 1.0f;
}

}  // namespace detail

/// Fills `out` (reusing its memory) from positions and normals, and d1, k1, k2 when `curvature` is given.
/// A vertex with a non-finite input or a normal or d1 that is not unit gets a zero normal: the sign pass
/// evaluates such vertices from the float inputs.
inline void make_compact_view_geometry(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                       const PrincipalCurvatures* curvature, CompactViewGeometry& out) {
    using G = CompactViewGeometry;
    const std::size_t nv = positions.size(), nb = (nv + G::block - 1) / G::block;
    // The grid: centred on the box of the finite positions, its step such that every offset rounds into int16.
    double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};
    bool any = false;
    for (const Vec3& p : positions) {
        if (!detail::finite(p)) continue;
        for (int c = 0; c < 3; ++c) {
            const double x = static_cast<double>(p[c]);
            lo[c] = any ? std::min(lo[c], x) : x;
            hi[c] = any ? std::max(hi[c], x) : x;
        }
        any = true;
    }
    out.origin = Vec3(static_cast<float>(0.5 * (lo[0] + hi[0])), static_cast<float>(0.5 * (lo[1] + hi[1])),
                      static_cast<float>(0.5 * (lo[2] + hi[2])));
    // The extent is measured from the rounded origin and the step made a little larger than extent / 32766:
    // every finite offset rounds into [-32766, 32766], so no position is clamped (each is within half a step).
    double extent = 0.0;
    for (int c = 0; c < 3; ++c)
        extent =
            std::max({extent, hi[c] - static_cast<double>(out.origin[c]), static_cast<double>(out.origin[c]) - lo[c]});
    const double step = (extent * (1.0 + 1e-6)) / 32766.0;
    out.step = step >= 1e-30 ? static_cast<float>(step) : 1.0f;  // a single point (or a speck): any step will do
    out.vertices = nv;
    out.geometry.assign(nb, G::GeometryBlock{});
    if (curvature) out.curvature.assign(nb, G::CurvatureBlock{});
    else out.curvature.clear();
    const double inv_step = 1.0 / static_cast<double>(out.step);
    for (std::size_t i = 0; i < nv; ++i) {
        G::GeometryBlock& g = out.geometry[i / G::block];
        const std::size_t j = i % G::block;
        const Vec3& p = positions[i];
        const Vec3& n = normals[i];
        bool usable = detail::finite(p) && detail::near_unit(n);
        if (curvature) {
            G::CurvatureBlock& c = out.curvature[i / G::block];
            const Vec3& a = curvature->d1[i];
            const float k1 = curvature->k1[i], k2 = curvature->k2[i];
            usable = usable && detail::near_unit(a) && std::isfinite(k1) && std::isfinite(k2);
            if (usable) {
                c.ax[j] = detail::unit_fixed(a.x), c.ay[j] = detail::unit_fixed(a.y), c.az[j] = detail::unit_fixed(a.z);
                c.k1[j] = k1, c.k2[j] = k2;
            }
        }
        if (!usable) continue;  // zero normal: decided from the float inputs
        std::int16_t q[3];
        for (int c = 0; c < 3; ++c) {
            const double s = (static_cast<double>(p[c]) - static_cast<double>(out.origin[c])) * inv_step;
            q[c] = static_cast<std::int16_t>(std::clamp(std::lround(s), -32767L, 32767L));
        }
        g.px[j] = q[0], g.py[j] = q[1], g.pz[j] = q[2];
        g.nx[j] = detail::unit_fixed(n.x), g.ny[j] = detail::unit_fixed(n.y), g.nz[j] = detail::unit_fixed(n.z);
    }
}

}  // namespace zahir
