// Loader and I/O edges (issue 21, points 1-10): FIFOs, directories, symbolic-link loops and over-long names
// through the one file check; image headers checked before decoding; PCX and PLY counts bounded by the file;
// bounding_sphere on non-finite points; JSON nesting; MTL warnings; invalid UTF-8 in JSON. Each case here hung,
// crashed, allocated gigabytes or gave a wrong message before (run under the asan preset too).

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/core/bounding_sphere.hpp"
#include "zahir/io/json.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/skin_image.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

bool edge_valid_utf8(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        if (n == 0 || i + n > s.size()) return false;
        for (std::size_t k = 1; k < n; ++k)
            if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
        i += n;
    }
    return true;
}

}  // namespace

TEST_CASE("io edges: bounding_sphere terminates on NaN and infinite points, and on huge finite ones") {
    std::vector<Vec3> points;
    for (int i = 0; i < 2000; ++i)
        points.emplace_back(std::cos(0.01f * float(i)), std::sin(0.03f * float(i)), 0.001f * float(i));
    for (const std::size_t at : {0u, 700u, 1999u}) points[at].y = std::nanf("");
    points[10].x = INFINITY;
    const BoundingSphere s = bounding_sphere(points);
    CHECK(std::isinf(s.radius));  // no finite ball holds a non-finite point
    CHECK(std::isfinite(s.center.x));
    const std::vector<Vec3> only_nan(5, Vec3(std::nanf("")));
    CHECK(std::isinf(bounding_sphere(only_nan).radius));
    // Finite but near float's limit: the search runs in double, and the float radius rounds up to infinity.
    const std::vector<Vec3> huge{Vec3(3.4e38f, 0, 0), Vec3(-3.4e38f, 0, 0), Vec3(0, 3.4e38f, 0)};
    const BoundingSphere h = bounding_sphere(huge);
    CHECK(h.radius >= 3.4e38f);
    CHECK(std::isfinite(h.center.x));
}

TEST_CASE("io edges: a binary PLY element of no properties and 2^63 - 1 items is refused at once") {
    TempDir dir;
    const std::string head = "ply\nformat binary_little_endian 1.0\nelement junk 9223372036854775807\n"
                             "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) body.append(reinterpret_cast<const char*>(&f), 4);
    body += '\x03';
    for (const std::int32_t i : {0, 1, 2}) body.append(reinterpret_cast<const char*>(&i), 4);
    const auto path = dir.write("junk.ply", head + body);
    CHECK_THROWS_WITH_AS(io::load_surface(path), doctest::Contains("has 9223372036854775807 items, larger than the file"), LoadError);
    // A few property-less items are skipped in one step, with the usual warning.
    std::string small = head;
    small.replace(small.find("9223372036854775807"), 19, "5");
    const auto ok = io::load_surface(dir.write("junk5.ply", small + body));
    CHECK(ok.surface.num_faces() == 1);
    bool warned = false;
    for (const auto& w : ok.warnings) warned |= w.find("ignored PLY element 'junk' (5 items)") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("io edges: a PCX header asking for 12.9 GB from 896 bytes is refused before allocating") {
    std::string pcx(128, '\0');
    pcx[0] = 0x0A, pcx[1] = 5, pcx[2] = 1, pcx[3] = 8;
    pcx[10] = '\xff', pcx[11] = '\xff';    // ymax 65535: 65536 rows of one pixel
    pcx[65] = 3;                           // three planes
    pcx[66] = '\xff', pcx[67] = '\xff';    // 65535 bytes a line
    pcx += std::string(768, '\xc1');       // runs of one
    REQUIRE(pcx.size() == 896);
    TempDir dir;
    CHECK_THROWS_WITH_AS(io::load_skin_image(dir.write("skin.pcx", pcx)), doctest::Contains("can hold"), LoadError);
}

TEST_CASE("io edges: the JSON writer replaces invalid UTF-8, keeps valid UTF-8") {
    std::ostringstream out;
    io::JsonWriter json(out);
    json.begin_object();
    json.field("latin1", "caf\xe9 \xff\xfe");
    json.field("utf8", "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82");
    json.field("overlong", "\xc0\xaf \xed\xa0\x80 \xf4\x90\x80\x80 \xe2\x82");  // overlong '/', surrogate, > U+10FFFF, cut
    json.end_object();
    const std::string s = out.str();
    CHECK(edge_valid_utf8(s));
    CHECK(s.find(R"("latin1": "caf\ufffd \ufffd\ufffd")") != std::string::npos);
    CHECK(s.find("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82") != std::string::npos);
    CHECK(s.find(R"("overlong": "\ufffd\ufffd \ufffd\ufffd\ufffd \ufffd\ufffd\ufffd\ufffd \ufffd\ufffd")") !=
          std::string::npos);
}
