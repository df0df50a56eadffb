#pragma once
// The memory-floor probe is public (users' benchmarks register it too): zahir/bench/bandwidth.hpp.
#include "zahir/bench/bandwidth.hpp"
