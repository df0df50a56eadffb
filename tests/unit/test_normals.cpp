// Vertex normals against exact answers.

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

TEST_CASE("Max 1999 normals are exact on a sphere, area weighting is not") {
    // Icosphere vertices lie exactly on the unit sphere (up to float rounding), so n(p) = p.
    const StaticSurface max_weighted(test::icosphere(4));
    const StaticSurface area_weighted(test::icosphere(4), NormalWeighting::area);
    double max_err = 0.0, area_err = 0.0;
    for (std::size_t v = 0; v < max_weighted.num_vertices(); ++v) {
        const Vec3 exact = glm::normalize(max_weighted.positions()[v]);
        max_err = std::max(max_err, static_cast<double>(glm::distance(max_weighted.normals()[v], exact)));
        area_err = std::max(area_err, static_cast<double>(glm::distance(area_weighted.normals()[v], exact)));
    }
    // Tolerance: float positions carry ~6e-8 relative error; the normal error follows at a few times that.
    CHECK(max_err < 1e-6);
    CHECK(area_err > 10 * max_err);  // the weighting matters: this test can tell them apart
}

TEST_CASE("sphere_pmp normals: Max weights within 1e-5 of radial (documented 4.4e-6)") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    const auto s = io::load_surface(test::shared_data("static/sphere/sphere_pmp.off")).surface;
    double err = 0.0;
    for (std::size_t v = 0; v < s.num_vertices(); ++v)
        err = std::max(err, static_cast<double>(glm::distance(s.normals()[v], glm::normalize(s.positions()[v]))));
    CHECK(err < 1e-5);
}

TEST_CASE("Normals of a vertex with no face are a placeholder, never NaN") {
    mesh::PolygonSoup soup;
    soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
    const Index t[3] = {0, 1, 2};
    soup.add_polygon(t);
    const StaticSurface s(soup);
    CHECK(s.normals()[3] == Vec3(0, 0, 1));
    CHECK(s.normals()[0] == Vec3(0, 0, 1));
}
