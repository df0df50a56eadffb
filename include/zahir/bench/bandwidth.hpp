#pragma once
// The memory floor: a STREAM-like triad a[i] = b[i] + s * c[i] over arrays far larger than the caches.
// Every benchmark registers it beside its own figures so that each report carries its floor; a user's benchmark
// does the same with run_with_floor (examples/benchmark_family). Needs Google Benchmark (libbenchmark-dev).

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

namespace zahir::bench {

/// 3 x 64 MiB of doubles per thread: well past any last-level cache on this machine kind.
inline constexpr std::size_t triad_elements = std::size_t{8} << 20;

inline void triad(benchmark::State& state) {
    // Each benchmark thread owns its arrays, so two threads measure two streams in parallel.
    std::vector<double> a(triad_elements, 0.0), b(triad_elements, 1.0), c(triad_elements, 2.0);
    const double s = 3.0;
    for (auto _ : state) {
        double* __restrict pa = a.data();
        const double* __restrict pb = b.data();
        const double* __restrict pc = c.data();
        for (std::size_t i = 0; i < triad_elements; ++i) pa[i] = pb[i] + s * pc[i];
        benchmark::ClobberMemory();
        benchmark::DoNotOptimize(a.data());
    }
    // STREAM counts 3 arrays moved (two reads, one write); write-allocate traffic is not counted.
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(3 * triad_elements * sizeof(double)));
}

/// Registers the triad for one and two threads, labelled as the floor.
inline void register_bandwidth_floor() {
    benchmark::RegisterBenchmark("floor/triad", triad)
        ->Threads(1)
        ->Threads(2)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

/// The end of every benchmark's main(): registers the floor beside what the caller registered, then runs.
inline int run_with_floor(int argc, char** argv) {
    register_bandwidth_floor();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

}  // namespace zahir::bench
