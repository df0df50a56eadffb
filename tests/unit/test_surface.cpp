// StaticSurface: topology arrays, caches and their invalidation, feature size.

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

TEST_CASE("Face neighbours are mutual and agree on the shared edge") {
    const StaticSurface s(test::torus(24, 12));
    const auto t = s.triangles();
    const auto nb = s.face_neighbors();
    for (std::size_t f = 0; f < t.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            const Index g = nb[f][i];
            REQUIRE(g != invalid_index);  // closed torus
            const Index a = t[f][i], b = t[f][(i + 1) % 3];
            int back = -1;
            for (int j = 0; j < 3; ++j)
                if (nb[g][j] == f) back = j;
            REQUIRE(back >= 0);
            // The neighbour runs the edge the other way: consistent orientation.
            CHECK(t[g][back] == b);
            CHECK(t[g][(back + 1) % 3] == a);
        }
    }
}

TEST_CASE("Torus: closed, one component, Euler characteristic 0") {
    const StaticSurface s(test::torus(30, 10));
    const auto r = analyze(s);
    CHECK(r.boundary_edges == 0);
    CHECK(r.components == 1);
    const long edges = static_cast<long>(3 * s.num_faces() / 2);
    CHECK(static_cast<long>(s.num_vertices()) - edges + static_cast<long>(s.num_faces()) == 0);
    CHECK(s.mesh().n_faces() == s.num_faces());
}

TEST_CASE("Feature size scales with the mesh, and caches follow set_positions") {
    StaticSurface s(test::torus(40, 20));
    const float before = s.feature_size();
    CHECK(before > 0.0f);
    const auto sphere_before = s.bounding_sphere();
    CHECK(sphere_before.radius == doctest::Approx(1.4).epsilon(1e-5));  // R + r
    const auto version = s.geometry_version();

    std::vector<Vec3> scaled(s.positions().begin(), s.positions().end());
    for (auto& p : scaled) p *= 2.0f;
    s.set_positions(scaled);
    CHECK(s.geometry_version() == version + 1);
    // Curvature halves, so RTSC's 0.01 / |k| doubles; float rounding of the fit leaves ~1e-6.
    CHECK(s.feature_size() == doctest::Approx(2.0 * before).epsilon(1e-5));
    CHECK(s.bounding_sphere().radius == doctest::Approx(2.8).epsilon(1e-5));
    // The OpenMesh view moved too.
    const auto p0 = s.mesh().point(s.mesh().vertex_handle(0));
    CHECK(p0[0] == scaled[0].x);
    CHECK_THROWS_AS(s.set_positions(std::span(scaled).first(3)), std::invalid_argument);
}

TEST_CASE("Median edge length on a mesh with known edges") {
    mesh::PolygonSoup soup;
    soup.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Index a[3] = {0, 1, 2}, b[3] = {0, 2, 3};
    soup.add_polygon(a);
    soup.add_polygon(b);
    // Edges counted per face corner: four sides of length 1, the diagonal twice; sorted 1 1 1 1 r r, the
    // median (element 3 of 6) is 1.
    const StaticSurface s(soup);
    CHECK(median_edge_length(s) == doctest::Approx(1.0));
    // Flat: every |k| is 0, so the feature size is the cap, 0.05 * bounding radius (half the diagonal).
    CHECK(s.feature_size() == doctest::Approx(0.05 * std::sqrt(0.5)).epsilon(1e-5));
}
