// Writers: what is written reads back to the same mesh; failed writes leave nothing behind.

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/write_mesh.hpp"

using namespace zahir;

TEST_CASE("PLY, OBJ and OFF round trips keep positions, order and triangles") {
    test::TempDir dir;
    const StaticSurface s(test::torus(12, 8));
    for (const char* name : {"t.ply", "t.obj", "t.off"}) {
        CAPTURE(name);
        io::write_mesh(dir.path() / name, s);
        const auto back = io::load_surface(dir.path() / name).surface;
        REQUIRE(back.num_vertices() == s.num_vertices());
        REQUIRE(back.num_faces() == s.num_faces());
        for (std::size_t v = 0; v < s.num_vertices(); ++v)
            CHECK(back.positions()[v] == s.positions()[v]);  // %.9g is exact for float
        CHECK(std::equal(back.triangles().begin(), back.triangles().end(), s.triangles().begin()));
    }
    io::write_ply(dir.path() / "a.ply", s, {}, {.binary = false});
    CHECK(io::load_surface(dir.path() / "a.ply").surface.positions()[5] == s.positions()[5]);
}

TEST_CASE("PLY extra vertex properties are written in the header and the body") {
    test::TempDir dir;
    const StaticSurface s(test::icosphere(1));
    std::vector<float> k(s.num_vertices());
    for (std::size_t v = 0; v < k.size(); ++v) k[v] = static_cast<float>(v) * 0.5f;
    const io::VertexProperty props[] = {{"k1", k}};
    io::write_ply(dir.path() / "k.ply", s, props, {.binary = false});
    const std::string text = test::read_bytes(dir.path() / "k.ply");
    CHECK(text.find("property float k1\n") != std::string::npos);
    CHECK(text.find(" 20.5\n") != std::string::npos);  // vertex 41's k1, last on its line
    CHECK(io::load_surface(dir.path() / "k.ply").surface.num_vertices() == s.num_vertices());
    const std::vector<float> short_values(3);
    const io::VertexProperty bad[] = {{"k2", short_values}};
    CHECK_THROWS_AS(io::write_ply(dir.path() / "bad.ply", s, bad), WriteError);
    CHECK(!std::filesystem::exists(dir.path() / "bad.ply"));
}

TEST_CASE("Writes into a missing folder or an unknown format fail with the path, leaving no file") {
    test::TempDir dir;
    const StaticSurface s(test::icosphere(0));
    CHECK_THROWS_WITH_AS(io::write_mesh(dir.path() / "no/such/dir/x.ply", s), doctest::Contains("does not exist"),
                         WriteError);
    CHECK_THROWS_WITH_AS(io::write_mesh(dir.path() / "x.stl", s), doctest::Contains("unknown mesh format"), WriteError);
    CHECK(std::filesystem::is_empty(dir.path()));
}
