// Strokes on the CPU (curves, resampling, ribbons, visibility runs, depth test, SVG) and the line pass on the
// null backend.

#include <algorithm>
#include <cmath>
#include <sstream>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/render/line_renderer.hpp"
#include "zahir/render/svg.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;
using namespace zahir::render;
using gl::NullBackend;

namespace {

std::vector<StrokePoint> stroke_points(std::initializer_list<Vec2> ps) {
    std::vector<StrokePoint> out;
    for (Vec2 p : ps) {
        StrokePoint q;
        q.p = p;
        q.width = 4.0f;
        out.push_back(q);
    }
    return out;
}

float distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 d = b - a;
    const float t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0f, 1.0f);
    return glm::length(p - (a + t * d));
}

float cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

bool in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
    const float d1 = cross2(b - a, p - a), d2 = cross2(c - b, p - b), d3 = cross2(a - c, p - c);
    const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
    return !(neg && pos);
}

/// Whether p is inside any triangle of append_triangles' output (7 floats a vertex).
bool covered(const std::vector<float>& tris, Vec2 p) {
    for (std::size_t i = 0; i + 21 <= tris.size(); i += 21)
        if (in_triangle(p, {tris[i], tris[i + 1]}, {tris[i + 7], tris[i + 8]}, {tris[i + 14], tris[i + 15]}))
            return true;
    return false;
}

/// The convex hull (Andrew's monotone chain), counter-clockwise in x-right y-up terms.
std::vector<Vec2> hull(std::vector<Vec2> p) {
    std::sort(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<Vec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross2(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    return h;
}

}  // namespace

TEST_CASE("strokes: Catmull-Rom passes through its control points, uniform and centripetal") {
    // Uneven spacing and a sharp turn: where uniform and centripetal differ most.
    const auto control = stroke_points({{10, 10}, {12, 11}, {40, 30}, {41, 60}, {90, 62}, {95, 20}});
    for (const float alpha : {0.0f, 0.5f}) {
        const CatmullRomCurve c{alpha};
        const auto s = resample(c, std::span<const StrokePoint>(control), false, 0.5f);
        for (const auto& q : control) {
            float best = 1e9f;
            for (const auto& r : s) best = std::min(best, glm::length(r.p - q.p));
            // Samples lie 0.5 px apart along the curve: one is within half of that of any point on it.
            CHECK(best <= 0.25f + 1e-3f);
        }
        // And exactly at the segment ends (float rounding of the pyramid only).
        for (std::size_t i = 1; i + 2 < control.size(); ++i) {
            CHECK(glm::length(c(control[i - 1].p, control[i].p, control[i + 1].p, control[i + 2].p, 0.0f) -
                              control[i].p) < 1e-4f);
            CHECK(glm::length(c(control[i - 1].p, control[i].p, control[i + 1].p, control[i + 2].p, 1.0f) -
                              control[i + 1].p) < 1e-4f);
        }
        CHECK(glm::length(s.front().p - control.front().p) < 1e-4f);
        CHECK(glm::length(s.back().p - control.back().p) < 1e-4f);
    }
    // Centripetal differs from uniform where spacing is uneven (the test above would pass for both anyway).
    const Vec2 u = CatmullRomCurve{0.0f}(control[0].p, control[1].p, control[2].p, control[3].p, 0.5f);
    const Vec2 v = CatmullRomCurve{0.5f}(control[0].p, control[1].p, control[2].p, control[3].p, 0.5f);
    CHECK(glm::length(u - v) > 0.5f);
}

TEST_CASE("strokes: the B-spline reproduces a straight line and stays in the control polygon's hull") {
    // Collinear points unevenly spaced: every sample on the line (1e-3 px: float evaluation), in order.
    const Vec2 o(5, 7), d = glm::normalize(Vec2(3, 1));
    std::vector<StrokePoint> line;
    for (float t : {0.0f, 3.0f, 4.0f, 20.0f, 21.0f, 50.0f}) line.push_back(stroke_points({o + t * d})[0]);
    const auto s = resample(BSplineCurve{}, std::span<const StrokePoint>(line), false, 1.0f);
    REQUIRE(s.size() > 40);
    float last = -1.0f;
    for (const auto& q : s) {
        CHECK(std::abs(cross2(d, q.p - o)) < 1e-3f);
        const float t = glm::dot(q.p - o, d);
        CHECK(t >= last - 1e-3f);
        last = t;
    }
    CHECK(glm::length(s.front().p - line.front().p) < 1e-4f);  // the reflected end neighbours
    CHECK(glm::length(s.back().p - line.back().p) < 1e-4f);

    // A zigzag: every sample inside the hull of the control points (1e-3 px), and not through the corners
    // (it approximates: the middle corner is missed by more than a pixel).
    const auto zig = stroke_points({{0, 0}, {10, 30}, {20, 0}, {30, 30}, {40, 0}, {50, 30}});
    std::vector<Vec2> ps;
    for (const auto& q : zig) ps.push_back(q.p);
    const auto h = hull(ps);
    const auto z = resample(BSplineCurve{}, std::span<const StrokePoint>(zig), false, 0.5f);
    for (const auto& q : z)
        for (std::size_t i = 0; i < h.size(); ++i) CHECK(cross2(h[(i + 1) % h.size()] - h[i], q.p - h[i]) >= -1e-3f);
    float best = 1e9f;
    for (const auto& q : z) best = std::min(best, glm::length(q.p - zig[2].p));
    CHECK(best > 1.0f);
}

TEST_CASE("strokes: resampling respects the spacing") {
    // A closed curve (a 12-gon of radius 60 px) through Catmull-Rom at 3 px: chords between samples are the
    // spacing less the chord-arc difference (under 0.01% at radius 60) and the dense evaluation's error (its
    // steps are 0.25 px), within 1%; the last interval closes the curve and is no longer than the spacing.
    std::vector<StrokePoint> ring;
    for (int i = 0; i < 12; ++i) {
        const float a = 2.0f * std::numbers::pi_v<float> * float(i) / 12.0f;
        ring.push_back(stroke_points({Vec2(100, 100) + 60.0f * Vec2(std::cos(a), std::sin(a))})[0]);
    }
    const float spacing = 3.0f;
    const auto s = resample(CatmullRomCurve{}, std::span<const StrokePoint>(ring), true, spacing);
    REQUIRE(s.size() > 100);
    for (std::size_t i = 0; i + 2 < s.size(); ++i) {
        const float d = glm::length(s[i + 1].p - s[i].p);
        CHECK(d <= spacing * 1.0001f);
        CHECK(d >= spacing * 0.99f);
    }
    CHECK(glm::length(s.back().p - s.front().p) < 1e-4f);
    CHECK(glm::length(s.back().p - s[s.size() - 2].p) <= spacing * 1.25f + 1e-3f);

    // The polyline keeps every control point and splits segments longer than the spacing.
    const auto poly = stroke_points({{0, 0}, {10, 0}, {10, 1}, {30, 1}});
    const auto p = resample(PolylineCurve{}, std::span<const StrokePoint>(poly), false, spacing);
    for (const auto& q : poly)
        CHECK(std::any_of(p.begin(), p.end(), [&](const StrokePoint& r) { return glm::length(r.p - q.p) < 1e-5f; }));
    for (std::size_t i = 0; i + 1 < p.size(); ++i) CHECK(glm::length(p[i + 1].p - p[i].p) <= spacing + 1e-4f);
}

TEST_CASE("strokes: a horizontal stroke has its width, caps as asked") {
    for (const Cap cap : {Cap::round, Cap::flat}) {
        const RibbonStroke k{cap};
        const auto piece = k.build(stroke_points({{10, 20}, {30, 20}, {50, 20}}), false, LineFamily::silhouette, false);
        for (std::size_t i = 0; i < 3; ++i) {
            CHECK(std::abs(std::abs(piece.left_in[i].y - 20.0f) - 2.0f) < 1e-5f);
            CHECK(std::abs(std::abs(piece.right_out[i].y - 20.0f) - 2.0f) < 1e-5f);
            CHECK(piece.left_in[i].x == doctest::Approx(piece.samples[i].p.x));
        }
        CHECK(discs(piece).size() == (cap == Cap::round ? 2u : 0u));
        std::vector<float> tris;
        append_triangles(piece, 0.5f, tris);
        CHECK(covered(tris, {30, 21.9f}));
        CHECK(!covered(tris, {30, 22.1f}));
        CHECK(covered(tris, {9, 20}) == (cap == Cap::round));  // 1 px beyond the end, inside the round cap
        CHECK(!covered(tris, {7.9f, 20}));
    }
}

TEST_CASE("strokes: joins leave no gaps at sharp corners") {
    // Two 40 px legs meeting at turns from 30 to 178 degrees; every point within 0.49 widths of the centre
    // line (a hair inside the ribbon's edge, so the test does not hinge on float ties at the boundary) is
    // covered by a triangle, and nothing beyond the miter limit is.
    for (const float turn : {30.0f, 90.0f, 120.0f, 150.0f, 178.0f}) {
        const float a = glm::radians(180.0f - turn);
        const Vec2 c(100, 100), p0 = c + Vec2(-40, 0), p2 = c + 40.0f * Vec2(-std::cos(a), std::sin(a));
        std::vector<StrokePoint> run;
        for (int i = 0; i <= 20; ++i) run.push_back(stroke_points({p0 + (c - p0) * (float(i) / 20.0f)})[0]);
        for (int i = 1; i <= 20; ++i) run.push_back(stroke_points({c + (p2 - c) * (float(i) / 20.0f)})[0]);
        for (auto& q : run) q.width = 6.0f;
        const auto piece = RibbonStroke{}.build(run, false, LineFamily::silhouette, false);
        std::vector<float> tris;
        append_triangles(piece, 0.5f, tris);
        int inside = 0, missed = 0, beyond = 0;
        for (float y = 80; y <= 120; y += 0.25f)
            for (float x = 80; x <= 120; x += 0.25f) {
                const float d = std::min(distance_to_segment({x, y}, p0, c), distance_to_segment({x, y}, c, p2));
                const bool cov = covered(tris, {x, y});
                if (d <= 0.49f * 6.0f) ++inside, missed += !cov;
                if (d > 2.0f * 3.0f + 1e-3f && cov) ++beyond;
            }
        INFO("turn " << turn);
        CHECK(inside > 100);
        CHECK(missed == 0);
        CHECK(beyond == 0);
    }
}

TEST_CASE("strokes: visibility runs, faint and dashed hidden lines") {
    Polyline line;
    line.family = LineFamily::silhouette;
    for (int i = 0; i <= 30; ++i) {
        LinePoint p;
        p.position = Vec3(-1.0f + float(i) / 15.0f, 0.0f, 0.0f);
        p.visible = i < 10 || i > 20;
        line.points.push_back(p);
    }
    View view;
    view.width = view.height = 200;
    view.camera.eye = Vec3(0, 0, 5);
    view.camera.fit_depth({Vec3(0), 1.5f});
    const std::vector<Polyline> lines{line};
    StrokeBuilder<PolylineCurve> b;
    b.style.width = 2.0f;
    for (const HiddenLines h : {HiddenLines::none, HiddenLines::faint, HiddenLines::dashed}) {
        b.style.hidden = h;
        const auto set = b.build(lines, view);
        std::size_t visible = 0, hidden = 0;
        for (const auto& p : set.pieces) {
            (p.hidden ? hidden : visible) += 1;
            for (const auto& q : p.samples) CHECK(q.alpha == doctest::Approx(p.hidden ? b.style.hidden_alpha : 1.0f));
            if (p.hidden && h == HiddenLines::dashed) {
                CHECK(p.cap == Cap::flat);
                CHECK(p.samples.back().s - p.samples.front().s <= 3.0f * 2.0f + 1e-3f);
            }
        }
        CHECK(visible == 2);
        if (h == HiddenLines::none) CHECK(hidden == 0);
        if (h == HiddenLines::faint) CHECK(hidden == 1);
        if (h == HiddenLines::dashed) CHECK(hidden >= 3);
        // Hidden pieces come first (painted under the visible ones).
        CHECK(std::is_partitioned(set.pieces.begin(), set.pieces.end(), [](const StrokePiece& p) { return p.hidden; }));
    }
}

TEST_CASE("strokes: the depth test keeps silhouettes and drops lines behind an occluder") {
    // A surface at depth 5 over x < 50 of a 100x20 image; none to the right.
    DepthImage img{100, 20, std::vector<float>(2000, 0.0f)};
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 50; ++x) img.depth[std::size_t(y * 100 + x)] = 5.0f;
    const DepthTest t;
    CHECK(t.visible(img, {20.5f, 10.5f}, 5.04f));  // on the surface, within 1%
    CHECK(!t.visible(img, {20.5f, 10.5f}, 5.2f));  // behind it
    CHECK(t.visible(img, {49.5f, 10.5f}, 5.2f));   // within a pixel of its outline: no occluder beside it
    CHECK(t.visible(img, {80.5f, 10.5f}, 50.0f));  // no surface there
    CHECK(t.visible(img, {0.2f, 10.5f}, 50.0f));   // at the image's border, nothing known beyond it
}

TEST_CASE("strokes: width by depth, taper, fade") {
    Polyline line;
    line.family = LineFamily::suggestive;
    for (int i = 0; i <= 40; ++i) {
        LinePoint p;
        p.position = Vec3(-1.0f + float(i) / 20.0f, 0.0f, -float(i) / 20.0f);
        p.ndotv = 0.5f;
        p.test = i < 20 ? 0.0f : 1.0f;  // faded out, then in
        line.points.push_back(p);
    }
    View view;
    view.width = view.height = 400;
    view.camera.eye = Vec3(0, 0, 5);
    view.camera.fit_depth({Vec3(0), 2.5f});
    const std::vector<Polyline> lines{line};
    StrokeBuilder<PolylineCurve> b;
    b.style.width = 4.0f;
    b.style.width_by = WidthBy::depth;
    b.style.reference_depth = 5.0f;
    auto set = b.build(lines, view);
    REQUIRE(set.pieces.size() == 1);
    const auto& s = set.pieces[0].samples;
    CHECK(s.front().width == doctest::Approx(4.0f).epsilon(1e-4));               // at the reference depth
    CHECK(s.back().width == doctest::Approx(4.0f * 5.0f / 7.0f).epsilon(1e-4));  // 2 units farther
    b.style.width_by = WidthBy::constant;
    b.style.taper = 20.0f;
    b.style.fade = true;
    b.style.feature_size = 1.0f;
    set = b.build(lines, view);
    const auto& t = set.pieces[0].samples;
    CHECK(t.front().width == doctest::Approx(0.0f));
    CHECK(t.back().width == doctest::Approx(0.0f));
    CHECK(t[t.size() / 2].width == doctest::Approx(4.0f));
    CHECK(t.front().alpha == doctest::Approx(0.0f));  // test 0: faded out
    // test / n.v = 2, k = 0.03: alpha = 2 / 2.03 (SuggestiveContour::fade).
    CHECK(t.back().alpha == doctest::Approx(2.0f / 2.03f).epsilon(1e-4));
}

TEST_CASE("strokes: width by curvature thins a tight circle more than a wide one") {
    // Samples on circles of radius 10 and 100 px, 1 px apart: the turning angle over the mean spacing is 1/R
    // (to 0.1%: the chord-arc difference at 1 px), so the width is w / (1 + w / R).
    for (const float radius : {10.0f, 100.0f}) {
        std::vector<StrokePoint> s;
        const int n = int(2.0f * std::numbers::pi_v<float> * radius);
        for (int i = 0; i <= n; ++i) {
            const float a = float(i) / radius;
            s.push_back(stroke_points({Vec2(200, 200) + radius * Vec2(std::cos(a), std::sin(a))})[0]);
        }
        AttributeStyle style;
        style.width = 4.0f;
        style.width_by = WidthBy::curvature;
        for (auto& q : s) q.width = style.width;
        style.finish(s, false);
        CHECK(s[std::size_t(n / 2)].width == doctest::Approx(4.0f / (1.0f + 4.0f / radius)).epsilon(2e-3));
    }
}

TEST_CASE("strokes: the SVG writes the ribbons' own points, once each") {
    StrokeSet set{100, 50, {}};
    auto grey = stroke_points({{10, 20}, {30, 20}, {50, 25}});
    for (auto& q : grey) q.color = Vec3(0.125f);
    set.pieces.push_back(RibbonStroke{}.build(grey, false, LineFamily::suggestive, false));
    set.pieces.push_back(
        RibbonStroke{Cap::flat}.build(stroke_points({{10, 40}, {90, 40}}), false, LineFamily::silhouette, false));
    std::ostringstream out;
    io::write_strokes_svg(out, set);
    const std::string svg = out.str();
    CHECK(svg.find("<g id=\"suggestive\"") < svg.find("<g id=\"silhouette\""));
    // Subpaths: 2 quads and 2 round caps, then 1 quad.
    CHECK(std::count(svg.begin(), svg.end(), 'M') == 2 + 2 + 1);
    CHECK(std::count(svg.begin(), svg.end(), 'A') == 2 * 2);
    char buf[64];
    const auto qs = quads(set.pieces[1]);
    const auto& q = qs[0];
    std::snprintf(buf, sizeof buf, "%.3f %.3f", double(q.corners[2].x), double(q.corners[2].y));
    CHECK(svg.find(buf) != std::string::npos);
    CHECK(svg.find("fill=\"#202020\"") != std::string::npos);  // the samples' colour, 0.125 -> 32
    CHECK(svg.find("fill=\"#000000\"") != std::string::npos);
    CHECK(svg.find("fill-opacity") == std::string::npos);  // opaque
}

TEST_CASE("line pass on the null backend: calls, depth read-back, nothing leaked") {
    NullBackend b;
    {
        const StaticSurface s(test::icosphere(2));
        View view;
        view.width = 64;
        view.height = 48;
        view.camera = frame_sphere(s.bounding_sphere(), view.aspect());
        LineView lv;
        lv.eye = view.camera.eye;
        auto lines = ContourExtractor<Silhouette>().extract(s, lv, compute_view_terms(s, lv));
        REQUIRE(!lines.empty());
        const GpuMesh<NullBackend> mesh(b, s);
        StrokeBuilder<> builder;
        builder.depth_test = DepthTest{};
        auto p = make_pipeline(b, ShadePass<NullBackend, GoochShading>(b), LinePass<NullBackend>(b, builder, lines),
                               CompositePass<NullBackend>(b));
        const Image image = p.run(b, mesh, view, 4);
        CHECK(image.width == 64);
        const auto names = b.program_names();
        CHECK(std::find(names.begin(), names.end(), "lines/strokes") != names.end());
        CHECK(std::find(names.begin(), names.end(), "surface/gbuffer") != names.end());
        CHECK(b.count("read_rgba32f") == 1);  // the depth for the test
        CHECK(b.draws() == 4);                // surface, depth, strokes, composite
        // The null backend's depth reads back as 0 (no surface): every sample counts as visible.
        const auto& set = p.pass<1>().strokes();
        REQUIRE(!set.pieces.empty());
        for (const auto& piece : set.pieces) CHECK(!piece.hidden);
        // The pass found by its type is the one at its index.
        CHECK(&p.pass<LinePass<NullBackend>>() == &p.pass<1>());
        // No lines: no stroke draw, and no error.
        p.pass<LinePass<NullBackend>>().set_lines({});
        p.run(b, mesh, view, 4);
        CHECK(b.draws() == 4 + 3);
        CHECK(b.errors().empty());
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("strokes: a family's own width overrides the common one, other families keep it") {
    AttributeStyle style;
    style.width = 2.0f;
    style.family_widths[std::size_t(LineFamily::silhouette.builtin)] = 4.5f;
    Polyline sil, sug;
    sil.family = LineFamily::silhouette;
    sug.family = LineFamily::suggestive;
    const LinePoint p{};
    CHECK(style.control(sil, p, 1.0f).width == 4.5f);
    CHECK(style.control(sug, p, 1.0f).width == 2.0f);
}
