#pragma once
// View and Light: what one frame is seen from and lit by.

#include <glm/geometric.hpp>

#include "zahir/render/camera.hpp"

namespace zahir::render {

/// A directional light fixed to the camera (a key light from the upper left, in front), and the scene's ambient.
struct Light {
    Vec3 direction = glm::normalize(Vec3(-0.4f, 0.5f, 0.77f));  // toward the light, view space
    Vec3 color{1.0f};
    Vec3 ambient{0.2f};  // reflected with Kd, plus the material's own Ka
};

struct View {
    Camera camera;
    int width = 512;
    int height = 512;
    Light light;

    float aspect() const { return float(width) / float(height); }
};

}  // namespace zahir::render
