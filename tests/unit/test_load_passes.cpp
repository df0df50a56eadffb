// The load path's shortcuts (issue 17 point 6) give what the general functions give, bit for bit: the normals
// build_mesh makes beside the neighbour table (per vertex, in threads) are compute_vertex_normals', for any
// thread count; orientation told that the neighbours are build_mesh's finds the same components and volumes;
// the report given the orientation's component count is the report that counts them.

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <map>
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
            // What the load passes on (load_impl.hpp): the orientation's degenerate faces, build_mesh's boundary
            // edges and isolated vertices (counted where it made the neighbour table itself).
            std::size_t degenerate = 0;
            const OrientationReport c =
                orientation(surface.positions(), surface.triangles(), surface.face_neighbors(), true, &degenerate);
            CHECK(c.face_component == a.face_component);
            CHECK(degenerate == full.degenerate_faces);
            const mesh::BuildReport& built = surface.build_report();
            if (built.boundary_edges != mesh::BuildReport::not_counted) {
                CHECK(built.boundary_edges == full.boundary_edges);
                CHECK(built.isolated_vertices == full.isolated_vertices);
            }
            const MeshReport known =
                analyze(surface, KnownCounts{a.components.size(), built.boundary_edges, built.isolated_vertices,
                                             degenerate, full.duplicate_vertices});
            CHECK(
                known.boundary_edges ==
                (built.boundary_edges == mesh::BuildReport::not_counted ? full.boundary_edges : built.boundary_edges));
            CHECK(known.isolated_vertices == full.isolated_vertices);
            CHECK(known.degenerate_faces == full.degenerate_faces);
            CHECK(std::memcmp(&known.bbox_min, &full.bbox_min, sizeof(Vec3)) == 0);
            CHECK(std::memcmp(&known.bbox_max, &full.bbox_max, sizeof(Vec3)) == 0);
        }
    }
}

TEST_CASE("build_mesh counts a dirty mesh's boundary and isolated vertices only where it made the table") {
    // Two triangles sharing an edge the same way round: OpenMesh decides, and nothing is counted.
    mesh::PolygonSoup s;
    s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(5, 5, 5)};
    const Index a[3] = {0, 1, 2}, b[3] = {0, 1, 3};
    s.add_polygon(a);
    s.add_polygon(b);
    const mesh::BuiltMesh dirty = mesh::build_mesh(s);
    REQUIRE(dirty.mesh);
    CHECK(dirty.report.boundary_edges == mesh::BuildReport::not_counted);
    // One triangle and two vertices no face uses: 3 boundary edges, 2 isolated vertices.
    s.offsets.resize(2);
    s.corner_vertex.resize(3);
    const mesh::BuiltMesh clean = mesh::build_mesh(s);
    CHECK(!clean.mesh);
    CHECK(clean.report.boundary_edges == 3);
    CHECK(clean.report.isolated_vertices == 2);
}

TEST_CASE("first_at_same_position: the first of each bit-identical position (-0 = +0), past the table's growth") {
    // Far more distinct positions than the table starts for (a quarter of them), each repeated at random,
    // some as -0 of an earlier +0: checked against an ordered map of the positions' bits.
    std::mt19937 rng(17);
    std::vector<Vec3> p;
    for (int i = 0; i < 20000; ++i) {
        const float x = static_cast<float>(rng() % 50) - 25.0f, y = static_cast<float>(rng() % 7) * 0.5f;
        p.emplace_back(x, y, (i % 3) ? 0.0f : -0.0f);
        if (rng() % 4 == 0) p.push_back(p[rng() % p.size()]);
    }
    std::map<std::array<std::uint32_t, 3>, Index> seen;
    std::vector<Index> expected;
    for (std::size_t v = 0; v < p.size(); ++v) {
        std::array<std::uint32_t, 3> key;
        for (int k = 0; k < 3; ++k) {
            const float x = p[v][k] == 0.0f ? 0.0f : p[v][k];
            std::memcpy(&key[static_cast<std::size_t>(k)], &x, 4);
        }
        expected.push_back(seen.try_emplace(key, static_cast<Index>(v)).first->second);
    }
    CHECK(mesh::first_at_same_position(p) == expected);
    CHECK(mesh::count_duplicate_vertices(p) == p.size() - seen.size());
}

TEST_CASE("binary STL: corners welded as they are read are the unwelded corners welded afterwards") {
    // A jittered torus's triangles as STL corners, a few at -0 where an earlier corner is at +0.
    mesh::PolygonSoup torus = test::jittered_torus(40, 20);
    torus.positions[3] = Vec3(0.0f, 0.0f, 0.5f);
    torus.positions[4] = Vec3(-0.0f, 0.0f, 0.5f);
    const std::size_t n = torus.num_polygons();
    std::string bytes(84 + 50 * n, '\0');
    const auto count = static_cast<std::uint32_t>(n);
    std::memcpy(bytes.data() + 80, &count, 4);
    mesh::PolygonSoup unwelded;
    for (std::size_t f = 0; f < n; ++f) {
        Index corners[3];
        for (int c = 0; c < 3; ++c) {
            const Vec3 q = torus.positions[torus.corner_vertex[3 * f + static_cast<std::size_t>(c)]];
            std::memcpy(bytes.data() + 84 + 50 * f + 12 + 12 * static_cast<std::size_t>(c), &q, 12);
            corners[c] = static_cast<Index>(unwelded.positions.size());
            unwelded.positions.push_back(q);
        }
        unwelded.add_polygon(corners);
    }
    mesh::weld_duplicate_vertices(unwelded);
    const mesh::PolygonSoup read = io::parse_stl(bytes, "torus.stl");
    CHECK(same_bits<Vec3>(read.positions, unwelded.positions));
    CHECK(read.corner_vertex == unwelded.corner_vertex);
    CHECK(read.offsets == unwelded.offsets);
    CHECK(read.positions.size() == torus.positions.size() - 1);  // vertices 3 and 4 are one position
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
