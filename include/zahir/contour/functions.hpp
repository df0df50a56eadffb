#pragma once
// Contour functions: the per-vertex scalars whose zero sets are line families, as small policy types.

#include <concepts>
#include <span>

#include <glm/geometric.hpp>

#include "zahir/contour/polyline.hpp"
#include "zahir/contour/view.hpp"

namespace zahir {

/// A line family defined as the zero set of a per-vertex function for a view. `values` writes one value per
/// vertex; `cull_back_faces` drops faces whose three corners all face away from the eye (n.v <= 0).
template <class F, class S>
concept ContourFunction = Surface<S> && requires(const F& f, const S& s, const ViewTerms& terms, std::span<float> out) {
    { F::family } -> std::convertible_to<LineFamily>;
    { F::cull_back_faces } -> std::convertible_to<bool>;
    f.values(s, terms, out);
};

/// A contour function with a test: a second per-vertex scalar, interpolated along the line, that must be
/// >= 0 where the line is kept (DeCarlo 2003's D_w kr > 0 for suggestive contours, kr >= 0 for contours).
template <class F, class S>
concept FilteredContourFunction = ContourFunction<F, S> && requires(const F& f, const S& s, const ViewTerms& terms,
                                                                    std::span<float> out) {
    f.tests(s, terms, out);
};

/// Occluding contours, all of them: the zero set of n.v, with no cull and no test ("contour_all").
/// The locally visible part (kr >= 0) needs curvature and is a filtered variant of this.
struct Silhouette {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;

    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
};

/// Isophotes: the zero set of n.l - level at the vertex normals, on front faces, with no test.
struct Isophote {
    static constexpr LineFamily family = LineFamily::isophote;
    static constexpr bool cull_back_faces = true;
    Vec3 light{0.0f, 0.0f, 1.0f};  // unit direction towards the light
    float level = 0.0f;

    template <Surface S>
    void values(const S& s, const ViewTerms&, std::span<float> out) const {
        const std::span<const Vec3> n = s.normals();
        for (std::size_t v = 0; v < n.size(); ++v) out[v] = glm::dot(n[v], light) - level;
    }
};

/// Where on an edge the zero lies: t in [0, 1] from the endpoint with value fa to the one with fb (opposite
/// signs, or fa == 0).
template <class Z>
concept ZeroCrossing = requires(const Z& z, float fa, float fb) {
    { z(fa, fb) } -> std::convertible_to<float>;
};

/// Linear interpolation of the function along the edge (what RTSC uses).
struct LinearCrossing {
    float operator()(float fa, float fb) const { return fa / (fa - fb); }
};

static_assert(ZeroCrossing<LinearCrossing>);

}  // namespace zahir
