// The load path's shortcuts (issue 17 point 6) give what the general functions give, bit for bit: the normals
// build_mesh makes beside the neighbour table (per vertex, in threads) are compute_vertex_normals', for any
// thread count; orientation told that the neighbours are build_mesh's finds the same components and volumes;
// the report given the orientation's component count is the report that counts them.

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "support.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/io/load.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/orientation.hpp"

using namespace zahir;

namespace {

template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

/// Meshes with what the per-vertex sums must get right: shuffled faces (corners of a vertex far apart in face
/// order), zero-length edges and repeated positions (skipped corners, -0 sums), an isolated vertex (the
/// placeholder), open boundaries; and the shared meshes (the large one only in optimised builds).
std::vector<std::pair<std::string, mesh::PolygonSoup>> soups() {
    std::vector<std::pair<std::string, mesh::PolygonSoup>> out;
    out.emplace_back("torus", test::jittered_torus(60, 30));
    mesh::PolygonSoup shuffled = test::torus(40, 20);
    {
        std::vector<Triangle> t(shuffled.num_polygons());
        std::memcpy(t.data(), shuffled.corner_vertex.data(), t.size() * sizeof(Triangle));
        std::shuffle(t.begin(), t.end(), std::mt19937(6));
        std::memcpy(shuffled.corner_vertex.data(), t.data(), t.size() * sizeof(Triangle));
        // Vertex 5 moved onto vertex 6: zero-length edges; vertex 7 onto -0 coordinates.
        shuffled.positions[5] = shuffled.positions[6];
        shuffled.positions[7] = Vec3(-0.0f, 0.0f, -0.0f);
        shuffled.positions.emplace_back(9.0f, 9.0f, 9.0f);  // isolated
    }
    out.emplace_back("shuffled torus, degenerate", std::move(shuffled));
    mesh::PolygonSoup open = test::torus(16, 8);
    open.offsets.resize(open.offsets.size() / 2);
    open.corner_vertex.resize(open.offsets.back());
    out.emplace_back("half a torus", std::move(open));
    for (const auto& path : test::static_meshes()) out.emplace_back(path.string(), io::load_polygons(path));
    return out;
}

}  // namespace

TEST_CASE("build_mesh: the normals made with the neighbour table are compute_vertex_normals' for any thread count") {
    for (const auto& [name, soup] : soups()) {
        CAPTURE(name);
        set_default_threads(1);
        const mesh::BuiltMesh one = mesh::build_mesh(soup, true);
        set_default_threads(0);
        if (one.mesh) {  // not manifold: OpenMesh decided, no normals were made
            CHECK(one.normals.empty());
            continue;
        }
        std::vector<Vec3> reference(one.positions.size());
        compute_vertex_normals(one.positions, one.triangles, reference);
        CHECK(same_bits<Vec3>(one.normals, reference));
        for (unsigned threads : {2u, 3u}) {
            set_default_threads(threads);
            const mesh::BuiltMesh many = mesh::build_mesh(soup, true);
            set_default_threads(0);
            CHECK(same_bits<Vec3>(many.normals, one.normals));
            CHECK(same_bits<FaceNeighbors>(many.neighbors, one.neighbors));
            CHECK(same_bits<Triangle>(many.triangles, one.triangles));
        }
        const mesh::BuiltMesh plain = mesh::build_mesh(soup);
        CHECK(plain.normals.empty());
        CHECK(same_bits<FaceNeighbors>(plain.neighbors, one.neighbors));
    }
}

TEST_CASE("orientation and the report given what the load knows are what they find by themselves") {
    for (const auto& [name, soup] : soups()) {
        CAPTURE(name);
        for (bool flip : {false, true}) {
            mesh::PolygonSoup s = soup;
            if (flip)
                for (std::size_t k = 0; k < s.num_polygons(); k += 3) reverse_polygon(s, k);  // mixed windings
            const StaticSurface surface(s);
            const OrientationReport a = orientation(surface);
            const OrientationReport b =
                orientation(surface.positions(), surface.triangles(), surface.face_neighbors(), true);
            CHECK(a.face_component == b.face_component);
            REQUIRE(a.components.size() == b.components.size());
            for (std::size_t k = 0; k < a.components.size(); ++k) {
                CHECK(a.components[k].faces == b.components[k].faces);
                CHECK(a.components[k].closed == b.components[k].closed);
                CHECK(std::memcmp(&a.components[k].volume, &b.components[k].volume, sizeof(double)) == 0);
            }
            const MeshReport full = analyze(surface), given = analyze(surface, a.components.size());
            CHECK(full.components == given.components);
            CHECK(full.boundary_edges == given.boundary_edges);
            CHECK(full.isolated_vertices == given.isolated_vertices);
            CHECK(full.degenerate_faces == given.degenerate_faces);
            CHECK(full.duplicate_vertices == given.duplicate_vertices);
        }
    }
}

TEST_CASE("LineReader: lines end at \\n or \\r\\n or \\r also past its 256-byte search window") {
    const auto lines = [](const std::string& text) {
        io::detail::LineReader r(text);
        std::string_view line;
        std::vector<std::string> out;
        while (r.next(line)) out.emplace_back(line);
        CHECK(r.line_number() == out.size());
        CHECK(r.offset() == text.size());
        return out;
    };
    using V = std::vector<std::string>;
    CHECK(lines("") == V{});
    CHECK(lines("a\nb") == V{"a", "b"});
    CHECK(lines("a\r\nb\r\n") == V{"a", "b"});
    CHECK(lines("a\rb\rc") == V{"a", "b", "c"});
    CHECK(lines("\n\n\r\r\n") == V{"", "", "", ""});
    const std::string x(1000, 'x'), y(600, 'y');
    CHECK(lines(x + "\n" + x + "\r" + x) == V{x, x, x});
    CHECK(lines(y + "\r\nz") == V{y, "z"});
    CHECK(lines(std::string(255, 'w') + "\r\n" + std::string(256, 'w') + "\n") ==
          V{std::string(255, 'w'), std::string(256, 'w')});
}
