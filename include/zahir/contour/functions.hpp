#pragma once
// Contour functions: the per-vertex scalars whose zero sets are line families, as small policy types.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/polyline.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/core/parallel.hpp"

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
concept FilteredContourFunction = ContourFunction<F, S> &&
    requires(const F& f, const S& s, const ViewTerms& terms, std::span<float> out) {
    f.tests(s, terms, out);
};

/// A line family made of per-face segments rather than the zero set of one per-vertex function (ridges,
/// valleys, principal highlights: contour/ridges.hpp): `lines` returns the chained polylines for a view.
template <class F, class S>
concept SegmentFamily = Surface<S> && requires(const F& f, const S& s, const ViewTerms& terms) {
    { F::family } -> std::convertible_to<LineFamily>;
    { f.lines(s, terms) } -> std::same_as<std::vector<Polyline>>;
};

/// Where the frame path (contour/frame_extractor.hpp) reads the sign of a family's value at each vertex: the sign
/// pass's bit of n.v or of kr sin^2 theta (a promise that the value has that sign at every vertex: the sign pass's
/// vector loops then decide it, and value_at runs only at the vertices of crossed faces), or `value`: value_at
/// itself, evaluated at every vertex (any per-vertex expression of n.v, kr and D_w kr).
enum class SignSource { ndotv, kr_sin2, value };

/// A contour function the frame extractor can take: its value (and test, if it has one) at a vertex from that
/// vertex's n.v, kr and D_w kr alone, with the sign of the value given by `sign_source`. Its `values` and
/// `tests` over all vertices, where it has them, are these same per-vertex expressions, so both paths give the
/// same bits. contour/frame_extractor.hpp's FrameFunction lists the members the frame path reads.
template <class F>
concept SignPassFunction = requires(const F& f, const VertexViewTerms& t) {
    { F::sign_source } -> std::convertible_to<SignSource>;
    { f.value_at(t) } -> std::convertible_to<float>;
};
template <class F>
concept FilteredSignPassFunction = SignPassFunction<F> && requires(const F& f, const VertexViewTerms& t) {
    { f.test_at(t) } -> std::convertible_to<float>;
};

/// The view terms a family needs beyond n.v: curvature-based families ask for kr and D_w kr, which the caller
/// computes once per view with the surface's curvature (SurfaceBase::view_terms(eye)).
template <class F>
inline constexpr bool needs_curvature = requires {
    requires F::needs_curvature;
};

/// A family the frame path takes (contour/frame_extractor.hpp's FrameExtractor, ContourExtractor without view
/// terms, gpu/frame.hpp's GpuFrame): the built-in Silhouette, LocallyVisibleSilhouette, SuggestiveContour and
/// SuggestiveHighlight, and any type of yours with the same members, which goes through the same code:
/// - `static constexpr LineFamily family` and `static constexpr bool cull_back_faces` (as a ContourFunction);
/// - `float value_at(const VertexViewTerms& t) const`: the value at a vertex from its n.v (t.ndotv) alone or, with
///   `static constexpr bool needs_curvature = true`, from n.v, kr and D_w kr too; the lines are its zero set;
/// - `static constexpr SignSource sign_source`: where the face scan reads the value's sign (SignSource::value:
///   value_at at every vertex; ndotv or kr_sin2: the sign pass's bit, when the value has that sign everywhere);
/// - optionally `float test_at(const VertexViewTerms& t) const`, the test (the line is kept where the
///   interpolated test is >= 0: FilteredSignPassFunction), and a `TestRule rule` member (where, TestRule).
/// contour/family_checks.hpp's check_frame_function names the member a type lacks.
template <class F>
concept FrameFunction = SignPassFunction<F> && requires {
    { F::family } -> std::convertible_to<LineFamily>;
    { F::cull_back_faces } -> std::convertible_to<bool>;
};

namespace detail {
inline void require_curvature_terms(const ViewTerms& terms, std::size_t n) {
    if (terms.kr.size() != n || terms.dwkr.size() != n)
        throw std::invalid_argument(
            "zahir: this line family needs kr and Dw kr in its ViewTerms: compute them with "
            "surface.view_terms(eye), not the n.v-only compute_view_terms()");
}

/// kr sin^2 theta (RTSC's kr_s): the suggestive contours' and highlights' value, the locally visible
/// contour's test.
inline float kr_sin2(const VertexViewTerms& t) { return t.kr * (1.0f - t.ndotv * t.ndotv); }

/// A family's feature size as given to its constructor: thresholds are in its units, so it must be the
/// surface's (surface.feature_size()); 0, a negative or a non-finite value is a mistake, refused here.
inline float checked_feature_size(float fs, const char* family) {
    if (!(fs > 0.0f) || !std::isfinite(fs))
        throw std::invalid_argument(std::string("zahir: ") + family + ": feature size " + std::to_string(fs) +
                                    " (it must be the surface's, surface.feature_size(), > 0 and finite)");
    return fs;
}

/// sign sin(theta) Dw kr - t cos(theta): suggestive contours (sign +1) and highlights (-1).
inline float suggestive_test(const VertexViewTerms& t, float sign, float threshold) {
    const float c = t.ndotv;
    const float s = std::sqrt(std::max(0.0f, 1.0f - c * c));
    return sign * s * t.dwkr - threshold * c;
}

/// out[v] = f(n.v, kr, Dw kr at v) for every vertex, split over default_threads().
template <class F>
void per_vertex_terms(const ViewTerms& terms, std::span<float> out, F&& f) {
    require_curvature_terms(terms, out.size());
    parallel_for(
        out.size(), 0,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t v = begin; v < end; ++v)
                out[v] = f(VertexViewTerms{terms.ndotv[v], terms.kr[v], terms.dwkr[v]});
        },
        16384);
}

}  // namespace detail

/// Occluding contours, all of them: the zero set of n.v, with no cull and no test ("contour_all").
/// The locally visible part (kr >= 0) needs curvature and is a filtered variant of this.
struct Silhouette {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;
    static constexpr SignSource sign_source = SignSource::ndotv;

    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
    float value_at(const VertexViewTerms& t) const { return t.ndotv; }
};

/// Occluding contours where they can be seen locally: n.v = 0 kept where kr >= 0 (the interpolated kr sin^2
/// theta, as RTSC's "contour"). Contour points with kr < 0 are always hidden by the surface next to them.
struct LocallyVisibleSilhouette {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;
    static constexpr bool needs_curvature = true;
    static constexpr SignSource sign_source = SignSource::ndotv;

    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
    template <Surface S>
    void tests(const S&, const ViewTerms& terms, std::span<float> out) const {
        detail::per_vertex_terms(terms, out, detail::kr_sin2);
    }
    float value_at(const VertexViewTerms& t) const { return t.ndotv; }
    float test_at(const VertexViewTerms& t) const { return detail::kr_sin2(t); }
};

/// Where a filtered family keeps its line, from the interpolated test (the numerator of RTSC's ratio) and n.v
/// (its denominator) at each point:
/// - `nonnegative` (Zahir's rule): test >= 0;
/// - `rtsc` (RTSC 1.6's rule): test / n.v >= 0, i.e. test and n.v of the same sign. Where n.v > 0 the two agree;
///   on the back-facing part of a partly back-facing face (n.v < 0) RTSC keeps the points with test < 0 and drops
///   those with test >= 0, which Zahir's rule does the other way round. Cuts fall at the zero of whichever of
///   the two changed sign between a kept and a dropped point.
enum class TestRule { nonnegative, rtsc };

/// The zero set of kr sin^2 theta on front faces, kept where Sign sin(theta) D_w kr - (threshold / fs^2)
/// cos(theta) >= 0: suggestive contours for Sign = +1, suggestive highlights for Sign = -1 (the two aliases
/// below), fs the surface's feature size. The feature size has no default (a default of 1 silently scaled
/// every threshold by the mesh's size): `SuggestiveContour{surface.feature_size()}`.
template <int Sign>
struct SuggestiveLine {
    static constexpr LineFamily family = Sign > 0 ? LineFamily::suggestive : LineFamily::suggestive_highlight;
    static constexpr bool cull_back_faces = true;
    static constexpr bool needs_curvature = true;
    static constexpr SignSource sign_source = SignSource::kr_sin2;
    static constexpr float default_threshold = Sign > 0 ? 0.01f : 0.02f;  // RTSC's defaults
    float feature_size;
    float threshold = default_threshold;
    TestRule rule = TestRule::nonnegative;  // TestRule::rtsc: RTSC's test / n.v >= 0 (see TestRule)

    explicit SuggestiveLine(float feature_size_, float threshold_ = default_threshold,
                            TestRule rule_ = TestRule::nonnegative)
        : feature_size(
              detail::checked_feature_size(feature_size_, Sign > 0 ? "SuggestiveContour" : "SuggestiveHighlight")),
          threshold(threshold_),
          rule(rule_) {}

    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        detail::per_vertex_terms(terms, out, detail::kr_sin2);
    }
    template <Surface S>
    void tests(const S&, const ViewTerms& terms, std::span<float> out) const {
        detail::per_vertex_terms(terms, out, [this](const VertexViewTerms& t) { return test_at(t); });
    }
    float value_at(const VertexViewTerms& t) const { return detail::kr_sin2(t); }
    float test_at(const VertexViewTerms& t) const {
        return detail::suggestive_test(t, static_cast<float>(Sign), threshold / (feature_size * feature_size));
    }

    /// DeCarlo et al. 2004's fade, as RTSC computes it: alpha = r / (r + 0.03 / fs^2) with r = tan(theta) D_w kr
    /// (less the threshold) at the point; 1 where the ratio cannot be formed. Changes opacity, never geometry.
    float fade(const LinePoint& p) const {
        if (!(p.ndotv > 0.0f)) return 1.0f;
        const float r = std::max(0.0f, p.test / p.ndotv);
        const float k = 0.03f / (feature_size * feature_size);
        return r / (r + k);
    }
};

/// Suggestive contours (DeCarlo et al. 2003): kr = 0 where D_w kr > 0, on front faces. As in RTSC, the zero
/// set is taken of kr sin^2 theta (the same curve, better conditioned) and the test is
/// sin(theta) D_w kr - (threshold / fs^2) cos(theta) >= 0, i.e. tan(theta) D_w kr > threshold / fs^2 where
/// the surface faces the eye, with RTSC's default threshold 0.01.
/// (RTSC also keeps, on partly back-facing faces, pieces where both that numerator and cos(theta) are
/// negative, and drops those where the numerator is >= 0 and cos(theta) < 0: TestRule::rtsc does the same.)
using SuggestiveContour = SuggestiveLine<1>;

/// Suggestive highlights (DeCarlo and Rusinkiewicz 2007): kr = 0 where D_w kr < 0 (maxima of n.v along w), on
/// front faces; the same zero set as suggestive contours (kr sin^2 theta), with RTSC's test
/// -sin(theta) D_w kr - (threshold / fs^2) cos(theta) >= 0 and default threshold 0.02.
using SuggestiveHighlight = SuggestiveLine<-1>;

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
/// signs, or fa == 0). A rule either reads the two values alone, or also the function's derivatives along the
/// edge, da and db (df/dt at each end, t running from a to b): the extractor then estimates vertex gradients.
template <class Z>
concept HermiteZeroCrossing = requires(const Z& z, float fa, float fb, float da, float db) {
    { z(fa, fb, da, db) } -> std::convertible_to<float>;
};
template <class Z>
concept ZeroCrossing = HermiteZeroCrossing<Z> || requires(const Z& z, float fa, float fb) {
    { z(fa, fb) } -> std::convertible_to<float>;
};

/// Linear interpolation of the function along the edge (what RTSC uses).
struct LinearCrossing {
    float operator()(float fa, float fb) const { return fa / (fa - fb); }
};

/// The zero of the cubic Hermite interpolant of (fa, da) and (fb, db) on [0, 1]: exact for a function that is
/// cubic along the edge, where the linear rule is exact only for a linear one. Where the cubic has several zeros
/// between opposite-signed ends, the one found is in the bracket Newton's method keeps from the linear estimate;
/// bisection takes over whenever a Newton step leaves the bracket, so the result is always a sign change of the
/// cubic in [0, 1].
struct HermiteCrossing {
    static double cubic(double t, double fa, double fb, double da, double db, double& slope) {
        const double t2 = t * t, t3 = t2 * t;
        slope = (6 * t2 - 6 * t) * fa + (3 * t2 - 4 * t + 1) * da + (6 * t - 6 * t2) * fb + (3 * t2 - 2 * t) * db;
        return (2 * t3 - 3 * t2 + 1) * fa + (t3 - 2 * t2 + t) * da + (3 * t2 - 2 * t3) * fb + (t3 - t2) * db;
    }
    float operator()(float fa, float fb, float da, float db) const {
        if (fa == 0.0f) return 0.0f;
        if (fb == 0.0f) return 1.0f;
        if (!std::isfinite(da) || !std::isfinite(db)) return LinearCrossing{}(fa, fb);
        double lo = 0.0, hi = 1.0;  // h(lo) has fa's sign, h(hi) fb's
        double t = static_cast<double>(fa) / (static_cast<double>(fa) - fb);
        for (int it = 0; it < 60 && hi - lo > 1e-9; ++it) {
            double slope = 0.0;
            const double h = cubic(t, fa, fb, da, db, slope);
            if (h == 0.0) return static_cast<float>(t);
            ((h > 0.0) == (fa > 0.0f) ? lo : hi) = t;
            const double next = slope != 0.0 ? t - h / slope : lo - 1.0;
            if (next > lo && next < hi && std::abs(next - t) < 1e-12) return static_cast<float>(next);
            t = next > lo && next < hi ? next : 0.5 * (lo + hi);
        }
        return static_cast<float>(t);
    }
};

static_assert(ZeroCrossing<LinearCrossing> && !HermiteZeroCrossing<LinearCrossing>);
static_assert(ZeroCrossing<HermiteCrossing> && HermiteZeroCrossing<HermiteCrossing>);

}  // namespace zahir
