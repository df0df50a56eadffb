// Hatching on a real context: a golden image of a hatched sphere and of hatched Spot, and the hatched sphere's
// mean darkness, region by region, against the darkness its lighting asks for.
//
// Golden tolerances, for llvmpipe: a pixel may differ by 8/255 in any channel, up to 3% of pixels by more, mean
// difference under 1.5/255. Hatching is almost all edges (1.6-texel black strokes on white, minified
// trilinearly), so a change in how a Mesa version rounds texture coordinates, LOD or interpolants moves stroke
// edges by a fraction of a pixel and flips many more pixels than a smooth style's goldens allow; a wrong tone
// blend, map, light or stroke field changes the tone of whole regions, far beyond these (the last case checks
// that the sphere fails Spot's golden and a relit sphere its own).

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "gl_support.hpp"
#include "scenes.hpp"
#include "zahir/io/load.hpp"
#include "zahir/render/hatching.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

constexpr test::GoldenTolerance hatching_tolerance{8, 0.03, 1.5};  // the reasons: the file's first comment

using Hatched = test::Shaded<HatchingShading>;

// A smaller map than the default (128 finest, 3 levels, fewer candidates) so the debug build makes it in seconds.
std::shared_ptr<const npr::TonalArtMap> test_tam() {
    static const auto tam = [] {
        npr::TamOptions o;
        o.finest = 128;
        o.levels = 3;
        o.candidates_light = 100;
        o.candidates_dark = 30;
        return std::make_shared<const npr::TonalArtMap>(npr::generate_tam(o));
    }();
    return tam;
}

/// A latitude-longitude unit sphere and its corner UVs: 8 tiles round the equator, 4 from pole to pole, so
/// strokes of the light tones run along the parallels and the cross-hatching along the meridians.
struct LatLongSphere {
    std::vector<Vec2> corner_uvs;
    StaticSurface surface;
    mesh::PolygonSoup soup(int rings, int segments) {
        mesh::PolygonSoup s;
        for (int i = 0; i <= rings; ++i)
            for (int j = 0; j <= segments; ++j) {  // column `segments` repeats column 0, with u = 8
                const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * j / segments;
                s.positions.emplace_back(float(std::sin(th) * std::cos(ph)), float(std::cos(th)),
                                         float(-std::sin(th) * std::sin(ph)));
            }
        const auto id = [&](int i, int j) { return Index(i * (segments + 1) + j); };
        const auto uv = [&](int i, int j) {
            return Vec2(8.0f * float(j) / float(segments), 4.0f * float(i) / float(rings));
        };
        for (int i = 0; i < rings; ++i)
            for (int j = 0; j < segments; ++j) {
                // Counter-clockwise seen from outside; the triangle that would be degenerate at a pole is left out.
                if (i + 1 < rings) {
                    const Index a[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)};
                    s.add_polygon(a);
                    corner_uvs.insert(corner_uvs.end(), {uv(i, j), uv(i + 1, j), uv(i + 1, j + 1)});
                }
                if (i > 0) {
                    const Index b[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
                    s.add_polygon(b);
                    corner_uvs.insert(corner_uvs.end(), {uv(i, j), uv(i + 1, j + 1), uv(i, j + 1)});
                }
            }
        return s;
    }
    LatLongSphere(int rings = 48, int segments = 96) : surface(soup(rings, segments)) {}
};

void check_golden(const Image& image, const std::string& name) { test::check_golden(image, name, hatching_tolerance); }

struct SphereDrawing {
    test::SphereScene scene;  // camera and exact ray-sphere hits
    LatLongSphere sphere;
    HatchingShading shading;
    View view = scene.view(256, 256);
    SphereDrawing() { shading.tam = test_tam(); }
    Image draw(test::Egl& b) const {
        const GpuMesh<test::Egl> mesh(b, sphere.surface,
                                      hatch_attributes(npr::hatch_coordinates_from_uvs(sphere.corner_uvs)));
        Hatched p{ShadePass<test::Egl, HatchingShading>(b, shading)};
        return p.run(b, mesh, view, 4, gl::Vec4(1));
    }
};

Image draw_spot(test::Egl& b) {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const GpuMesh<test::Egl> mesh(b, loaded.surface, hatch_attributes(npr::hatch_coordinates(loaded.surface)));
    View v;
    v.width = v.height = 256;
    v.camera = frame_sphere(loaded.surface.bounding_sphere(), 1.0f, -150.0f, 15.0f);
    HatchingShading h;
    h.tam = test_tam();
    Hatched p{ShadePass<test::Egl, HatchingShading>(b, h)};
    return p.run(b, mesh, v, 4, gl::Vec4(1));
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "hatching golden images: a sphere with a parameterisation and Spot with its field") {
    check_golden(SphereDrawing().draw(b), "sphere-hatching.png");
    check_golden(draw_spot(b), "spot-hatching.png");
}

TEST_CASE_FIXTURE(test::GlTest, "hatching: mean darkness follows the light, region by region") {
    const SphereDrawing d;
    const Image image = d.draw(b);
    // Bin the pixels well inside the disc by N.L at their exact sphere point; the poles (|n.y| > 0.7, where the
    // meridians crowd and the mip level follows the compressed direction) and the rim (n.v < 0.3, foreshortened
    // the same way) are left out.
    constexpr int bins = 10;
    std::array<double, bins> ink{}, want{};
    std::array<int, bins> count{};
    const Vec3 l = glm::normalize(d.view.light.direction);
    const float darkest = d.shading.tones().back();  // measured over the finest level: once, not per pixel
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Vec3 ray = test::SphereScene::ray(d.view, x, y);
            const auto hit = d.scene.hit(ray);
            if (!hit) continue;
            const Vec3 n = glm::normalize(*hit - Vec3(0, 0, -d.scene.distance));
            if (std::abs(n.y) > 0.7f || glm::dot(n, -ray) < 0.3f) continue;
            const float ndl = glm::dot(n, l);
            const int k = std::clamp(int((ndl + 1.0f) / 2.0f * bins), 0, bins - 1);
            ink[std::size_t(k)] += 1.0 - image.pixel(x, y)[0] / 255.0;
            want[std::size_t(k)] += std::min(d.shading.darkness(ndl), darkest);
            ++count[std::size_t(k)];
        }
    int used = 0;
    double previous = 2.0;
    for (int k = 0; k < bins; ++k) {
        if (count[std::size_t(k)] < 400) continue;  // a few strokes only: too few pixels to measure a tone
        ++used;
        const double mean = ink[std::size_t(k)] / count[std::size_t(k)],
                     expected = want[std::size_t(k)] / count[std::size_t(k)];
        MESSAGE("N.L bin " << k << " (" << count[std::size_t(k)] << " pixels): darkness " << mean << ", light asks "
                           << expected);
        // Within 0.06 of the light's darkness: the finest level's tones are within 0.01 of their measured
        // values, the coarser levels the screen mostly samples within 0.03 of their targets, and a region of a
        // few hundred pixels holds a few dozen stroke pieces, whose coverage varies by a few hundredths.
        CHECK_MESSAGE(std::abs(mean - expected) < 0.06,
                      "N.L bin " << k << ": darkness " << mean << ", light asks " << expected);
        // Darker where N.L is smaller (bins go up in N.L).
        if (previous < 2.0) CHECK_MESSAGE(mean < previous, "bin " << k << " not lighter than the one before");
        previous = mean;
    }
    CHECK(used >= 5);
}

TEST_CASE_FIXTURE(test::GlTest, "hatching golden comparison can fail: another light, another model") {
    if (test::update_golden()) return;
    SphereDrawing relit;
    relit.view.light.direction = glm::normalize(Vec3(0.4f, 0.5f, 0.77f));  // from the upper right instead
    const auto golden = io::read_png(test::golden_dir() / "sphere-hatching.png");
    const auto d = test::compare(relit.draw(b), golden, hatching_tolerance.per_pixel);
    CHECK(d.over > hatching_tolerance.outliers);
    CHECK(d.mean > hatching_tolerance.mean);
    const auto e = test::compare(SphereDrawing().draw(b), io::read_png(test::golden_dir() / "spot-hatching.png"),
                                 hatching_tolerance.per_pixel);
    CHECK(e.over > hatching_tolerance.outliers);
}
