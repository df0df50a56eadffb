// Hatching (npr/hatch_field.hpp, render/hatching.hpp) without a GL context: the direction field follows
// curvature and is smooth, the per-vertex charts agree across edges, a parameterisation passes through, the tone
// blend gives the light's darkness, and the policy on the null backend makes what the shader samples.

#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/render/hatching.hpp"
#include "zahir/render/pipeline.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;
using namespace zahir::npr;
using gl::NullBackend;

namespace {

std::shared_ptr<const TonalArtMap> small_tam() {
    static const auto tam = [] {
        TamOptions o;
        o.finest = 64;
        o.levels = 2;
        o.candidates_light = 20;
        o.candidates_dark = 10;
        return std::make_shared<const TonalArtMap>(generate_tam(o));
    }();
    return tam;
}

// Unit vector around the tube at a point of torus(nu, nv, R, r) (tube direction d/dv).
Vec3 around_tube(const Vec3& p, double R) {
    const double u = std::atan2(p.y, p.x);
    const Vec3 centre(float(R * std::cos(u)), float(R * std::sin(u)), 0.0f);
    const Vec3 radial = glm::normalize(p - centre);
    const Vec3 ring(float(-std::sin(u)), float(std::cos(u)), 0.0f);
    return glm::normalize(glm::cross(ring, radial));
}

}  // namespace

TEST_CASE("hatch field: on a torus strokes run around the tube, the direction of larger curvature") {
    // Torus R = 1, r = 0.4: |k| around the tube is 1/r = 2.5, along the ring at most 1/(R - r) = 1.67 on the inner
    // equator and 0.71 on the outer one, so the larger |k| is around the tube everywhere.
    const StaticSurface s(test::jittered_torus(48, 20, 1.0, 0.4, 0.3, 3));
    const HatchField f =
        hatch_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius);
    std::size_t off = 0;
    for (std::size_t i = 0; i < s.num_vertices(); ++i) {
        CHECK(std::abs(glm::length(f.direction[i]) - 1.0f) < 1e-4f);
        CHECK(std::abs(glm::dot(f.direction[i], s.normals()[i])) < 1e-4f);
        // Within 15 degrees of the tube direction, on all but a few vertices (the jittered mesh's estimates).
        off += std::abs(glm::dot(f.direction[i], around_tube(s.positions()[i], 1.0))) < std::cos(glm::radians(15.0f));
    }
    CHECK(off <= s.num_vertices() / 50);
}

TEST_CASE("hatch field: stroke coordinates follow the field, modulo whole tiles, on almost every face") {
    // A cylinder of radius 0.5 (40 x 21 vertices, height 1): strokes go round it, and with a tile of pi / 8 the
    // circumference is exactly 8 tiles, so the field integrates with no residual in the continuum: what is
    // left is discretisation (chords for arcs, per-vertex frames): 0.35% measured.
    const StaticSurface s(test::cylinder(40, 21, 0.5, 1.0));
    HatchFieldOptions o;
    o.tile = std::numbers::pi_v<float> / 8.0f;
    const HatchField f =
        hatch_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius, o);
    CHECK(f.tile == o.tile);
    const HatchCoordinates c = hatch_coordinates(f, s.positions(), s.normals(), s.triangles());
    REQUIRE(c.uv.size() == s.num_faces() * 3);
    // Rings of strokes close on themselves, which phases modulo a tile allow: no face needs its own chart.
    CHECK(c.own_charts <= s.num_faces() / 100);
    // On each face the change of (u, v) along an edge is the edge in the field's frame, in tiles, and the lines
    // of constant v (the strokes) run along the field: mean residual under 1% of an edge, stroke direction
    // within 5 degrees of the field on 95% of faces.
    double residual = 0.0, length = 0.0;
    std::size_t aligned = 0;
    for (std::size_t fi = 0; fi < s.num_faces(); ++fi) {
        const auto& tri = s.triangles()[fi];
        const Vec3 p0 = s.positions()[tri[0]], p1 = s.positions()[tri[1]], p2 = s.positions()[tri[2]];
        const Vec2 q0 = c.uv[3 * fi], q1 = c.uv[3 * fi + 1], q2 = c.uv[3 * fi + 2];
        // The 3D direction of increasing u with v constant: solve for the gradient of v in the face's plane.
        const Vec3 e1 = p1 - p0, e2 = p2 - p0, n = glm::normalize(glm::cross(e1, e2));
        const Vec2 d1 = q1 - q0, d2 = q2 - q0;
        const float det = d1.x * d2.y - d1.y * d2.x;
        if (std::abs(det) < 1e-12f) continue;
        const Vec3 along_u = glm::normalize((e1 * d2.y - e2 * d1.y) / det);  // d p / d u at constant v
        const Vec3 t = glm::normalize(f.direction[tri[0]] + f.direction[tri[1]] + f.direction[tri[2]]);
        aligned +=
            std::abs(glm::dot(glm::normalize(along_u - glm::dot(along_u, n) * n), t)) > std::cos(glm::radians(5.0f));
        const Vec3 ea = e1;
        const Vec2 want(glm::dot(ea, f.direction[tri[0]]),
                        glm::dot(ea, glm::cross(s.normals()[tri[0]], f.direction[tri[0]])));
        residual += glm::length(d1 - want / f.tile);
        length += glm::length(want / f.tile);
    }
    MESSAGE("relative edge residual " << residual / length << ", faces aligned within 5 degrees "
                                      << double(aligned) / double(s.num_faces()));
    CHECK(residual / length < 0.01);
    CHECK(aligned >= s.num_faces() * 95 / 100);
}

TEST_CASE("hatch field: a parameterisation passes through, scaled to tiles") {
    const std::vector<Vec2> uvs{{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {0.25f, 0}, {1, 1}};
    const HatchCoordinates c = hatch_coordinates_from_uvs(uvs, 4.0f);
    REQUIRE(c.uv.size() == uvs.size());
    for (std::size_t k = 0; k < uvs.size(); ++k) CHECK(c.uv[k] == 4.0f * uvs[k]);
    CHECK(c.own_charts == 0);
}

TEST_CASE("hatching: the tone blend gives the light's darkness up to the darkest tone") {
    render::HatchingShading h;
    h.tam = small_tam();
    const auto tones = h.tones();
    REQUIRE(tones.size() == 8);
    for (float ndl = -0.5f; ndl <= 1.0f; ndl += 0.01f) {
        const float d = h.darkness(ndl);
        const auto w = h.tone_weights(d);
        float sum = 0.0f, mean = 0.0f;
        for (std::size_t k = 0; k < w.size(); ++k) {
            CHECK(w[k] >= 0.0f);
            sum += w[k], mean += w[k] * tones[k];
        }
        CHECK(sum <= 1.0f + 1e-6f);  // white takes the rest
        CHECK(mean == doctest::Approx(std::min(d, tones.back())).epsilon(1e-5));
    }
    CHECK(h.darkness(1.0f) == 0.0f);
    CHECK(h.darkness(-1.0f) == doctest::Approx(1.0f - h.ambient));
    CHECK(h.darkness(0.0f) == doctest::Approx(1.0f - (h.ambient + (1.0f - h.ambient) * h.wrap / (1.0f + h.wrap))));
}

TEST_CASE("hatching on the null backend: two mipmapped map textures, the stroke attribute, one draw") {
    const StaticSurface s(test::torus(24, 12));
    NullBackend b;
    const render::GpuMesh<NullBackend> mesh(b, s, render::hatch_attributes(hatch_coordinates(s)));
    REQUIRE(mesh.extra_locations().size() == 1);
    CHECK(mesh.extra_locations()[0] == 3);
    render::HatchingShading h;
    h.tam = small_tam();
    render::View v;
    v.width = v.height = 32;
    v.camera = render::frame_sphere(s.bounding_sphere(), 1.0f);
    {
        render::Pipeline<NullBackend, render::ShadePass<NullBackend, render::HatchingShading>> p{
            render::ShadePass<NullBackend, render::HatchingShading>(b, h)};
        const Image image = p.run(b, mesh, v, 1);
        CHECK(image.width == 32);
    }
    CHECK(b.errors().empty());
    std::size_t map_textures = 0, bound = 0;
    for (const auto& c : b.calls()) {
        map_textures += c.op == "create_texture" && c.detail.rfind("64x64", 0) == 0;
        bound += c.op == "bind_texture" && (c.detail == "2" || c.detail == "3");
        if (c.op == "set_uniform") CHECK(c.detail != "u_tone[8]");
    }
    CHECK(map_textures == 2);
    CHECK(bound == 2);
    CHECK(b.count("draw") == 1);
    CHECK(std::count_if(b.calls().begin(), b.calls().end(),
                        [](const auto& c) { return c.op == "set_uniform" && c.detail == "u_tone[7]"; }) == 1);
}

TEST_CASE("extra corner attributes: reserved locations and wrong sizes are refused") {
    const StaticSurface s(test::icosphere(1));
    NullBackend b;
    std::vector<render::CornerAttribute> bad{{2, 4, std::vector<float>(s.num_faces() * 12)}};
    CHECK_THROWS_WITH_AS(render::GpuMesh<NullBackend>(b, s, bad), doctest::Contains("locations from 3"),
                         std::invalid_argument);
    bad = {{3, 4, std::vector<float>(5)}};
    CHECK_THROWS_WITH_AS(render::GpuMesh<NullBackend>(b, s, bad), doctest::Contains("corners"), std::invalid_argument);
}

TEST_CASE("null backend: a texture's own mipmap chain must match its description") {
    NullBackend b;
    gl::TextureDesc d{8, 8, gl::TextureFormat::rgba8, 1, gl::Filter::linear, gl::Wrap::repeat, true, 4};
    CHECK(gl::texture_bytes(d) == std::size_t(4 * (64 + 16 + 4 + 1)));
    const std::vector<std::uint8_t> ok(gl::texture_bytes(d)), short_(100);
    b.create_texture(d, ok);
    CHECK(b.errors().empty());
    b.create_texture(d, short_);
    CHECK(b.errors().size() == 1);
}
