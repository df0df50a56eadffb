// PLY triangle strips (element tristrips, -1 restarts, alternating winding), ASCII and binary.

#include <bit>
#include <cstring>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

// A ribbon of 8 vertices, v(2k) = (k, 0, 0) and v(2k+1) = (k, 1, 0), then a triangle of 3 more at z = 1.
constexpr float strip_xyz[11][3] = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {2, 0, 0}, {2, 1, 0},
                                    {3, 0, 0}, {3, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
// The ribbon as one strip, a restart, and the triangle as a strip whose repeated 10s add nothing.
constexpr std::int32_t strip_list[] = {0, 1, 2, 3, 4, 5, 6, 7, -1, 8, 9, 10, 10, 10};
// Triangle i of a strip is (s_i, s_i+1, s_i+2), the odd ones with their first two swapped.
const std::vector<std::array<Index, 3>> strip_triangles = {{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 5},
                                                           {4, 5, 6}, {6, 5, 7}, {8, 9, 10}};

std::string strips_header(const char* format, const char* list_type) {
    return std::string("ply\nformat ") + format +
           " 1.0\nelement vertex 11\nproperty float x\nproperty float y\n"
           "property float z\nelement tristrips 1\nproperty list int " +
           list_type + " vertex_indices\nend_header\n";
}

std::string ascii_strips() {
    std::string s = strips_header("ascii", "int");
    for (const auto& p : strip_xyz)
        s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    s += std::to_string(std::size(strip_list));
    for (auto i : strip_list) s += " " + std::to_string(i);
    return s + "\n";
}

/// `unsigned_list`: the indices as uint, the restart as 2^32 - 1.
std::string binary_strips(bool big_endian, bool unsigned_list) {
    std::string s =
        strips_header(big_endian ? "binary_big_endian" : "binary_little_endian", unsigned_list ? "uint" : "int");
    const auto put = [&](auto v) {
        char b[sizeof v];
        std::memcpy(b, &v, sizeof v);
        if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof v);
        s.append(b, sizeof v);
    };
    for (const auto& p : strip_xyz)
        for (float c : p) put(c);
    put(static_cast<std::int32_t>(std::size(strip_list)));
    for (auto i : strip_list) put(static_cast<std::uint32_t>(i));  // -1 -> 2^32 - 1, the same bytes
    return s;
}

std::vector<std::array<Index, 3>> polygons_of(const mesh::PolygonSoup& soup) {
    std::vector<std::array<Index, 3>> out;
    for (std::size_t k = 0; k < soup.num_polygons(); ++k) {
        REQUIRE(soup.polygon_size(k) == 3);
        const Index* c = soup.corner_vertex.data() + soup.offsets[k];
        out.push_back({c[0], c[1], c[2]});
    }
    return out;
}

}  // namespace

TEST_CASE("PLY strips: ASCII and binary tristrips give the known triangles, every one wound as the first") {
    test::TempDir dir;
    const std::pair<const char*, std::string> files[] = {
        {"ascii.ply", ascii_strips()},
        {"le.ply", binary_strips(false, false)},
        {"be.ply", binary_strips(true, false)},
        {"le_uint.ply", binary_strips(false, true)},
    };
    for (const auto& [name, bytes] : files) {
        CAPTURE(name);
        const auto path = dir.write(name, bytes);
        CHECK(polygons_of(io::load_polygons(path)) == strip_triangles);
        const auto loaded = io::load_surface(path);
        const auto& s = loaded.surface;
        REQUIRE(s.num_faces() == 7);
        CHECK(s.num_vertices() == 11);
        // The ribbon's six triangles face -z (the strip's first, (0,0) (0,1) (1,0), does), the last one +z.
        for (std::size_t f = 0; f < s.num_faces(); ++f) {
            const auto& t = s.triangles()[f];
            const Vec3 n =
                glm::cross(s.positions()[t[1]] - s.positions()[t[0]], s.positions()[t[2]] - s.positions()[t[0]]);
            CHECK(n.z == (f < 6 ? -1.0f : 1.0f));
        }
        // The repeated 10s make no triangle and no warning about dropped ones.
        for (const auto& w : loaded.warnings) CHECK(w.find("dropped") == std::string::npos);
    }
}

TEST_CASE("PLY strips: bad strips fail with one line that says what") {
    test::TempDir dir;
    std::string out_of_range = ascii_strips();
    out_of_range.replace(out_of_range.rfind(" 10\n"), 4, " 11\n");
    CHECK_THROWS_WITH_AS(io::load_polygons(dir.write("range.ply", out_of_range)),
                         doctest::Contains("tristrips 0: vertex index 11 out of range [0, 11)"), LoadError);
    std::string floats = ascii_strips();
    floats.replace(floats.find("list int int"), 12, "list int float");
    CHECK_THROWS_WITH_AS(io::load_polygons(dir.write("float.ply", floats)),
                         doctest::Contains("tristrips vertex_indices are not integers"), LoadError);
    const std::string empty = strips_header("ascii", "int") +
                              "0 0 0\n1 0 0\n0 1 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n"
                              "0 0 0\n0 0 0\n0 0 0\n0 0 0\n2 0 1\n";
    CHECK_THROWS_WITH_AS(io::load_polygons(dir.write("empty.ply", empty)),
                         doctest::Contains("no faces: the triangle strips hold no triangle"), LoadError);
}
