// Stroke rendering on a real context: widths in pixel rows, silhouettes of a sphere drawn whole, hidden lines of
// a sphere behind a sphere left out, the SVG's ribbons covering the raster's pixels, and golden images of Spot
// for each curve policy and stroke style.
//
// Golden tolerances (tests/data/golden/spot-strokes-*.png, 128x128, 4 samples), for llvmpipe: 6/255 per channel
// and a mean under 0.75/255 as in test_gl_golden.cpp, but only 0.3% of pixels over the per-channel tolerance
// (not 1%): strokes cover about 5% of the image, so 0.3% is still 6% of their pixels for rasterisation and MSAA
// rules that move edge coverage, while two curve policies differ in 0.7% to 1% of pixels.

#include <cstdlib>
#include <sstream>

#include "gl_support.hpp"
#include "scenes.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/io/load.hpp"
#include "zahir/render/line_renderer.hpp"
#include "zahir/render/svg.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

using E = test::Egl;
using LinesOnly = Pipeline<E, LinePass<E>, CompositePass<E>>;
constexpr test::GoldenTolerance strokes_tolerance{6, 0.003, 0.75};  // the reasons: the file's first comment

/// A StrokeSet drawn alone into a target with `samples`, read back top row first (premultiplied over
/// transparent black: alpha is the coverage).
Image draw_set(E& b, const StrokeSet& set, int samples) {
    RenderTarget<E> target(b, set.width, set.height, gl::TextureFormat::rgba8, samples, true);
    LineRenderer<E> r(b);
    target.begin(gl::ClearValue{gl::Vec4(0.0f), 1.0f});
    r.draw(set);
    target.end();
    Image image(set.width, set.height);
    image.rgba = flip_rows(b.read_rgba8(target.framebuffer(), 0, set.width, set.height), set.width, set.height);
    return image;
}

int alpha(const Image& im, int x, int y) { return im.pixel(x, y)[3]; }

std::vector<StrokePoint> run(std::initializer_list<Vec2> ps, float width) {
    std::vector<StrokePoint> out;
    for (Vec2 p : ps) {
        StrokePoint q;
        q.p = p;
        q.width = width;
        out.push_back(q);
    }
    return out;
}

/// The darkest red value within one pixel of (x, y).
int darkest(const Image& im, float x, float y) {
    int best = 255;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int px = int(std::floor(x)) + dx, py = int(std::floor(y)) + dy;
            if (px >= 0 && py >= 0 && px < im.width && py < im.height) best = std::min(best, int(im.pixel(px, py)[0]));
        }
    return best;
}

/// Radius in pixels of the outline of a unit sphere at distance d, seen with a vertical fov and height h.
float outline_radius(float d, float fov_deg, int h) {
    return std::tan(std::asin(1.0f / d)) / std::tan(glm::radians(fov_deg) / 2.0f) * float(h) / 2.0f;
}

StaticSurface two_spheres(Vec3 back_center) {
    mesh::PolygonSoup soup = test::icosphere(5, 1.0f);
    const mesh::PolygonSoup back = test::icosphere(5, 1.0f);
    const auto base = Index(soup.positions.size());
    for (const Vec3& p : back.positions) soup.positions.push_back(p + back_center);
    for (std::size_t k = 0; k < back.num_polygons(); ++k) {
        std::vector<Index> v;
        for (Index c = back.offsets[k]; c < back.offsets[k + 1]; ++c) v.push_back(back.corner_vertex[c] + base);
        soup.add_polygon(v);
    }
    return StaticSurface(soup);
}

std::vector<Polyline> silhouettes(const StaticSurface& s, Vec3 eye, bool raycast) {
    LineView lv;
    lv.eye = eye;
    auto lines = ContourExtractor<Silhouette>().extract(s, lv, compute_view_terms(s, lv));
    if (raycast) RayCastVisibility(s).apply(s, lv, lines);
    return lines;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "strokes: a horizontal line of known width covers exactly its pixel rows") {
    // Width 4 centred on y = 32 spans [30, 34]: rows 30 to 33 (centres 30.5 to 33.5), one sample a pixel so
    // coverage is all or nothing; width 3 on y = 47.5 spans [46, 49]: rows 46 to 48.
    StrokeSet set{64, 64, {}};
    set.pieces.push_back(
        RibbonStroke{Cap::flat}.build(run({{8, 32}, {30, 32}, {56, 32}}, 4.0f), false, LineFamily::silhouette, false));
    set.pieces.push_back(
        RibbonStroke{Cap::flat}.build(run({{8, 47.5f}, {56, 47.5f}}, 3.0f), false, LineFamily::silhouette, false));
    const Image im = draw_set(b, set, 1);
    for (int x = 8; x < 56; ++x) {
        INFO("column " << x);
        for (int y = 26; y < 38; ++y) CHECK(alpha(im, x, y) == (y >= 30 && y <= 33 ? 255 : 0));
        for (int y = 43; y < 52; ++y) CHECK(alpha(im, x, y) == (y >= 46 && y <= 48 ? 255 : 0));
    }
    for (int y = 30; y <= 33; ++y) {  // flat ends
        CHECK(alpha(im, 7, y) == 0);
        CHECK(alpha(im, 56, y) == 0);
    }
}

TEST_CASE_FIXTURE(test::GlTest, "strokes: the silhouette of a single sphere is drawn whole (depth test and ray cast)") {
    const test::SphereScene scene;
    const View view = scene.view(256, 256);
    const GpuMesh<E> mesh(b, scene.surface);
    const float r = outline_radius(scene.distance, view.camera.fov_y, view.height);
    for (const bool depth : {true, false}) {
        StrokeBuilder<> builder;
        builder.style.width = 2.0f;
        if (depth) builder.depth_test = DepthTest{};
        LinesOnly p(LinePass<E>(b, builder, silhouettes(scene.surface, view.camera.eye, !depth)), CompositePass<E>(b));
        const Image im = p.run(b, mesh, view, 4, gl::Vec4(1));
        // 720 points of the analytic outline: each has a stroke pixel (red < 128: over half covered) within one
        // pixel. The mesh's outline is within 0.03 px of the circle (level-5 icosphere, sagitta of its edges).
        int drawn = 0;
        for (int k = 0; k < 720; ++k) {
            const float a = 2.0f * std::numbers::pi_v<float> * float(k) / 720.0f;
            drawn += darkest(im, 128.0f + r * std::cos(a), 128.0f + r * std::sin(a)) < 128;
        }
        INFO((depth ? "depth test" : "ray cast"));
        CHECK(drawn == 720);
        // Nothing inside or outside the ring (the sphere's interior has no silhouette).
        CHECK(darkest(im, 128.0f, 128.0f) == 255);
        CHECK(darkest(im, 128.0f + r + 6.0f, 128.0f) == 255);
    }
}

TEST_CASE_FIXTURE(test::GlTest, "strokes: hidden lines of a sphere behind a sphere are not drawn") {
    // The front unit sphere at the origin, another 3 units behind it and 1 to the side, seen from z = 8.
    const Vec3 back(1.0f, 0.0f, -3.0f);
    const StaticSurface s = two_spheres(back);
    View view;
    view.width = view.height = 256;
    view.camera.eye = Vec3(0, 0, 8);
    view.camera.target = Vec3(0);
    view.camera.fov_y = 30.0f;
    view.camera.fit_depth(s.bounding_sphere());
    const GpuMesh<E> mesh(b, s);
    const ScreenProjection project(view);
    Vec2 c_front, c_back;
    float depth = 0;
    project(Vec3(0), c_front, depth);
    project(back, c_back, depth);
    const float r_front = outline_radius(8.0f, 30.0f, 256);
    const float r_back = outline_radius(11.0f, 30.0f, 256);
    // Depth test, ray cast, and (the control that shows the test can fail) no visibility at all.
    for (const int mode : {0, 1, 2}) {
        const bool use_depth = mode == 0;
        StrokeBuilder<> builder;
        if (use_depth) builder.depth_test = DepthTest{};
        LinesOnly p(LinePass<E>(b, builder, silhouettes(s, view.camera.eye, mode == 1)), CompositePass<E>(b));
        const Image im = p.run(b, mesh, view, 4, gl::Vec4(1));
        int hidden = 0, hidden_drawn = 0, visible = 0, visible_missed = 0;
        for (int k = 0; k < 720; ++k) {
            const float a = 2.0f * std::numbers::pi_v<float> * float(k) / 720.0f;
            // The back outline seen from the eye is (nearly: perspective moves it by under 0.1 px here) the
            // circle about its projected centre.
            const Vec2 q = c_back + r_back * Vec2(std::cos(a), std::sin(a));
            const float inside = r_front - glm::length(q - c_front);  // > 0: behind the front sphere
            if (inside > 4.0f) ++hidden, hidden_drawn += darkest(im, q.x, q.y) < 250;
            if (inside < -4.0f) ++visible, visible_missed += darkest(im, q.x, q.y) >= 128;
        }
        INFO((mode == 0 ? "depth test" : mode == 1 ? "ray cast" : "none"));
        CHECK(hidden > 100);
        if (mode == 2) CHECK(hidden_drawn > hidden / 2);
        else CHECK(hidden_drawn == 0);
        CHECK(visible > 100);
        CHECK(visible_missed == 0);
    }
}

namespace {

/// Pixel centres the SVG's path subpaths (our own quads "M..L..L..L..Z" and circles "M..A..A..Z") cover by
/// the nonzero rule, with every subpath wound the same way: inside any of them.
std::vector<char> svg_coverage(const std::string& svg, int w, int h) {
    std::vector<char> cov(std::size_t(w) * std::size_t(h), 0);
    std::size_t pos = 0;
    while ((pos = svg.find("<path d=\"", pos)) != std::string::npos) {
        pos += 9;
        const std::size_t end = svg.find('"', pos);
        std::istringstream in(svg.substr(pos, end - pos));
        char cmd;
        while (in >> cmd && cmd == 'M') {
            Vec2 p[4];
            in >> p[0].x >> p[0].y >> cmd;
            if (cmd == 'L') {
                in >> p[1].x >> p[1].y >> cmd >> p[2].x >> p[2].y >> cmd >> p[3].x >> p[3].y >> cmd;  // ..Z
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const Vec2 c(float(x) + 0.5f, float(y) + 0.5f);
                        int wind = 0;
                        for (int i = 0; i < 4; ++i) {
                            const Vec2 a = p[i], bb = p[(i + 1) % 4];
                            const float side = (bb.x - a.x) * (c.y - a.y) - (c.x - a.x) * (bb.y - a.y);
                            if (a.y <= c.y && bb.y > c.y && side > 0) ++wind;
                            if (a.y > c.y && bb.y <= c.y && side < 0) --wind;
                        }
                        if (wind != 0) cov[std::size_t(y * w + x)] = 1;
                    }
            } else {  // A r r 0 1 1 x y A r r 0 1 1 x y Z
                float r, rr, f0, f1, f2, x1, y1;
                in >> r >> rr >> f0 >> f1 >> f2 >> x1 >> y1 >> cmd >> r >> rr >> f0 >> f1 >> f2 >> x1 >> y1 >> cmd;
                const Vec2 centre(p[0].x + r, p[0].y);
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        if (glm::length(Vec2(float(x) + 0.5f, float(y) + 0.5f) - centre) < r)
                            cov[std::size_t(y * w + x)] = 1;
            }
        }
        pos = end;
    }
    return cov;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "strokes: the SVG covers the pixels the raster covers") {
    // Spot's silhouettes and suggestive contours, Catmull-Rom, round caps, 3 px, at 160x160 with one sample a
    // pixel: a pixel is covered in the raster when its centre is in a triangle, in the SVG when it is in a
    // subpath. They may differ only where a centre lies within float rounding of an edge, or between a disc
    // and its inscribed polygon (sagitta under 0.05 px): under 1% of the covered pixels.
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const auto& s = loaded.surface;
    View view;
    view.width = view.height = 160;
    view.camera = frame_sphere(s.bounding_sphere(), 1.0f, -150.0f, 15.0f);
    LineView lv;
    lv.eye = view.camera.eye;
    const auto terms = s.view_terms(lv.eye);
    auto lines = ContourExtractor<Silhouette>().extract(s, lv, terms);
    auto sug = ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()}).extract(s, lv, terms);
    lines.insert(lines.end(), sug.begin(), sug.end());
    RayCastVisibility(s).apply(s, lv, lines);
    StrokeBuilder<> builder;
    builder.curve.curve = CatmullRomCurve{};
    builder.style.width = 3.0f;
    const StrokeSet set = builder.build(lines, view);
    const Image raster = draw_set(b, set, 1);
    std::ostringstream out;
    io::write_strokes_svg(out, set);
    const auto cov = svg_coverage(out.str(), 160, 160);
    int covered = 0, differ = 0;
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 160; ++x) {
            const bool r = alpha(raster, x, y) > 0, v = cov[std::size_t(y * 160 + x)] != 0;
            covered += r;
            differ += r != v;
        }
    CHECK(covered > 1000);
    CHECK(double(differ) <= 0.01 * double(covered));
}

namespace {

struct SpotStrokes {
    io::LoadedSurface loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    View view() const {
        View v;
        v.width = v.height = 128;
        v.camera = frame_sphere(loaded.surface.bounding_sphere(), 1.0f, -150.0f, 15.0f);
        return v;
    }
    std::vector<Polyline> lines() const {
        const auto& s = loaded.surface;
        LineView lv;
        lv.eye = view().camera.eye;
        const auto terms = s.view_terms(lv.eye);
        auto out = ContourExtractor<Silhouette>().extract(s, lv, terms);
        auto sug = ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()}).extract(s, lv, terms);
        out.insert(out.end(), sug.begin(), sug.end());
        RayCastVisibility(s).apply(s, lv, out);
        return out;
    }
};

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "strokes: golden images of Spot for each curve policy and stroke style") {
    const SpotStrokes spot;
    const auto lines = spot.lines();
    const GpuMesh<E> mesh(b, spot.loaded.surface);
    struct Case {
        const char* name;
        StrokeBuilder<> builder;
        bool gooch;
    };
    std::vector<Case> cases;
    for (const char* curve : {"none", "catmull-rom", "bspline"}) {
        StrokeBuilder<> sb;
        if (std::string_view(curve) == "catmull-rom") sb.curve.curve = CatmullRomCurve{};
        if (std::string_view(curve) == "bspline") sb.curve.curve = BSplineCurve{};
        sb.style.width = 1.5f;
        sb.style.fade = true;
        sb.style.feature_size = spot.loaded.surface.feature_size();
        cases.push_back({curve, sb, true});
    }
    StrokeBuilder<> dashed;  // hidden lines dashed, flat caps, tapered ends, lines alone
    dashed.curve.curve = CatmullRomCurve{};
    dashed.stroke.cap = Cap::flat;
    dashed.style.hidden = HiddenLines::dashed;
    dashed.style.taper = 8.0f;
    cases.push_back({"dashed", dashed, false});
    StrokeBuilder<> faint;  // depth-tested, hidden faint, width by depth
    faint.curve.curve = BSplineCurve{};
    faint.depth_test = DepthTest{};
    faint.style.hidden = HiddenLines::faint;
    faint.style.width_by = WidthBy::depth;
    cases.push_back({"faint", faint, false});
    std::vector<Image> images;
    for (const auto& c : cases) {
        std::vector<Polyline> ls = lines;
        if (c.builder.depth_test)
            for (auto& l : ls)
                for (auto& p : l.points) p.visible = true;  // the depth test decides
        Image image;
        if (c.gooch) {
            Pipeline<E, ShadePass<E, GoochShading>, LinePass<E>, CompositePass<E>> p(
                ShadePass<E, GoochShading>(b), LinePass<E>(b, c.builder, ls), CompositePass<E>(b));
            image = p.run(b, mesh, spot.view(), 4, gl::Vec4(1));
        } else {
            LinesOnly p(LinePass<E>(b, c.builder, ls), CompositePass<E>(b));
            image = p.run(b, mesh, spot.view(), 4, gl::Vec4(1));
        }
        images.push_back(image);
        test::check_golden(image, std::string("spot-strokes-") + c.name + ".png", strokes_tolerance);
    }
    // The curve policies draw different strokes, so each golden tests its own policy: between any two of them
    // (0.7% to 1.0% measured on llvmpipe), more than twice the golden's outlier budget of pixels differ.
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
            const double over =
                test::compare(images[std::size_t(i)], images[std::size_t(j)], strokes_tolerance.per_pixel).over;
            MESSAGE(std::string(cases[std::size_t(i)].name)
                    << " vs " << std::string(cases[std::size_t(j)].name) << ": " << over * 100 << "% of pixels differ");
            CHECK(over > 2.0 * strokes_tolerance.outliers);
        }
}
