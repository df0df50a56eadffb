#pragma once
// The view-dependent terms per vertex (DeCarlo et al. 2003): n.v, the radial curvature kr and its
// derivative D_w kr, for an eye point.
//
// (surface/view_terms.hpp). With v = normalize(eye - p),
// cos(theta) = n.v and w = the unit projection of v into the tangent plane:
//   kr   = II(w, w) = k1 cos^2(phi) + k2 sin^2(phi), phi the angle from d1 to w,
//   dwkr = D_w kr = C(w, w, w) - 2 tau_r^2 cot(theta), tau_r = II(w, n x w) (the perspective term drops out).
// Where v is along the normal (sin(theta) <= 1e-6) w is undefined: kr is set to the mean curvature (the mean of
// kr over all w) and dwkr to 0, finite by construction.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/face_math.hpp"
#include "zahir/surface/curvature/types.hpp"
#include "zahir/surface/view_terms.hpp"

namespace zahir {

/// The unit view vector v = normalize(eye - p) the view terms use; the normal where p is the eye.
inline Vec3 unit_view(const Vec3& p, const Vec3& n, const Vec3& eye) {
    const Vec3 view = eye - p;
    const float lv = glm::length(view);
    return lv > 0.0f ? view / lv : n;
}

/// kr, Dw kr and n.v at vertex i for an eye point (see ViewTerms): compute_view_terms' per-vertex step, also
/// what the frame extractor (contour/frame.hpp) evaluates at the few vertices its lines touch, so both give
/// the same bits.
inline VertexViewTerms vertex_view_terms(std::size_t i, std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv,
                                         const Vec3& eye);

/// The same terms at vertex i for the unit view vector `view` there: vertex_view_terms for an eye point, and
/// for an orthographic view the camera's direction towards the viewer, the same at every vertex. The formula
/// is one for both: along w the view vector of an eye point changes only along w itself (its tangential part
/// is (w - sin(theta) v) / distance projected, parallel to w), so only the turning normal turns w and Dw kr
/// has no term of the eye's distance (DeCarlo et al. 2004, Dw kr = C(w,w,w) + 2 K cot(theta) where kr = 0).
inline VertexViewTerms vertex_view_terms_for(std::size_t i, const Vec3& view, std::span<const Vec3> normals,
                                             const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv) {
    VertexViewTerms out;
    out.ndotv = glm::dot(normals[i], view);
    // In (d1, d2): w = (a, b) / sin(theta).
    const float a = glm::dot(view, curv.d1[i]), b = glm::dot(view, curv.d2[i]);
    const float s2 = a * a + b * b;
    const float k1 = curv.k1[i], k2 = curv.k2[i];
    if (!(s2 > 1e-12f)) {
        out.kr = 0.5f * (k1 + k2);
        out.dwkr = 0.0f;
        return out;
    }
    const float s = std::sqrt(s2);
    const float wa = a / s, wb = b / s;
    const auto& c = deriv.c[i];
    const float cwww = wa * wa * (wa * c[0] + 3.0f * wb * c[1]) + wb * wb * (3.0f * wa * c[2] + wb * c[3]);
    const float tau = (k2 - k1) * wa * wb;
    out.kr = k1 * wa * wa + k2 * wb * wb;
    out.dwkr = cwww - 2.0f * tau * tau * out.ndotv / s;
    return out;
}

inline VertexViewTerms vertex_view_terms(std::size_t i, std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv,
                                         const Vec3& eye) {
    return vertex_view_terms_for(i, unit_view(positions[i], normals[i], eye), normals, curv, deriv);
}

namespace detail {

/// out's three terms for vertices 0..nv-1, `at(i)` each, split over `threads`.
template <class At>
void fill_view_terms(std::size_t nv, unsigned threads, ViewTerms& out, At&& at) {
    out.ndotv.resize(nv), out.kr.resize(nv), out.dwkr.resize(nv);
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const VertexViewTerms t = at(i);
            out.ndotv[i] = t.ndotv;
            out.kr[i] = t.kr;
            out.dwkr[i] = t.dwkr;
        }
    });
}

}  // namespace detail

/// kr, Dw kr and n.v for an eye point, per vertex (see ViewTerms). Cheap enough to run every frame, but a
/// frame of lines needs them at few vertices: contour/frame.hpp's FrameExtractor computes them only there.
inline void compute_view_terms(std::span<const Vec3> positions, std::span<const Vec3> normals,
                               const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv, const Vec3& eye,
                               ViewTerms& out, unsigned threads = 0) {
    out.eye = eye;
    detail::fill_view_terms(positions.size(), threads, out,
                            [&](std::size_t i) { return vertex_view_terms(i, positions, normals, curv, deriv, eye); });
}

/// kr, Dw kr and n.v per vertex for an orthographic view: `towards_viewer` (unit) is v at every vertex. `eye`
/// (the camera's position) is kept in `out` for what measures depth from it.
inline void compute_view_terms_along(std::span<const Vec3> normals, const PrincipalCurvatures& curv,
                                     const CurvatureDerivatives& deriv, const Vec3& towards_viewer, const Vec3& eye,
                                     ViewTerms& out, unsigned threads = 0) {
    out.eye = eye;
    detail::fill_view_terms(normals.size(), threads, out, [&](std::size_t i) {
        return vertex_view_terms_for(i, towards_viewer, normals, curv, deriv);
    });
}

}  // namespace zahir
