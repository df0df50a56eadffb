// Contour extraction against known answers: the sphere's silhouette circle, closed chains on closed meshes,
// consistency of every chain, isophote planes, boundaries, creases and ray-cast visibility.

#include <limits>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/contour/apparent_ridges.hpp"
#include "zahir/contour/edge_lines.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// Every pair of consecutive points lies on two edges of one face, and each point on its edge.
template <class S>
void check_chain(const S& s, const Polyline& line) {
    const auto t = s.triangles();
    const auto face_has_edge = [&](Index f, const std::array<Index, 2>& e) {
        for (int i = 0; i < 3; ++i) {
            const Index a = t[f][i], b = t[f][(i + 1) % 3];
            if ((a == e[0] && b == e[1]) || (a == e[1] && b == e[0])) return true;
        }
        return false;
    };
    const std::size_t n = line.points.size();
    REQUIRE(n >= 2);
    const std::size_t pairs = line.closed ? n : n - 1;
    for (std::size_t i = 0; i < pairs; ++i) {
        const auto& a = line.points[i];
        const auto& b = line.points[(i + 1) % n];
        CHECK((face_has_edge(b.face, a.edge) || face_has_edge(a.face, b.edge)));
        CHECK((face_has_edge(b.face, b.edge) && face_has_edge(a.face, a.edge)));
    }
}

}  // namespace

TEST_CASE("Sphere silhouette: one closed circle of radius r sqrt(1 - r^2/d^2) at r^2/d from the centre") {
    const float r = 1.0f, d = 3.0f;
    const StaticSurface s(test::icosphere(5, r));  // 10242 vertices, edges about 0.035
    const LineView view{Vec3(0.3f, -0.2f, 1.0f) * (d / glm::length(Vec3(0.3f, -0.2f, 1.0f))), {}};
    const auto lines = ContourExtractor<Silhouette>().extract(s, view);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].closed);
    check_chain(s, lines[0]);
    const Vec3 axis = glm::normalize(view.eye);
    const double expected_radius = r * std::sqrt(1.0 - r * r / (d * d)), expected_plane = r * r / d;
    double max_radius_err = 0.0, max_plane_err = 0.0;
    for (const auto& p : lines[0].points) {
        const double along = glm::dot(p.position, axis);
        const double radial = glm::length(p.position - static_cast<float>(along) * axis);
        max_plane_err = std::max(max_plane_err, std::abs(along - expected_plane));
        max_radius_err = std::max(max_radius_err, std::abs(radial - expected_radius));
        CHECK(std::abs(p.value) < 1e-6f);  // on the zero set, up to float rounding of the interpolation
    }
    // Tolerance: crossings lie on chords of the sphere, inside it by up to h^2/8 (h = 0.035: 1.5e-4), and n.v is
    // interpolated linearly along an edge whose normals turn by h/r, which moves the crossing by up to about
    // h^2/4 (3e-4). 5e-4 bounds both; measured here: 2.2e-4 radial, 1.4e-4 along the axis.
    MESSAGE("max radius error " << max_radius_err << ", max plane error " << max_plane_err);
    CHECK(max_radius_err < 5e-4);
    CHECK(max_plane_err < 5e-4);
}

TEST_CASE("Sphere silhouette error falls under refinement") {
    const LineView view{Vec3(0, 0, 3), {}};
    double previous = 1.0;
    for (int level = 2; level <= 5; ++level) {
        const StaticSurface s(test::icosphere(level));
        const auto lines = ContourExtractor<Silhouette>().extract(s, view);
        REQUIRE(lines.size() == 1);
        double err = 0.0;
        for (const auto& p : lines[0].points)
            err = std::max(err, std::abs(glm::length(Vec2(p.position.x, p.position.y)) - std::sqrt(8.0) / 3.0));
        CAPTURE(level);
        CHECK(err < previous);
        previous = err;
    }
}

TEST_CASE("Torus silhouettes are closed, consistent chains from several views") {
    const StaticSurface s(test::torus(96, 48));
    for (const Vec3 eye : {Vec3(0, 0, 4), Vec3(4, 0, 0.5f), Vec3(2.5f, 1.5f, 2.0f)}) {
        CAPTURE(eye);
        const auto lines = ContourExtractor<Silhouette>().extract(s, LineView{eye, {}});
        REQUIRE(!lines.empty());
        for (const auto& line : lines) {
            CHECK(line.closed);
            check_chain(s, line);
            for (const auto& p : line.points) CHECK(std::abs(p.value) < 1e-6f);
        }
    }
}

TEST_CASE("Isophotes of a sphere are the planes (p - c).l = r level") {
    const StaticSurface s(test::icosphere(5));
    const Vec3 light = glm::normalize(Vec3(1, 2, 3));
    const LineView view{light * 4.0f, light};
    // Seen from along the light, front faces are those with (p - c).l > 1/4: levels above that are whole circles.
    for (const float level : {0.3f, 0.55f, 0.8f}) {
        const auto lines = ContourExtractor<Isophote>(Isophote{light, level}).extract(s, view);
        REQUIRE(lines.size() == 1);
        CHECK(lines[0].closed);
        double err = 0.0;
        for (const auto& p : lines[0].points)
            err = std::max(err, std::abs(static_cast<double>(glm::dot(p.position, light)) - level));
        CAPTURE(level);
        CHECK(err < 5e-4);  // the same chord and interpolation bound as the silhouette
    }
}

TEST_CASE("Back-face culling: an isophote on the far side is not drawn") {
    const StaticSurface s(test::icosphere(4));
    const Vec3 light(0, 0, 1);
    // Eye on -z: the lit cap (n.l = 0.8) faces away from it.
    const auto lines = ContourExtractor<Isophote>(Isophote{light, 0.8f}).extract(s, LineView{Vec3(0, 0, -4), light});
    CHECK(lines.empty());
}

TEST_CASE("Boundaries: the hemisphere's rim is one closed loop of 120 edges") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    const auto s = io::load_surface(test::shared_data("static/sphere/hemisphere_pmp.off")).surface;
    const auto lines = boundary_lines(s, compute_view_terms(s, LineView{}));
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].closed);
    CHECK(lines[0].points.size() == 120);
}

TEST_CASE("Boundaries of an open strip, creases of a cube") {
    // A strip of two squares: one boundary loop of 6 edges.
    mesh::PolygonSoup strip;
    strip.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    const Index q1[4] = {0, 1, 4, 3}, q2[4] = {1, 2, 5, 4};
    strip.add_polygon(q1);
    strip.add_polygon(q2);
    const StaticSurface s(strip);
    const auto b = boundary_lines(s, ViewTerms{});
    REQUIRE(b.size() == 1);
    CHECK(b[0].closed);
    CHECK(b[0].points.size() == 6);
    CHECK(crease_lines(s, ViewTerms{}).empty());  // flat: no crease

    // A cube: 12 crease edges (90 degrees) and none along the face diagonals, chained at the 8 corners
    // (degree 3), so 12 open polylines of one edge each.
    mesh::PolygonSoup cube;
    for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    const Index faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) cube.add_polygon(f);
    const StaticSurface c(cube);
    REQUIRE(analyze(c).boundary_edges == 0);
    const auto creases = crease_lines(c, ViewTerms{}, 30.0f);
    CHECK(creases.size() == 12);
    for (const auto& l : creases) CHECK(l.points.size() == 2);
    CHECK(crease_lines(c, ViewTerms{}, 95.0f).empty());
}

TEST_CASE("Ray-cast visibility: a sphere behind a sphere hides what geometry says") {
    // Front sphere radius 1 at the origin, back sphere radius 1 at z = -4, eye at z = +6 on the common axis.
    mesh::PolygonSoup front = test::icosphere(4), back = test::icosphere(4);
    mesh::PolygonSoup both = front;
    const auto offset = static_cast<Index>(both.positions.size());
    for (const auto& p : back.positions) both.positions.push_back(p + Vec3(0, 0, -4));
    for (std::size_t k = 0; k < back.num_polygons(); ++k) {
        std::array<Index, 3> t;
        for (int c = 0; c < 3; ++c) t[c] = back.corner_vertex[back.offsets[k] + c] + offset;
        both.add_polygon(t);
    }
    const StaticSurface s(both);
    const LineView view{Vec3(0, 0, 6), {}};
    auto lines =
        ContourExtractor<Silhouette, LinearCrossing, RayCastVisibility>({}, {}, RayCastVisibility(s)).extract(s, view);
    REQUIRE(lines.size() == 2);
    std::size_t checked = 0;
    for (const auto& line : lines) {
        for (const auto& p : line.points) {
            // The back silhouette is a circle of radius sqrt(1 - 1/100) at z = -4 + 0.1; seen from z = 6 its points
            // are behind the front sphere exactly when the eye ray passes within radius 1 of the origin.
            const bool is_back = p.position.z < -2.0f;
            if (!is_back) {
                CHECK(p.visible);
                continue;
            }
            const Vec3 dir = glm::normalize(view.eye - p.position);
            const Vec3 closest = p.position + glm::dot(-p.position, dir) * dir;
            const float miss = glm::length(closest);
            // Geometry says hidden when the ray passes inside the front sphere; the mesh is inscribed (edge h =
            // 0.07: sagitta 6e-4), so points within 2e-3 of the tangent ray are not judged.
            if (std::abs(miss - 1.0f) < 2e-3f) continue;
            CHECK(p.visible == (miss > 1.0f));
            ++checked;
        }
    }
    CHECK(checked > 100);
    // Seen from the eye, the back silhouette subtends atan(0.995 / 9.9) = 5.7 degrees and the front sphere
    // asin(1 / 6) = 9.6 degrees: the back circle is hidden all round, the front one visible all round.
    const auto hidden = visible_runs(lines, false);
    REQUIRE(hidden.size() == 1);
    CHECK(hidden[0].points.front().position.z < -2.0f);
    CHECK(visible_runs(lines, true).size() == 1);
}

TEST_CASE("Flat and degenerate input: no garbage lines") {
    // A flat square seen from above: n.v > 0 everywhere, no silhouette.
    mesh::PolygonSoup square;
    square.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Index q[4] = {0, 1, 2, 3};
    square.add_polygon(q);
    const StaticSurface s(square);
    CHECK(ContourExtractor<Silhouette>().extract(s, LineView{Vec3(0.5f, 0.5f, 2), {}}).empty());
    // Seen exactly edge-on, every n.v is 0: all vertices are on one side (f >= 0), so no face is crossed.
    CHECK(ContourExtractor<Silhouette>().extract(s, LineView{Vec3(0.5f, -3, 0), {}}).empty());
}

TEST_CASE("Ray-cast visibility: every silhouette point of a convex mesh is visible, from any eye outside") {
    // An ellipsoid (1, 0.7, 0.5) from an icosphere: convex, so nothing can hide its contour.
    mesh::PolygonSoup soup = test::icosphere(4);
    for (auto& p : soup.positions) p *= Vec3(1.0f, 0.7f, 0.5f);
    const StaticSurface s(soup);
    const RayCastVisibility vis(s);
    for (const Vec3 eye : {Vec3(0, 0, 3), Vec3(2, 1.5f, 1), Vec3(-3, 0.2f, -0.5f), Vec3(0.1f, 2.5f, 0.1f)}) {
        CAPTURE(eye);
        auto lines = ContourExtractor<Silhouette>().extract(s, LineView{eye, {}});
        vis.apply(s, LineView{eye, {}}, lines);
        std::size_t hidden = 0, total = 0;
        for (const auto& l : lines)
            for (const auto& p : l.points) hidden += !p.visible, ++total;
        CHECK(total > 50);
        CHECK(hidden == 0);
    }
}

TEST_CASE("Ray-cast visibility: transitions are refined to where the occluder's edge projects") {
    // Unit sphere, eye at z = 10, and a square occluder in the plane z = 2 covering x < 0. A silhouette point
    // (x0, y0, 0.1) is hidden exactly when x0 < 0, so the transitions sit at x0 = 0.
    mesh::PolygonSoup soup = test::icosphere(4);
    const auto base = static_cast<Index>(soup.positions.size());
    soup.positions.insert(soup.positions.end(), {{-3, -3, 2}, {0, -3, 2}, {0, 3, 2}, {-3, 3, 2}});
    const Index quad[4] = {base, base + 1, base + 2, base + 3};
    soup.add_polygon(quad);
    const StaticSurface s(soup);
    const LineView view{Vec3(0, 0, 10), {}};
    auto lines =
        ContourExtractor<Silhouette, LinearCrossing, RayCastVisibility>({}, {}, RayCastVisibility(s)).extract(s, view);
    REQUIRE(lines.size() == 1);
    const auto& pts = lines[0].points;
    std::size_t transitions = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto& a = pts[i];
        const auto& b = pts[(i + 1) % pts.size()];
        if (a.visible == b.visible) continue;
        ++transitions;
        // Tolerance: 8 bisection steps on a segment of about 0.05 leave 2e-4; the normal offset of the ray's
        // origin (a quarter edge, 0.02, radial) moves the ray's x at the occluder by 0.02 * |x0| ~ 0.
        CHECK(std::abs(a.position.x) < 1e-3f);
        CHECK(std::abs(b.position.x) < 1e-3f);
    }
    CHECK(transitions == 2);
    for (const auto& p : pts)
        if (std::abs(p.position.x) > 1e-2f) CHECK(p.visible == (p.position.x > 0.0f));
}

static_assert(ContourFunction<Silhouette, StaticSurface> && !FilteredContourFunction<Silhouette, StaticSurface>);
static_assert(FilteredContourFunction<LocallyVisibleSilhouette, StaticSurface>);
static_assert(FilteredContourFunction<SuggestiveContour, StaticSurface>);
static_assert(needs_curvature<SuggestiveContour> && !needs_curvature<Silhouette>);

TEST_CASE("Suggestive contours of a Gaussian bump seen from above: the circle rho = sigma") {
    const float sigma = 0.3f;
    const StaticSurface s(test::gaussian_bump(161, 0.5f, sigma));
    const LineView view{Vec3(0, 0, 50), {}};
    const ViewTerms terms = s.view_terms(view.eye);
    const SuggestiveContour sc{s.feature_size(), 0.01f};
    const auto lines = ContourExtractor<SuggestiveContour>(sc).extract(s, view, terms);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].closed);
    check_chain(s, lines[0]);
    double max_err = 0.0;
    for (const auto& p : lines[0].points) {
        max_err = std::max(max_err, std::abs(static_cast<double>(glm::length(Vec2(p.position))) - sigma));
        CHECK(p.test >= 0.0f);
        CHECK(sc.fade(p) > 0.0f);
        CHECK(sc.fade(p) <= 1.0f);
    }
    // Tolerance: the grid spacing is 0.0125 (sigma / 24) and kr comes from a discrete fit whose error on a
    // regular grid is second order; 0.5% of sigma (an eighth of a grid step) bounds where the interpolated
    // zero of kr can sit. Measured: 3.5e-4, 0.12% of sigma.
    MESSAGE("suggestive contour radius: max error " << max_err << " (sigma " << sigma << ")");
    CHECK(max_err < 0.005 * sigma);
    // Viewed from above, the bump has no occluding contour.
    CHECK(ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms).empty());
}

TEST_CASE("No suggestive contours on a sphere or an ellipsoid, and the locally visible contour is the whole contour") {
    mesh::PolygonSoup ellipsoid = test::icosphere(4);
    for (auto& p : ellipsoid.positions) p *= Vec3(1.0f, 0.7f, 0.5f);
    for (const auto* soup : {&ellipsoid}) {
        const StaticSurface s(*soup);
        for (const Vec3 eye : {Vec3(0, 0, 3), Vec3(2, 1, 1.5f)}) {
            const LineView view{eye, {}};
            const ViewTerms terms = s.view_terms(eye);
            CHECK(ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()})
                      .extract(s, view, terms)
                      .empty());
            // Convex: kr > 0 everywhere, so the kr test keeps the whole contour.
            const auto all = ContourExtractor<Silhouette>().extract(s, view, terms);
            const auto visible = ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms);
            REQUIRE(all.size() == visible.size());
            for (std::size_t k = 0; k < all.size(); ++k) CHECK(all[k].points.size() == visible[k].points.size());
        }
    }
    const StaticSurface sphere(test::icosphere(4));
    CHECK(ContourExtractor<SuggestiveContour>(SuggestiveContour{sphere.feature_size()})
              .extract(sphere, LineView{Vec3(0, 0, 3), {}}, sphere.view_terms(Vec3(0, 0, 3)))
              .empty());
}

TEST_CASE("Torus: the kr test removes the inner contour's hidden part, leaving open ends at cusps") {
    const StaticSurface s(test::torus(120, 60));
    const Vec3 eye(3.0f, 0.0f, 1.5f);
    const LineView view{eye, {}};
    const ViewTerms terms = s.view_terms(eye);
    const auto all = ContourExtractor<Silhouette>().extract(s, view, terms);
    const auto visible = ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms);
    std::size_t all_points = 0, visible_points = 0, open = 0;
    for (const auto& l : all) all_points += l.points.size();
    for (const auto& l : visible) {
        visible_points += l.points.size();
        open += !l.closed;
        for (const auto& p : l.points) CHECK(p.test >= -1e-6f);
        check_chain(s, l);
    }
    CHECK(visible_points < all_points);  // the hyperbolic inner part has kr < 0 pieces
    CHECK(open > 0);                     // they end at cusps
}

TEST_CASE("Families that need curvature refuse view terms without it") {
    const StaticSurface s(test::icosphere(2));
    const LineView view{Vec3(0, 0, 3), {}};
    CHECK_THROWS_AS(ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()})
                        .extract(s, view, compute_view_terms(s, view)),
                    std::invalid_argument);
}

TEST_CASE("Families with thresholds in feature-size units refuse a feature size that is not one") {
    // No default (a failtest shows SuggestiveContour{} does not compile); 0, negative, NaN and inf are refused by
    // name, since they would turn every threshold into 0 or infinity.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (const float bad : {0.0f, -0.1f, nan, inf}) {
        CHECK_THROWS_WITH_AS(SuggestiveContour{bad}, doctest::Contains("SuggestiveContour: feature size"),
                             std::invalid_argument);
        CHECK_THROWS_WITH_AS(SuggestiveHighlight{bad}, doctest::Contains("SuggestiveHighlight"), std::invalid_argument);
        CHECK_THROWS_WITH_AS(Ridge{bad}, doctest::Contains("Ridge: feature size"), std::invalid_argument);
        CHECK_THROWS_WITH_AS(Valley{bad}, doctest::Contains("Valley: feature size"), std::invalid_argument);
        CHECK_THROWS_AS(PrincipalHighlight{bad}, std::invalid_argument);
        CHECK_THROWS_AS(ApparentRidge{bad}, std::invalid_argument);
    }
    const SuggestiveContour sc{0.25f};
    CHECK(sc.feature_size == 0.25f);
    CHECK(sc.threshold == 0.01f);  // RTSC's default
    CHECK(SuggestiveHighlight{0.25f}.threshold == 0.02f);
}
