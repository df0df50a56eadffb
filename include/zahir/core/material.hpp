#pragma once
// Material: the subset of Wavefront MTL that Zahir's renderers use.

#include <memory>
#include <string>

#include "zahir/core/image.hpp"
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
    std::string library;              // the .mtl file the material was read from; empty when none
    // The diffuse image already decoded (a glTF image embedded in the file, an MD2 skin): renderers use it
    // instead of reading diffuse_texture. Shared, so copies of the material do not copy pixels.
    std::shared_ptr<const Image> diffuse_image;
};

}  // namespace zahir
