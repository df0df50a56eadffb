// GpuFrameExtractor (gpu/frame_extractor.hpp) in place of FrameExtractor: the same families and options, the same
// polylines point for point (every field), on the bundled Spot and a torus, for the curvature families together,
// n.v alone, and n.v from the curvature terms (with_curvature_terms). Then a second mesh of the same size through the
// same extractor (a new frame for other triangles), and the frame's buffers after it.

#include <filesystem>
#include <vector>

#include <doctest/doctest.h>

#include "../unit/support.hpp"
#include "gl_support.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/gpu/frame_extractor.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

/// How many points of `got` differ from `want` in any field (and lines of another family, closure or length).
std::size_t line_differences(const std::vector<std::vector<Polyline>>& got,
                             const std::vector<std::vector<Polyline>>& want) {
    if (got.size() != want.size()) return 1;
    std::size_t bad = 0;
    for (std::size_t k = 0; k < want.size(); ++k) {
        if (got[k].size() != want[k].size()) return bad + 1;
        for (std::size_t l = 0; l < want[k].size(); ++l) {
            const Polyline &g = got[k][l], &w = want[k][l];
            if (g.family != w.family || g.closed != w.closed || g.points.size() != w.points.size()) {
                ++bad;
                continue;
            }
            for (std::size_t i = 0; i < w.points.size(); ++i) {
                const LinePoint &a = g.points[i], &b = w.points[i];
                bad +=
                    !(a.position == b.position && a.normal == b.normal && a.face == b.face && a.edge == b.edge &&
                      a.t == b.t && a.value == b.value && a.test == b.test && a.ndotv == b.ndotv && a.depth == b.depth);
            }
        }
    }
    return bad;
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "GpuFrameExtractor: FrameExtractor's lines, field for field, from the GPU's frame") {
    std::vector<StaticSurface> surfaces;
    surfaces.push_back(
        io::load_surface(std::filesystem::path(ZAHIR_BUNDLED_DATA_DIR) / "spot/spot_triangulated.obj").surface);
    surfaces.emplace_back(test::torus(40, 30));
    std::size_t lines_compared = 0;
    for (const StaticSurface& s : surfaces) {
        const float fs = s.feature_size();
        const std::vector<std::vector<FrameFamily>> sets{
            {Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs}, SuggestiveHighlight{fs}}, {Silhouette{}}};
        const auto views = bench::orbit_views(bounding_sphere(s.positions()));
        for (const auto& families : sets) {
            for (const bool curvature_terms : {false, true}) {
                FrameExtractor<> cpu(families);
                cpu.with_curvature_terms(curvature_terms);
                gpu::GpuFrameExtractor<gl::EglBackend> gpu_x(b, families);
                gpu_x.with_curvature_terms(curvature_terms);
                for (std::size_t vi = 0; vi < views.size(); vi += 5) {
                    CAPTURE(vi);
                    const auto want = cpu.extract(s, views[vi]);
                    const auto got = gpu_x.extract(s, views[vi]);
                    CHECK(line_differences(got, want) == 0);
                    CHECK(gpu_x.crossed_faces() == cpu.crossed_faces());
                    for (const auto& l : want) lines_compared += l.size();
                }
            }
        }
    }
    MESSAGE(lines_compared << " polylines compared");
    CHECK(lines_compared > 0);
}

TEST_CASE_FIXTURE(
    test::GlTest,
    "GpuFrameExtractor: another mesh of the same size gets its own lines, and frame() before any extract is refused") {
    gpu::GpuFrameExtractor<gl::EglBackend> x(b, {Silhouette{}});
    CHECK_THROWS_WITH_AS(x.frame(), "zahir: GpuFrameExtractor::frame() before the first extract()", std::logic_error);
    const StaticSurface near_sphere(mesh::icosphere(3, 1.0f)), far_sphere(mesh::icosphere(3, 2.0f));
    LineView view;
    view.eye = Vec3(0.0f, 0.0f, 5.0f);
    const auto a = x.extract(near_sphere, view), c = x.extract(far_sphere, view);
    CHECK(line_differences(a, FrameExtractor<>({Silhouette{}}).extract(near_sphere, view)) == 0);
    CHECK(line_differences(c, FrameExtractor<>({Silhouette{}}).extract(far_sphere, view)) == 0);
    CHECK(line_differences(a, c) != 0);  // the second is not the first's lines again
    CHECK(x.frame().segment_count(0) == x.crossed_faces()[0]);
}
