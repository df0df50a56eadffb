#pragma once
// Curvature, derivatives and view terms for any zahir::Surface (templates over the Surface concept).

#include <span>

#include "zahir/core/concepts.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/derivatives.hpp"
#include "zahir/surface/curvature/point_areas.hpp"
#include "zahir/surface/curvature/principal.hpp"
#include "zahir/surface/curvature/radial.hpp"
#include "zahir/surface/curvature/smoothing.hpp"
#include "zahir/surface/curvature/types.hpp"
#include "zahir/surface/curvature/vertex_corners.hpp"
#include "zahir/surface/normals_max1999.hpp"
#include "zahir/surface/view_terms.hpp"

namespace zahir {

/// Everything curvature-related for one surface at one time.
struct SurfaceCurvature {
    VertexCorners corners;
    PointAreas areas;
    PrincipalCurvatures curvature;
    CurvatureDerivatives derivatives;
};

/// Computes areas, curvature and derivatives (smoothed when options.smoothing_sigma > 0: curvature is smoothed,
/// derivatives are fitted to the smoothed curvature and smoothed in turn, as RTSC does).
template <Surface S>
SurfaceCurvature compute_curvature(const S& surface, const CurvatureOptions& options = {}) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Vec3> n = surface.normals();
    const std::span<const Triangle> t = surface.triangles();
    SurfaceCurvature out;
    out.corners = build_vertex_corners(p.size(), t);
    compute_areas_and_curvatures(p, n, t, out.corners, out.areas, out.curvature, options.threads);
    if (options.smoothing_sigma > 0.0f) {
        PrincipalCurvatures smoothed;
        smooth_principal_curvatures(p, n, t, out.corners, out.areas, options.smoothing_sigma, out.curvature, smoothed,
                                    options.threads);
        out.curvature = std::move(smoothed);
    }
    compute_curvature_derivatives(p, n, t, out.corners, out.areas, out.curvature, out.derivatives, options.threads);
    if (options.smoothing_sigma > 0.0f) {
        CurvatureDerivatives smoothed;
        smooth_curvature_derivatives(p, n, t, out.corners, out.areas, options.smoothing_sigma, out.curvature,
                                     out.derivatives, smoothed, options.threads);
        out.derivatives = std::move(smoothed);
    }
    return out;
}

/// View terms for any Surface, given its curvature.
template <Surface S>
ViewTerms view_terms(const S& surface, const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv,
                     const Vec3& eye, unsigned threads = 0) {
    ViewTerms out;
    compute_view_terms(surface.positions(), surface.normals(), curv, deriv, eye, out, threads);
    return out;
}

}  // namespace zahir
