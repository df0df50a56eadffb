// build_mesh without OpenMesh (issue 17 point 6, issue 18): on a manifold mesh the triangles and the face-neighbour
// table come from Zahir's own corner table and no OpenMesh copy is made until StaticSurface::mesh() asks; on a
// dirty mesh OpenMesh decides which triangles stay, as before. Both must give what inserting every triangle into
// OpenMesh in file order gives (the reference below, which is how build_mesh worked before).

#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// The kept triangles and their neighbours when every triangle of `soup` (all triangles here) goes into
/// OpenMesh in order.
struct Reference {
    std::vector<Triangle> triangles;
    std::vector<FaceNeighbors> neighbors;
    std::size_t refused = 0;
};

Reference openmesh_reference(const mesh::PolygonSoup& soup) {
    mesh::TriMesh m;
    for (const Vec3& p : soup.positions) m.add_vertex(mesh::TriMesh::Point(p.x, p.y, p.z));
    Reference r;
    omerr().disable();
    for (std::size_t k = 0; k < soup.num_polygons(); ++k) {
        REQUIRE(soup.polygon_size(k) == 3);
        const Index* c = soup.corner_vertex.data() + soup.offsets[k];
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
        if (m.add_face(m.vertex_handle(c[0]), m.vertex_handle(c[1]), m.vertex_handle(c[2])).is_valid())
            r.triangles.push_back({c[0], c[1], c[2]});
        else ++r.refused;
    }
    omerr().enable();
    r.neighbors = mesh::face_neighbors(m, r.triangles);
    return r;
}

void check_same_as_openmesh(const mesh::PolygonSoup& soup, bool expect_manifold) {
    const mesh::BuiltMesh built = mesh::build_mesh(soup);
    const Reference ref = openmesh_reference(soup);
    CHECK(bool(built.mesh) == !expect_manifold);  // the OpenMesh copy exists only where OpenMesh had to decide
    CHECK(built.report.dropped_non_manifold == ref.refused);
    REQUIRE(built.triangles.size() == ref.triangles.size());
    CHECK(std::equal(built.triangles.begin(), built.triangles.end(), ref.triangles.begin()));
    CHECK(std::equal(built.neighbors.begin(), built.neighbors.end(), ref.neighbors.begin()));
    // The lazy copy takes every triangle, face f being triangle f.
    const mesh::TriMesh m = mesh::to_openmesh(built.positions, {}, built.triangles, built.corner_uvs);
    CHECK(m.n_faces() == built.triangles.size());
}

mesh::PolygonSoup soup_of(std::vector<Vec3> positions, const std::vector<Triangle>& triangles) {
    mesh::PolygonSoup s;
    s.positions = std::move(positions);
    for (const auto& t : triangles) s.add_polygon(t);
    return s;
}

}  // namespace

TEST_CASE("build_mesh: a manifold mesh, in file order and shuffled, needs no OpenMesh and matches it") {
    mesh::PolygonSoup torus = test::torus(40, 20);
    check_same_as_openmesh(torus, true);
    // Shuffled faces: OpenMesh meets vertices with several fans on the way and still takes every face.
    std::vector<Triangle> t;
    for (std::size_t k = 0; k < torus.num_polygons(); ++k)
        t.push_back({torus.corner_vertex[3 * k], torus.corner_vertex[3 * k + 1], torus.corner_vertex[3 * k + 2]});
    std::mt19937 rng(17);
    std::shuffle(t.begin(), t.end(), rng);
    check_same_as_openmesh(soup_of(torus.positions, t), true);
    // Open: half the faces gone (a boundary, single open fans).
    t.resize(t.size() / 2);
    const auto half = soup_of(torus.positions, t);
    const bool manifold = mesh::detail::manifold_neighbors(t, torus.positions.size()).size() == t.size();
    check_same_as_openmesh(half, manifold);
}

TEST_CASE("build_mesh: dirty meshes are left to OpenMesh, with its choices") {
    const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-1, 0, 0}, {0, -1, 0}};
    SUBCASE("an edge with three faces") {
        check_same_as_openmesh(soup_of(p, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), false);
    }
    SUBCASE("neighbours wound oppositely") { check_same_as_openmesh(soup_of(p, {{0, 1, 2}, {0, 1, 3}}), false); }
    SUBCASE("a bow tie: two fans at vertex 0") { check_same_as_openmesh(soup_of(p, {{0, 1, 2}, {0, 5, 6}}), false); }
    SUBCASE("two closed fans at one vertex: two tetrahedra sharing vertex 0") {
        const std::vector<Vec3> q = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
        check_same_as_openmesh(
            soup_of(q, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}}),
            false);
    }
    SUBCASE("a vertex of valence above the quadratic test's limit") {
        std::vector<Vec3> q = {{0, 0, 0}};
        std::vector<Triangle> fan;
        const std::size_t n = 300;
        for (std::size_t i = 0; i < n; ++i) {
            const float a = 6.2831853f * static_cast<float>(i) / n;
            q.emplace_back(std::cos(a), std::sin(a), 0.0f);
            fan.push_back({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % n)});
        }
        check_same_as_openmesh(soup_of(q, fan), false);
    }
}

TEST_CASE("build_mesh: every shared mesh gives OpenMesh's triangles and neighbours") {
    if (!test::has_shared_data()) return;
    for (const char* name :
         {"static/bunny/bun_zipper.ply", "static/bunny/bunny_pmp.off", "static/spot/spot_triangulated.obj",
          "static/fandisk/fandisk_pmp.off", "static/sphere/hemisphere_pmp.off", "static/camelhead/camelhead_libigl.off",
          "static/teapot/teapot.obj"}) {
        CAPTURE(name);
        mesh::PolygonSoup soup = io::load_polygons(test::shared_data(name));
        // The reference takes triangles: split the file's polygons the way build_mesh does.
        const mesh::BuiltMesh first = mesh::build_mesh(soup);
        mesh::PolygonSoup triangles;
        triangles.positions = soup.positions;
        for (std::size_t k = 0; k < soup.num_polygons(); ++k) {
            std::vector<std::array<Index, 3>> local;
            const std::span<const Index> c(soup.corner_vertex.data() + soup.offsets[k], soup.polygon_size(k));
            mesh::triangulate_polygon(soup.positions, c, local);
            for (const auto& l : local) triangles.add_polygon(std::array<Index, 3>{c[l[0]], c[l[1]], c[l[2]]});
        }
        const Reference ref = openmesh_reference(triangles);
        CHECK(first.report.dropped_non_manifold == ref.refused);
        REQUIRE(first.triangles.size() == ref.triangles.size());
        CHECK(std::equal(first.triangles.begin(), first.triangles.end(), ref.triangles.begin()));
        CHECK(std::equal(first.neighbors.begin(), first.neighbors.end(), ref.neighbors.begin()));
    }
}

TEST_CASE("StaticSurface::mesh() is made when asked, at the current positions, and copies keep their own") {
    StaticSurface s(test::torus(12, 6));
    const StaticSurface before = s;
    std::vector<Vec3> moved(s.positions().begin(), s.positions().end());
    for (auto& q : moved) q += Vec3(1.0f, 0.0f, 0.0f);
    s.set_positions(moved);
    CHECK(s.mesh().n_faces() == s.num_faces());
    CHECK(s.mesh().point(s.mesh().vertex_handle(3))[0] == moved[3].x);
    CHECK(before.mesh().point(before.mesh().vertex_handle(3))[0] == before.positions()[3].x);
    CHECK(before.positions()[3].x != moved[3].x);
    const auto n = s.mesh().normal(s.mesh().vertex_handle(3));
    CHECK(n[2] == s.normals()[3].z);
}
