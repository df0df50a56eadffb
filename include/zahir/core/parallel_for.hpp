#pragma once
// parallel_for: splits [0, n) into contiguous chunks, one per thread, and runs them on std::threads.

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace zahir {

/// Calls `f(begin, end)` on `threads` contiguous chunks of [0, n) (0 threads: one per hardware thread), in
/// parallel; chunks are never smaller than `min_chunk`, so small inputs run on the calling thread alone and
/// pay no thread start-up. Each index is visited exactly once, so results do not depend on the thread count.
template <class F>
void parallel_for(std::size_t n, unsigned threads, std::size_t min_chunk, F&& f) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t by_size = std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_chunk));
    const std::size_t parts = std::min<std::size_t>(threads, by_size);
    if (parts <= 1) {
        f(std::size_t{0}, n);
        return;
    }
    std::vector<std::jthread> pool;
    pool.reserve(parts - 1);
    const std::size_t chunk = (n + parts - 1) / parts;
    for (std::size_t p = 1; p < parts; ++p) {
        const std::size_t b = std::min(n, p * chunk), e = std::min(n, b + chunk);
        pool.emplace_back([&f, b, e] { f(b, e); });
    }
    f(std::size_t{0}, std::min(n, chunk));
}  // the jthreads join here

}  // namespace zahir
