// The renderers on the null backend: which calls, which resources, nothing leaked; and the shading formulas.

#include <algorithm>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/render/pipeline.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;
using namespace zahir::render;
using gl::NullBackend;

namespace {

template <class S>
using Shaded = Pipeline<NullBackend, ShadePass<NullBackend, S>>;
using Edges = Pipeline<NullBackend, ShadePass<NullBackend, GoochShading>, GBufferPass<NullBackend>,
                       EdgePass<NullBackend>, CompositePass<NullBackend>>;

View test_view(const StaticSurface& s, int w = 64, int h = 48) {
    View v;
    v.width = w;
    v.height = h;
    v.camera = frame_sphere(s.bounding_sphere(), v.aspect());
    return v;
}

std::vector<std::string> created_textures(const NullBackend& b) {
    std::vector<std::string> out;
    for (const auto& c : b.calls())
        if (c.op == "create_texture") out.push_back(c.detail);
    return out;
}

}  // namespace

TEST_CASE("null backend: fake handles, recorded calls, misuse reported") {
    NullBackend b;
    const float data[] = {1, 2, 3};
    const auto buf = b.create_buffer(data);
    const auto buf2 = b.create_buffer(data);
    CHECK(buf.id != buf2.id);
    CHECK(b.live_resources() == 2);
    b.destroy(buf);
    b.destroy(buf);  // twice: an error, not a crash
    REQUIRE(b.errors().size() == 1);
    CHECK(b.errors()[0].find("is not live") != std::string::npos);
    b.destroy(buf2);
    CHECK(b.live_resources() == 0);
    // A draw with nothing bound is misuse: Zahir renders offscreen only.
    const auto prog = b.create_program("p", "#version 450 core\n", "#version 450 core\n");
    const auto vao = b.create_vertex_array({});
    b.draw(prog, vao, 0, 3, {});
    CHECK(b.errors().back().find("no framebuffer bound") != std::string::npos);
    b.destroy(prog);
    b.destroy(vao);
    CHECK(b.live_resources() == 0);
}

TEST_CASE("RAII handles destroy once, and moving hands ownership over") {
    NullBackend b;
    {
        auto t = gl::make_texture(b, {4, 4});
        CHECK(b.live(gl::ResourceKind::texture) == 1);
        auto u = std::move(t);
        CHECK_FALSE(t);
        CHECK(u);
        gl::Texture<NullBackend> w;
        w = std::move(u);
        CHECK(b.live(gl::ResourceKind::texture) == 1);
    }
    CHECK(b.live_resources() == 0);
    CHECK(b.errors().empty());
}

TEST_CASE("shader errors name the program and stage and carry the log") {
    NullBackend b;
    try {
        (void)b.create_program("surface/broken", "void main() {}", "#version 450 core\n");
        FAIL("no ShaderError");
    } catch (const gl::ShaderError& e) {
        CHECK(e.program() == "surface/broken");
        CHECK(e.stage() == "link");
        CHECK(std::string(e.what()).find("surface/broken") != std::string::npos);
        CHECK(std::string(e.what()).find("#version") != std::string::npos);
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("phong on the null backend: one program, one multisampled target, one draw of every corner") {
    NullBackend b;
    const StaticSurface s(test::icosphere(2));
    {
        const GpuMesh<NullBackend> mesh(b, s);
        CHECK(mesh.corners() == int(3 * s.num_faces()));
        Shaded<PhongShading> p{ShadePass<NullBackend, PhongShading>(b)};
        const Image image = p.run(b, mesh, test_view(s), 4);
        CHECK(image.width == 64);
        CHECK(image.height == 48);
        CHECK(b.program_names() == std::vector<std::string>{"surface/phong"});
        CHECK(b.draws() == 1);
        const auto draw = std::find_if(b.calls().begin(), b.calls().end(), [](auto& c) { return c.op == "draw"; });
        REQUIRE(draw != b.calls().end());
        CHECK(draw->detail == std::to_string(3 * s.num_faces()));
        CHECK(b.count("resolve") == 1);
        const auto textures = created_textures(b);
        CHECK(std::count(textures.begin(), textures.end(), "64x48 samples=4") == 2);  // colour and depth
        CHECK(b.count("read_rgba8") == 1);
        // A second frame reuses the target: no new resources.
        const auto live = b.live_resources();
        (void)p.run(b, mesh, test_view(s), 4);
        CHECK(b.live_resources() == live);
    }
    CHECK(b.errors().empty());
    CHECK(b.live_resources() == 0);
}

TEST_CASE("samples are clamped to what the backend allows, and 1 sample needs no resolve") {
    NullBackend b(2);
    const StaticSurface s(test::icosphere(1));
    {
        const GpuMesh<NullBackend> mesh(b, s);
        Shaded<GoochShading> p{ShadePass<NullBackend, GoochShading>(b)};
        (void)p.run(b, mesh, test_view(s), 16);
        const auto textures = created_textures(b);
        CHECK(std::count(textures.begin(), textures.end(), "64x48 samples=2") == 2);
        CHECK(b.errors().empty());
    }
    NullBackend one;
    {
        const GpuMesh<NullBackend> mesh(one, s);
        Shaded<GoochShading> p{ShadePass<NullBackend, GoochShading>(one)};
        (void)p.run(one, mesh, test_view(s), 1);
        CHECK(one.count("resolve") == 0);
    }
    CHECK(b.live_resources() == 0);
    CHECK(one.live_resources() == 0);
}

TEST_CASE("edges pipeline: gooch, geometry buffer, edge filter, composite, in four draws, nothing leaked") {
    NullBackend b;
    const StaticSurface s(test::torus(24, 12));
    {
        const GpuMesh<NullBackend> mesh(b, s);
        Edges p{ShadePass<NullBackend, GoochShading>(b), GBufferPass<NullBackend>(b), EdgePass<NullBackend>(b),
                CompositePass<NullBackend>(b)};
        static_assert(Edges::size() == 4);
        (void)p.run(b, mesh, test_view(s), 4);
        auto names = b.program_names();
        std::sort(names.begin(), names.end());
        CHECK(names == std::vector<std::string>{"image/composite", "image/edges", "surface/gbuffer", "surface/gooch"});
        CHECK(b.draws() == 4);
        CHECK(b.count("resolve") == 1);  // only the shaded image is multisampled
        CHECK(b.errors().empty());
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("one draw per material, in material order") {
    auto soup = test::icosphere(1);
    soup.materials = {Material{}, Material{}};
    soup.materials[0].name = "a";
    soup.materials[1].name = "b";
    for (std::size_t f = 0; f < soup.num_polygons(); ++f) soup.polygon_material.push_back(f % 3 == 0 ? 1 : 0);
    const StaticSurface s(soup);
    NullBackend b;
    {
        const GpuMesh<NullBackend> mesh(b, s);
        REQUIRE(mesh.ranges().size() == 2);
        CHECK(mesh.ranges()[0].material == 0);
        CHECK(mesh.ranges()[1].first == mesh.ranges()[0].count);
        CHECK(mesh.ranges()[0].count + mesh.ranges()[1].count == int(3 * s.num_faces()));
        Shaded<PhongShading> p{ShadePass<NullBackend, PhongShading>(b)};
        (void)p.run(b, mesh, test_view(s));
        CHECK(b.draws() == 2);
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("textured shading: a material without map_Kd or a mesh without UVs is an error that says so") {
    const StaticSurface s(test::icosphere(1));
    TexturedShading t;
    Material m[1];
    m[0].name = "skin";
    CHECK_THROWS_WITH_AS(t.texture_paths(m, false), doctest::Contains("no texture coordinates"), LoadError);
    CHECK_THROWS_WITH_AS(t.texture_paths(m, true), doctest::Contains("'skin' has no map_Kd"), LoadError);
    t.texture = "/somewhere/skin.png";
    CHECK(t.texture_paths(m, true).at(0) == "/somewhere/skin.png");
    // On the null backend the renderer loads the (missing) file at the first draw and reports it.
    NullBackend b;
    {
        const GpuMesh<NullBackend> mesh(b, s);
        Shaded<TexturedShading> p{
            ShadePass<NullBackend, TexturedShading>(b, {std::filesystem::path("/nonexistent/t.png")})};
        CHECK_THROWS_AS((void)p.run(b, mesh, test_view(s)), LoadError);
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("Blinn-Phong: the check values of the algorithms notes") {
    // N = V = (0,0,1), L = normalize(1,0,1): N.H = cos(22.5 deg) = 0.92388, and 0.92388^32 = 0.07938.
    const Vec3 n(0, 0, 1), v(0, 0, 1), l = glm::normalize(Vec3(1, 0, 1));
    CHECK(glm::dot(n, glm::normalize(l + v)) == doctest::Approx(0.92388).epsilon(1e-5));
    CHECK(blinn_phong_specular(n, v, l, Vec3(1), 32.0f).x == doctest::Approx(0.07938).epsilon(1e-4));
    // No highlight from a light behind the surface, even where N.H > 0.
    CHECK(blinn_phong_specular(n, v, glm::normalize(Vec3(1, 0, -0.1f)), Vec3(1), 1.0f).x == 0.0f);
    Light light;
    light.direction = l;
    light.color = Vec3(1.0f);  // the notes' check values are for a unit light (the default is 0.8)
    light.ambient = Vec3(0.1f);
    Material m;
    m.diffuse = Vec3(0.5f);
    m.specular = Vec3(1.0f);
    m.shininess = 32;
    const Vec3 c = blinn_phong(n, v, light, m);
    CHECK(c.x == doctest::Approx(0.1 * 0.5 + 0.5 * std::sqrt(0.5) + 0.07938).epsilon(1e-4));
}

TEST_CASE("Gooch: warm faces the light (the course notes' pitfall), and the check values") {
    const GoochShading g;
    const Vec3 kd(1, 0, 0);
    CHECK(g.cool(kd) == Vec3(0.2f, 0.0f, 0.4f));
    CHECK(g.warm(kd).x == doctest::Approx(1.0));
    CHECK(g.warm(kd).y == doctest::Approx(0.4));
    CHECK(g.warm(kd).z == 0.0f);
    const Vec3 mid = g.tone(kd, 0.0f);
    CHECK(mid.x == doctest::Approx(0.6));
    CHECK(mid.y == doctest::Approx(0.2));
    CHECK(mid.z == doctest::Approx(0.2));
    // Facing the light is warm (k_warm), facing away is cool: t = (1 + N.L) / 2 is not clamped.
    CHECK(g.tone(kd, 1.0f).x == doctest::Approx(g.warm(kd).x));
    CHECK(g.tone(kd, -1.0f).z == doctest::Approx(g.cool(kd).z));
}

TEST_CASE("toon ramp: N flat tones, the 2-band boundary at 0.5, darkest tone the shadow level") {
    ToonShading two;
    two.bands = 2;
    CHECK(two.tone(0.49f) == doctest::Approx(two.shadow));
    CHECK(two.tone(0.51f) == doctest::Approx(1.0));
    CHECK(two.tone(-0.5f) == doctest::Approx(two.shadow));
    for (int bands = 2; bands <= 8; ++bands) {
        ToonShading t;
        t.bands = bands;
        const Image r = t.ramp();
        REQUIRE(r.width == 32);
        std::vector<int> tones;
        for (int i = 0; i < r.width; ++i) tones.push_back(r.pixel(i, 0)[0]);
        CHECK(std::is_sorted(tones.begin(), tones.end()));
        std::sort(tones.begin(), tones.end());
        CHECK(std::unique(tones.begin(), tones.end()) - tones.begin() == bands);
        CHECK(r.pixel(31, 0)[0] == 255);
    }
}

TEST_CASE("the default camera frames the bounding sphere from any orbit, at any aspect") {
    const BoundingSphere sphere{Vec3(1, -2, 3), 2.5f};
    for (float aspect : {0.5f, 1.0f, 2.0f})
        for (float az : {0.0f, 90.0f, -150.0f})
            for (float el : {0.0f, 45.0f, -80.0f}) {
                const Camera c = frame_sphere(sphere, aspect, az, el, 30.0f);
                CHECK(glm::length(c.target - sphere.center) < 1e-5f);
                // The sphere's outline subtends asin(r / d) from the eye: it must fit the narrower half-angle,
                // with the 5% margin (so between 90% and 100% of it).
                const float d = glm::length(c.eye - sphere.center);
                const float half_y = glm::radians(15.0f), half_x = std::atan(std::tan(half_y) * aspect);
                const float fill = std::tan(std::asin(sphere.radius / d)) / std::tan(std::min(half_x, half_y));
                CHECK(fill < 1.0f);
                CHECK(fill > 0.9f);
                CHECK(c.near_plane < d - sphere.radius);
                CHECK(c.far_plane > d + sphere.radius);
                CHECK(c.near_plane > 0.0f);
            }
}

namespace {

// The ShadingModel archetype: nothing but what the concept asks (a name and a GLSL shade function).
struct ArchetypeShading {
    static constexpr std::string_view name = "archetype";
    static std::string glsl() { return "vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float d) { return vec4(1.0); }\n"; }
};
static_assert(ShadingModel<ArchetypeShading>);

// The ImageFilter archetype.
struct ArchetypeFilter {
    static constexpr std::string_view name = "archetype";
    static constexpr int inputs = 1;
    static std::string glsl() { return "#version 450 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"; }
};
static_assert(ImageFilter<ArchetypeFilter>);

template <gl::GlBackend B>
class ArchetypeFilterPass {
public:
    explicit ArchetypeFilterPass(B& b) : r_(b) {}
    void run(Frame<B>& f) {
        const gl::TextureId in[] = {f.color};
        f.output = &r_.render(in, f.view.width, f.view.height);
    }

private:
    ImageRenderer<B, ArchetypeFilter> r_;
};

}  // namespace

TEST_CASE("archetypes: a shading policy and a filter with only what the concepts ask make a pipeline") {
    NullBackend b;
    const StaticSurface s(test::icosphere(1));
    {
        const GpuMesh<NullBackend> mesh(b, s);
        Pipeline<NullBackend, ShadePass<NullBackend, ArchetypeShading>, ArchetypeFilterPass<NullBackend>> p{
            ShadePass<NullBackend, ArchetypeShading>(b), ArchetypeFilterPass<NullBackend>(b)};
        (void)p.run(b, mesh, test_view(s));
        auto names = b.program_names();
        std::sort(names.begin(), names.end());
        CHECK(names == std::vector<std::string>{"image/archetype", "surface/archetype"});
        CHECK(b.draws() == 2);
        CHECK(b.errors().empty());
    }
    CHECK(b.live_resources() == 0);
}
