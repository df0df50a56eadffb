// Lapped textures on a real context: a golden image of a lapped sphere, no pixel of the surface left to the
// base pass (no coverage seams), and the patches' depth handling (nothing of the far side shows through).
//
// Tolerances (llvmpipe), as for the style goldens in test_gl_golden.cpp: a channel may differ by 6/255 (LLVM
// versions round interpolation and the 8-bit conversion a step or two differently), up to 1% of pixels by more
// (coverage moved by a sample at silhouettes and patch rims), mean absolute difference under 0.75/255. Patches
// placed differently (another seed) change far more than that, which the second test shows.

#include <cstdlib>

#include "gl_support.hpp"
#include "scenes.hpp"
#include "zahir/npr/lapped.hpp"
#include "zahir/render/lapped_renderer.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

constexpr test::GoldenTolerance lapped_tolerance{6, 0.01, 0.75};  // the reasons: the file's first comment

struct LappedSphere {
    StaticSurface surface{test::icosphere(4, 1.0f)};  // 5120 faces
    Image texture = npr::example_texture(128);
    npr::Splotch splotch{texture, "example"};
    npr::TangentField field = npr::axis_field(surface.positions(), surface.triangles(), Vec3(0, 1, 0), 0.6f);

    npr::LappedTextures lapped(std::uint64_t seed) const {
        npr::LappedOptions o;
        o.seed = seed;
        return npr::lapped_textures(surface, field, splotch, o);
    }
    View view() const {
        View v;
        v.width = v.height = 128;
        v.camera = frame_sphere(surface.bounding_sphere(), 1.0f, 20.0f, 20.0f);
        return v;
    }
};

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "lapped sphere: golden image within the stated tolerances") {
    const LappedSphere scene;
    const auto lapped = scene.lapped(1);
    LappedRenderer<test::Egl> renderer(b, scene.surface, lapped, scene.texture);
    const Image image = renderer.render(scene.view(), 4, gl::Vec4(1.0f));
    test::check_golden(image, "lapped-sphere.png", lapped_tolerance);
    if (test::update_golden()) return;
    const auto path = test::golden_dir() / "lapped-sphere.png";
    // The comparison can fail: another seed places other patches.
    LappedRenderer<test::Egl> other(b, scene.surface, scene.lapped(2), scene.texture);
    const auto e =
        test::compare(other.render(scene.view(), 4, gl::Vec4(1.0f)), io::read_png(path), lapped_tolerance.per_pixel);
    CHECK(e.over > lapped_tolerance.outliers);
    CHECK(e.mean > lapped_tolerance.mean);
}

TEST_CASE_FIXTURE(test::GlTest, "lapped sphere: every surface pixel is painted by an opaque patch") {
    // With the base pass in pure magenta, a colour the green example texture never has, any pixel that is not
    // covered by some patch's opaque region would keep a magenta tint. One sample per pixel, so silhouette pixels
    // are either surface or background; a 2% tint (5/255 of magenta's red+blue over green) is the threshold.
    const LappedSphere scene;
    const auto lapped = scene.lapped(1);
    LappedRenderer<test::Egl> renderer(b, scene.surface, lapped, scene.texture);
    renderer.set_base_color(Vec3(1.0f, 0.0f, 1.0f));
    View v = scene.view();
    v.width = v.height = 256;
    const Image image = renderer.render(v, 1, gl::Vec4(0.0f));
    int surface = 0, tinted = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        if (image.rgba[i + 3] == 0) continue;
        ++surface;
        // Green texture: blue stays below green everywhere; magenta raises blue and red above green.
        if (int(image.rgba[i + 2]) > int(image.rgba[i + 1]) + 5) ++tinted;
    }
    CHECK(surface > 256 * 256 / 3);  // the sphere fills about 40% of the frame
    CHECK_MESSAGE(tinted == 0, tinted << " of " << surface << " surface pixels show the base pass");
    // The control: with every patch dropped but the first, most of the surface is magenta.
    npr::LappedTextures one = lapped;
    one.patches.resize(1);
    LappedRenderer<test::Egl> sparse(b, scene.surface, one, scene.texture);
    sparse.set_base_color(Vec3(1.0f, 0.0f, 1.0f));
    const Image bare = sparse.render(v, 1, gl::Vec4(0.0f));
    int bare_tinted = 0;
    for (std::size_t i = 0; i < bare.rgba.size(); i += 4)
        if (bare.rgba[i + 3] != 0 && int(bare.rgba[i + 2]) > int(bare.rgba[i + 1]) + 5) ++bare_tinted;
    CHECK(bare_tinted > surface / 2);
}
