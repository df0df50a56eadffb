#pragma once
// What the curvature estimate gives per vertex, and the tables it is computed from (surface/curvature.hpp).

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "zahir/core/types.hpp"

namespace zahir {

/// For each vertex, the face corners that touch it, in face order: corner 3f + j is corner j of face f.
/// Depends on the triangles only, so it survives a change of positions.
struct VertexCorners {
    std::vector<Index> offsets;  // size num_vertices + 1; vertex v owns corners[offsets[v] .. offsets[v + 1])
    std::vector<Index> corners;  // size 3 * num_faces

    std::span<const Index> of(std::size_t v) const {
        return std::span<const Index>(corners).subspan(offsets[v], offsets[v + 1] - offsets[v]);
    }
};

/// Mixed Voronoi areas: one per face corner (3f + j) and their sum per vertex. The vertex areas sum to the
/// surface's area.
struct PointAreas {
    std::vector<float> corner;
    std::vector<float> vertex;
};

/// Per-vertex marks for places where the estimate is a documented placeholder rather than a fit.
enum CurvatureFlag : std::uint8_t {
    curvature_ok = 0,
    curvature_no_area = 1,   // no face of positive area touches the vertex (isolated, or only degenerate faces):
                             // k1 = k2 = 0 and derivatives 0; d1, d2 are some tangent frame of the normal
    curvature_no_fit = 2,    // faces touch it, but none could be fitted (all singular): k1 = k2 = 0
    curvature_repaired = 4,  // a non-finite intermediate (never expected) was replaced by 0
};

/// Principal curvatures and directions per vertex.
struct PrincipalCurvatures {
    std::vector<float> k1, k2;        // k1 >= k2
    std::vector<Vec3> d1, d2;         // unit, tangent, d2 = n x d1
    std::vector<std::uint8_t> flags;  // CurvatureFlag bits

    std::size_t size() const { return k1.size(); }
    float mean(std::size_t v) const { return 0.5f * (k1[v] + k2[v]); }
    float gaussian(std::size_t v) const { return k1[v] * k2[v]; }
};

/// The derivative tensor C = grad II per vertex: (a, b, c, d) = (C111, C112, C122, C222) in (d1, d2).
struct CurvatureDerivatives {
    std::vector<std::array<float, 4>> c;

    std::size_t size() const { return c.size(); }
    /// sqrt(a^2 + 3b^2 + 3c^2 + d^2): independent of the directions' signs.
    float magnitude(std::size_t v) const {
        const auto& x = c[v];
        return std::sqrt(x[0] * x[0] + 3.0f * x[1] * x[1] + 3.0f * x[2] * x[2] + x[3] * x[3]);
    }
};

// View-dependent terms for one eye point, per vertex (DeCarlo et al. 2003), in ViewTerms
// (surface/view_terms.hpp). With v = normalize(eye - p),
// cos(theta) = n.v and w = the unit projection of v into the tangent plane:
//   kr   = II(w, w) = k1 cos^2(phi) + k2 sin^2(phi), phi the angle from d1 to w,
//   dwkr = D_w kr = C(w, w, w) - 2 tau_r^2 cot(theta), tau_r = II(w, n x w) (the perspective term drops out).
// Where v is along the normal (sin(theta) <= 1e-6) w is undefined: kr is set to the mean curvature (the mean of
// kr over all w) and dwkr to 0, finite by construction.

struct CurvatureOptions {
    unsigned threads = 0;  // 0: default_threads()
    /// Width sigma (model units) of the diffusion filter applied to curvature and then to its derivatives
    /// (fact sheet sec. 1.7); 0 keeps the raw per-vertex estimates.
    float smoothing_sigma = 0.0f;
};

}  // namespace zahir
