// The frame path (contour/extractor.hpp's FrameExtractor, contour/sign_pass.hpp) against the generic one: the
// same polylines for silhouettes, locally visible silhouettes, suggestive contours and highlights on a torus, a
// sphere and Spot, from several eyes; the sign pass against the exact per-vertex signs.

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

std::vector<LineView> eyes_around(const StaticSurface& s) {
    const auto b = s.bounding_sphere();
    std::vector<LineView> out;
    for (int k = 0; k < 6; ++k) {
        const float a = 0.9f * static_cast<float>(k) + 0.3f;
        const Vec3 dir = glm::normalize(Vec3(std::cos(a), std::sin(a), 0.6f - 0.25f * static_cast<float>(k)));
        out.push_back({b.center + (2.5f + 0.4f * static_cast<float>(k)) * b.radius * dir, {}});
    }
    return out;
}

/// Same chain structure (count, closed, length, edges, faces) and points within `tol` of each other. The two paths
/// evaluate the same per-vertex expressions, so the points are expected to agree bit for bit; `tol` (given by the
/// caller, a millionth of the model's size) only allows for the compiler evaluating an expression differently in
/// the two inlined contexts.
void check_same_lines(const std::vector<Polyline>& a, const std::vector<Polyline>& b, float tol) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].family == b[i].family);
        CHECK(a[i].closed == b[i].closed);
        REQUIRE(a[i].points.size() == b[i].points.size());
        for (std::size_t j = 0; j < a[i].points.size(); ++j) {
            const LinePoint &p = a[i].points[j], &q = b[i].points[j];
            CHECK(p.edge == q.edge);
            CHECK(p.face == q.face);
            CHECK(glm::distance(p.position, q.position) <= tol);
            CHECK(std::abs(p.value - q.value) <= 1e-6f);  // values of order 1 (n.v) or fs^-2 kr sin^2: rounding
            CHECK(std::abs(p.test - q.test) <= 1e-6f * (1.0f + std::abs(p.test)));
            CHECK(std::abs(p.ndotv - q.ndotv) <= 1e-6f);
        }
    }
}

/// Every family of the frame path against ContourExtractor on the full curvature view terms, for each eye.
/// Returns the number of points compared per family, so the caller can check the comparison is not vacuous.
std::vector<std::size_t> compare_frame_with_generic(const StaticSurface& s) {
    const float fs = s.feature_size();
    const float tol = 1e-6f * s.bounding_sphere().radius;
    const FrameExtractor<> frame({Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs},
                                  SuggestiveHighlight{fs}});
    std::vector<std::size_t> points(4, 0);
    for (const LineView& view : eyes_around(s)) {
        const ViewTerms terms = s.view_terms(view.eye);
        const auto fast = frame.extract(s, view);
        REQUIRE(fast.size() == 4);
        const std::vector<Polyline> generic[4] = {
            ContourExtractor<Silhouette>().extract(s, view, terms),
            ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms),
            ContourExtractor<SuggestiveContour>(SuggestiveContour{fs}).extract(s, view, terms),
            ContourExtractor<SuggestiveHighlight>(SuggestiveHighlight{fs}).extract(s, view, terms),
        };
        for (int k = 0; k < 4; ++k) {
            CAPTURE(k);
            check_same_lines(fast[static_cast<std::size_t>(k)], generic[k], tol);
            points[static_cast<std::size_t>(k)] += count_points(generic[k]);
        }
        // The single-family path (ContourExtractor without view terms) is the frame path too.
        check_same_lines(ContourExtractor<SuggestiveContour>(SuggestiveContour{fs}).extract(s, view), generic[2], tol);
    }
    return points;
}

}  // namespace

TEST_CASE("Frame path: the same lines as the generic path on a torus, every family, six eyes") {
    const StaticSurface s(test::torus(96, 64));
    const auto points = compare_frame_with_generic(s);
    // A torus has silhouettes from every eye and suggestive contours on its inner, saddle-shaped part.
    CHECK(points[0] > 500);
    CHECK(points[1] > 200);
    CHECK(points[2] > 50);
}

TEST_CASE("Frame path: the same lines as the generic path on a sphere (silhouettes only, no suggestive lines)") {
    const StaticSurface s(test::icosphere(4));
    const auto points = compare_frame_with_generic(s);
    CHECK(points[0] > 500);
    CHECK(points[2] == 0);  // kr > 0 everywhere on a sphere
}

TEST_CASE("Frame path: the same lines as the generic path on Spot") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const auto points = compare_frame_with_generic(loaded.surface);
    CHECK(points[0] > 300);
    CHECK(points[2] > 50);
    CHECK(points[3] > 20);
}

TEST_CASE("Frame path without curvature: silhouettes equal those from compute_view_terms") {
    const StaticSurface s(test::torus(80, 50));
    const FrameExtractor<> frame({Silhouette{}});
    for (const LineView& view : eyes_around(s)) {
        const auto generic = ContourExtractor<Silhouette>().extract(s, view, compute_view_terms(s, view));
        const auto fast = frame.extract(s, view);
        check_same_lines(fast[0], generic, 1e-6f * s.bounding_sphere().radius);
        check_same_lines(ContourExtractor<Silhouette>().extract(s, view), generic, 1e-6f * s.bounding_sphere().radius);
        CHECK(count_points(generic) > 100);
    }
    // Without curvature the surface's curvature caches are never filled.
    CHECK(s.cache_counts().curvature == 0);
}

TEST_CASE("Sign pass: every vertex's byte is the one the exact per-vertex terms give") {
    // The vector pass decides from N = n.(eye - p) and (k1 - k2)(d1.(eye - p))^2 + k2(|eye - p|^2 - N^2) and hands
    // near-zero cases to the exact terms: no vertex may differ, including one the eye is placed on (n.v = 0 there,
    // and |eye - p| = 0) and eyes along a vertex normal (sin theta = 0).
    const StaticSurface s(test::torus(40, 30));
    const auto& curv = s.curvature();
    const auto& deriv = s.curvature_derivatives();
    const auto p = s.positions();
    const auto n = s.normals();
    std::vector<LineView> views = eyes_around(s);
    views.push_back({p[17], {}});
    views.push_back({p[101] + 2.0f * n[101], {}});
    views.push_back({p[333] - 0.5f * n[333], {}});
    for (const bool kr : {false, true}) {
        for (const LineView& view : views) {
            const SignPassInput in{p, n, kr ? &curv : nullptr, kr ? &deriv : nullptr, view.eye};
            std::vector<std::uint8_t> bits(p.size());
            sign_pass(in, bits, 1);
            std::size_t differ = 0, kr_positive = 0, front = 0;
            for (std::size_t v = 0; v < p.size(); ++v) {
                differ += bits[v] != detail::exact_sign_byte(in, v);
                kr_positive += (bits[v] & sign_bits::kr_sin2_nonnegative) != 0;
                front += (bits[v] & sign_bits::front) != 0;
            }
            CHECK(differ == 0);
            CHECK(front > 0);
            CHECK(front < p.size());
            if (kr) CHECK((kr_positive > 0 && kr_positive < p.size()));  // the torus has both signs of kr
        }
    }
}

#if ZAHIR_HAS_SIMD
TEST_CASE("simd::load_xyz4 reads what store_xyz4 writes") {
    float a[12];
    for (int i = 0; i < 12; ++i) a[i] = static_cast<float>(i);
    simd::F4 x, y, z;
    simd::load_xyz4(a, x, y, z);
    for (int k = 0; k < 4; ++k) {
        CHECK(x[k] == static_cast<float>(3 * k));
        CHECK(y[k] == static_cast<float>(3 * k + 1));
        CHECK(z[k] == static_cast<float>(3 * k + 2));
    }
    float b[12] = {};
    simd::store_xyz4(b, x, y, z);
    for (int i = 0; i < 12; ++i) CHECK(b[i] == a[i]);
    CHECK(simd::any(simd::I4{0, 0, -1, 0}));
    CHECK(!simd::any(simd::I4{}));
    CHECK(simd::abs(simd::F4{-1.5f, 2.0f, -0.0f, 0.0f})[0] == 1.5f);
}
#endif
