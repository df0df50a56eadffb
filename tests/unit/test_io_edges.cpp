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
#include "zahir/io/detail/json_depth.hpp"
#include "zahir/io/json.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/io/png.hpp"
#include "zahir/io/skin_image.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// The reason unreadable_reason gives for `path`, or "" when the file is readable.
std::string edge_reason(const std::filesystem::path& path, std::uintmax_t limit = io::detail::max_input_bytes) {
    std::uintmax_t size = 0;
    return io::detail::unreadable_reason(path, limit, size).value_or("");
}

std::filesystem::path edge_fifo(const TempDir& dir, const std::string& name) {
    const auto p = dir.path() / name;
    REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
    return p;
}

std::filesystem::path edge_loop(const TempDir& dir, const std::string& name) {
    const auto p = dir.path() / name;
    std::filesystem::create_symlink(name, p);  // a link to itself
    return p;
}

/// An 18-byte TGA header (uncompressed true colour, 24 bits) claiming w x h pixels, followed by `pixels` bytes.
std::string edge_tga(std::uint16_t w, std::uint16_t h, std::size_t pixels = 0, std::uint8_t type = 2) {
    std::string t(18, '\0');
    t[2] = static_cast<char>(type);
    t[12] = static_cast<char>(w & 0xFF), t[13] = static_cast<char>(w >> 8);
    t[14] = static_cast<char>(h & 0xFF), t[15] = static_cast<char>(h >> 8);
    t[16] = 24;
    return t + std::string(pixels, '\x40');
}

/// A PNG signature and IHDR chunk claiming w x h (no pixel data: the header alone).
std::string edge_png_header(std::uint32_t w, std::uint32_t h) {
    std::string p = "\x89PNG\r\n\x1a\n";
    p += std::string("\0\0\0\x0dIHDR", 8);
    for (const std::uint32_t v : {w, h})
        for (int s = 24; s >= 0; s -= 8) p += static_cast<char>((v >> s) & 0xFF);
    p += std::string("\x08\x06\0\0\0", 5);  // 8 bits, RGBA, deflate, filter 0, no interlace
    p += std::string(4, '\0');              // CRC (stb_image does not check it)
    return p;
}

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

TEST_CASE("io edges: one file check says what is wrong with FIFOs, directories, loops and long names") {
    TempDir dir;
    const auto file = dir.write("ok.txt", "hello");
    CHECK(edge_reason(file) == "");
    CHECK(edge_reason(file, 4).find("more than the 4") != std::string::npos);
    CHECK(edge_reason(dir.path() / "missing") == "no such file");
    CHECK(edge_reason(dir.path()).find("is a directory") != std::string::npos);
    CHECK(edge_reason(edge_fifo(dir, "f")).find("not a regular file") != std::string::npos);
    CHECK(edge_reason(edge_loop(dir, "loop")) == "is a symbolic link loop");
    CHECK(edge_reason(dir.path() / std::string(5000, 'a')) == "file name too long");
    // read_file refuses them all with a LoadError naming the file, and never opens the FIFO.
    CHECK_THROWS_WITH_AS(io::detail::read_file(dir.path() / "f"), doctest::Contains("not a regular file"), LoadError);
    CHECK_THROWS_WITH_AS(io::detail::read_file(dir.path() / "loop"), doctest::Contains("loop"), LoadError);
    CHECK(io::detail::read_file(file) == "hello");
}

TEST_CASE("io edges: read_png goes through the file check (FIFO, loop, long name: LoadError, not a hang or throw)") {
    TempDir dir;
    CHECK_THROWS_WITH_AS(io::read_png(edge_fifo(dir, "t.png")), doctest::Contains("not a regular file"), LoadError);
    CHECK_THROWS_WITH_AS(io::read_png(edge_loop(dir, "l.png")), doctest::Contains("symbolic link loop"), LoadError);
    CHECK_THROWS_WITH_AS(io::read_png(dir.path() / (std::string(5000, 'x') + ".png")),
                         doctest::Contains("file name too long"), LoadError);
    CHECK_THROWS_WITH_AS(io::load_skin_image(edge_fifo(dir, "s.tga")), doctest::Contains("not a regular file"),
                         LoadError);
}

TEST_CASE("io edges: an OBJ's map_Kd naming a FIFO, a loop or a long name is a warning that says which") {
    TempDir dir;
    edge_fifo(dir, "fifo.png");
    edge_loop(dir, "loop.png");
    const std::string long_name = std::string(5000, 'n') + ".png";
    dir.write("m.mtl", "newmtl a\nmap_Kd fifo.png\nnewmtl b\nmap_Kd loop.png\nnewmtl c\nmap_Kd " + long_name + "\n");
    const auto obj = dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    const auto loaded = io::load_surface(obj);
    std::string all;
    for (const auto& w : loaded.warnings) all += w + "\n";
    CHECK_MESSAGE(all.find("'fifo.png': is not a regular file") != std::string::npos, all);
    CHECK_MESSAGE(all.find("'loop.png': is a symbolic link loop") != std::string::npos, all);
    CHECK_MESSAGE(all.find("file name too long") != std::string::npos, all);
}

TEST_CASE("io edges: bounding_sphere terminates on NaN and infinite points, and on huge finite ones") {
    // Before: a NaN point was inside no ball, so Welzl recursed on every later point (1,600 points: 3 s, growing
    // as n^3) and returned a finite radius that held nothing (1.49 here). Now non-finite points are left out of
    // the search, the centre is that of the finite points, and the radius is +infinity.
    std::vector<Vec3> points;
    for (int i = 0; i < 1600; ++i)
        points.emplace_back(std::cos(0.01f * float(i)), std::sin(0.03f * float(i)), 0.001f * float(i));
    const BoundingSphere finite = bounding_sphere(points);
    REQUIRE(std::isfinite(finite.radius));
    for (const float bad : {std::nanf(""), INFINITY}) {
        std::vector<Vec3> with_bad = points;
        with_bad.push_back(with_bad[800]);
        with_bad[800].y = bad;
        const BoundingSphere s = bounding_sphere(with_bad);
        CHECK(std::isinf(s.radius));  // no finite ball holds a non-finite point
        // The same finite points in another order: Welzl's answer is exact up to rounding (1e-5 of the radius).
        CHECK(glm::length(s.center - finite.center) <= 1e-5f * finite.radius);
    }
    const std::vector<Vec3> only_nan(5, Vec3(std::nanf("")));
    CHECK(std::isinf(bounding_sphere(only_nan).radius));
    // Finite but near float's limit: the search runs in double, and the float radius rounds up to infinity.
    const std::vector<Vec3> huge{Vec3(3.4e38f, 0, 0), Vec3(-3.4e38f, 0, 0), Vec3(0, 3.4e38f, 0)};
    const BoundingSphere h = bounding_sphere(huge);
    CHECK(h.radius >= 3.4e38f);
    CHECK(std::isfinite(h.center.x));
}

TEST_CASE("io edges: JSON nesting is bounded by a scan that skips strings and escapes") {
    const std::string deep = std::string(513, '[') + std::string(513, ']');
    CHECK_THROWS_WITH_AS(io::detail::check_json_depth(deep, "f.gltf"), doctest::Contains("more than 512 levels"),
                         LoadError);
    CHECK_NOTHROW(io::detail::check_json_depth(std::string(512, '[') + std::string(512, ']'), "f.gltf"));
    // Brackets inside strings, and an escaped quote before them, do not count.
    CHECK_NOTHROW(io::detail::check_json_depth(R"({"a":"\"[[[{{{","b":[1]})", "f.gltf", 2));
    CHECK_THROWS_AS(io::detail::check_json_depth(R"({"a":"\\",[[1]]})", "f.gltf", 2), LoadError);
}

TEST_CASE("io edges: a binary PLY element of no properties and 2^63 - 1 items is refused at once") {
    TempDir dir;
    const std::string head =
        "ply\nformat binary_little_endian 1.0\nelement junk 9223372036854775807\n"
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
        body.append(reinterpret_cast<const char*>(&f), 4);
    body += '\x03';
    for (const std::int32_t i : {0, 1, 2}) body.append(reinterpret_cast<const char*>(&i), 4);
    const auto path = dir.write("junk.ply", head + body);
    CHECK_THROWS_WITH_AS(io::load_surface(path),
                         doctest::Contains("has 9223372036854775807 items, larger than the file"), LoadError);
    // A few property-less items are skipped in one step, with the usual warning.
    std::string small = head;
    small.replace(small.find("9223372036854775807"), 19, "5");
    const auto ok = io::load_surface(dir.write("junk5.ply", small + body));
    CHECK(ok.surface.num_faces() == 1);
    bool warned = false;
    for (const auto& w : ok.warnings) warned |= w.find("ignored PLY element 'junk' (5 items)") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("io edges: image headers are checked before decoding (TGA skins, PNG textures)") {
    TempDir dir;
    // 18 bytes claiming 16384 x 16384: refused from the header, before stb_image allocates 1 GiB.
    const auto big = dir.write("big.tga", edge_tga(16384, 16384));
    CHECK_THROWS_WITH_AS(io::load_skin_image(big), doctest::Contains("16384 x 16384 pixels is larger than"), LoadError);
    // Within the pixel limit but more pixels than the bytes can hold (uncompressed: one byte a pixel at least).
    const auto lying = dir.write("lying.tga", edge_tga(4096, 4096, 100));
    CHECK_THROWS_WITH_AS(io::load_skin_image(lying), doctest::Contains("more than its 118 bytes can hold"), LoadError);
    const auto lying_rle = dir.write("rle.tga", edge_tga(4096, 4096, 100, 10));
    CHECK_THROWS_WITH_AS(io::load_skin_image(lying_rle), doctest::Contains("bytes can hold"), LoadError);
    // A real small TGA still decodes.
    const auto small = io::load_skin_image(dir.write("small.tga", edge_tga(2, 2, 12)));
    CHECK(small.width == 2);
    CHECK(small.rgba[0] == 0x40);
    // As an MD2's skin: a warning, the model still loads.
    std::filesystem::copy_file(zahir::test::test_data("md2/tetra.md2"), dir.path() / "tetra.md2");
    dir.write("tetra.tga", edge_tga(16384, 16384));
    const auto md2 = io::load_md2(dir.path() / "tetra.md2");
    CHECK(!md2.skin);
    std::string all;
    for (const auto& w : md2.warnings) all += w + "\n";
    CHECK_MESSAGE(all.find("larger than") != std::string::npos, all);
    // read_png (map_Kd and --texture images): the IHDR alone says 8192 x 16384.
    const auto bomb = dir.write("bomb.png", edge_png_header(8192, 16384));
    CHECK_THROWS_WITH_AS(io::read_png(bomb), doctest::Contains("8192 x 16384 pixels is larger than"), LoadError);
}

TEST_CASE("io edges: a PCX header asking for 12.9 GB from 896 bytes is refused before allocating") {
    std::string pcx(128, '\0');
    pcx[0] = 0x0A, pcx[1] = 5, pcx[2] = 1, pcx[3] = 8;
    pcx[10] = '\xff', pcx[11] = '\xff';  // ymax 65535: 65536 rows of one pixel
    pcx[65] = 3;                         // three planes
    pcx[66] = '\xff', pcx[67] = '\xff';  // 65535 bytes a line
    pcx += std::string(768, '\xc1');     // runs of one
    REQUIRE(pcx.size() == 896);
    TempDir dir;
    CHECK_THROWS_WITH_AS(io::load_skin_image(dir.write("skin.pcx", pcx)), doctest::Contains("can hold"), LoadError);
}

TEST_CASE("io edges: a material library that is not one shows none of its content, and warnings are capped") {
    TempDir dir;
    std::string secret;
    for (int i = 0; i < 50; ++i) secret += "user" + std::to_string(i) + ":x:1000:1000::/home:/bin/sh\n";
    dir.write("passwd", secret);
    const auto obj = dir.write("a.obj", "mtllib passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const auto loaded = io::load_surface(obj);
    std::string all;
    for (const auto& w : loaded.warnings) all += w + "\n";
    CHECK_MESSAGE(all.find("user") == std::string::npos, all);
    CHECK_MESSAGE(all.find("not a material library (no newmtl statement in 50 lines)") != std::string::npos, all);
    // 100 undefined materials: 19 warnings and one line counting the other 81.
    std::string many = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 100; ++i) many += "usemtl m" + std::to_string(i) + "\nf 1 2 3\n";
    const auto soup = io::parse_obj(many, "many.obj");
    REQUIRE(soup.warnings.size() == io::detail::max_warnings);
    CHECK(soup.warnings.back() == "81 more warnings not shown");
}

TEST_CASE("io edges: the JSON writer replaces invalid UTF-8, keeps valid UTF-8") {
    std::ostringstream out;
    io::JsonWriter json(out);
    json.begin_object();
    json.field("latin1", "caf\xe9 \xff\xfe");
    json.field("utf8", "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82");
    // An overlong '/', a surrogate, a code point above U+10FFFF, a sequence cut short.
    json.field("overlong", "\xc0\xaf \xed\xa0\x80 \xf4\x90\x80\x80 \xe2\x82");
    json.end_object();
    const std::string s = out.str();
    CHECK(edge_valid_utf8(s));
    CHECK(s.find(R"("latin1": "caf\ufffd \ufffd\ufffd")") != std::string::npos);
    CHECK(s.find("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82") != std::string::npos);
    CHECK(s.find(R"("overlong": "\ufffd\ufffd \ufffd\ufffd\ufffd \ufffd\ufffd\ufffd\ufffd \ufffd\ufffd")") !=
          std::string::npos);
}
