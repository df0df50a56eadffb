// Keyframe surfaces: interpolation cost per vertex (linear, Catmull-Rom), and the per-frame cost of set_time
// (positions, then normals blended or recomputed) on a real MD2 model and on a 1M-vertex synthetic mesh.
// The full frame adds what a line drawing of the moving surface needs at each time: curvature and its
// derivatives (recomputed, since set_time drops the caches), n.v, kr and Dw kr for one eye, silhouettes and
// suggestive contours chained into polylines.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "bandwidth.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/surface/keyframe_surface.hpp"

namespace {

using namespace zahir;

/// Four keyframes of n vertices (a wobbling line of points): enough for Catmull-Rom's neighbours.
std::vector<std::vector<Vec3>> keys(std::size_t n) {
    std::vector<std::vector<Vec3>> k(4, std::vector<Vec3>(n));
    for (std::size_t f = 0; f < 4; ++f)
        for (std::size_t v = 0; v < n; ++v) k[f][v] = Vec3(float(v), std::sin(float(v + f)), float(f));
    return k;
}

template <class Policy>
void interpolate(benchmark::State& state) {
    const std::size_t n = static_cast<std::size_t>(state.range(0));
    const auto k = keys(n);
    std::vector<Vec3> out(n);
    const KeySegment seg{k[0].data(), k[1].data(), k[2].data(), k[3].data(), n};
    const Policy policy{};
    float s = 0.25f;
    for (auto _ : state) {
        policy.interpolate(seg, s, out);
        benchmark::DoNotOptimize(out.data());
        s = s > 0.9f ? 0.1f : s + 0.01f;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
}

/// A torus grid of nu x nv vertices, keyframes scaling its tube radius.
KeyframeModel torus_keys(int nu, int nv, int frames) {
    KeyframeModel m;
    auto& soup = m.connectivity;
    const auto id = [&](int i, int j) { return static_cast<Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
    for (int f = 0; f < frames; ++f) {
        Keyframe key{"wobble" + std::to_string(f), {}, {}};
        const double r = 0.3 + 0.05 * f;
        for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) {
                const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
                key.positions.emplace_back((1 + r * std::cos(v)) * std::cos(u), (1 + r * std::cos(v)) * std::sin(u),
                                           r * std::sin(v));
            }
        m.frames.push_back(std::move(key));
    }
    soup.positions = m.frames[0].positions;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const Index t1[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                        t2[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    m.animations = animations_from_frame_names(m.frames, 10.0);
    return m;
}

template <class Surface>
void per_frame(benchmark::State& state, Surface& s) {
    double t = s.time();  // continues the surface's clock: a static surface keeps it from run to run
    for (auto _ : state) {
        t += 0.0371;  // never a key time: every call interpolates
        s.set_time(t);
        benchmark::DoNotOptimize(s.positions().data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(s.num_vertices()));
    state.counters["vertices"] = static_cast<double>(s.num_vertices());
}

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t0) {
    const Clock::time_point t1 = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    t0 = t1;
    return ms;
}

/// One frame of a line drawing of the moving surface, in timed stages: set_time (interpolated positions and
/// normals), curvature (point areas and principal curvatures), derivatives (of curvature), feature size (with
/// the bounding sphere it needs), contours (kr, Dw kr and n.v for one eye, silhouettes and suggestive contours
/// chained). The counters are each stage's mean wall time per frame; their sum is the frame.
///
/// The surface is static (built once per process) and google-benchmark calls this once per run (its iteration
/// estimate, then each repetition), so the time continues from the surface's own clock: a run restarting at
/// t = 0.0371 would hand set_time the time the surface already shows, which (rightly) recomputes nothing, and
/// the frame would reuse the previous run's curvature. The benchmark checks that every timed frame filled the
/// curvature cache once, and fails otherwise. One untimed warm-up frame first builds what does not depend on
/// the time (the vertex-corner table) and the extractor's scratch, so the first iteration is not a cold start.
template <class Surface>
void full_frame(benchmark::State& state, Surface& s) {
    const ContourExtractor<Silhouette> silhouettes;
    double t = s.time();
    std::size_t lines = 0;
    double set_time_ms = 0.0, curvature_ms = 0.0, derivatives_ms = 0.0, feature_ms = 0.0, contours_ms = 0.0;
    const auto frame = [&](bool timed) {
        t += 0.0371;  // never a key time: every call interpolates
        Clock::time_point t0 = Clock::now();
        s.set_time(t);
        benchmark::DoNotOptimize(s.positions().data());
        if (timed) set_time_ms += ms_since(t0);
        benchmark::DoNotOptimize(s.curvature().k1.data());
        if (timed) curvature_ms += ms_since(t0);
        benchmark::DoNotOptimize(s.curvature_derivatives().c.data());
        if (timed) derivatives_ms += ms_since(t0);
        const float feature = s.feature_size();
        benchmark::DoNotOptimize(s.bounding_sphere().radius);
        if (timed) feature_ms += ms_since(t0);
        LineView view;
        view.eye = s.bounding_sphere().center + Vec3(0.0f, 0.3f, 3.0f) * s.bounding_sphere().radius;
        const ViewTerms terms = s.view_terms(view.eye);
        auto sil = silhouettes.extract(s, view, terms);
        auto sug = ContourExtractor<SuggestiveContour>(SuggestiveContour{feature}).extract(s, view, terms);
        lines = sil.size() + sug.size();
        benchmark::DoNotOptimize(sil.data());
        benchmark::DoNotOptimize(sug.data());
        if (timed) contours_ms += ms_since(t0);
    };
    frame(false);
    const auto filled_before = s.cache_counts().curvature;
    for (auto _ : state) frame(true);
    const auto filled = s.cache_counts().curvature - filled_before;
    if (filled != static_cast<std::uint64_t>(state.iterations())) {
        state.SkipWithError(("curvature filled " + std::to_string(filled) + " times in " +
                             std::to_string(state.iterations()) + " frames: a frame reused a cache")
                                .c_str());
        return;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(s.num_vertices()));
    state.counters["vertices"] = static_cast<double>(s.num_vertices());
    state.counters["polylines"] = static_cast<double>(lines);
    const auto per_frame_ms = [](double total) {
        return benchmark::Counter(total, benchmark::Counter::kAvgIterations);
    };
    state.counters["set_time_ms"] = per_frame_ms(set_time_ms);
    state.counters["curvature_ms"] = per_frame_ms(curvature_ms);
    state.counters["derivatives_ms"] = per_frame_ms(derivatives_ms);
    state.counters["feature_size_ms"] = per_frame_ms(feature_ms);
    state.counters["contours_ms"] = per_frame_ms(contours_ms);
}

/// The two halves of set_time on their own, on the surface's keys at a time between keys: positions by the
/// interpolation policy, then normals by the normals policy (blend and renormalise, or recompute from faces).
template <class Interp, class Normals, bool normals>
void set_time_stage(benchmark::State& state, const KeyframeSurface<Interp>& s) {
    const std::size_t n = s.num_vertices();
    std::vector<Vec3> positions(s.positions().begin(), s.positions().end()), out(n);
    const auto q = s.sample(s.time() + 0.0371);
    const auto keys = [&](auto member) {
        const auto data = [&](Index f) { return (s.keyframes()[f].*member).data(); };
        return KeySegment{q.before ? data(*q.before) : nullptr, data(q.from), data(q.to),
                          q.after ? data(*q.after) : nullptr, n};
    };
    const KeySegment pk = keys(&Keyframe::positions), nk = keys(&Keyframe::normals);
    s.interpolation().interpolate(pk, q.s, positions);
    const Normals policy{};
    for (auto _ : state) {
        if constexpr (normals) policy.update(s.interpolation(), nk, q.s, positions, s.triangles(), out);
        else s.interpolation().interpolate(pk, q.s, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
}

/// The 1M-vertex torus (2M faces), built once per surface type and shared by the benchmarks that use that type.
template <class Surface>
Surface& large_surface() {
    static Surface s(torus_keys(1000, 1000, 4));
    return s;
}

template <class Surface>
void large_full_frame(benchmark::State& state) {
    full_frame(state, large_surface<Surface>());
}

template <class Interp>
void large_interpolate(benchmark::State& state) {
    set_time_stage<Interp, InterpolatedNormals, false>(state, large_surface<KeyframeSurface<Interp>>());
}

template <class Normals>
void large_normals(benchmark::State& state) {
    set_time_stage<LinearInterpolation, Normals, true>(state, large_surface<KeyframeSurface<>>());
}

/// Sydney's `run`, set_time alone or the full frame (`full`); skipped when ../shared/data is absent.
template <class Surface, bool full = false>
void md2_frame(benchmark::State& state) {
    const std::filesystem::path path = std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / "md2/sydney/sydney.md2";
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    Surface s(io::load_md2(path).model);
    s.select_animation("run");
    if constexpr (full) full_frame(state, s);
    else per_frame(state, s);
}

/// Sydney's `run` split like the large frame: positions alone (`normals` false) or the normals policy alone.
template <class Interp, class Normals, bool normals>
void md2_stage(benchmark::State& state) {
    const std::filesystem::path path = std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / "md2/sydney/sydney.md2";
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    KeyframeSurface<Interp> s(io::load_md2(path).model);
    s.select_animation("run");
    set_time_stage<Interp, Normals, normals>(state, s);
}

template <class Surface>
void large_frame(benchmark::State& state) {
    per_frame(state, large_surface<Surface>());
}

}  // namespace

BENCHMARK(interpolate<LinearInterpolation>)->Arg(1 << 10)->Arg(1 << 20);
BENCHMARK(interpolate<CatmullRomInterpolation>)->Arg(1 << 10)->Arg(1 << 20);
BENCHMARK(md2_frame<KeyframeSurface<LinearInterpolation, InterpolatedNormals>>);
BENCHMARK(md2_frame<KeyframeSurface<CatmullRomInterpolation, InterpolatedNormals>>);
BENCHMARK(md2_frame<KeyframeSurface<LinearInterpolation, RecomputedNormals>>);
BENCHMARK(large_frame<KeyframeSurface<LinearInterpolation, InterpolatedNormals>>)->Unit(benchmark::kMillisecond);
BENCHMARK(large_frame<KeyframeSurface<CatmullRomInterpolation, InterpolatedNormals>>)->Unit(benchmark::kMillisecond);
BENCHMARK(large_frame<KeyframeSurface<LinearInterpolation, RecomputedNormals>>)->Unit(benchmark::kMillisecond);
BENCHMARK(md2_frame<KeyframeSurface<LinearInterpolation, InterpolatedNormals>, true>)->Unit(benchmark::kMillisecond);
BENCHMARK(md2_stage<LinearInterpolation, InterpolatedNormals, false>);
BENCHMARK(md2_stage<LinearInterpolation, InterpolatedNormals, true>);
BENCHMARK(md2_stage<LinearInterpolation, RecomputedNormals, true>);
// A frame is about half a second: a minimum of 2 s per run averages several frames in each repetition.
BENCHMARK(large_full_frame<KeyframeSurface<LinearInterpolation, InterpolatedNormals>>)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(large_interpolate<LinearInterpolation>)->Unit(benchmark::kMillisecond);
BENCHMARK(large_interpolate<CatmullRomInterpolation>)->Unit(benchmark::kMillisecond);
BENCHMARK(large_normals<InterpolatedNormals>)->Unit(benchmark::kMillisecond);
BENCHMARK(large_normals<RecomputedNormals>)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) { return zahir::bench::run_with_floor(argc, argv); }
