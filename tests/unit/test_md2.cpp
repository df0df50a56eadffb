// Quake II MD2: a synthetic file whose every byte the test knows, hostile copies of it, the normal table, and
// the two real models of ../shared/data/md2 against the counts in ../shared/data/README.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include "support.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/mesh/split_non_manifold.hpp"
#include "zahir/surface/keyframe_surface.hpp"
#include "zahir/surface/uv_seams.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// MD2 coordinates as the file stores them (Z-up), not turned Y-up as load_md2 does by default: what the
/// hand-decoded values and the normal table below are written in.
io::Md2Options md2_file_axes() {
    io::Md2Options o;
    o.up_axis = UpAxis::y;
    return o;
}

template <class T>
void put(std::string& b, std::size_t at, T v) {
    if (b.size() < at + sizeof v) b.resize(at + sizeof v, '\0');
    std::memcpy(b.data() + at, &v, sizeof v);
}

// The synthetic file's layout (byte offsets), so hostile tests can name the byte they corrupt.
constexpr std::size_t ofs_skins = 68, ofs_st = 132, ofs_tris = 148, ofs_frames = 196, frame_size = 56, ofs_glcmds = 364,
                      ofs_end = 448;

/// A tetrahedron: 4 vertices, 4 st, 4 triangles, 3 frames ("wave01", "wave02", "run1"), one skin name,
/// a strip and a fan of OpenGL commands. Frame 0 is the fact sheet's example: scale (0.1, 0.2, 0.3),
/// translate (-10, 0, 5), vertex 0 bytes (100, 50, 255) -> (0, 10, 81.5).
std::string synthetic_md2() {
    std::string b;
    const std::int32_t header[17] = {844121161,
                                     8,
                                     64,
                                     32,
                                     int(frame_size),
                                     1,
                                     4,
                                     4,
                                     4,
                                     21,
                                     3,
                                     int(ofs_skins),
                                     int(ofs_st),
                                     int(ofs_tris),
                                     int(ofs_frames),
                                     int(ofs_glcmds),
                                     int(ofs_end)};
    for (int i = 0; i < 17; ++i) put(b, 4 * i, header[i]);
    const char skin[] = "models/test/skin.pcx";
    b.resize(ofs_skins + 64, '\0');
    std::memcpy(b.data() + ofs_skins, skin, sizeof skin);
    const std::int16_t st[4][2] = {{0, 0}, {64, 0}, {0, 32}, {32, 16}};
    for (int i = 0; i < 4; ++i) put(b, ofs_st + 4 * i, st[i][0]), put(b, ofs_st + 4 * i + 2, st[i][1]);
    // Clockwise seen from outside (Quake II's front faces); st index = vertex index except triangle 3.
    const std::int16_t tris[4][6] = {{0, 2, 1, 0, 2, 1}, {0, 1, 3, 0, 1, 3}, {1, 2, 3, 1, 2, 3}, {0, 3, 2, 3, 3, 2}};
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 6; ++c) put(b, ofs_tris + 12 * i + 2 * c, tris[i][c]);
    const char* names[3] = {"wave01", "wave02", "run1"};
    for (int f = 0; f < 3; ++f) {
        const std::size_t at = ofs_frames + frame_size * f;
        const float scale[3] = {0.1f, 0.2f, 0.3f}, translate[3] = {-10.0f, 0.0f, 5.0f + float(f)};
        for (int c = 0; c < 3; ++c) put(b, at + 4 * c, scale[c]), put(b, at + 12 + 4 * c, translate[c]);
        b.resize(at + 40, '\0');
        std::memcpy(b.data() + at + 24, names[f], std::strlen(names[f]));
        const std::uint8_t v[4][4] = {{100, 50, 255, 5}, {0, 0, 0, 0}, {255, 0, 0, 161}, {0, 255, 0, 2}};
        for (int i = 0; i < 4; ++i)
            for (int c = 0; c < 4; ++c) put(b, at + 40 + 4 * i + c, v[i][c]);
    }
    // Strip of 3, fan of 3, end: 1 + 9 + 1 + 9 + 1 = 21 words.
    std::size_t w = ofs_glcmds;
    const auto word = [&](auto v) { put(b, w, v), w += 4; };
    word(std::int32_t{3});
    for (int i = 0; i < 3; ++i) word(0.25f * float(i)), word(0.5f), word(std::int32_t{i});
    word(std::int32_t{-3});
    for (int i = 1; i < 4; ++i) word(0.5f), word(0.25f * float(i)), word(std::int32_t{i});
    word(std::int32_t{0});
    REQUIRE(b.size() == ofs_end);
    return b;
}

/// A minimal MD2 (no skins, st or OpenGL commands): `xyz` vertex bytes, `tris` triangles (clockwise, as Quake II
/// stores them), `frames` frames whose translate z is the frame number.
std::string tiny_md2(const std::vector<std::array<std::uint8_t, 3>>& xyz,
                     const std::vector<std::array<std::int16_t, 3>>& tris, int frames) {
    const std::int32_t n = std::int32_t(xyz.size()), t = std::int32_t(tris.size()), fsize = 40 + 4 * n;
    const std::int32_t ofs_tri = 68, ofs_frame = ofs_tri + 12 * t, end = ofs_frame + frames * fsize;
    const std::int32_t header[17] = {844121161, 8,      0,  0,  fsize,   0,         n,   0,  t,
                                     0,         frames, 68, 68, ofs_tri, ofs_frame, end, end};
    std::string b;
    for (int i = 0; i < 17; ++i) put(b, 4 * std::size_t(i), header[i]);
    for (std::size_t i = 0; i < tris.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) put(b, std::size_t(ofs_tri) + 12 * i + 2 * c, tris[i][c]);
    for (int f = 0; f < frames; ++f) {
        const std::size_t at = std::size_t(ofs_frame) + std::size_t(fsize) * std::size_t(f);
        for (std::size_t c = 0; c < 3; ++c) put(b, at + 4 * c, 1.0f), put(b, at + 12 + 4 * c, c == 2 ? float(f) : 0.0f);
        const std::string name = "fan" + std::to_string(f + 1);
        b.resize(at + 40, '\0');
        std::memcpy(b.data() + at + 24, name.data(), name.size());
        for (std::size_t v = 0; v < xyz.size(); ++v)
            for (std::size_t c = 0; c < 4; ++c)
                put(b, at + 40 + 4 * v + c, std::uint8_t(c < 3 ? xyz[v][c] + (c == 0 ? 10 * f : 0) : 0));
    }
    REQUIRE(b.size() == std::size_t(end));
    return b;
}

std::string with_i32(std::string b, std::size_t at, std::int32_t v) { return put(b, at, v), b; }
std::string with_i16(std::string b, std::size_t at, std::int16_t v) { return put(b, at, v), b; }

/// parse_md2 must throw a LoadError naming "test.md2" and the given byte offset, with `reason` in its message.
void check_error(const std::string& bytes, std::size_t byte, const std::string& reason) {
    try {
        io::parse_md2(bytes, "test.md2");
    } catch (const LoadError& e) {
        CAPTURE(e.what());
        CHECK(e.file() == "test.md2");
        CHECK(e.byte_offset() == byte);
        CHECK(std::string(e.what()).find("test.md2: byte " + std::to_string(byte) + ": ") == 0);
        CHECK(e.reason().find(reason) != std::string::npos);
        return;
    }
    FAIL("parsing succeeded, expected: " << reason);
}

double angle_degrees(Vec3 a, Vec3 b) {
    return std::acos(std::clamp(static_cast<double>(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)) *
           180.0 / 3.14159265358979323846;
}

}  // namespace

TEST_CASE("MD2 normal table: 162 unit vectors on the frequency-4 geodesic icosahedron, the fact sheet's entries") {
    // The construction: each icosahedron face (vertices (+-1, 0, +-phi) and cyclic permutations, normalised)
    // split into barycentric (i, j, k) / 4 and projected; 162 distinct points.
    const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<DVec3> ico;
    for (double a : {-1.0, 1.0})
        for (double b : {-phi, phi}) ico.insert(ico.end(), {{a, 0, b}, {0, b, a}, {b, a, 0}});
    for (auto& p : ico) p = glm::normalize(p);
    std::vector<DVec3> geodesic;
    double min_edge = 10;
    for (std::size_t i = 0; i < 12; ++i)
        for (std::size_t j = i + 1; j < 12; ++j) min_edge = std::min(min_edge, glm::length(ico[i] - ico[j]));
    const auto adjacent = [&](std::size_t i, std::size_t j) { return glm::length(ico[i] - ico[j]) < min_edge + 1e-9; };
    for (std::size_t a = 0; a < 12; ++a)
        for (std::size_t b = a + 1; b < 12; ++b)
            for (std::size_t c = b + 1; c < 12; ++c) {
                if (!adjacent(a, b) || !adjacent(b, c) || !adjacent(a, c)) continue;
                for (int i = 0; i <= 4; ++i)
                    for (int j = 0; i + j <= 4; ++j) {
                        const DVec3 p =
                            glm::normalize(double(i) * ico[a] + double(j) * ico[b] + double(4 - i - j) * ico[c]);
                        bool seen = false;
                        for (const auto& g : geodesic) seen = seen || glm::length(g - p) < 1e-6;
                        if (!seen) geodesic.push_back(p);
                    }
            }
    REQUIRE(geodesic.size() == 162);
    std::set<std::size_t> matched;
    for (std::size_t i = 0; i < io::md2_normal_count; ++i) {
        const DVec3 n(io::md2_normal(i));
        CAPTURE(i);
        CHECK(glm::length(n) == doctest::Approx(1.0).epsilon(2e-6));  // six printed digits: |n| - 1 < 2e-6
        std::size_t nearest = 0;
        for (std::size_t g = 1; g < geodesic.size(); ++g)
            if (glm::length(geodesic[g] - n) < glm::length(geodesic[nearest] - n)) nearest = g;
        CHECK(glm::length(geodesic[nearest] - n) < 2e-6);  // same six digits
        matched.insert(nearest);
    }
    CHECK(matched.size() == 162);  // every geodesic point appears once
    // ../shared/algorithms/textures-shading-animation.md, sec. 4
    CHECK(io::md2_normal(0) == Vec3(-0.525731f, 0.0f, 0.850651f));
    CHECK(io::md2_normal(1) == Vec3(-0.442863f, 0.238856f, 0.864188f));
    CHECK(io::md2_normal(2) == Vec3(-0.295242f, 0.0f, 0.955423f));
    CHECK(io::md2_normal(3) == Vec3(-0.309017f, 0.5f, 0.809017f));
    CHECK(io::md2_normal(4) == Vec3(-0.162460f, 0.262866f, 0.951056f));
    CHECK(io::md2_normal(5) == Vec3(0.0f, 0.0f, 1.0f));
    CHECK(io::md2_normal(161) == Vec3(-0.688191f, -0.587785f, -0.425325f));
}

TEST_CASE("MD2 synthetic: header, skins, st, triangles, frames, names, OpenGL commands") {
    const std::string bytes = synthetic_md2();
    // tests/data/md2/tetra.md2 (for the CLI tests) is this file, byte for byte.
    CHECK(test::read_bytes(test::test_data("md2/tetra.md2")) == bytes);
    const io::Md2File f = io::parse_md2(bytes, "test.md2");
    CHECK(f.warnings.empty());
    CHECK(f.skins == std::vector<std::string>{"models/test/skin.pcx"});
    REQUIRE(f.frames.size() == 3);
    CHECK(f.frames[0].name == "wave01");
    CHECK(f.frames[2].name == "run1");
    REQUIRE(f.gl_commands.size() == 2);
    CHECK(!f.gl_commands[0].fan);
    CHECK(f.gl_commands[1].fan);
    CHECK(f.gl_commands[1].corners[2].xyz == 3);
    CHECK(f.gl_commands[1].corners[2].t == 0.75f);  // already normalised: read as stored

    const KeyframeModel m = io::md2_keyframes(f, md2_file_axes());
    REQUIRE(m.frames.size() == 3);
    // The fact sheet's example, float arithmetic on exactly representable results but inexact 0.1, 0.2, 0.3:
    // within 1e-5 (a few ulps of 81.5).
    CHECK(m.frames[0].positions[0].x == doctest::Approx(0.0).epsilon(1e-5));
    CHECK(m.frames[0].positions[0].y == doctest::Approx(10.0).epsilon(1e-5));
    CHECK(m.frames[0].positions[0].z == doctest::Approx(81.5).epsilon(1e-5));
    // Bytes are unsigned: 255 * 0.1 - 10 = 15.5, not -0.1 - 10 (the signed-byte bug).
    CHECK(m.frames[1].positions[2].x == doctest::Approx(15.5).epsilon(1e-5));
    CHECK(m.frames[1].positions[2].z == doctest::Approx(6.0).epsilon(1e-5));  // frame 1's translate z = 6
    CHECK(m.frames[0].normals[0] == io::md2_normal(5));
    CHECK(m.frames[0].normals[2] == io::md2_normal(161));
    REQUIRE(m.animations.size() == 2);
    CHECK(m.animations[0].name == "wave");
    CHECK(m.animations[0].frame_count == 2);
    CHECK(m.animations[1].name == "run");
    CHECK(m.animations[1].first_frame == 2);
    CHECK(m.animations[1].fps == 10.0);

    KeyframeSurface<> s(m);
    REQUIRE(s.num_faces() == 4);
    CHECK(s.num_vertices() == 4);
    // Reversed winding: file (0, 2, 1) becomes (0, 1, 2), and its corner UVs follow.
    CHECK(s.triangles()[0] == Triangle{0, 1, 2});
    CHECK(s.corner_uvs()[1] == Vec2(1.0f, 1.0f));  // st (64, 0) / (64, 32), v flipped: (1, 1 - 0)
    CHECK(s.corner_uvs()[2] == Vec2(0.0f, 0.0f));  // st (0, 32)
    // Triangle 3 gives vertex 0 the st (32, 16): vertex 0 has two UVs, so the seam split makes one extra vertex.
    const UvSeamSplit split = split_uv_seams(s);
    CHECK(split.vertex.size() == 5);
    // Outward: the file's triangles are clockwise seen from outside; reversed, the recomputed normals point
    // away from the centroid.
    KeyframeSurface<LinearInterpolation, RecomputedNormals> r(m);
    const Vec3 centroid = 0.25f * (r.positions()[0] + r.positions()[1] + r.positions()[2] + r.positions()[3]);
    for (std::size_t v = 0; v < 4; ++v) CHECK(glm::dot(r.normals()[v], r.positions()[v] - centroid) > 0.0f);
}

TEST_CASE("MD2 hostile: each problem a LoadError naming the file and the byte") {
    const std::string good = synthetic_md2();
    check_error("IDP", 3, "truncated: an MD2 header needs 68 bytes");
    check_error(with_i32(good, 0, 0x33504449), 0, "not an MD2 file");  // "IDP3", an MD3
    check_error(with_i32(good, 4, 7), 4, "version 7");
    check_error(with_i32(good, 24, -1), 24, "num_xyz is negative");
    check_error(with_i32(good, 40, 0), 40, "no frames");
    check_error(with_i32(good, 16, 20), 16, "framesize 20 is smaller than 40 + 4 * num_xyz = 56");
    check_error(with_i32(good, 8, 0), 8, "skin size 0 x 32");
    check_error(with_i32(good, 64, 100000), good.size(), "the header says the file ends at byte 100000");
    check_error(with_i32(good, 64, 10), 64, "ofs_end 10 is inside the header");
    // Offsets beyond the end, and counts too large for the file.
    check_error(with_i32(good, 56, 400), 56, "frames section [400, 568) lies outside");
    check_error(with_i32(good, 40, 1000000), 56, "frames section");
    check_error(with_i32(good, 32, 0x7fffffff), 52, "triangles section");
    check_error(with_i32(good, 48, 2), 48, "st section [2, 18)");
    check_error(with_i32(good, 36, 1 << 30), 60, "glcmds section");
    // Indices out of range: triangle 2, corner 1 (vertex index at byte 148 + 24 + 2, st index 6 bytes later).
    check_error(with_i16(good, ofs_tris + 26, 4), ofs_tris + 26, "triangle 2: vertex index 4 out of range");
    check_error(with_i16(good, ofs_tris + 26, -1), ofs_tris + 26, "vertex index -1 out of range");
    check_error(with_i16(good, ofs_tris + 32, 9), ofs_tris + 32, "texture coordinate index 9 out of range");
    check_error(with_i32(good, ofs_glcmds + 12, 7), ofs_glcmds + 12, "OpenGL command: vertex index 7");
    check_error(with_i32(good, ofs_glcmds, 50), ofs_glcmds, "runs past num_glcmds");
    std::string nan = good;
    put(nan, ofs_frames + frame_size + 4, std::nanf(""));
    check_error(nan, ofs_frames + frame_size + 4, "frame scale is not a finite number");
    // Too many vertices for 16-bit indices, before any section is looked at.
    check_error(with_i32(good, 24, 70000), 24, "cannot be indexed by 16-bit triangles");
}

TEST_CASE("MD2 hostile: truncated at every byte, random corruption loads or fails cleanly") {
    const std::string good = synthetic_md2();
    for (std::size_t n = 0; n < good.size(); ++n) {
        CAPTURE(n);
        check_error(good.substr(0, n), n, "truncated");
    }
    // Non-fatal problems are warnings: normal index 200, a missing GL terminator, trailing bytes.
    std::string odd = good;
    put(odd, ofs_frames + 40 + 3, std::uint8_t{200});
    odd = with_i32(odd, 36, 20);  // num_glcmds stops before the terminating 0
    odd += "pad";
    const io::Md2File f = io::parse_md2(odd, "odd.md2");
    CHECK(f.warnings.size() == 3);
    const KeyframeModel m = io::md2_keyframes(f);
    CHECK(glm::length(m.frames[0].normals[0]) == doctest::Approx(1.0).epsilon(1e-6));  // recomputed, unit

    std::mt19937 rng(20261215);  // fixed seed: the same corruptions every run
    for (int trial = 0; trial < 2000; ++trial) {
        std::string b = good;
        const int flips = 1 + int(rng() % 4);
        for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xff);
        try {
            const auto file = io::parse_md2(b, "fuzz.md2");
            const KeyframeModel km = io::md2_keyframes(file);
            KeyframeSurface<CatmullRomInterpolation> s(km);
            s.set_time(0.123);
            for (const Vec3& p : s.positions()) REQUIRE(std::isfinite(p.x + p.y + p.z));
        } catch (const LoadError& e) {
            REQUIRE(e.byte_offset().has_value());
        }
    }
}

TEST_CASE("MD2 load_md2: the skin is found beside the model and decoded, errors name the path") {
    TempDir dir;
    const auto md2 = dir.write("model.md2", synthetic_md2());
    auto loaded = io::load_md2(md2);
    CHECK(!loaded.skin_path);
    CHECK(loaded.warnings.size() == 1);  // no skin image found

    // A 2 x 2 PCX: one plane, 8 bits, RLE run of 3 then a literal index 0xC1 escaped as a run of 1.
    std::string pcx(128, '\0');
    pcx[0] = 0x0A, pcx[1] = 5, pcx[2] = 1, pcx[3] = 8;
    put(pcx, 8, std::uint16_t{1}), put(pcx, 10, std::uint16_t{1}), pcx[65] = 1, put(pcx, 66, std::uint16_t{2});
    pcx += std::string{char(0xC3), char(7), char(0xC1), char(0xC1)};
    pcx += '\x0C';
    std::string palette(768, '\0');
    palette[3 * 7] = char(10), palette[3 * 7 + 1] = char(20), palette[3 * 7 + 2] = char(30);
    palette[3 * 0xC1] = char(200);
    pcx += palette;
    dir.write("skin.pcx", pcx);  // named by the file's skin path models/test/skin.pcx
    loaded = io::load_md2(md2);
    REQUIRE(loaded.skin);
    CHECK(loaded.skin_path->filename() == "skin.pcx");
    CHECK(loaded.skin->width == 2);
    CHECK(loaded.skin->rgba ==
          std::vector<std::uint8_t>{10, 20, 30, 255, 10, 20, 30, 255, 10, 20, 30, 255, 200, 0, 0, 255});

    std::string cut = synthetic_md2();
    cut.resize(100);
    const auto bad = dir.write("cut.md2", cut);
    CHECK_THROWS_WITH_AS(io::load_md2(bad), doctest::Contains("cut.md2: byte 100: truncated"), LoadError);
}

TEST_CASE("BMP skins: 8-bit palettised bottom-up and 24-bit top-down") {
    const auto bmp = [](int bits, int h, const std::string& palette, const std::string& pixels) {
        std::string b(54, '\0');
        b[0] = 'B', b[1] = 'M';
        put(b, 10, std::uint32_t(54 + palette.size())), put(b, 14, std::uint32_t{40});
        put(b, 18, std::int32_t{2}), put(b, 22, std::int32_t{h}), put(b, 26, std::uint16_t{1});
        put(b, 28, std::uint16_t(bits));
        return b + palette + pixels;
    };
    // Palette: 0 -> red, 1 -> blue (stored blue, green, red, 0); rows padded to 4 bytes; bottom row first.
    const std::string pal{char(0), char(0), char(255), char(0), char(255), char(0), char(0), char(0)};
    auto img =
        io::detail::decode_bmp(bmp(8, 2, pal + std::string(1016, '\0'), std::string{0, 1, 0, 0, 1, 1, 0, 0}), "a.bmp");
    CHECK(img.rgba == std::vector<std::uint8_t>{0, 0, 255, 255, 0, 0, 255, 255, 255, 0, 0, 255, 0, 0, 255, 255});
    img = io::detail::decode_bmp(bmp(24, -1, "", std::string{1, 2, 3, 4, 5, 6, 0, 0}), "b.bmp");
    CHECK(img.rgba == std::vector<std::uint8_t>{3, 2, 1, 255, 6, 5, 4, 255});
    CHECK_THROWS_WITH_AS(io::detail::decode_bmp(bmp(24, 2, "", std::string(8, '\0')), "c.bmp"),
                         doctest::Contains("c.bmp: byte 62: truncated"), LoadError);
}

TEST_CASE("MD2 real files: counts from ../shared/data/README.md, frames, animations, decoding, normals") {
    if (!test::has_shared_data()) return;
    struct Expected {
        const char* file;
        int xyz, st, tris, glcmds;
        int skin_w, skin_h;
        const char* skin;
    };
    for (const Expected e : {Expected{"md2/sydney/sydney.md2", 342, 456, 679, 3326, 308, 193, "sydney.bmp"},
                             Expected{"md2/faerie/faerie.md2", 366, 487, 654, 3335, 220, 193, "faerie2.bmp"}}) {
        CAPTURE(e.file);
        const auto loaded = io::load_md2(test::shared_data(e.file), md2_file_axes());  // the file's box below
        const auto& f = loaded.file;
        CHECK(f.header.num_xyz == e.xyz);
        CHECK(f.st.size() == std::size_t(e.st));
        CHECK(f.triangles.size() == std::size_t(e.tris));
        CHECK(f.header.num_glcmds == e.glcmds);
        CHECK(f.skins.empty());  // "0 embedded skin names"
        CHECK(f.frames.size() == 198);
        const auto& anims = loaded.model.animations;
        REQUIRE(anims.size() == 16);
        CHECK(anims[0].name == "stand");
        CHECK(anims[0].first_frame == 0);
        CHECK(anims[0].frame_count == 40);  // the player convention: stand 0-39, run 40-45
        CHECK(anims[1].name == "run");
        CHECK(anims[1].first_frame == 40);
        CHECK(anims[1].frame_count == 6);
        CHECK(anims[3].name == "pain");  // pain1-3, 54-65, once trailing digits are stripped
        CHECK(anims[3].first_frame == 54);
        CHECK(anims[3].frame_count == 12);
        CHECK(anims[15].name == "death");
        CHECK(anims[15].first_frame + anims[15].frame_count == 198);
        REQUIRE(loaded.skin);
        CHECK(loaded.skin_path->filename() == e.skin);
        CHECK(loaded.skin->width == e.skin_w);  // the image has the header's skin size
        CHECK(loaded.skin->height == e.skin_h);

        // Every frame of these files uses bytes 0 and 255 on every axis, so its box is exactly
        // [translate, translate + 255 scale]; float rounding of v * scale + translate: 1e-4 of a 50-unit model.
        for (std::size_t k = 0; k < f.frames.size(); ++k) {
            Vec3 lo(1e30f), hi(-1e30f);
            for (const Vec3& p : loaded.model.frames[k].positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
            const auto& fr = f.frames[k];
            for (int c = 0; c < 3; ++c) {
                REQUIRE(lo[c] == doctest::Approx(fr.translate[c]).epsilon(1e-4));
                REQUIRE(hi[c] == doctest::Approx(fr.translate[c] + 255.0f * fr.scale[c]).epsilon(1e-4));
            }
        }
        // Surface: every file triangle kept. Six triangles in each file cannot join their neighbours in a half-edge
        // mesh (counted when they were dropped before); the copies they need are extra vertices, mapped back to
        // the file's, at their positions in every frame.
        KeyframeSurface<> s(loaded.model);
        CHECK(s.num_faces() == std::size_t(e.tris));
        CHECK(s.build_report().dropped_non_manifold == 0);
        CHECK(s.num_vertices() == std::size_t(e.xyz) + 10);
        REQUIRE(loaded.model.source_vertex.size() == s.num_vertices());
        for (std::size_t v = std::size_t(e.xyz); v < s.num_vertices(); ++v) {
            const Index src = loaded.model.source_vertex[v];
            REQUIRE(src < Index(e.xyz));
            for (const auto& key : loaded.model.frames) REQUIRE(key.positions[v] == key.positions[src]);
        }
        CHECK(std::any_of(loaded.warnings.begin(), loaded.warnings.end(), [](const std::string& w) {
            return w.find("10 vertices duplicated so that 6 triangles are kept") != std::string::npos;
        }));
    }

    // Hand-decoded (bytes read with a hex dump, times scale plus translate, 5 decimals): sydney frame 0 vertex 0
    // bytes (156, 169, 91) normal index 41; frame 100 vertex 7 bytes (155, 166, 124) normal index 55.
    // Tolerance 1e-4: the printed decimals; a byte read one off would miss by a whole scale step (> 0.05).
    const auto sydney = io::load_md2(test::shared_data("md2/sydney/sydney.md2"), md2_file_axes());
    const auto& fr = sydney.model.frames;
    CHECK(fr[0].positions[0].x == doctest::Approx(0.36268).epsilon(1e-4));
    CHECK(fr[0].positions[0].y == doctest::Approx(2.65242).epsilon(1e-4));
    CHECK(fr[0].positions[0].z == doctest::Approx(-4.40208).epsilon(1e-4));
    CHECK(fr[100].positions[7].x == doctest::Approx(3.96277).epsilon(1e-4));
    CHECK(fr[100].positions[7].y == doctest::Approx(-2.65785).epsilon(1e-4));
    CHECK(fr[100].positions[7].z == doctest::Approx(2.09901).epsilon(1e-4));
    CHECK(fr[0].normals[0] == io::md2_normal(41));
    CHECK(fr[100].normals[7] == io::md2_normal(55));
    CHECK(fr[0].name == "stand1");
    CHECK(fr[197].name == "death20");
}

TEST_CASE("MD2 non-manifold: a fan of four triangles on one edge keeps every triangle through copied vertices") {
    // Vertices 0 and 1 span the shared edge; 2..5 are the fins' tips around it. Triangles (0,1,2), (1,0,3),
    // (0,1,4), (1,0,5): the edge has four faces, and the third and fourth repeat the first two's direction,
    // so a half-edge mesh takes the first two only (before this, the last two were dropped).
    const std::vector<std::array<std::uint8_t, 3>> xyz = {{0, 0, 0},    {0, 0, 100},  {100, 0, 50},
                                                          {0, 100, 50}, {200, 0, 50}, {0, 200, 50}};
    const std::vector<std::array<std::int16_t, 3>> tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 0, 5}};
    TempDir dir;
    const auto path = dir.write("fan.md2", tiny_md2(xyz, tris, 3));
    const io::LoadedMd2 loaded = io::load_md2(path);
    const KeyframeModel& m = loaded.model;
    KeyframeSurface<> s(m);
    CHECK(s.num_faces() == 4);
    CHECK(s.build_report().dropped_non_manifold == 0);
    REQUIRE(s.num_vertices() > 6);
    REQUIRE(m.source_vertex.size() == s.num_vertices());
    for (std::size_t v = 0; v < 6; ++v) CHECK(m.source_vertex[v] == Index(v));
    // Each triangle still names its file vertices, through the map, in Zahir's (reversed) winding.
    for (std::size_t f = 0; f < 4; ++f) {
        const Triangle& t = s.triangles()[f];
        CHECK(m.source_vertex[t[0]] == Index(tris[f][0]));
        CHECK(m.source_vertex[t[1]] == Index(tris[f][2]));
        CHECK(m.source_vertex[t[2]] == Index(tris[f][1]));
    }
    // Only the shared edge's ends need copies; a copy moves with its file vertex in every frame.
    for (std::size_t v = 6; v < s.num_vertices(); ++v) {
        CHECK(m.source_vertex[v] <= 1);
        for (const auto& key : m.frames) CHECK(key.positions[v] == key.positions[m.source_vertex[v]]);
    }
    s.set_time(0.15);  // between frames 1 and 2: copies stay on their file vertex
    for (std::size_t v = 6; v < s.num_vertices(); ++v) CHECK(s.positions()[v] == s.positions()[m.source_vertex[v]]);
    const std::string added =
        std::to_string(s.num_vertices() - 6) + " vertices duplicated so that 2 triangles are kept";
    CHECK(std::any_of(loaded.warnings.begin(), loaded.warnings.end(),
                      [&](const std::string& w) { return w.find(added) != std::string::npos; }));

    // A manifold file is left alone: no copies, no map, no warning.
    const auto plain = io::md2_keyframes(io::parse_md2(tiny_md2(xyz, {{0, 1, 2}, {1, 0, 3}}, 1), "plain.md2"));
    CHECK(plain.source_vertex.empty());
    CHECK(plain.frames[0].positions.size() == 6);
    CHECK(plain.warnings.empty());
}

TEST_CASE("split_non_manifold: three faces on an edge, a flipped neighbour, a repeated triangle") {
    // Copies fit as few corners as they can: one per refused triangle here, reused where an earlier copy fits.
    const std::vector<Triangle> tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {0, 2, 3}, {0, 1, 2}, {5, 5, 6}};
    const mesh::ManifoldSplit split = mesh::split_non_manifold(tris, 7);
    REQUIRE(split.triangles.size() == tris.size());
    CHECK(split.num_input == 7);
    CHECK(split.triangles_changed >= 2);
    CHECK(split.triangles[0] == tris[0]);  // accepted as they are
    CHECK(split.triangles[1] == tris[1]);
    CHECK(split.triangles[5] == tris[5]);  // names a vertex twice: left for build_mesh to drop
    for (std::size_t f = 0; f < tris.size(); ++f)
        for (std::size_t c = 0; c < 3; ++c) CHECK(split.source[split.triangles[f][c]] == tris[f][c]);
    // A mesh built from the result refuses nothing but the repeated-vertex triangle.
    mesh::PolygonSoup soup;
    soup.positions.resize(split.source.size(), Vec3(0.0f));
    for (std::size_t v = 0; v < split.source.size(); ++v)
        soup.positions[v] = Vec3(float(split.source[v]), float(v % 3), 0.0f);
    for (const Triangle& t : split.triangles) soup.add_polygon(t);
    const auto built = mesh::build_mesh(soup);
    CHECK(built.report.dropped_non_manifold == 0);
    CHECK(built.report.dropped_repeated_vertex == 1);
    CHECK(built.triangles.size() == tris.size() - 1);
    // Every vertex is used: no spare copy survives.
    std::vector<bool> seen(split.source.size(), false);
    for (const Triangle& t : split.triangles)
        for (Index v : t) seen[v] = true;
    for (std::size_t v = 7; v < seen.size(); ++v) CHECK(seen[v]);
}

TEST_CASE("MD2 normal table order agrees with real files: recomputed normals, averaged per index") {
    if (!test::has_shared_data()) return;
    // For each index, the mean direction of the normals Zahir recomputes from the decoded frames at every vertex
    // the files give that index. A wrong order would put means tens of degrees from their entries.
    std::vector<Vec3> sum(io::md2_normal_count, Vec3(0.0f));
    for (const char* file : {"md2/sydney/sydney.md2", "md2/faerie/faerie.md2"}) {
        const auto loaded = io::load_md2(test::shared_data(file), md2_file_axes());
        KeyframeSurface<LinearInterpolation, RecomputedNormals> s(loaded.model);
        for (Index k = 0; k < loaded.file.frames.size(); ++k) {
            s.set_frame(k);
            // The file's own vertices (the copies that keep non-manifold triangles follow them).
            for (std::size_t v = 0; v < loaded.file.frames[k].vertices.size(); ++v)
                sum[loaded.file.frames[k].vertices[v][3]] += s.normals()[v];
        }
    }
    // Each mean must lie closer to its own entry than the table's two closest entries lie to each other (14.5
    // degrees): nearer than that, no other order could explain it. The worst measured is 13.2 degrees (exporters
    // quantise the smoothed normals of their own mesh, not the ones recomputed here), and the mean is the
    // nearest entry of all for 160 of the 162 indices.
    double spacing = 180;
    for (std::size_t i = 0; i < io::md2_normal_count; ++i)
        for (std::size_t j = i + 1; j < io::md2_normal_count; ++j)
            spacing = std::min(spacing, angle_degrees(io::md2_normal(i), io::md2_normal(j)));
    CHECK(spacing == doctest::Approx(14.545).epsilon(1e-3));
    std::size_t nearest_is_own = 0;
    double worst = 0;
    for (std::size_t i = 0; i < io::md2_normal_count; ++i) {
        CAPTURE(i);
        REQUIRE(glm::length(sum[i]) > 0.0f);  // every index is used by these two files
        const double a = angle_degrees(sum[i], io::md2_normal(i));
        worst = std::max(worst, a);
        CHECK(a < spacing);
        std::size_t best = 0;
        for (std::size_t j = 1; j < io::md2_normal_count; ++j)
            if (glm::dot(sum[i], io::md2_normal(j)) > glm::dot(sum[i], io::md2_normal(best))) best = j;
        nearest_is_own += best == i;
    }
    MESSAGE("worst angle between a mean recomputed normal and its table entry: " << worst << " degrees");
    CHECK(nearest_is_own >= 158);  // 160 of 162 measured
}
