// Hatching preprocessing on the CPU: generating the default tonal art map (6 tones, 256 finest, 4 levels,
// 1000 to 100 candidates per stroke; Praun 2001, sec. 4), and the stroke field with its coordinates
// (npr/hatch_field.hpp: the globally optimal line field of npr/direction_field.hpp, orientation, the two stripe
// eigenproblems) on Spot (5,856 faces), max-planck (19,996), bunny_pmp (69,666), the armadillo (86,482) and
// its twice Loop-subdivided version (1,383,712 faces, the size issue 19 asks for in 10 s). Curvature is computed before
// the timed loop (it is cached by the surface and timed in bench_curvature). The frame time of the hatching shader is
// in bench_render.

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "bandwidth.hpp"
#include "zahir/io/load.hpp"
#include "zahir/npr/hatch_field.hpp"
#include "zahir/npr/tam.hpp"

namespace {

using namespace zahir;

void tam(benchmark::State& state) {
    npr::TamOptions o;
    o.threads = unsigned(state.range(0));
    std::size_t strokes = 0;
    for (auto _ : state) {
        const auto map = npr::generate_tam(o);
        strokes = map.strokes().size();
        benchmark::DoNotOptimize(map.darkness(5, 3).data());
    }
    state.counters["strokes"] = double(strokes);
}

void field(benchmark::State& state, const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    const auto loaded = io::load_surface(path);
    const auto& s = loaded.surface;
    (void)s.curvature();
    std::size_t own = 0;
    for (auto _ : state) {
        const auto c = npr::hatch_coordinates(s);
        own = c.own_charts;
        benchmark::DoNotOptimize(c.uv.data());
    }
    state.counters["faces"] = double(s.num_faces());
    state.counters["own_charts"] = double(own);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::RegisterBenchmark("tam/default", tam)
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
    const std::filesystem::path shared = ZAHIR_SHARED_DATA_DIR, bundled = ZAHIR_BUNDLED_DATA_DIR;
    benchmark::RegisterBenchmark("field/spot", field, bundled / "spot/spot_triangulated.obj")
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("field/max_planck", field, shared / "static/maxplanck/max-planck.obj")
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("field/bunny_pmp", field, shared / "static/bunny/bunny_pmp.off")
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("field/armadillo", field, shared / "static/armadillo/armadillo_libigl.obj")
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("field/armadillo_loop2", field, shared / "static/armadillo/armadillo_loop2.ply")
        ->Unit(benchmark::kSecond)
        ->Iterations(1);
    return zahir::bench::run_with_floor(argc, argv);
}
