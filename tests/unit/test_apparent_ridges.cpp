// Apparent ridges (contour/apparent_ridges.hpp) against known answers: on a sphere q1 = 1 / (r^2 cos^2 theta) with
// t1 along w and the lines only next to the contour; on a parabolic cylinder seen from above its axis, the line
// along the axis; chains consistent; the family through ContourExtractor.

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "support.hpp"
#include "zahir/contour/apparent_ridges.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// The parabolic cylinder z = -s x^2 / 2 over [-1, 1]^2, n x n vertices, CCW seen from +z.
mesh::PolygonSoup parabolic_cylinder(int n, double s) {
    mesh::PolygonSoup soup;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * j / (n - 1);
            soup.positions.emplace_back(x, y, -0.5 * s * x * x);
        }
    const auto id = [&](int i, int j) { return static_cast<Index>(j * n + i); };
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const Index t1[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                        t2[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    return soup;
}

/// Consecutive points lie on one face: the vertices of their two edges (a centre node carries an edge of its
/// face) are all corners of one triangle, the face recorded at either point or, for a node first made by the
/// face across its edge, another.
template <class S>
void check_faces_shared(const S& s, const Polyline& line) {
    const auto t = s.triangles();
    const auto holds = [&](Index f, const LinePoint& a, const LinePoint& b) {
        const auto in = [&](Index v) { return t[f][0] == v || t[f][1] == v || t[f][2] == v; };
        return in(a.edge[0]) && in(a.edge[1]) && in(b.edge[0]) && in(b.edge[1]);
    };
    REQUIRE(line.points.size() >= 2);
    for (std::size_t i = 0; i + 1 < line.points.size(); ++i) {
        const auto &a = line.points[i], &b = line.points[i + 1];
        bool shared = holds(a.face, a, b) || holds(b.face, a, b);
        for (std::size_t f = 0; f < t.size() && !shared; ++f) shared = holds(static_cast<Index>(f), a, b);
        CHECK(shared);
    }
}

}  // namespace

TEST_CASE("Apparent curvature of a sphere: q1 = 1 / (r^2 cos^2 theta), t1 along w") {
    const float r = 2.0f;
    const StaticSurface s(test::icosphere(4, r));
    const Vec3 eye(0.0f, 0.0f, 3.0f * r);
    ApparentCurvature ac;
    compute_apparent_curvature(s.positions(), s.normals(), s.curvature(), eye, ac, 1);
    std::size_t checked = 0;
    for (std::size_t v = 0; v < s.num_vertices(); ++v) {
        const float c = ac.ndotv[v];
        if (!(c > 0.2f)) continue;
        // The estimated curvatures of icosphere(4) are 1/r within about 1% (test_curvature.cpp); q1 is their
        // square over cos^2 theta, so 3% leaves room for both factors.
        CHECK(ac.q1[v] == doctest::Approx(1.0 / (r * r * c * c)).epsilon(0.03));
        const Vec3 n = s.normals()[v];
        const Vec3 view = glm::normalize(eye - s.positions()[v]);
        const Vec3 w = view - glm::dot(view, n) * n;
        if (glm::length(w) > 0.3f) {
            // t1 is the projected view direction (either sign); the curvature estimate's anisotropy tilts it by
            // less than the 0.02 radian tolerance of |cos|.
            CHECK(std::abs(glm::dot(ac.t1[v], glm::normalize(w))) > 0.9998f);
            ++checked;
        }
    }
    CHECK(checked > 500);
}

TEST_CASE("Apparent ridges of a sphere: only next to the contour, none inside") {
    const StaticSurface s(test::icosphere(4));
    for (const Vec3 eye : {Vec3(0, 0, 3), Vec3(2, -1, 2), Vec3(-4, 0.5f, 1)}) {
        const LineView view{eye, {}};
        // Threshold 0: every maximum of q1 along t1 is drawn. q1 grows towards the contour on both sides, so the
        // maxima are in the band of faces the contour crosses: |n.v| there is under the n.v change across a
        // face of this mesh (edges about 0.08 r long, so about 0.1), 0.2 with margin.
        const auto lines =
            ContourExtractor<ApparentRidge>(ApparentRidge{1.0f, 0.0f}).extract(s, view, s.view_terms(eye));
        CHECK(count_points(lines) > 20);
        for (const auto& l : lines) {
            check_faces_shared(s, l);
            for (const auto& p : l.points) CHECK(std::abs(p.ndotv) < 0.2f);
        }
    }
}

TEST_CASE("Apparent ridges of a parabolic cylinder seen from above its axis: the axis line x = 0") {
    // z = -x^2 (s = 2) seen from (0, 0, 20): by the x -> -x symmetry q1 is even in x, and with
    // q1 ~ (k / cos theta)^2 = s^2 / (1 + s^2 x^2)^2 (orthographic limit) it is largest on the axis.
    const int n = 41;  // grid spacing 0.05
    const StaticSurface s(parabolic_cylinder(n, 2.0));
    const Vec3 eye(0.0f, 0.0f, 20.0f);
    const auto lines =
        ContourExtractor<ApparentRidge>(ApparentRidge{1.0f, 0.5f}).extract(s, LineView{eye, {}}, s.view_terms(eye));
    REQUIRE(!lines.empty());
    float ymin = 1.0f, ymax = -1.0f;
    for (const auto& l : lines) {
        check_faces_shared(s, l);
        for (const auto& p : l.points) {
            // The axis x = 0 is a column of vertices; crossings lie on the edges next to it: within one grid
            // spacing (0.05).
            CHECK(std::abs(p.position.x) <= 0.05f);
            ymin = std::min(ymin, p.position.y);
            ymax = std::max(ymax, p.position.y);
        }
    }
    // It runs along the whole strip, boundary rows aside (one-sided derivative estimates there).
    CHECK(ymin < -0.85f);
    CHECK(ymax > 0.85f);
}

TEST_CASE("Apparent ridges on Spot: lines, all of the family, with consistent chains") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    const auto b = s.bounding_sphere();
    const Vec3 eye = b.center + 3.0f * b.radius * glm::normalize(Vec3(1.0f, 0.3f, 1.5f));
    const float fs = s.feature_size();
    const auto lines =
        ContourExtractor<ApparentRidge>(ApparentRidge{fs}).extract(s, LineView{eye, {}}, s.view_terms(eye));
    CHECK(count_points(lines) > 50);
    for (const auto& l : lines) {
        CHECK(l.family == LineFamily::apparent_ridge);
        check_faces_shared(s, l);
        bool above = false;
        for (const auto& p : l.points) above |= p.test > 0.0f;
        CHECK(above);  // a segment survives only with q1 above the threshold at one end
    }
    // A higher threshold keeps fewer lines.
    const auto fewer =
        ContourExtractor<ApparentRidge>(ApparentRidge{fs, 1.0f}).extract(s, LineView{eye, {}}, s.view_terms(eye));
    CHECK(count_points(fewer) < count_points(lines));
}
