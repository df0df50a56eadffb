// Loaders on small files whose contents are known exactly.

#include <bit>
#include <cstring>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

// Two triangles sharing an edge (a unit square in z = 0), and an extra isolated vertex last.
constexpr std::string_view square_off = "OFF\n# comment\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n9 9 9\n3 0 1 2\n3 0 2 3\n";

std::string binary_ply(bool big_endian) {
    std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const auto put = [&](auto v) {
        char b[sizeof v];
        std::memcpy(b, &v, sizeof v);
        if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof v);
        s.append(b, sizeof v);
    };
    const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& p : xyz)
        for (float c : p) put(c);
    s.push_back(4);
    for (std::int32_t i : {0, 1, 2, 3}) put(i);
    return s;
}

std::string binary_stl(const std::vector<std::array<float, 9>>& tris) {
    std::string s(80, ' ');
    const auto n = static_cast<std::uint32_t>(tris.size());
    s.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : tris) {
        const float normal[3] = {0, 0, 1};
        s.append(reinterpret_cast<const char*>(normal), 12);
        s.append(reinterpret_cast<const char*>(t.data()), 36);
        s.append(2, '\0');
    }
    return s;
}

}  // namespace

TEST_CASE("OFF: counts, vertex order, isolated vertex kept and reported") {
    TempDir dir;
    const auto loaded = io::load_surface(dir.write("square.off", square_off));
    const auto& s = loaded.surface;
    CHECK(s.num_vertices() == 5);
    CHECK(s.num_faces() == 2);
    CHECK(s.positions()[4] == Vec3(9, 9, 9));
    CHECK(s.positions()[2] == Vec3(1, 1, 0));
    const auto r = analyze(s);
    CHECK(r.boundary_edges == 4);
    CHECK(r.components == 1);
    CHECK(r.isolated_vertices == 1);
    CHECK(s.normals()[0] == Vec3(0, 0, 1));
}

TEST_CASE("OFF: counts on the keyword line, COFF colours and polygons") {
    TempDir dir;
    const auto s = io::load_surface(dir.write("a.off",
                                              "COFF 4 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n1 1 0 1 0 0 1\n"
                                              "0 1 0 1 0 0 1\n4 0 1 2 3 255 0 0\n"))
                       .surface;
    CHECK(s.num_vertices() == 4);
    CHECK(s.num_faces() == 2);
    CHECK(s.build_report().non_triangles == 1);
}

TEST_CASE("PLY: ASCII, binary little- and big-endian give the same mesh") {
    TempDir dir;
    const auto ascii = io::load_surface(dir.write("a.ply",
                                                  "ply\nformat ascii 1.0\ncomment hi\nelement vertex 4\n"
                                                  "property float x\nproperty float y\nproperty float z\n"
                                                  "property uchar confidence\n"
                                                  "element face 1\nproperty list uchar int vertex_indices\n"
                                                  "end_header\n0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n4 0 1 2 3\n"))
                           .surface;
    const auto le = io::load_surface(dir.write("le.ply", binary_ply(false))).surface;
    const auto be = io::load_surface(dir.write("be.ply", binary_ply(true))).surface;
    for (const auto* s : {&ascii, &le, &be}) {
        CHECK(s->num_vertices() == 4);
        CHECK(s->num_faces() == 2);
        CHECK(s->positions()[1] == Vec3(1, 0, 0));
        CHECK(std::equal(s->triangles().begin(), s->triangles().end(), ascii.triangles().begin()));
    }
}

TEST_CASE("PLY: per-vertex texture coordinates become corner UVs") {
    TempDir dir;
    const auto s = io::load_surface(dir.write("uv.ply",
                                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                              "property float y\nproperty float z\nproperty float u\n"
                                              "property float v\nelement face 1\n"
                                              "property list uchar uint vertex_indices\nend_header\n"
                                              "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"))
                       .surface;
    REQUIRE(s.has_uvs());
    CHECK(s.corner_uvs()[1] == Vec2(1, 0));
    CHECK(s.corner_uvs()[2] == Vec2(0, 1));
}

TEST_CASE("STL: ASCII and binary, corners welded into shared vertices") {
    TempDir dir;
    const auto ascii = io::load_surface(dir.write("a.stl",
                                                  "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                                  "vertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
                                                  "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\n"
                                                  "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n"))
                           .surface;
    // A binary STL may begin with "solid": the size decides.
    std::string bin = binary_stl({{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, -0.0f, 1, 0}});
    bin.replace(0, 5, "solid");
    const auto binary = io::load_surface(dir.write("b.stl", bin)).surface;
    for (const auto* s : {&ascii, &binary}) {
        CHECK(s->num_vertices() == 4);
        CHECK(s->num_faces() == 2);
        CHECK(analyze(*s).boundary_edges == 4);  // welded: the diagonal is shared
    }
}

TEST_CASE("OBJ: materials from MTL, texture paths, corner UVs, negative indices, polygons") {
    TempDir dir;
    dir.write("tex.png", "not really a png; only its existence is checked");
    dir.write("m.mtl",
              "newmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 32\nmap_Kd -s 1 1 1 tex.png\n"
              "newmtl blue\nKd 0 0 1\nd 0.5\nmap_Kd missing.png\n");
    const auto loaded = io::load_surface(dir.write("a.obj",
                                                   "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                                   "usemtl red\nf 1/1/1 2/2/1 3/3/1\n"
                                                   "usemtl blue\nf -4/-4 -2/-2 -1/-1\n"));
    const auto& s = loaded.surface;
    CHECK(s.num_vertices() == 4);
    CHECK(s.num_faces() == 2);
    REQUIRE(s.materials().size() == 2);
    CHECK(s.materials()[0].name == "red");
    CHECK(s.materials()[0].diffuse == Vec3(1, 0, 0));
    CHECK(s.materials()[0].shininess == 32.0f);
    CHECK(std::filesystem::path(s.materials()[0].diffuse_texture).filename() == "tex.png");
    CHECK(s.materials()[1].opacity == 0.5f);
    CHECK(s.face_materials()[0] == 0);
    CHECK(s.face_materials()[1] == 1);
    REQUIRE(s.has_uvs());
    CHECK(s.corner_uvs()[4] == Vec2(1, 1));  // face 2, corner 1 is vt -2 = vt 3
    bool warned = false;
    for (const auto& w : loaded.warnings) warned |= w.find("missing.png") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("OBJ: one mtllib statement may name several libraries") {
    TempDir dir;
    dir.write("a.mtl", "newmtl red\nKd 1 0 0\n");
    dir.write("b.mtl", "newmtl green\nKd 0 1 0\n");
    const auto loaded = io::load_surface(dir.write("two.obj",
                                                   "mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                   "usemtl green\nf 1 2 3\n"));
    REQUIRE(loaded.surface.materials().size() == 2);
    CHECK(loaded.surface.materials()[loaded.surface.face_materials()[0]].diffuse == Vec3(0, 1, 0));
    for (const auto& w : loaded.warnings) CHECK_MESSAGE(w.find("material") == std::string::npos, w);
}

TEST_CASE("OBJ: a missing .mtl and an undefined material are warnings, not failures") {
    TempDir dir;
    const auto loaded =
        io::load_surface(dir.write("a.obj", "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl ghost\nf 1 2 3\n"));
    CHECK(loaded.surface.num_faces() == 1);
    REQUIRE(loaded.warnings.size() >= 2);
    CHECK(loaded.warnings[0].find("nowhere.mtl") != std::string::npos);
    CHECK(loaded.surface.materials()[0].name == "ghost");
}

TEST_CASE("Triangulation: a concave polygon keeps its area and orientation") {
    TempDir dir;
    // An L-shaped hexagon of area 3 in z = 0, counter-clockwise about +z.
    const auto s = io::load_surface(dir.write("l.obj",
                                              "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
                                              "f 1 2 3 4 5 6\n"))
                       .surface;
    REQUIRE(s.num_faces() == 4);
    double area = 0.0;
    for (const auto& t : s.triangles()) {
        const Vec3 n = glm::cross(s.positions()[t[1]] - s.positions()[t[0]], s.positions()[t[2]] - s.positions()[t[0]]);
        CHECK(n.z > 0.0f);  // every triangle faces +z: none flipped, none outside the polygon
        area += 0.5 * n.z;
    }
    CHECK(area == doctest::Approx(3.0).epsilon(1e-12));
}

TEST_CASE("Welding merges duplicate vertices only when asked") {
    TempDir dir;
    const auto path = dir.write("dup.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n");
    const auto plain = io::load_surface(path);
    CHECK(plain.surface.num_vertices() == 6);
    CHECK(analyze(plain.surface).duplicate_vertices == 2);
    CHECK(analyze(plain.surface).components == 2);
    const auto welded = io::load_surface(path, {.weld = true});
    CHECK(welded.welded == 2);
    CHECK(welded.surface.num_vertices() == 4);
    CHECK(analyze(welded.surface).components == 1);
    CHECK(analyze(welded.surface).boundary_edges == 4);
}

TEST_CASE("Non-manifold input: OpenMesh's refusals are counted and reported") {
    TempDir dir;
    // Three triangles on one edge (0, 1): the third makes it a complex edge.
    const auto loaded = io::load_surface(dir.write("fin.off",
                                                   "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                                   "3 0 1 2\n3 1 0 3\n3 0 1 4\n"));
    CHECK(loaded.surface.num_faces() == 2);
    CHECK(loaded.surface.build_report().dropped_non_manifold == 1);
    bool said = false;
    for (const auto& w : loaded.warnings) said |= w.find("OpenMesh refused") != std::string::npos;
    CHECK(said);
}
