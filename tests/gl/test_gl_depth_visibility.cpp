// The depth-buffer visibility policy against ray casting: a sphere behind a sphere, and Spot's own occlusion.

#include "../unit/support.hpp"
#include "gl_support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/io/load.hpp"
#include "zahir/render/depth_visibility.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// Each point as a polyline of its own, so a policy marks it without inserting refined transitions.
std::vector<Polyline> single_points(const std::vector<Polyline>& lines) {
    std::vector<Polyline> out;
    for (const auto& l : lines)
        for (const auto& p : l.points) out.push_back(Polyline{l.family, false, {p}});
    return out;
}

struct Agreement {
    std::size_t points = 0, same = 0, depth_hidden = 0, ray_hidden = 0;
    std::size_t back = 0, back_depth_hidden = 0;  // points where n.v < -0.01, not counted above
    double fraction() const { return points ? double(same) / double(points) : 0.0; }
};

template <class S, class Depth>
Agreement compare(const S& s, const LineView& view, const std::vector<Polyline>& lines, const Depth& depth) {
    auto by_depth = single_points(lines), by_ray = by_depth;
    depth.apply(s, view, by_depth);
    RayCastVisibility(s).apply(s, view, by_ray);
    Agreement a;
    for (std::size_t i = 0; i < by_depth.size(); ++i) {
        const bool d = by_depth[i].points[0].visible, r = by_ray[i].points[0].visible;
        if (by_depth[i].points[0].ndotv < -0.01f) {
            ++a.back;
            a.back_depth_hidden += !d;
            continue;
        }
        ++a.points;
        a.same += d == r;
        a.depth_hidden += !d;
        a.ray_hidden += !r;
    }
    return a;
}

render::View camera_view(const BoundingSphere& sphere, Vec3 eye, int size) {
    render::View v;
    v.width = v.height = size;
    v.camera.eye = eye;
    v.camera.target = sphere.center;
    v.camera.fov_y = 30.0f;
    v.camera.fit_depth(sphere);
    return v;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "depth-buffer visibility agrees with ray casting on a sphere behind a sphere") {
    // Front unit sphere at the origin, back unit sphere at (0.9, 0, -4), eye on +z: the back silhouette is
    // partly hidden by the front sphere and partly seen beside it.
    mesh::PolygonSoup both = test::icosphere(4);
    const mesh::PolygonSoup back = test::icosphere(4);
    const auto offset = static_cast<Index>(both.positions.size());
    for (const auto& p : back.positions) both.positions.push_back(p + Vec3(0.9f, 0, -4));
    for (std::size_t k = 0; k < back.num_polygons(); ++k) {
        std::array<Index, 3> t;
        for (int c = 0; c < 3; ++c) t[c] = back.corner_vertex[back.offsets[k] + c] + offset;
        both.add_polygon(t);
    }
    const StaticSurface s(both);
    const render::View rv = camera_view(s.bounding_sphere(), Vec3(0, 0, 6), 512);
    const LineView view{rv.camera.eye, {}};
    const auto lines = ContourExtractor<Silhouette>().extract(s, view);
    REQUIRE(lines.size() == 2);

    const render::DepthBufferVisibility<gl::EglBackend> depth(b, s, rv);
    const Agreement a = compare(s, view, lines, depth);
    MESSAGE("sphere behind sphere: " << a.points << " points, depth and ray casting agree on " << a.same
                                     << "; hidden: depth " << a.depth_hidden << ", rays " << a.ray_hidden);
    // They differ only within a pixel or so of the front sphere's outline (the depth test's neighbourhood,
    // window 1, counts a hidden point there as visible): that strip holds a few points of the back circle's
    // 300-odd, so 98% must agree.
    CHECK(a.ray_hidden > 50);
    CHECK(a.fraction() > 0.98);

    // The front silhouette is not swallowed by the surface it lies on: every point of it is visible.
    auto marked = single_points(lines);
    depth.apply(s, view, marked);
    std::size_t front = 0, front_visible = 0;
    for (const auto& l : marked)
        if (l.points[0].position.z > -2.0f) ++front, front_visible += l.points[0].visible;
    CHECK(front > 100);
    CHECK(front_visible == front);
    // Without the neighbourhood and the tolerance (a plain depth comparison) the same silhouette is partly
    // swallowed: the pixel under a rim point often shows the surface in front of it.
    const render::DepthBufferVisibility<gl::EglBackend> naive(b, s, rv, 0, 0.0f);
    auto naive_marked = single_points(lines);
    naive.apply(s, view, naive_marked);
    std::size_t naive_visible = 0;
    for (const auto& l : naive_marked)
        if (l.points[0].position.z > -2.0f) naive_visible += l.points[0].visible;
    MESSAGE("front silhouette visible: " << front_visible << " of " << front
                                         << "; plain depth test: " << naive_visible);
    CHECK(naive_visible < front);
    // The lines' eye must be the camera's.
    auto again = lines;
    CHECK_THROWS_AS(depth.apply(s, LineView{Vec3(0, 1, 6), {}}, again), std::invalid_argument);
}

TEST_CASE_FIXTURE(test::GlTest,
                  "depth-buffer visibility agrees with ray casting on Spot's silhouettes and suggestive contours") {
    const auto s = io::load_surface(test::bundled_data("spot/spot_triangulated.obj")).surface;
    for (const Vec3 dir : {Vec3(0.5f, 0.26f, 0.83f), Vec3(-0.9f, 0.3f, -0.3f)}) {
        const render::View rv =
            camera_view(s.bounding_sphere(),
                        s.bounding_sphere().center + 4.0f * s.bounding_sphere().radius * glm::normalize(dir), 800);
        const LineView view{rv.camera.eye, {}};
        const ViewTerms terms = s.view_terms(view.eye);
        // The contour's kr < 0 parts are hidden by the surface right beside them (the ray caster, which skips
        // a point's 1-ring, cannot see that occluder): compare the locally visible contour.
        auto lines = ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms);
        auto sc = ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()}).extract(s, view, terms);
        lines.insert(lines.end(), sc.begin(), sc.end());
        const render::DepthBufferVisibility<gl::EglBackend> depth(b, s, rv);
        const Agreement a = compare(s, view, lines, depth);
        CAPTURE(dir);
        MESSAGE("Spot: " << a.points << " points, agree on " << a.same << " (" << a.fraction() * 100.0
                         << "%); hidden: depth " << a.depth_hidden << ", rays " << a.ray_hidden << "; back-facing "
                         << a.back << ", hidden by depth " << a.back_depth_hidden);
        // Disagreement sits where a line passes within a pixel or two of an occluding outline, which the depth
        // test's neighbourhood and the ray caster's skipped 1-ring and normal offset judge differently: measured
        // 1.1% and 3.5% of points for these two views, so 95% must agree.
        CHECK(a.ray_hidden > 50);
        CHECK(a.fraction() > 0.95);
        // Suggestive contours keep pieces on partly back-facing faces (RTSC's rule). On a closed surface such a
        // point is hidden; the ray caster, starting off the surface along the normal with the point's 1-ring
        // skipped, mostly misses that, the depth test sees it except within its neighbourhood of the outline.
        // Those points are left out of the comparison and only reported.
    }
}
