// Stroke building on the CPU per frame (project, style, resample, visibility runs, ribbons) for Spot's
// silhouettes and suggestive contours at 800x800, for each curve policy; the lines are extracted once. The
// floor printed beside it is the triad bandwidth (the stroke builder is compute-bound: it reads the lines once).

#include <vector>

#include "bandwidth.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/io/load.hpp"
#include "zahir/render/strokes.hpp"

namespace {

using namespace zahir;
using namespace zahir::render;

struct Scene {
    io::LoadedSurface loaded = io::load_surface(std::string(ZAHIR_BUNDLED_DATA_DIR) + "/spot/spot_triangulated.obj");
    View view;
    std::vector<Polyline> lines;
    Scene() {
        const auto& s = loaded.surface;
        view.width = view.height = 800;
        view.camera = frame_sphere(s.bounding_sphere(), 1.0f, -150.0f, 15.0f);
        LineView lv;
        lv.eye = view.camera.eye;
        const auto terms = s.view_terms(lv.eye);
        lines = ContourExtractor<Silhouette>().extract(s, lv, terms);
        auto sug = ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()}).extract(s, lv, terms);
        lines.insert(lines.end(), sug.begin(), sug.end());
        RayCastVisibility(s).apply(s, lv, lines);
    }
};

const Scene& scene() {
    static const Scene s;
    return s;
}

template <class Curve>
void build(benchmark::State& state) {
    const Scene& sc = scene();
    StrokeBuilder<Curve> b;
    b.style.fade = true;
    b.style.feature_size = sc.loaded.surface.feature_size();
    std::size_t samples = 0;
    const std::size_t points = count_points(sc.lines);
    for (auto _ : state) {
        const StrokeSet set = b.build(sc.lines, sc.view);
        samples = 0;
        for (const auto& p : set.pieces) samples += p.samples.size();
        benchmark::DoNotOptimize(set.pieces.data());
    }
    state.counters["points"] = double(points);
    state.counters["samples"] = double(samples);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::RegisterBenchmark("strokes/build_polyline", build<PolylineCurve>)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("strokes/build_catmull_rom", build<CatmullRomCurve>)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("strokes/build_bspline", build<BSplineCurve>)->Unit(benchmark::kMicrosecond);
    return zahir::bench::run_with_floor(argc, argv);
}
