// Memory bandwidth probe: `bench_bandwidth` prints the triad's bytes/s for one and two threads.
#include "bandwidth.hpp"

int main(int argc, char** argv) { return zahir::bench::run_with_floor(argc, argv); }
