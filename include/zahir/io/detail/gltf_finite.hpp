#pragma once
// Finiteness checks for glTF numbers. glTF 2.0 (sec. 3.6.2.1) forbids NaN and infinities in accessors; one NaN
// position made bounding_sphere spin and an infinite key wrote `null` into JSON. Accessor floats are checked as
// they are decoded; the JSON's own numbers that become floats (node transforms, colour factors) are checked to
// be finite and inside float's range, since converting a larger double to float is undefined behaviour.

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/core/error.hpp"

namespace zahir::io::detail {

/// Throws LoadError(file, "WHAT: element E component C is not finite (VALUE)") at the first NaN or infinity.
inline void check_finite(std::span<const float> values, std::size_t components, const std::string& file,
                         const std::string& what) {
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
            throw LoadError(file, what + ": element " + std::to_string(i / components) + " component " +
                                      std::to_string(i % components) + " is not finite (" +
                                      (std::isnan(values[i]) ? "NaN"
                                       : values[i] > 0       ? "inf"
                                                             : "-inf") +
                                      ")");
}

/// The JSON numbers that become floats: each node's matrix, translation, rotation and scale, each material's
/// base colour factor. Throws LoadError naming the node or material and the field.
inline void check_gltf_json_floats(const tinygltf::Model& m, const std::string& file) {
    const auto check = [&](const std::vector<double>& xs, const std::string& what) {
        for (std::size_t i = 0; i < xs.size(); ++i)
            if (!(std::abs(xs[i]) <= double(std::numeric_limits<float>::max())))
                throw LoadError(file, what + "[" + std::to_string(i) + "] is " +
                                          (std::isfinite(xs[i]) ? "beyond float range" : "not finite"));
    };
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
        const auto& n = m.nodes[i];
        const std::string node = "node " + std::to_string(i);
        check(n.matrix, node + " matrix");
        check(n.translation, node + " translation");
        check(n.rotation, node + " rotation");
        check(n.scale, node + " scale");
    }
    for (std::size_t i = 0; i < m.materials.size(); ++i)
        check(m.materials[i].pbrMetallicRoughness.baseColorFactor,
              "material " + std::to_string(i) + " baseColorFactor");
}

}  // namespace zahir::io::detail
