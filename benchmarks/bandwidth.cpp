// Memory bandwidth probe: `bench_bandwidth` prints the triad's bytes/s for one and two threads.
#include "bandwidth.hpp"

int main(int argc, char** argv) {
    zahir::bench::register_bandwidth_floor();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
}
