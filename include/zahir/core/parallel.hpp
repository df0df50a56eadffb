#pragma once
// parallel_for: static block partition of an index range over a persistent pool of worker threads, for
// deterministic per-item loops.
//
// Why std::thread and not OpenMP: Zahir is header-only, so OpenMP would put -fopenmp (and libgomp) on every
// consumer's compile and link line through the installed config; std::execution needs TBB with libstdc++.
// The workers are started on first use and kept for the life of the process, so a call costs a wake-up and a
// wait (microseconds), not a thread start per block (tens of microseconds; a contour frame makes several calls).
// A call made while the pool is busy (from a worker, i.e. nested, or from a second user thread) starts its own
// threads for that call instead, as the pool's first version did for every call. Each item's result depends
// only on its own inputs (no shared reductions), so the output is bitwise the same for any thread count.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace zahir {

namespace detail {
inline std::atomic<unsigned>& default_threads_storage() {
    static std::atomic<unsigned> n{0};
    return n;
}

/// The process's worker threads. run(blocks, job) calls job(b) for b in [1, blocks) on workers while the caller
/// runs job(0), and returns when all have finished. Only one run at a time: try_run returns false (and does
/// nothing) when another run holds the pool.
class WorkerPool {
public:
    using Job = void (*)(void* context, std::size_t block);

    static WorkerPool& instance() {
        static WorkerPool pool;
        return pool;
    }

    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    ~WorkerPool() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (auto& t : workers_) t.join();
    }

    bool try_run(std::size_t blocks, Job job, void* context) {
        std::unique_lock busy(busy_, std::try_to_lock);
        if (!busy.owns_lock()) return false;
        const std::size_t helpers = blocks - 1;
        {
            std::lock_guard lock(mutex_);
            while (workers_.size() < helpers) {
                const std::size_t index = workers_.size();
                workers_.emplace_back([this, index] { work(index); });
            }
            job_ = job;
            context_ = context;
            active_ = helpers;
            remaining_ = helpers;
            ++generation_;
        }
        wake_.notify_all();
        job(context, 0);
        std::unique_lock lock(mutex_);
        done_.wait(lock, [this] { return remaining_ == 0; });
        return true;
    }

private:
    WorkerPool() = default;

    void work(std::size_t index) {
        std::size_t seen = 0;
        {
            std::lock_guard lock(mutex_);
            seen = generation_ - 1;  // a worker started for a run takes part in that run
        }
        for (;;) {
            Job job = nullptr;
            void* context = nullptr;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
                if (index >= active_) continue;
                job = job_;
                context = context_;
            }
            job(context, index + 1);  // the job catches its own exceptions
            std::lock_guard lock(mutex_);
            if (--remaining_ == 0) done_.notify_one();
        }
    }

    std::mutex busy_;   // held for a whole run
    std::mutex mutex_;  // guards the fields below
    std::condition_variable wake_, done_;
    std::vector<std::thread> workers_;
    Job job_ = nullptr;
    void* context_ = nullptr;
    std::size_t active_ = 0, remaining_ = 0, generation_ = 0;
    bool stop_ = false;
};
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
    const std::size_t blocks =
        std::min<std::size_t>(threads, std::max<std::size_t>(1, n / std::max<std::size_t>(1, serial_below / 2)));
    if (blocks <= 1 || n < serial_below) {
        if (n > 0) body(std::size_t{0}, n);
        return;
    }
    std::vector<std::exception_ptr> errors(blocks);
    const auto run = [&](std::size_t b) {
        try {
            body(n * b / blocks, n * (b + 1) / blocks);
        } catch (...) {
            errors[b] = std::current_exception();
        }
    };
    using Run = decltype(run);
    const auto job = [](void* context, std::size_t b) { (*static_cast<const Run*>(context))(b); };
    if (!detail::WorkerPool::instance().try_run(blocks, job, const_cast<void*>(static_cast<const void*>(&run)))) {
        std::vector<std::thread> pool;  // the pool is busy (nested or concurrent call): threads for this call
        pool.reserve(blocks - 1);
        for (std::size_t b = 1; b < blocks; ++b) pool.emplace_back(run, b);
        run(0);
        for (auto& t : pool) t.join();
    }
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace zahir
