// What `zahir animate` relies on, without a GL context: the APNG writer (chunks, CRCs, sequence numbers and the
// pixels decoded back), GpuMesh::update on the null backend, in-memory textures, skin and embedded glTF images
// through stb_image (and clear errors for broken ones), and contours and curvature recomputed as time changes.

#include <cstring>
#include <fstream>

#include <doctest/doctest.h>
#include <stb_image.h>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/io/apng.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/io/png.hpp"
#include "zahir/render/pipeline.hpp"
#include "zahir/surface/keyframe_surface.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// CRC-32 bit by bit (no table), to check the writer's table-driven one independently.
std::uint32_t bitwise_crc(std::string_view bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (const char ch : bytes) {
        c ^= static_cast<std::uint8_t>(ch);
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

std::uint32_t be32(std::string_view d, std::size_t at) {
    return std::uint32_t(std::uint8_t(d[at])) << 24 | std::uint32_t(std::uint8_t(d[at + 1])) << 16 |
           std::uint32_t(std::uint8_t(d[at + 2])) << 8 | std::uint32_t(std::uint8_t(d[at + 3]));
}

struct Chunk {
    std::string type;
    std::string data;
};

/// Splits a PNG file into chunks, checking each CRC with bitwise_crc.
std::vector<Chunk> read_chunks(const std::string& file) {
    REQUIRE(file.size() >= 8);
    REQUIRE(file.substr(0, 8) == std::string("\x89PNG\r\n\x1A\n", 8));
    std::vector<Chunk> out;
    for (std::size_t at = 8; at < file.size();) {
        REQUIRE(at + 12 <= file.size());
        const std::uint32_t n = be32(file, at);
        REQUIRE(at + 12 + n <= file.size());
        const std::string_view typed(file.data() + at + 4, 4 + n);
        CHECK(be32(file, at + 8 + n) == bitwise_crc(typed));
        out.push_back({std::string(typed.substr(0, 4)), std::string(typed.substr(4))});
        at += 12 + n;
    }
    return out;
}

/// Inflates and unfilters an RGBA8 rectangle (PNG sec. 9), written here apart from the writer's filter.
std::vector<std::uint8_t> decode_rows(const std::string& z, int w, int h) {
    int n = 0;
    char* raw = stbi_zlib_decode_malloc(z.data(), int(z.size()), &n);
    REQUIRE(raw);
    const std::string data(raw, std::size_t(n));
    stbi_image_free(raw);
    const std::size_t stride = std::size_t(w) * 4;
    REQUIRE(data.size() == (stride + 1) * std::size_t(h));
    std::vector<std::uint8_t> out(stride * std::size_t(h));
    for (int y = 0; y < h; ++y) {
        const int type = std::uint8_t(data[std::size_t(y) * (stride + 1)]);
        REQUIRE(type <= 4);
        for (std::size_t i = 0; i < stride; ++i) {
            const int x = std::uint8_t(data[std::size_t(y) * (stride + 1) + 1 + i]);
            const int a = i >= 4 ? out[std::size_t(y) * stride + i - 4] : 0;
            const int b = y > 0 ? out[std::size_t(y - 1) * stride + i] : 0;
            const int c = i >= 4 && y > 0 ? out[std::size_t(y - 1) * stride + i - 4] : 0;
            int pred = 0;
            if (type == 1) pred = a;
            if (type == 2) pred = b;
            if (type == 3) pred = (a + b) / 2;
            if (type == 4) {
                const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
                pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
            }
            out[std::size_t(y) * stride + i] = std::uint8_t(x + pred);
        }
    }
    return out;
}

Image gradient(int w, int h, int seed) {
    Image im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            auto* p = im.pixel(x, y);
            p[0] = std::uint8_t(x * 40 + seed), p[1] = std::uint8_t(y * 60), p[2] = std::uint8_t(x * y + 7), p[3] = 255;
        }
    return im;
}

std::string base64(std::string_view in) {
    static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
        std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
        if (i + 1 < in.size()) v |= std::uint32_t(std::uint8_t(in[i + 1])) << 8;
        if (i + 2 < in.size()) v |= std::uint8_t(in[i + 2]);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < in.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? table[v & 63] : '=';
    }
    return out;
}

/// A one-triangle glTF with UVs whose material's base colour is the image `png` embedded as a buffer view
/// (after the geometry in the one buffer) or as a data URI.
std::string textured_triangle_gltf(const std::string& png, bool in_buffer_view) {
    std::string geometry;
    const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, /* uv */ 0, 0, 1, 0, 0, 1};
    geometry.assign(reinterpret_cast<const char*>(data), sizeof data);
    std::string buffer = geometry + (in_buffer_view ? png : std::string());
    const std::string image = in_buffer_view ? R"({"bufferView":2,"mimeType":"image/png"})"
                                             : R"({"uri":"data:image/png;base64,)" + base64(png) + R"("})";
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"material":0}]}],)"
           R"("materials":[{"name":"paint","pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
           R"("textures":[{"source":0}],"images":[)" +
           image +
           R"(],)"
           R"("buffers":[{"byteLength":)" +
           std::to_string(buffer.size()) + R"(,"uri":"data:application/octet-stream;base64,)" + base64(buffer) +
           R"("}],)"
           R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24})" +
           (in_buffer_view ? R"(,{"buffer":0,"byteOffset":60,"byteLength":)" + std::to_string(png.size()) + "}" : "") +
           R"(],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
           R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}]})";
}

std::string png_bytes(const TempDir& dir, const Image& im) {
    const auto p = dir.path() / "encoded.png";
    io::write_png(p, im);
    return test::read_bytes(p);
}

/// A sphere (key 0) stretched along x by `stretch` (key 1): every in-between time is an ellipsoid with
/// semi-axes (1 + (stretch - 1) s, 1, 1), since the keys differ by a linear map.
KeyframeModel stretching_sphere(float stretch) {
    KeyframeModel m;
    m.connectivity = test::icosphere(4);  // 2562 vertices, edges about 0.06
    m.fps = 1.0;
    Keyframe a{"grow1", m.connectivity.positions, {}}, b{"grow2", {}, {}};
    for (const Vec3& p : m.connectivity.positions) b.positions.emplace_back(stretch * p.x, p.y, p.z);
    m.frames = {std::move(a), std::move(b)};
    m.animations = animations_from_frame_names(m.frames, m.fps);
    return m;
}

}  // namespace

TEST_CASE("png_crc: the known check values of CRC-32") {
    // "123456789" -> CBF43926 is the standard check value of this CRC; every PNG's IEND chunk ends AE426082.
    const std::string check = "123456789";
    CHECK(io::detail::png_crc(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())) ==
          0xCBF43926u);
    const std::uint8_t iend[] = {'I', 'E', 'N', 'D'};
    CHECK(io::detail::png_crc(iend) == 0xAE426082u);
}

TEST_CASE("APNG: chunks in order with valid CRCs, and every frame decodes back to the pixels given") {
    TempDir dir;
    const auto path = dir.path() / "anim.png";
    const int w = 7, h = 5;
    Image f0 = gradient(w, h, 0), f1 = f0, f2;
    // Frame 1 changes two pixels, (2, 1) and (4, 3): its rectangle is x 2..4, y 1..3.
    f1.pixel(2, 1)[0] = 1, f1.pixel(4, 3)[2] = 250;
    f2 = f1;  // frame 2 repeats frame 1: a 1 x 1 rectangle
    {
        io::ApngWriter apng(path, w, h, 3, 12.0);
        apng.add(f0), apng.add(f1), apng.add(f2);
        apng.finish();
    }
    const auto chunks = read_chunks(test::read_bytes(path));
    std::vector<std::string> types;
    for (const auto& c : chunks) types.push_back(c.type);
    CHECK(types == std::vector<std::string>{"IHDR", "acTL", "fcTL", "IDAT", "fcTL", "fdAT", "fcTL", "fdAT", "IEND"});
    REQUIRE(types.size() == 9);
    CHECK(be32(chunks[0].data, 0) == std::uint32_t(w));
    CHECK(be32(chunks[0].data, 4) == std::uint32_t(h));
    CHECK(chunks[0].data.substr(8) == std::string("\x08\x06\x00\x00\x00", 5));  // 8-bit RGBA, not interlaced
    CHECK(be32(chunks[1].data, 0) == 3);                                        // frames
    CHECK(be32(chunks[1].data, 4) == 0);                                        // plays: forever

    // fcTL: sequence, width, height, x, y, delay 1/12 s, dispose none, blend source.
    struct Control {
        std::uint32_t seq, w, h, x, y;
    };
    const Control expected[] = {{0, 7, 5, 0, 0}, {1, 3, 3, 2, 1}, {3, 1, 1, 0, 0}};
    Image canvas(w, h);
    const Image* frames[] = {&f0, &f1, &f2};
    for (int k = 0; k < 3; ++k) {
        const std::string& fc = chunks[std::size_t(2 + 2 * k)].data;
        REQUIRE(fc.size() == 26);
        CHECK(be32(fc, 0) == expected[k].seq);
        CHECK(be32(fc, 4) == expected[k].w);
        CHECK(be32(fc, 8) == expected[k].h);
        CHECK(be32(fc, 12) == expected[k].x);
        CHECK(be32(fc, 16) == expected[k].y);
        CHECK(fc.substr(20) == std::string("\x00\x01\x00\x0C\x00\x00", 6));
        std::string z = chunks[std::size_t(3 + 2 * k)].data;
        if (k > 0) {
            CHECK(be32(z, 0) == expected[k].seq + 1);  // fdAT's sequence number follows its fcTL's
            z = z.substr(4);
        }
        const auto px = decode_rows(z, int(expected[k].w), int(expected[k].h));
        for (std::uint32_t y = 0; y < expected[k].h; ++y)
            std::memcpy(canvas.pixel(int(expected[k].x), int(expected[k].y + y)), px.data() + y * expected[k].w * 4,
                        expected[k].w * 4);
        CHECK(canvas.rgba == frames[k]->rgba);  // exact: PNG is lossless
    }
    // The default image (IDAT) is the first frame, so a viewer without APNG shows frame 0; read_png agrees.
    CHECK(io::read_png(path).rgba == f0.rgba);
}

TEST_CASE("APNG: wrong frame sizes, too many or too few frames are errors, and an unfinished file is removed") {
    TempDir dir;
    const auto path = dir.path() / "a.png";
    {
        io::ApngWriter apng(path, 4, 4, 2, 10.0);
        CHECK_THROWS_WITH_AS(apng.add(gradient(3, 4, 0)), doctest::Contains("frame of 3x4 in an animation of 4x4"),
                             WriteError);
        apng.add(gradient(4, 4, 0));
        CHECK_THROWS_WITH_AS(apng.finish(), doctest::Contains("1 APNG frames of 2"), WriteError);
        apng.add(gradient(4, 4, 1));
        CHECK_THROWS_WITH_AS(apng.add(gradient(4, 4, 2)), doctest::Contains("more APNG frames than announced"),
                             WriteError);
    }
    CHECK(!std::filesystem::exists(path));  // never finished
    CHECK_THROWS_AS(io::ApngWriter(dir.path() / "no" / "such" / "folder.png", 4, 4, 1, 10.0), WriteError);
    CHECK_THROWS_AS(io::ApngWriter(path, 4, 4, 0, 10.0), WriteError);
    // A fractional rate is written in milliseconds: 1000 / 7.5 = 133 ms.
    {
        io::ApngWriter apng(path, 1, 1, 1, 7.5);
        apng.add(gradient(1, 1, 0));
        apng.finish();
    }
    const auto chunks = read_chunks(test::read_bytes(path));
    REQUIRE(chunks.size() == 5);
    CHECK(chunks[2].data.substr(20, 4) == std::string("\x00\x85\x03\xE8", 4));  // 133 / 1000
}

TEST_CASE("GpuMesh::update rewrites the one vertex buffer in place as the surface moves") {
    KeyframeSurface<LinearInterpolation> s(stretching_sphere(2.0f));
    gl::NullBackend b;
    {
        render::GpuMesh<gl::NullBackend> mesh(b, s);
        const auto live = b.live_resources();
        const float r0 = mesh.bounding_sphere().radius;
        s.set_time(1.0);
        mesh.update(b, s);
        CHECK(b.errors().empty());
        CHECK(b.live_resources() == live);  // nothing created
        const auto& last = b.calls().back();
        CHECK(last.op == "update_buffer");
        CHECK(last.detail == std::to_string(3 * s.num_faces() * 8));
        // The bounding sphere follows the surface: centred at 0 by symmetry, so its radius is the farthest vertex,
        // 1 on the sphere and max |(2x, y, z)| stretched (equal up to float rounding: relative 1e-5).
        float farthest = 0.0f;
        for (const Vec3& p : s.positions()) farthest = std::max(farthest, glm::length(p));
        CHECK(r0 == doctest::Approx(1.0).epsilon(1e-5));
        CHECK(mesh.bounding_sphere().radius == doctest::Approx(farthest).epsilon(1e-5));
        CHECK(farthest > 1.9f);  // the stretch shows (icosphere(4) has a vertex within 0.06 of the x axis)
        // Another connectivity is refused.
        KeyframeSurface<LinearInterpolation> other([] {
            KeyframeModel m;
            m.connectivity = test::icosphere(1);
            m.frames = {Keyframe{"a1", m.connectivity.positions, {}}};
            m.animations = animations_from_frame_names(m.frames, 10.0);
            return m;
        }());
        CHECK_THROWS_WITH_AS(mesh.update(b, other), doctest::Contains("corners for a mesh of"), std::invalid_argument);
    }
    CHECK(b.live_resources() == 0);
    // The null backend checks the size itself too.
    const float three[] = {1, 2, 3}, two[] = {1, 2};
    const auto buf = b.create_buffer(three);
    b.update_buffer(buf, two);
    REQUIRE(b.errors().size() == 1);
    CHECK(b.errors()[0].find("2 floats for a buffer of 3") != std::string::npos);
    b.destroy(buf);
}

TEST_CASE("textured shading: a decoded image is used before map_Kd, --texture before both, and uploads at its size") {
    Material m[2];
    m[0].name = "decoded";
    m[0].diffuse_texture = "/not/read.png";
    m[0].diffuse_image = std::make_shared<const Image>(gradient(5, 3, 0));
    m[1].name = "file";
    m[1].diffuse_texture = "/somewhere/file.png";
    render::TexturedShading t;
    const auto sources = t.texture_sources(m, true);
    REQUIRE(sources.size() == 2);
    CHECK(std::get<std::shared_ptr<const Image>>(sources[0]) == m[0].diffuse_image);
    CHECK(std::get<std::filesystem::path>(sources[1]) == "/somewhere/file.png");
    CHECK(t.texture_paths(m, true) == std::vector<std::filesystem::path>{"/somewhere/file.png"});
    t.texture = "/given.png";
    CHECK(t.texture_paths(m, true) == std::vector<std::filesystem::path>{"/given.png", "/given.png"});

    // On the null backend, a mesh whose one material holds an image draws with a 5 x 3 texture, reading no file.
    auto soup = test::icosphere(1);
    soup.uvs = {Vec2(0.5f)};
    soup.corner_uv.assign(soup.num_polygons() * 3, 0);  // every corner at the one UV
    soup.materials = {m[0]};
    KeyframeModel km;
    km.connectivity = soup;
    km.frames = {Keyframe{"k1", soup.positions, {}}};
    km.animations = animations_from_frame_names(km.frames, 10.0);
    const KeyframeSurface<LinearInterpolation> s(std::move(km));
    REQUIRE(s.has_uvs());
    gl::NullBackend b;
    {
        const render::GpuMesh<gl::NullBackend> mesh(b, s);
        using Textured = render::Pipeline<gl::NullBackend, render::ShadePass<gl::NullBackend, render::TexturedShading>>;
        Textured p{render::ShadePass<gl::NullBackend, render::TexturedShading>(b)};
        render::View v;
        v.width = 16, v.height = 16;
        v.camera = render::frame_sphere(s.bounding_sphere(), 1.0f);
        (void)p.run(b, mesh, v);
        bool uploaded = false;
        for (const auto& c : b.calls())
            uploaded = uploaded || (c.op == "create_texture" && c.detail.starts_with("5x3 "));
        CHECK(uploaded);
        CHECK(b.errors().empty());
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("skins in PNG beside an MD2 decode through stb_image into the model material, and broken ones say so") {
    TempDir dir;
    const Image skin = gradient(6, 4, 3);
    const std::string png = png_bytes(dir, skin);
    // tetra.md2 names models/test/skin.pcx; skin.png beside it is found by that name with another extension.
    const auto model = dir.write("tetra.md2", test::read_bytes(test::test_data("md2/tetra.md2")));
    dir.write("skin.png", png);
    const auto loaded = io::load_md2(model);
    REQUIRE(loaded.skin);
    CHECK(loaded.skin->rgba == skin.rgba);  // lossless
    REQUIRE(loaded.model.connectivity.materials.size() == 1);
    const Material& m = loaded.model.connectivity.materials[0];
    REQUIRE(m.diffuse_image);
    CHECK(m.diffuse_image->width == 6);
    CHECK(m.name == "skin.png");

    // Truncated to its first 40 bytes (signature, IHDR and part of IDAT): a LoadError from load_skin_image, a
    // warning (and no material image) from load_md2, which keeps the model usable.
    const auto truncated = dir.write("skin.png", png.substr(0, 40));
    const std::string expected = truncated.string() + ": not a decodable image";
    CHECK_THROWS_WITH_AS(io::load_skin_image(truncated), doctest::Contains(expected.c_str()), LoadError);
    const auto broken = io::load_md2(model);
    CHECK(!broken.skin);
    CHECK(broken.model.connectivity.materials.empty());
    bool warned = false;
    for (const auto& w : broken.warnings) warned = warned || w.find("skin not loaded") != std::string::npos;
    CHECK(warned);
    // Not an image at all, and an empty file.
    CHECK_THROWS_WITH_AS(io::load_skin_image(dir.write("noise.tga", "this is not a picture")),
                         doctest::Contains("not a decodable image"), LoadError);
    CHECK_THROWS_WITH_AS(io::load_skin_image(dir.write("empty.jpg", "")), doctest::Contains("empty image"), LoadError);
}

TEST_CASE("glTF: an embedded base-colour image decodes, from a buffer view or a data URI, and a truncated one warns") {
    TempDir dir;
    const Image pixels = gradient(4, 2, 9);
    const std::string png = png_bytes(dir, pixels);
    for (const bool view : {true, false}) {
        CAPTURE(view);
        const auto f = io::load_gltf(dir.write("t.gltf", textured_triangle_gltf(png, view)));
        CHECK(f.model.warnings.empty());
        REQUIRE(f.model.mesh.materials.size() == 1);
        const Material& m = f.model.mesh.materials[0];
        REQUIRE(m.diffuse_image);
        CHECK(m.diffuse_image->rgba == pixels.rgba);
        CHECK(m.diffuse_texture.empty());
    }
    for (const bool view : {true, false}) {
        CAPTURE(view);
        const auto f = io::load_gltf(dir.write("t.gltf", textured_triangle_gltf(png.substr(0, 45), view)));
        REQUIRE(f.model.mesh.materials.size() == 1);
        CHECK(!f.model.mesh.materials[0].diffuse_image);
        REQUIRE(f.model.warnings.size() == 1);
        CHECK(f.model.warnings[0].find("image 0 (image/png): not a decodable image") != std::string::npos);
    }
    if (test::has_shared_data()) {
        const auto fox = io::load_gltf(test::shared_data("skinned/fox/Fox.glb"));
        REQUIRE(fox.model.mesh.materials.size() == 1);
        REQUIRE(fox.model.mesh.materials[0].diffuse_image);
        CHECK(fox.model.mesh.materials[0].diffuse_image->width > 0);
        CHECK(fox.model.warnings.empty());
    }
}

TEST_CASE("an animated closed surface: silhouettes stay closed and curvature follows the time") {
    KeyframeSurface<LinearInterpolation> s(stretching_sphere(2.0f));
    s.set_time_mode(TimeMode::clamp);
    const float d = 5.0f;
    const LineView view{Vec3(0.0f, 0.0f, d), {}};
    // The ellipsoid x^2/a^2 + y^2 + z^2 = 1 seen from (0, 0, d): its silhouette lies in the polar plane z = 1/d,
    // so it is the ellipse x^2/a^2 + y^2 = 1 - 1/d^2, reaching x = a sqrt(1 - 1/d^2).
    for (const double t : {0.0, 0.5, 1.0}) {
        CAPTURE(t);
        s.set_time(t);
        const double a = 1.0 + t;
        const auto lines = ContourExtractor<Silhouette>().extract(s, view);
        REQUIRE(lines.size() == 1);
        CHECK(lines[0].closed);
        float reach = 0.0f;
        for (const auto& p : lines[0].points) reach = std::max(reach, p.position.x);
        // Tolerance 1%: crossings lie on chords (inside by about h^2 k / 8 with h <= 0.12 on the stretched mesh,
        // k <= 2: under 0.004), and n.v is interpolated linearly along edges; both are well under 0.01 a.
        CHECK(reach == doctest::Approx(a * std::sqrt(1.0 - 1.0 / (d * d))).epsilon(0.01));

        // Curvature at the vertex on +x (the icosphere has vertices on no axis, so the nearest one): on the
        // ellipsoid (a, 1, 1) at (a, 0, 0) both principal curvatures are a / 1^2 = a (1 on the sphere, 2 at t = 1).
        const auto pos = s.positions();
        std::size_t tip = 0;
        for (std::size_t v = 0; v < pos.size(); ++v)
            if (pos[v].x > pos[tip].x) tip = v;
        const auto& c = s.curvature();
        // Tolerance 10%: the nearest vertex is off the axis by up to one edge (0.06 before stretching), where the
        // curvature of the stretched ellipsoid falls from a by up to about 6%; the Rusinkiewicz estimate adds a
        // few percent at this resolution.
        CHECK(c.k1[tip] == doctest::Approx(a).epsilon(0.10));
        CHECK(c.k2[tip] == doctest::Approx(a).epsilon(0.10));
    }
}
