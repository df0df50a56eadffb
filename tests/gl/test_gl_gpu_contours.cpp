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

}  // namespace

// End points within 1e-6 R: both sides place the point at t = fa / (fa - fb) along the same edge from the same
// end, from n.v computed in the same order (gpu/glsl.hpp); a GPU's division and root may be off by an ulp or
// two (GLSL allows 2.5 ulp), which moves t by a few 1e-7 relative (fa and fb have opposite signs, so
// |fa - fb| >= |fa|) and the point by that times the edge's length, plus an ulp of the coordinates (6e-8 of
// their size, which is at most a few R on these meshes): well under 1e-6 R. A point on another edge or from the
// other end is off by a fraction of an edge (1e-3 R or more).
TEST_CASE_FIXTURE(test::GlTest, "gpu frame: signs, crossed faces and segments match the CPU's over the orbit") {
    std::size_t meshes_run = 0, views_run = 0, faces_checked = 0;
    double worst = 0.0;
    for (const auto& path : meshes()) {
        if (!std::filesystem::exists(path)) continue;
        const auto loaded = io::load_surface(path);
        const auto& s = loaded.surface;
        CAPTURE(path.string());
        ++meshes_run;
        const std::vector<FrameFamily> families{Silhouette{}};
        gpu::GpuFrame<gl::EglBackend> frame(b, s.triangles(), s.positions().size(), families);
        frame.set_geometry(s.positions(), s.normals());
        FrameExtractor<> cpu(families);
        zahir::FrameScratch scratch;
        const BoundingSphere sphere = bounding_sphere(s.positions());
        const auto views = bench::orbit_views(sphere);
        for (std::size_t vi = 0; vi < views.size(); vi += view_step) {
            const LineView& view = views[vi];
            CAPTURE(vi);
            ++views_run;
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
        }
    }
    MESSAGE(meshes_run << " meshes, " << views_run << " views, " << faces_checked
                       << " crossed faces; largest end point difference " << worst << " R");
    CHECK(meshes_run >= 1);
    CHECK(worst <= 1e-6);
}
