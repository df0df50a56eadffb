// Every style has a golden image of Spot (tests/data/golden/spot-STYLE.png, 128x128, 4 samples), compared with
// stated tolerances. ZAHIR_UPDATE_GOLDEN=1 rewrites them (look at them before committing).
//
// Tolerances, for llvmpipe: a pixel may differ by up to 6/255 in any channel (different LLVM versions round
// interpolation and the float-to-8-bit conversion differently, a step or two), and up to 1% of pixels may differ
// by more (the outline, where a changed rasterisation or MSAA rule moves coverage by a sample); the mean
// absolute difference must stay under 0.75/255. A wrong shading formula, light, camera or texture orientation
// changes most of the model's pixels by far more (the test below checks that one style fails another's golden).

#include <cstdlib>

#include "gl_support.hpp"
#include "scenes.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

constexpr test::GoldenTolerance style_tolerance{6, 0.01, 0.75};  // the reasons: the file's first comment

struct Spot {
    io::LoadedSurface loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    View view() const {
        View v;
        v.width = v.height = 128;
        v.camera = frame_sphere(loaded.surface.bounding_sphere(), 1.0f, -150.0f, 15.0f);
        return v;
    }
};

template <class P>
Image draw(test::Egl& b, P pipeline, const Spot& spot) {
    const GpuMesh<test::Egl> mesh(b, spot.loaded.surface);
    return pipeline.run(b, mesh, spot.view(), 4, gl::Vec4(1, 1, 1, 1));
}

Image draw_style(test::Egl& b, std::string_view style, const Spot& spot) {
    using E = test::Egl;
    if (style == "phong") return draw(b, test::Shaded<PhongShading>{ShadePass<E, PhongShading>(b)}, spot);
    if (style == "gooch") return draw(b, test::Shaded<GoochShading>{ShadePass<E, GoochShading>(b)}, spot);
    if (style == "toon") return draw(b, test::Shaded<ToonShading>{ShadePass<E, ToonShading>(b)}, spot);
    if (style == "textured")
        return draw(b,
                    test::Shaded<TexturedShading>{
                        ShadePass<E, TexturedShading>(b, {test::bundled_data("spot/spot_texture.png")})},
                    spot);
    if (style == "normals") return draw(b, test::Shaded<NormalShading>{ShadePass<E, NormalShading>(b)}, spot);
    if (style == "depth") return draw(b, test::Shaded<DepthShading>{ShadePass<E, DepthShading>(b)}, spot);
    if (style == "edges")
        return draw(b,
                    Pipeline<E, ShadePass<E, GoochShading>, GBufferPass<E>, EdgePass<E>, CompositePass<E>>{
                        ShadePass<E, GoochShading>(b), GBufferPass<E>(b), EdgePass<E>(b), CompositePass<E>(b)},
                    spot);
    if (style == "lines")
        return draw(b,
                    Pipeline<E, GBufferPass<E>, EdgePass<E>, CompositePass<E>>{GBufferPass<E>(b), EdgePass<E>(b),
                                                                               CompositePass<E>(b)},
                    spot);
    FAIL("unknown style " << style);
    return {};
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "golden images: every style of Spot within the stated tolerances") {
    const Spot spot;
    for (const char* style : {"phong", "gooch", "toon", "textured", "normals", "depth", "edges", "lines"}) {
        const Image image = draw_style(b, style, spot);
        const auto path = test::golden_dir() / (std::string("spot-") + style + ".png");
        test::check_golden(image, std::string("spot-") + style + ".png", style_tolerance);
    }
}

TEST_CASE_FIXTURE(test::GlTest, "golden comparison can fail: each style is far from the others' goldens") {
    if (test::update_golden()) return;
    const Spot spot;
    const Image phong = draw_style(b, "phong", spot);
    for (const char* other : {"gooch", "toon", "edges"}) {
        const Image golden = io::read_png(test::golden_dir() / (std::string("spot-") + other + ".png"));
        const auto d = test::compare(phong, golden, style_tolerance.per_pixel);
        CHECK_MESSAGE((d.over > style_tolerance.outliers && d.mean > style_tolerance.mean), "phong vs " << other);
    }
    // A camera turned by 2 degrees is caught too.
    Spot turned;
    const GpuMesh<test::Egl> mesh(b, turned.loaded.surface);
    View v = turned.view();
    v.camera = frame_sphere(turned.loaded.surface.bounding_sphere(), 1.0f, -148.0f, 15.0f);
    test::Shaded<PhongShading> p{ShadePass<test::Egl, PhongShading>(b)};
    const auto d = test::compare(p.run(b, mesh, v, 4, gl::Vec4(1)), io::read_png(test::golden_dir() / "spot-phong.png"),
                                 style_tolerance.per_pixel);
    CHECK(d.over > style_tolerance.outliers);
}
