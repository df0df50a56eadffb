#pragma once
// The curvature buffer the GPU's sign pass and segments read: 12 floats a vertex, d1 (3), d2 (3), k1, k2 and the
// derivative tensor C (C111, C112, C122, C222), as surface/curvature's PrincipalCurvatures and
// CurvatureDerivatives hold them.

#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/surface/curvature/types.hpp"

namespace zahir::gpu {

inline constexpr std::size_t curvature_floats = 12;

/// The buffer's contents for `vertices` vertices; std::invalid_argument when the arrays have another size.
inline std::vector<float> pack_curvature(const PrincipalCurvatures& k, const CurvatureDerivatives& c,
                                         std::size_t vertices) {
    if (k.k1.size() != vertices || k.k2.size() != vertices || k.d1.size() != vertices || k.d2.size() != vertices ||
        c.c.size() != vertices)
        throw std::invalid_argument("zahir: GPU curvature: curvature of " + std::to_string(k.k1.size()) +
                                    " vertices and derivatives of " + std::to_string(c.c.size()) + " for " +
                                    std::to_string(vertices) + " vertices");
    std::vector<float> out(curvature_floats * vertices);
    for (std::size_t v = 0; v < vertices; ++v) {
        float* o = &out[curvature_floats * v];
        for (int j = 0; j < 3; ++j) o[j] = k.d1[v][j], o[3 + j] = k.d2[v][j];
        o[6] = k.k1[v], o[7] = k.k2[v];
        for (int j = 0; j < 4; ++j) o[8 + j] = c.c[v][static_cast<std::size_t>(j)];
    }
    return out;
}

}  // namespace zahir::gpu
