// The GPU frame path (gpu/frame.hpp) against the CPU's (contour/frame_extractor.hpp) over the 16-view orbit of
// bench/orbit.hpp: the sign bytes bitwise equal, the crossed faces and their edge masks identical, the segment
// end points within 1e-6 of the bounding radius, and the polylines chained from the GPU's faces the CPU's.
// Meshes: the static meshes of ../shared/data and the bundled Spot; in Debug and under ASan five of at most
// 7000 faces, over 3 of the 16 views (CI's budget), every mesh and all 16 views in optimised builds.

#include <algorithm>
#include <filesystem>
#include <map>
#include <vector>

#include <doctest/doctest.h>

#include "gl_support.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/gpu/frame.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool every_mesh = true;
constexpr int view_step = 1;  // all 16 views
#else
constexpr bool every_mesh = false;
constexpr int view_step = 6;  // views 0, 6 and 12
#endif

/// The bundled Spot and the shared static meshes: in Debug and under ASan those of a few thousand faces only
/// (chosen by name: loading the others costs more than the checks).
std::vector<std::filesystem::path> meshes() {
    std::vector<std::filesystem::path> out{std::filesystem::path(ZAHIR_BUNDLED_DATA_DIR) /
                                           "spot/spot_triangulated.obj"};
    const std::filesystem::path shared(ZAHIR_SHARED_DATA_DIR);
    if (!std::filesystem::is_directory(shared)) return out;
    for (const char* f : {"static/bunny/bunny_libigl.off", "static/sphere/hemisphere_pmp.off",
                          "static/sphere/sphere_low_pmp.off", "static/teapot/teapot.obj"})
        out.push_back(shared / f);
    if (every_mesh)
        for (const char* f :
             {"static/bunny/bunny_pmp.off", "static/bunny/bun_zipper.ply", "static/armadillo/armadillo_libigl.obj",
              "static/fandisk/fandisk_pmp.off", "static/maxplanck/max-planck.obj", "static/sphere/sphere_pmp.off",
              "static/camelhead/camelhead_libigl.off", "static/bob/bob_tri.obj", "static/spot/spot_quadrangulated.obj",
              "static/armadillo/armadillo_loop2.ply"})
            out.push_back(shared / f);
    return out;
}

std::uint64_t edge_key(Index a, Index b) { return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b); }

/// Calls f(surface) for each mesh of meshes() there is (with its path captured); returns how many.
template <class F>
std::size_t for_each_mesh(F&& f) {
    std::size_t n = 0;
    for (const auto& path : meshes()) {
        if (!std::filesystem::exists(path)) continue;
        const auto loaded = io::load_surface(path);
        CAPTURE(path.string());
        ++n;
        f(loaded.surface);
    }
    return n;
}

/// Calls f(view) for every view_step-th view of the orbit around `sphere` (with its number captured); returns how
/// many.
template <class F>
std::size_t for_each_view(const BoundingSphere& sphere, F&& f) {
    const auto views = bench::orbit_views(sphere);
    std::size_t n = 0;
    for (std::size_t vi = 0; vi < views.size(); vi += view_step, ++n) {
        CAPTURE(vi);
        f(views[vi]);
    }
    return n;
}

}  // namespace

// End points within 1e-6 R (the issue's bound): both sides place the point at t = fa / (fa - fb) along the same
// edge from the same end, from n.v computed as the CPU computes it (gpu/view_terms_glsl.hpp makes the GPU's floats
// the CPU's, so on llvmpipe the test finds 0). A point on another edge or from the other end is off by a fraction
// of an edge (1e-3 R or more).
TEST_CASE_FIXTURE(test::GlTest, "gpu frame: signs, crossed faces and segments match the CPU's over the orbit") {
    std::size_t views_run = 0, faces_checked = 0;
    double worst = 0.0;
    const std::size_t meshes_run = for_each_mesh([&](const StaticSurface& s) {
        const std::vector<FrameFamily> families{Silhouette{}};
        gpu::GpuFrame<gl::EglBackend> frame(b, s.triangles(), s.positions().size(), families);
        frame.set_geometry(s.positions(), s.normals());
        FrameExtractor<> cpu(families);
        zahir::FrameScratch scratch;
        const BoundingSphere sphere = bounding_sphere(s.positions());
        views_run += for_each_view(sphere, [&](const LineView& view) {
            frame.run(view);
            // 1. Signs: the CPU frame path's own first step.
            const SignPassInput in = zahir::detail::frame_sign_input(s, view, families, false);
            const auto sel = zahir::detail::frame_selects(families);
            zahir::detail::frame_signs_and_faces(s, in, sel, scratch, 0);
            const auto gpu_signs = frame.read_signs();
            REQUIRE(gpu_signs.size() == s.positions().size());
            const bool signs_equal = std::equal(gpu_signs.begin(), gpu_signs.end(), scratch.signs.begin());
            REQUIRE_MESSAGE(signs_equal, "sign bytes differ");
            // 2. Crossed faces and masks: identical (the GPU's list sorted).
            const auto crossed = frame.read_crossed(0, s.triangles());
            REQUIRE(crossed.faces == scratch.crossed[0].faces);
            REQUIRE(crossed.masks == scratch.crossed[0].masks);
            faces_checked += crossed.size();
            // 3. Segment end points against the CPU's line points on the same edges.
            const auto lines = cpu.extract(s, view)[0];
            std::map<std::uint64_t, Vec3> cpu_points;
            for (const Polyline& l : lines)
                for (const LinePoint& p : l.points) cpu_points[edge_key(p.edge[0], p.edge[1])] = p.position;
            const auto seg = frame.read_segments(0);
            std::map<std::uint64_t, int> seen;
            for (std::size_t i = 0; i < seg.faces.size(); ++i) {
                const std::pair<std::uint64_t, Vec3> ends[2] = {
                    {edge_key(seg.edges[i].a0, seg.edges[i].b0), seg.points[i].p0},
                    {edge_key(seg.edges[i].a1, seg.edges[i].b1), seg.points[i].p1}};
                for (const auto& [key, p] : ends) {
                    const auto it = cpu_points.find(key);
                    REQUIRE_MESSAGE(it != cpu_points.end(), "a GPU end point on an edge the CPU's lines do not cross");
                    worst = std::max(worst, static_cast<double>(glm::distance(p, it->second) / sphere.radius));
                    ++seen[key];
                }
            }
            CHECK(seen.size() == cpu_points.size());
            // 4. The polylines chained on the CPU from the GPU's crossed faces: the CPU's, point for point.
            std::vector<std::vector<Polyline>> from_gpu;
            frame.extract(s, view, from_gpu);
            REQUIRE(from_gpu[0].size() == lines.size());
            for (std::size_t l = 0; l < lines.size(); ++l) {
                REQUIRE(from_gpu[0][l].points.size() == lines[l].points.size());
                for (std::size_t q = 0; q < lines[l].points.size(); ++q)
                    REQUIRE(from_gpu[0][l].points[q].position == lines[l].points[q].position);
            }
        });
    });
    MESSAGE(meshes_run << " meshes, " << views_run << " views, " << faces_checked
                       << " crossed faces; largest end point difference " << worst << " R");
    CHECK(meshes_run >= 1);
    CHECK(worst <= 1e-6);
}

namespace {

/// A segment of a line: two consecutive points (and the closing pair of a closed line).
struct LineSegment {
    const LinePoint* p;
    const LinePoint* q;
};
std::vector<LineSegment> line_segments(const std::vector<Polyline>& lines) {
    std::vector<LineSegment> out;
    for (const Polyline& l : lines) {
        for (std::size_t i = 0; i + 1 < l.points.size(); ++i) out.push_back({&l.points[i], &l.points[i + 1]});
        if (l.closed && l.points.size() > 2) out.push_back({&l.points.back(), &l.points.front()});
    }
    return out;
}

/// The largest distance (in `radius`) between each CPU line segment and the GPU segment of the same face, found
/// by the crossed edges of its ends (a trimmed end keeps its kept end's edge on the CPU, its crossing's edge on the
/// GPU: both among the GPU segment's two edges); -1 when a segment has no GPU match or the counts differ.
double segment_distance(const std::vector<Polyline>& lines, const gpu::GpuFrame<gl::EglBackend>::Segments& seg,
                        float radius) {
    const std::vector<LineSegment> cpu = line_segments(lines);
    if (cpu.size() != seg.faces.size()) return -1.0;
    std::multimap<std::uint64_t, std::size_t> by_edge;
    for (std::size_t i = 0; i < seg.faces.size(); ++i) {
        by_edge.emplace(edge_key(seg.edges[i].a0, seg.edges[i].b0), i);
        by_edge.emplace(edge_key(seg.edges[i].a1, seg.edges[i].b1), i);
    }
    std::vector<char> used(seg.faces.size(), 0);
    double worst = 0.0;
    for (const LineSegment& c : cpu) {
        const std::uint64_t kp = edge_key(c.p->edge[0], c.p->edge[1]), kq = edge_key(c.q->edge[0], c.q->edge[1]);
        double best = 1e30;
        std::size_t best_i = seg.faces.size();
        for (auto [it, end] = by_edge.equal_range(kp); it != end; ++it) {
            const std::size_t i = it->second;
            const std::uint64_t e0 = edge_key(seg.edges[i].a0, seg.edges[i].b0),
                                e1 = edge_key(seg.edges[i].a1, seg.edges[i].b1);
            if (used[i] || (kq != e0 && kq != e1)) continue;
            const Vec3 g0 = seg.points[i].p0, g1 = seg.points[i].p1;
            const double d = std::min(std::max(glm::distance(c.p->position, g0), glm::distance(c.q->position, g1)),
                                      std::max(glm::distance(c.p->position, g1), glm::distance(c.q->position, g0)));
            if (d < best) best = d, best_i = i;
        }
        if (best_i == seg.faces.size()) return -1.0;
        used[best_i] = 1;
        worst = std::max(worst, best / static_cast<double>(radius));
    }
    return worst;
}

}  // namespace

// The curvature families of the frame path together (n.v then from the curvature view terms, as on the CPU), with
// the CPU's curvature uploaded: the sign bytes (n.v and kr bits) bitwise equal, each family's crossed faces
// identical, every segment the test keeps (trimmed where it cuts) matched to the CPU lines' segment of the same
// face within 1e-6 R (the GPU's values, tests, crossings and cuts are the CPU's floats bit for bit, gpu/segments.hpp,
// so the distances are 0 where the rule holds; 1e-6 R is the issue's bound), and the lines chained from the GPU's
// faces the CPU's. A segment kept on one side only, or trimmed at another place, is off by a fraction of an edge.
TEST_CASE_FIXTURE(test::GlTest, "gpu frame: kr signs and suggestive segments match the CPU's over the orbit") {
    std::size_t views_run = 0, segments_checked = 0;
    double worst = 0.0;
    const std::size_t meshes_run = for_each_mesh([&](const StaticSurface& s) {
        const float fs = s.feature_size();
        const std::vector<FrameFamily> families{Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs},
                                                SuggestiveHighlight{fs}, SuggestiveContour{fs, 0.01f, TestRule::rtsc}};
        gpu::GpuFrame<gl::EglBackend> frame(b, s.triangles(), s.positions().size(), families);
        REQUIRE(frame.needs_curvature());
        frame.set_geometry(s.positions(), s.normals());
        frame.set_curvature(s.curvature(), s.curvature_derivatives());
        FrameExtractor<> cpu(families);
        zahir::FrameScratch scratch;
        const BoundingSphere sphere = bounding_sphere(s.positions());
        views_run += for_each_view(sphere, [&](const LineView& view) {
            frame.run(view);
            const SignPassInput in = zahir::detail::frame_sign_input(s, view, families, false);
            REQUIRE(in.curvature != nullptr);
            zahir::detail::frame_signs_and_faces(s, in, zahir::detail::frame_selects(families), scratch, 0);
            const auto gpu_signs = frame.read_signs();
            REQUIRE(std::equal(gpu_signs.begin(), gpu_signs.end(), scratch.signs.begin()));
            const auto lines = cpu.extract(s, view);
            std::vector<std::vector<Polyline>> from_gpu;
            frame.extract(s, view, from_gpu);
            for (std::size_t k = 0; k < families.size(); ++k) {
                CAPTURE(k);
                const auto crossed = frame.read_crossed(k, s.triangles());
                REQUIRE(crossed.faces == scratch.crossed[k].faces);
                REQUIRE(crossed.masks == scratch.crossed[k].masks);
                const auto seg = frame.read_segments(k);
                const double d = segment_distance(lines[k], seg, sphere.radius);
                REQUIRE_MESSAGE(d >= 0.0, "the GPU's kept segments are not the CPU lines' segments");
                worst = std::max(worst, d);
                segments_checked += seg.faces.size();
                REQUIRE(from_gpu[k].size() == lines[k].size());
                for (std::size_t l = 0; l < lines[k].size(); ++l) {
                    REQUIRE(from_gpu[k][l].points.size() == lines[k][l].points.size());
                    for (std::size_t q = 0; q < lines[k][l].points.size(); ++q)
                        REQUIRE(from_gpu[k][l].points[q].position == lines[k][l].points[q].position);
                }
            }
        });
    });
    MESSAGE(meshes_run << " meshes, " << views_run << " views, " << segments_checked
                       << " kept segments; largest end point difference " << worst << " R");
    CHECK(meshes_run >= 1);
    CHECK(segments_checked > 0);
    CHECK(worst <= 1e-6);
}
