#pragma once
// ViewTerms: the per-vertex quantities of one view, computed once per frame and shared by every line family.

#include <vector>

#include "zahir/core/types.hpp"

namespace zahir {

/// Per-vertex, for one eye point. `ndotv` is always there (contour/view.hpp computes it alone); `kr` and
/// `dwkr` come with curvature (surface/curvature.hpp's compute_view_terms) and are empty otherwise.
struct ViewTerms {
    Vec3 eye{0.0f};
    std::vector<float> ndotv;  // n . v, v = normalize(eye - p)
    std::vector<float> kr;     // radial curvature, k1 cos^2 phi + k2 sin^2 phi (DeCarlo 2003)
    std::vector<float> dwkr;   // its derivative along w, the projected view direction
};

/// The same three terms at one vertex: what a family's per-vertex value and test are made of (the frame
/// extractor of contour/frame.hpp computes them only at the vertices its lines touch).
struct VertexViewTerms {
    float ndotv = 0.0f;
    float kr = 0.0f;
    float dwkr = 0.0f;
};

}  // namespace zahir
