#pragma once
// Camera: look-at and perspective (or orthographic), framing a bounding sphere by default, orbiting by azimuth and
// elevation.

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/types.hpp"

namespace zahir::render {

struct Camera {
    Vec3 eye{0.0f, 0.0f, 3.0f};
    Vec3 target{0.0f};
    Vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y = 30.0f;  // vertical field of view, degrees
    float near_plane = 0.1f;
    float far_plane = 10.0f;
    // Above 0: an orthographic camera whose picture spans this many model units vertically (fov_y unused;
    // the eye still says where the camera is, so depth and the shaders' view vector are as in perspective).
    float ortho_height = 0.0f;

    glm::mat4 view() const { return glm::lookAt(eye, target, up); }
    glm::mat4 projection(float aspect) const {
        if (ortho_height > 0.0f) {
            const float h = ortho_height / 2.0f, w = h * aspect;
            return glm::ortho(-w, w, -h, h, near_plane, far_plane);
        }
        return glm::perspective(glm::radians(fov_y), aspect, near_plane, far_plane);
    }

    /// Near and far planes that hold `sphere` from the current eye, with a margin so nothing is clipped.
    void fit_depth(const BoundingSphere& sphere) {
        const float d = glm::length(sphere.center - eye);
        const float r = std::max(sphere.radius, 1e-6f);
        far_plane = d + 1.05f * r;
        near_plane = std::max(d - 1.05f * r, far_plane * 1e-3f);
    }
};

/// A camera looking at the sphere's centre from azimuth (degrees about +Y, 0 on +Z, positive toward +X) and
/// elevation (degrees above the XZ plane), at the distance where the sphere just fits the narrower of the two
/// fields of view, with a 5% margin.
inline Camera frame_sphere(const BoundingSphere& sphere, float aspect, float azimuth = 0.0f, float elevation = 0.0f,
                           float fov_y = 30.0f) {
    const float half_y = glm::radians(fov_y) / 2.0f;
    const float half_x = std::atan(std::tan(half_y) * aspect);
    const float r = std::max(sphere.radius, 1e-6f);
    const float distance = 1.05f * r / std::sin(std::min(half_x, half_y));
    const float az = glm::radians(azimuth), el = glm::radians(std::clamp(elevation, -89.0f, 89.0f));
    const Vec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    Camera c;
    c.target = sphere.center;
    c.eye = sphere.center + distance * dir;
    c.up = Vec3(0.0f, 1.0f, 0.0f);
    c.fov_y = fov_y;
    c.fit_depth(sphere);
    return c;
}

}  // namespace zahir::render
