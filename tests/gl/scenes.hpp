#pragma once
// Scenes the GL tests draw: a unit sphere seen down -Z, and Spot in every style.

#include <cmath>

#include "../unit/support.hpp"
#include "zahir/render/pipeline.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::test {

using Egl = gl::EglBackend;
template <class S>
using Shaded = render::Pipeline<Egl, render::ShadePass<Egl, S>>;

/// A unit icosphere at the origin (level 5: 20480 faces, edges about 0.04 long) seen from (0, 0, distance)
/// with a 30-degree vertical field of view, so view space is world space shifted by -distance along z.
struct SphereScene {
    StaticSurface surface{icosphere(5, 1.0f)};
    float distance = 4.0f;
    render::View view(int width, int height) const {
        render::View v;
        v.width = width;
        v.height = height;
        v.camera.eye = Vec3(0, 0, distance);
        v.camera.target = Vec3(0);
        v.camera.up = Vec3(0, 1, 0);
        v.camera.fov_y = 30.0f;
        v.camera.fit_depth(surface.bounding_sphere());
        return v;
    }
    /// The view ray through the centre of pixel (x, y) (y down, as images are stored), in view space.
    static Vec3 ray(const render::View& v, int x, int y) {
        const float t = std::tan(glm::radians(v.camera.fov_y) / 2.0f);
        const float nx = (float(x) + 0.5f) / float(v.width) * 2.0f - 1.0f;
        const float ny = 1.0f - (float(y) + 0.5f) / float(v.height) * 2.0f;
        return glm::normalize(Vec3(nx * t * v.aspect(), ny * t, -1.0f));
    }
    /// Where the ray meets the exact unit sphere centred at (0, 0, -distance) in view space, if it does.
    std::optional<Vec3> hit(Vec3 dir) const {
        const Vec3 c(0, 0, -distance);
        const float b = glm::dot(dir, c);
        const float disc = b * b - (glm::dot(c, c) - 1.0f);
        if (disc < 0) return std::nullopt;
        return dir * (b - std::sqrt(disc));
    }
};

}  // namespace zahir::test
