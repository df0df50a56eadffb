// Benchmarking a line family of your own against Zahir's built-in one, on the real meshes and the 16-view orbit
// the library's own rows use, with the machine's memory floor printed beside them:
//   build/release/bin/benchmark_family --benchmark_repetitions=5            (the shared meshes, if found)
//   build/release/bin/benchmark_family data/spot/spot_triangulated.obj       (your meshes)
// Rows, each on 1 and 2 threads (the last number of the name):
// - family/MESH/builtin: Silhouette through FrameExtractor<> (one sign pass, n.v only where lines are);
// - family/MESH/yours: the same silhouette written as a user's FrameFunction (MySilhouette below), through the same
//   frame path by the same door (its sign from the sign pass's n.v bit, as the built-in's);
// - family/MESH/yours_own_sign: the same with SignSource::value (its sign from value_at at every vertex: what a
//   family whose value is not n.v's or kr's sign uses);
// - family/MESH/yours_view_terms: MySilhouette as a ContourFunction, through ContourExtractor over full view terms;
// - floor/triad: the memory bandwidth.
// Bytes per row: what a frame must read at least once (position and normal per vertex, three indices per face),
// so bytes_per_second against the triad's shows how far each is from the floor. To compare rows, run them
// interleaved: --benchmark_repetitions=9 --benchmark_enable_random_interleaving=true, and read the medians.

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

// Your family: here the silhouette, the zero set of n.v, written from the library's concepts alone: FrameFunction
// (value_at, sign_source: the frame path) and ContourFunction (values: per-vertex values over full view terms).
struct MySilhouette {
    static constexpr LineFamily family{"my_silhouette", 0x000000};
    static constexpr bool cull_back_faces = false;
    static constexpr SignSource sign_source = SignSource::ndotv;  // its value has n.v's sign: the sign pass's bit
    float value_at(const VertexViewTerms& t) const { return t.ndotv; }
    template <class S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
};
// The same, its sign bits made from value_at at every vertex.
struct MySilhouetteOwnSign : MySilhouette {
    static constexpr SignSource sign_source = SignSource::value;
};

// `points`: the mean over the orbit's views, counted once before timing, so the two rows can be compared (the same
// lines give the same count).
void set_counters(benchmark::State& state, const StaticSurface& s, double points) {
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["points"] = points;
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(24 * s.num_vertices() + 12 * s.num_faces()));
}

/// A family through FrameExtractor on state.range(0) threads (Families{}: the family, or a variant's first one).
template <class Families>
void frame_row(benchmark::State& state, const StaticSurface* s) {
    const auto views = bench::orbit_views(s->bounding_sphere());
    FrameExtractor<LinearCrossing, Families> extractor({Families{}});
    extractor.threads(static_cast<unsigned>(state.range(0)));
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

/// MySilhouette through ContourExtractor over full view terms on state.range(0) threads.
void view_terms_row(benchmark::State& state, const StaticSurface* s) {
    set_default_threads(static_cast<unsigned>(state.range(0)));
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
    set_default_threads(0);
}

void register_mesh(const std::string& name, const StaticSurface* s) {
    const auto row = [&](const char* what, void (*fn)(benchmark::State&, const StaticSurface*)) {
        benchmark::RegisterBenchmark(("family/" + name + "/" + what).c_str(), fn, s)
            ->Arg(1)
            ->Arg(2)
            ->Unit(benchmark::kMillisecond);
    };
    row("builtin", frame_row<FrameFamily>);  // the default family set, holding Silhouette
    row("yours", frame_row<MySilhouette>);
    row("yours_own_sign", frame_row<MySilhouetteOwnSign>);
    row("yours_view_terms", view_terms_row);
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
