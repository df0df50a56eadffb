// Hatching on a moving surface (issue 19): the walking Fox, hatched with stroke coordinates made once on its
// bind pose and carried by the skinning, against the same hatching made again on every frame's pose.
//
// Coherence: frame k's picture is warped to frame k + 1 by the surface's own motion. An id render of frame
// k + 1 gives each pixel its face and barycentric coordinates (so its rest-pose point); that point, skinned as
// at frame k, projects to where it was in frame k's picture, which is sampled there (bilinearly). Pixels whose
// point was hidden at frame k (frame k's id render there shows a rest-pose point farther than 2% of the
// radius away) are left out. The correlation of darkness between the warped frame k and frame k + 1 over the
// pixels left is the measure: >= 0.8 for the rest-pose coordinates (measured 0.97; the per-frame field, whose
// stripe phases are found again on every pose, 0.24-0.35); both numbers are printed.

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "gl_support.hpp"
#include "scenes.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/render/hatching.hpp"

using namespace zahir;
using namespace zahir::render;

namespace {

/// Per-corner colours as they are (an id or barycentric render; drawn with one sample, so nothing blends).
struct CornerColourShading {
    static constexpr std::string_view name = "corner-colour";
    static std::string vertex_glsl() { return surface_vertex_glsl({{3, "vec3", "colour"}}); }
    static std::string glsl() {
        return "in vec3 v_colour;\n"
               "vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) { return vec4(v_colour, 1.0); }\n";
    }
};

/// Face f + 1 in three bytes on all three corners, or each corner's barycentric unit vector.
std::vector<CornerAttribute> corner_colours(std::size_t faces, bool ids) {
    std::vector<CornerAttribute> out(1);
    out[0].location = hatch_uv_location;
    out[0].components = 3;
    for (std::size_t f = 0; f < faces; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::size_t id = f + 1;
            if (ids)
                out[0].values.insert(out[0].values.end(), {float(id & 255) / 255.0f, float((id >> 8) & 255) / 255.0f,
                                                           float((id >> 16) & 255) / 255.0f});
            else
                out[0].values.insert(out[0].values.end(),
                                     {k == 0 ? 1.0f : 0.0f, k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f});
        }
    return out;
}

/// A pixel's surface point: face and barycentric coordinates (none where the background shows).
struct SurfacePoint {
    std::size_t face = 0;
    Vec3 bary{0.0f};
};

using SkinnedFox = SkinnedSurface<LinearBlend>;

/// One frame: the hatched picture's darkness and each pixel's surface point.
struct Frame {
    std::vector<double> ink;
    std::vector<std::optional<SurfacePoint>> point;
    std::vector<Vec3> positions;  // the surface's vertices at this frame
};

Vec3 at(std::span<const Vec3> p, const Triangle& t, const Vec3& b) {
    return b.x * p[t[0]] + b.y * p[t[1]] + b.z * p[t[2]];
}

std::shared_ptr<const npr::TonalArtMap> motion_tam() {
    static const auto tam = std::make_shared<const npr::TonalArtMap>(
        npr::generate_tam({.finest = 128, .levels = 3, .candidates_light = 60, .candidates_dark = 20}));
    return tam;
}

Frame draw_frame(test::Egl& b, const SkinnedFox& s, const std::vector<CornerAttribute>& hatch_uv, const View& view) {
    Frame fr;
    fr.positions.assign(s.positions().begin(), s.positions().end());
    HatchingShading h;
    h.tam = motion_tam();
    const GpuMesh<test::Egl> mesh(b, s, hatch_uv);
    test::Shaded<HatchingShading> hatched{ShadePass<test::Egl, HatchingShading>(b, h)};
    const Image ink = hatched.run(b, mesh, view, 4, gl::Vec4(1, 1, 1, 0));
    const GpuMesh<test::Egl> ids(b, s, corner_colours(s.num_faces(), true));
    const GpuMesh<test::Egl> barys(b, s, corner_colours(s.num_faces(), false));
    test::Shaded<CornerColourShading> colour{ShadePass<test::Egl, CornerColourShading>(b)};
    const Image id = colour.run(b, ids, view, 1, gl::Vec4(0));
    const Image bc = colour.run(b, barys, view, 1, gl::Vec4(0));
    const std::size_t n = std::size_t(view.width) * std::size_t(view.height);
    fr.ink.resize(n);
    fr.point.resize(n);
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(view.width) + std::size_t(x);
            fr.ink[i] = 1.0 - ink.pixel(x, y)[0] / 255.0;
            const auto* q = id.pixel(x, y);
            const std::size_t face = std::size_t(q[0]) | std::size_t(q[1]) << 8 | std::size_t(q[2]) << 16;
            if (q[3] != 255 || face == 0 || face > s.num_faces()) continue;
            const auto* c = bc.pixel(x, y);
            Vec3 bary(c[0], c[1], c[2]);
            const float sum = bary.x + bary.y + bary.z;
            if (!(sum > 0.0f)) continue;
            fr.point[i] = SurfacePoint{face - 1, bary / sum};
        }
    return fr;
}

/// The correlation of frame `a` warped to frame `b` with frame `b` (see the header comment).
double warped_correlation(const Frame& a, const Frame& b, std::span<const Triangle> tris, std::span<const Vec3> rest,
                          const View& view, float radius) {
    const glm::mat4 pv = view.camera.projection(view.aspect()) * view.camera.view();
    const int w = view.width, h = view.height;
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    std::size_t count = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
            if (!b.point[i]) continue;
            const auto& t = tris[b.point[i]->face];
            const glm::vec4 clip = pv * glm::vec4(at(a.positions, t, b.point[i]->bary), 1.0f);
            if (!(clip.w > 0.0f)) continue;
            // Pixel centres sit at half-integers; image rows run top down.
            const float px = (clip.x / clip.w * 0.5f + 0.5f) * float(w) - 0.5f;
            const float py = (0.5f - clip.y / clip.w * 0.5f) * float(h) - 0.5f;
            const int x0 = int(std::floor(px)), y0 = int(std::floor(py));
            if (x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) continue;
            const Vec3 want = at(rest, t, b.point[i]->bary);
            double v = 0.0;
            bool visible = true;
            for (int dy = 0; dy < 2 && visible; ++dy)
                for (int dx = 0; dx < 2 && visible; ++dx) {
                    const std::size_t j = std::size_t(y0 + dy) * std::size_t(w) + std::size_t(x0 + dx);
                    const auto& p = a.point[j];
                    visible = p && glm::length(at(rest, tris[p->face], p->bary) - want) <= 0.02f * radius;
                    const double wx = dx ? px - float(x0) : 1.0f - (px - float(x0));
                    const double wy = dy ? py - float(y0) : 1.0f - (py - float(y0));
                    v += wx * wy * a.ink[j];
                }
            if (!visible) continue;
            const double u = b.ink[i];
            ++count;
            sa += v, sb += u, saa += v * v, sbb += u * u, sab += v * u;
        }
    REQUIRE(count > 1000);
    const double c = double(count);
    const double cov = sab / c - sa / c * sb / c, va = saa / c - sa / c * sa / c, vb = sbb / c - sb / c * sb / c;
    return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "hatching sticks to the walking Fox: rest-pose coordinates against per-frame ones") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    SkinnedFox s = io::load_skinned_surface<LinearBlend>(test::shared_data("skinned/fox/Fox.glb"), Welding::exact);
    REQUIRE(s.select_clip("Walk"));
    // A tile of the map spans 64 pixels (the 128-texel map shows its 64-texel level: strokes 2 pixels wide).
    const auto field_at = [&](const View& view) {
        npr::HatchFieldOptions o;
        const float distance = glm::length(view.camera.eye - s.bounding_sphere().center);
        o.tile = 64.0f * 2.0f * distance * std::tan(glm::radians(view.camera.fov_y) / 2.0f) / float(view.height);
        return hatch_attributes(npr::hatch_coordinates(s, o));
    };
    // 160 x 160 pixels, the camera fixed on the first frame's sphere (grown a fifth: the walk stays in place).
    s.set_time(0.0);
    BoundingSphere sphere = s.bounding_sphere();
    sphere.radius *= 1.2f;
    View view;
    view.width = view.height = 160;
    view.camera = frame_sphere(sphere, 1.0f, 60.0f, 10.0f);
    s.set_bind_pose();
    const std::vector<Vec3> rest(s.positions().begin(), s.positions().end());
    const auto rest_uv = field_at(view);
    // Four frames at 30 fps, a third into the walk.
    std::vector<Frame> carried, remade;
    for (int k = 0; k < 4; ++k) {
        s.set_time(0.3 + k / 30.0);
        carried.push_back(draw_frame(b, s, rest_uv, view));
        remade.push_back(draw_frame(b, s, field_at(view), view));
    }
    for (int k = 0; k + 1 < 4; ++k) {
        const double c = warped_correlation(carried[std::size_t(k)], carried[std::size_t(k) + 1], s.triangles(), rest,
                                            view, sphere.radius);
        const double r = warped_correlation(remade[std::size_t(k)], remade[std::size_t(k) + 1], s.triangles(), rest,
                                            view, sphere.radius);
        std::printf("Fox walk frame %d -> %d: warped correlation, rest-pose field %.3f, per-frame field %.3f\n", k,
                    k + 1, c, r);
        CHECK(c >= 0.8);
        CHECK(r < c);  // the per-frame field swims (measured 0.24-0.35): the measure tells the two apart
    }
}
