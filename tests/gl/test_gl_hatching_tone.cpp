// Hatching tone against the light on real meshes (issue 19): Spot, the bunny and Max Planck from three views,
// each hatched with its field, blurred by a Gaussian of one stroke spacing and compared over the covered pixels
// with the tone the light asks for (the shading's own diffuse darkness, from a normals render with the same
// camera, blurred the same way): mean absolute error <= 0.08 and correlation >= 0.9, both printed.

#include <cmath>
#include <cstdio>
#include <vector>

#include "gl_support.hpp"
#include "scenes.hpp"
#include "zahir/io/load.hpp"
#include "zahir/render/hatching.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

// The default tones (near white to near black) on a smaller map, so the debug build makes it in seconds.
std::shared_ptr<const npr::TonalArtMap> tone_tam() {
    static const auto tam = std::make_shared<const npr::TonalArtMap>(
        npr::generate_tam({.finest = 128, .levels = 3, .candidates_light = 60, .candidates_dark = 20}));
    return tam;
}

/// Blurs `v` (w x h) where `mask` is set, normalised by the blurred mask (so the background does not bleed in).
std::vector<double> masked_blur(const std::vector<double>& v, const std::vector<char>& mask, int w, int h,
                                double sigma) {
    const int r = int(std::ceil(3.0 * sigma));
    std::vector<double> k(std::size_t(2 * r + 1));
    for (int i = -r; i <= r; ++i) k[std::size_t(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
    std::vector<double> num(v.size()), den(v.size()), tn(v.size()), td(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) num[i] = mask[i] ? v[i] : 0.0, den[i] = mask[i] ? 1.0 : 0.0;
    for (int pass = 0; pass < 2; ++pass) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                double a = 0.0, b = 0.0;
                for (int i = -r; i <= r; ++i) {
                    const int xx = pass == 0 ? x + i : x, yy = pass == 0 ? y : y + i;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    const std::size_t j = std::size_t(yy) * std::size_t(w) + std::size_t(xx);
                    a += k[std::size_t(i + r)] * num[j];
                    b += k[std::size_t(i + r)] * den[j];
                }
                const std::size_t j = std::size_t(y) * std::size_t(w) + std::size_t(x);
                tn[j] = a, td[j] = b;
            }
        num.swap(tn), den.swap(td);
    }
    for (std::size_t i = 0; i < v.size(); ++i) num[i] = den[i] > 0.0 ? num[i] / den[i] : 0.0;
    return num;
}

struct ToneScore {
    double mae = 0.0, correlation = 0.0;
};

/// The view from `azimuth` (320 x 320, elevation 15 degrees; the distance does not depend on the azimuth).
View tone_view(const StaticSurface& s, float azimuth) {
    View view;
    view.width = view.height = 320;
    view.camera = frame_sphere(s.bounding_sphere(), 1.0f, azimuth, 15.0f);
    return view;
}

/// The stroke coordinates, made once per model (the debug build's field solve is most of this test's time).
std::vector<CornerAttribute> tone_attributes(const StaticSurface& s) {
    const View view = tone_view(s, 0.0f);
    // A tile of the map spans 80 pixels: 128 texels, so the screen samples the 64-texel level, where strokes
    // are 1.6 texels = 2 pixels wide, and the mid tone's strokes (darkness 0.33) lie about 5 texels = 6
    // pixels apart: the blur's sigma.
    const float distance = glm::length(view.camera.eye - s.bounding_sphere().center);
    const float per_pixel = 2.0f * distance * std::tan(glm::radians(view.camera.fov_y) / 2.0f) / float(view.height);
    npr::HatchFieldOptions field;
    field.tile = 80.0f * per_pixel;
    return hatch_attributes(npr::hatch_coordinates(s, field));
}

ToneScore tone_score(test::Egl& b, const StaticSurface& s, const std::vector<CornerAttribute>& attributes,
                     float azimuth) {
    const View view = tone_view(s, azimuth);
    HatchingShading h;
    h.tam = tone_tam();
    const GpuMesh<test::Egl> mesh(b, s, attributes);
    test::Shaded<HatchingShading> hatched{ShadePass<test::Egl, HatchingShading>(b, h)};
    const Image ink = hatched.run(b, mesh, view, 4, gl::Vec4(1, 1, 1, 0));
    test::Shaded<NormalShading> normals{ShadePass<test::Egl, NormalShading>(b)};
    const Image nimg = normals.run(b, mesh, view, 1, gl::Vec4(0));
    const int w = view.width, hgt = view.height;
    const std::size_t n = std::size_t(w) * std::size_t(hgt);
    std::vector<double> got(n), want(n);
    std::vector<char> mask(n);
    const Vec3 l = glm::normalize(view.light.direction);
    const float darkest = h.tones().back();  // measured over the finest level: once, not per pixel
    for (int y = 0; y < hgt; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
            const auto* p = ink.pixel(x, y);
            const auto* q = nimg.pixel(x, y);
            mask[i] = p[3] == 255 && q[3] == 255;
            got[i] = 1.0 - p[0] / 255.0;
            Vec3 nv(q[0] / 127.5f - 1.0f, q[1] / 127.5f - 1.0f, q[2] / 127.5f - 1.0f);
            if (glm::length(nv) > 0.0f) nv = glm::normalize(nv);
            want[i] = std::min(h.darkness(glm::dot(nv, l)), darkest);
        }
    const double sigma = 6.0;
    const auto bg = masked_blur(got, mask, w, hgt, sigma), bw = masked_blur(want, mask, w, hgt, sigma);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, err = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!mask[i]) continue;
        ++count;
        sa += bg[i], sb += bw[i], saa += bg[i] * bg[i], sbb += bw[i] * bw[i], sab += bg[i] * bw[i];
        err += std::abs(bg[i] - bw[i]);
    }
    REQUIRE(count > 1000);
    const double c = double(count);
    ToneScore t;
    t.mae = err / c;
    const double cov = sab / c - sa / c * sb / c, va = saa / c - sa / c * sa / c, vb = sbb / c - sb / c * sb / c;
    t.correlation = va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
    return t;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "hatching tone tracks the light on spot, bunny and max-planck from three views") {
    struct Model {
        std::filesystem::path file;
        bool shared;
    };
    for (const Model& m : {Model{test::bundled_data("spot/spot_triangulated.obj"), false},
                           Model{test::shared_data("static/bunny/bunny_pmp.off"), true},
                           Model{test::shared_data("static/maxplanck/max-planck.obj"), true}}) {
        if (m.shared && !test::has_shared_data()) {
            MESSAGE("skipped (../shared/data is absent): " << m.file.string());
            continue;
        }
#if !defined(__OPTIMIZE__)
        // The bunny (70k faces) and Max Planck: optimised builds only (the sanitizer build is -O1, so CI runs
        // all three there). Their field solves take about 15 s of CPU at -O0 (Eigen unoptimised); Spot covers
        // the same code in Debug.
        if (m.shared) {
            MESSAGE("skipped in an unoptimised build: " << m.file.string());
            continue;
        }
#endif
        const auto loaded = io::load_surface(m.file);
        const auto attributes = tone_attributes(loaded.surface);
        for (const float azimuth : {0.0f, 120.0f, 240.0f}) {
            const ToneScore t = tone_score(b, loaded.surface, attributes, azimuth);
            std::printf("%s azimuth %.0f: blurred hatching vs light: mean abs error %.3f, correlation %.3f\n",
                        m.file.filename().string().c_str(), double(azimuth), t.mae, t.correlation);
            CHECK(t.mae <= 0.08);
            CHECK(t.correlation >= 0.9);
        }
    }
}
