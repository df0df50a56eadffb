// Lines for an orthographic view (the view direction the same at every point) against known answers: a
// sphere's silhouette is its great circle perpendicular to the direction, a Gaussian bump seen from above has
// its suggestive contour at rho = sigma, and rays parallel to the direction see past a smaller sphere in front.

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

TEST_CASE("Orthographic sphere silhouette: the great circle perpendicular to the view direction") {
    const StaticSurface s(test::icosphere(4));  // 2562 vertices, edges about 0.07
    const Vec3 towards_viewer = glm::normalize(Vec3(0.3f, -0.2f, 1.0f));
    // The camera's position (3 radii away) only sets depth: a perspective eye there would put the circle at
    // r^2 / d = 0.33 from the centre, with radius 0.94.
    const Vec3 eye = 3.0f * towards_viewer;
    ViewTerms terms;
    compute_view_terms_along(s, towards_viewer, eye, terms);
    const auto lines = ContourExtractor<Silhouette>().extract(s, LineView{eye, {}}, terms);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].closed);
    double max_radius_err = 0.0, max_plane_err = 0.0;
    for (const auto& p : lines[0].points) {
        const double along = glm::dot(p.position, towards_viewer);
        max_plane_err = std::max(max_plane_err, std::abs(along));
        max_radius_err = std::max(max_radius_err, std::abs(glm::length(p.position) - 1.0));
    }
    // Tolerance: as for the perspective circle (test_contours), crossings lie on chords, inside the sphere by up
    // to h^2/8 (h = 0.07: 6e-4), and n.v interpolated along an edge whose normals turn by h moves the crossing
    // by up to about h^2/4 (1.2e-3); 2e-3 bounds both. Measured: 8.2e-4 radial, 2.7e-7 along the direction.
    MESSAGE("max radius error " << max_radius_err << ", max plane error " << max_plane_err);
    CHECK(max_radius_err < 2e-3);
    CHECK(max_plane_err < 2e-3);
}

TEST_CASE("Orthographic suggestive contours of a Gaussian bump seen from above: the circle rho = sigma") {
    const float sigma = 0.3f;
    const StaticSurface s(test::gaussian_bump(81, 0.5f, sigma));
    const Vec3 up(0.0f, 0.0f, 1.0f), eye(0.0f, 0.0f, 3.0f);
    ViewTerms terms;
    compute_view_terms_along(s.normals(), s.curvature(), s.curvature_derivatives(), up, eye, terms);
    const SuggestiveContour sc{s.feature_size(), 0.01f};
    const auto lines = ContourExtractor<SuggestiveContour>(sc).extract(s, LineView{eye, {}}, terms);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].closed);
    double max_err = 0.0;
    for (const auto& p : lines[0].points) {
        max_err = std::max(max_err, std::abs(static_cast<double>(glm::length(Vec2(p.position))) - sigma));
        CHECK(p.test >= 0.0f);  // Dw kr > 0: the near side of the inflection, as seen along +z
    }
    // Seen straight down the axis, kr is the curvature along the radius, zero at the inflection rho = sigma.
    // Tolerance: the grid spacing is 0.025 (sigma / 12); as in test_contours' perspective case, an eighth of
    // a grid step (1% of sigma) bounds where the interpolated zero of the discrete kr can sit. Measured: 1.4e-3.
    MESSAGE("orthographic suggestive contour radius: max error " << max_err << " (sigma " << sigma << ")");
    CHECK(max_err < 0.01 * sigma);
}

TEST_CASE("Orthographic ray-cast visibility: parallel rays see a larger sphere behind a smaller one") {
    // Front sphere radius 1 at the origin; back sphere radius 1.2 at z = -4; the view along -z. Parallel rays
    // from the back silhouette (radius 1.2) pass outside the front sphere: all visible. Rays to an eye point at
    // z = 3 would all cross the front sphere (it spans 19.5 degrees from there, the back circle 9.7).
    mesh::PolygonSoup both = test::icosphere(3);
    test::append_shifted(both, test::icosphere(3, 1.2f), Vec3(0, 0, -4));
    const StaticSurface s(both);
    const Vec3 towards_viewer(0.0f, 0.0f, 1.0f), eye(0.0f, 0.0f, 3.0f);
    ViewTerms terms;
    compute_view_terms_along(s, towards_viewer, eye, terms);
    auto lines = ContourExtractor<Silhouette>().extract(s, LineView{eye, {}}, terms);
    REQUIRE(lines.size() == 2);
    auto perspective = lines;
    const RayCastVisibility vis(s);
    vis.apply_parallel(s, towards_viewer, 3.0f * s.bounding_sphere().radius, lines);
    vis.apply(s, LineView{eye, {}}, perspective);
    std::size_t back_points = 0, back_hidden_in_perspective = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
        for (const auto& p : lines[k].points) CHECK(p.visible);
        for (const auto& p : perspective[k].points)
            if (p.position.z < -2.0f) ++back_points, back_hidden_in_perspective += !p.visible;
    }
    CHECK(back_points > 0);
    CHECK(back_hidden_in_perspective == back_points);  // the test can tell the two kinds of ray apart
}
