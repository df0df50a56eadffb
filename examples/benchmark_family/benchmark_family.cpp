// Benchmarking a line family of your own against Zahir's built-in one, on the real meshes and the 16-view orbit
// the library's own rows use, with the machine's memory floor printed beside them:
//   build/release/bin/benchmark_family --benchmark_repetitions=5            (the shared meshes, if found)
//   build/release/bin/benchmark_family data/spot/spot_triangulated.obj       (your meshes)
// Rows: family/MESH/builtin is Silhouette through FrameExtractor (one sign pass, n.v only where lines are);
// family/MESH/yours is the same silhouette written as a user's ContourFunction, through ContourExtractor over
// full view terms; floor/triad is the memory bandwidth. Bytes per row: what a frame must read at least once
// (position and normal per vertex, three indices per face), so bytes_per_second against the triad's shows how
// far each is from the floor.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "zahir/bench/bandwidth.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/bench/shared_meshes.hpp"
#include "zahir/contour/extractor.hpp"

namespace {

using namespace zahir;

// Your family: here the silhouette, the zero set of n.v, written from the ContourFunction concept alone.
struct MySilhouette {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;
    template <class S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
};

// `points`: the mean over the orbit's views, counted once before timing, so the two rows can be compared (the same
// lines give the same count).
void set_counters(benchmark::State& state, const StaticSurface& s, double points) {
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["points"] = points;
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(24 * s.num_vertices() + 12 * s.num_faces()));
}

void builtin(benchmark::State& state, const StaticSurface* s) {
    const auto views = bench::orbit_views(s->bounding_sphere());
    const FrameExtractor<> extractor({Silhouette{}});
    std::vector<std::vector<Polyline>> lines;
    double points = 0.0;
    for (const LineView& view : views) {
        extractor.extract(*s, view, lines);
        points += static_cast<double>(count_points(lines[0])) / static_cast<double>(views.size());
    }
    std::size_t k = 0;
    for (auto _ : state) {
        extractor.extract(*s, views[k++ % views.size()], lines);
        benchmark::DoNotOptimize(lines.data());
    }
    set_counters(state, *s, points);
}

void yours(benchmark::State& state, const StaticSurface* s) {
    const auto views = bench::orbit_views(s->bounding_sphere());
    const ContourExtractor<MySilhouette> extractor;
    ViewTerms terms;
    double points = 0.0;
    for (const LineView& view : views) {
        compute_view_terms(*s, view, terms);
        points +=
            static_cast<double>(count_points(extractor.extract(*s, view, terms))) / static_cast<double>(views.size());
    }
    std::size_t k = 0;
    for (auto _ : state) {
        const LineView& view = views[k++ % views.size()];
        compute_view_terms(*s, view, terms);
        const auto lines = extractor.extract(*s, view, terms);
        benchmark::DoNotOptimize(lines.data());
    }
    set_counters(state, *s, points);
}

void register_mesh(const std::string& name, const StaticSurface* s) {
    benchmark::RegisterBenchmark(("family/" + name + "/builtin").c_str(), builtin, s)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("family/" + name + "/yours").c_str(), yours, s)->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);  // takes the --benchmark_* flags; what is left are mesh files
    int registered = 0;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path path = argv[i];
        if (!std::filesystem::exists(path)) {
            std::fprintf(stderr, "benchmark_family: %s: no such file\n", argv[i]);
            return 2;
        }
        try {
            register_mesh(path.stem().string(), bench::shared_surface(path.string()));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "benchmark_family: %s\n", e.what());  // the loader's line names the file
            return 2;
        }
        ++registered;
    }
    if (argc == 1)
        for (const bench::SharedMesh& m : bench::shared_meshes)
            if (const StaticSurface* s = bench::shared_surface(m.name)) {
                register_mesh(std::string(m.name), s);
                ++registered;
            }
    if (registered == 0) {
        std::fprintf(stderr,
                     "benchmark_family: the shared meshes were not found (set ZAHIR_SHARED_DATA to the "
                     "folder, or name mesh files)\n");
        return 2;
    }
    bench::register_bandwidth_floor();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
