#pragma once
// parallel_for: static block partition of an index range over std::threads, for deterministic per-item loops.
//
// Why std::thread and not OpenMP: Zahir is header-only, so OpenMP would put -fopenmp (and libgomp) on every
// consumer's compile and link line through the installed config; std::execution needs TBB with libstdc++.
// A per-call pool of at most a few threads costs tens of microseconds, which is noise beside loops over 1e5
// items, and loops below `serial_below` items run inline. Each item's result depends only on its own inputs
// (no shared reductions), so the output is bitwise the same for any thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace zahir {

namespace detail {
inline std::atomic<unsigned>& default_threads_storage() {
    static std::atomic<unsigned> n{0};
    return n;
}
}  // namespace detail

/// Threads used when a caller passes 0: set_default_threads(n) if n > 0 was set, else the hardware's count.
inline unsigned default_threads() {
    const unsigned set = detail::default_threads_storage().load(std::memory_order_relaxed);
    if (set > 0) return set;
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Sets the thread count that `threads = 0` means (0 restores the hardware's count).
inline void set_default_threads(unsigned n) { detail::default_threads_storage().store(n, std::memory_order_relaxed); }

/// Calls body(begin, end) on contiguous blocks that cover [0, n), one block per thread (the caller runs the
/// first). `threads = 0` means default_threads(). Runs inline when n < serial_below. The first exception a
/// block throws is rethrown after every block has finished.
template <class Body>
void parallel_for(std::size_t n, unsigned threads, Body&& body, std::size_t serial_below = 2048) {
    if (threads == 0) threads = default_threads();
    const std::size_t blocks = std::min<std::size_t>(threads, std::max<std::size_t>(1, n / std::max<std::size_t>(1, serial_below / 2)));
    if (blocks <= 1 || n < serial_below) {
        if (n > 0) body(std::size_t{0}, n);
        return;
    }
    std::vector<std::exception_ptr> errors(blocks);
    std::vector<std::thread> pool;
    pool.reserve(blocks - 1);
    const auto run = [&](std::size_t b) {
        try {
            body(n * b / blocks, n * (b + 1) / blocks);
        } catch (...) {
            errors[b] = std::current_exception();
        }
    };
    for (std::size_t b = 1; b < blocks; ++b) pool.emplace_back(run, b);
    run(0);
    for (auto& t : pool) t.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace zahir
