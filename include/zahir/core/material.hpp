#pragma once
// Material: the subset of Wavefront MTL that Zahir's renderers use.

#include <string>

#include "zahir/core/types.hpp"

namespace zahir {

struct Material {
    std::string name = "default";
    Vec3 diffuse{0.8f, 0.8f, 0.8f};   // Kd
    Vec3 specular{0.0f, 0.0f, 0.0f};  // Ks
    Vec3 ambient{0.0f, 0.0f, 0.0f};   // Ka
    float shininess = 1.0f;           // Ns, the Phong exponent
    float opacity = 1.0f;             // d (or 1 - Tr)
    std::string diffuse_texture;      // map_Kd, resolved against the .mtl's folder; empty when none
};

}  // namespace zahir
