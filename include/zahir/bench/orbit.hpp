#pragma once
// The views line-drawing benchmarks use, for Zahir's own rows and for comparisons with other programs on the same
// meshes (issue 16 measured RTSC 1.6 with these): eyes on a circle around the bounding sphere.

#include <cmath>
#include <numbers>
#include <vector>

#include "zahir/contour/view.hpp"
#include "zahir/core/bounding_sphere.hpp"

namespace zahir::bench {

/// `count` eyes at `distance` bounding radii from the sphere's centre, `elevation_deg` degrees above its
/// equator (+Y up), at azimuths 0, 360 / count, ... degrees about +Y (0 on +Z, then toward +X); no light.
inline std::vector<LineView> orbit_views(const BoundingSphere& sphere, int count = 16, float distance = 3.0f,
                                         float elevation_deg = 15.0f) {
    std::vector<LineView> out;
    const double el = elevation_deg * std::numbers::pi / 180.0;
    for (int k = 0; k < count; ++k) {
        const double az = 2.0 * std::numbers::pi * k / count;
        const Vec3 dir(static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)),
                       static_cast<float>(std::cos(el) * std::cos(az)));
        out.push_back({sphere.center + distance * sphere.radius * dir, {}});
    }
    return out;
}

}  // namespace zahir::bench
