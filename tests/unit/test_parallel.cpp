// parallel_for over the persistent worker pool: every index covered exactly once for any thread count, blocks
// contiguous and in order, exceptions rethrown after all blocks finish, and nested or concurrent calls (which
// find the pool busy and start their own threads) still cover their ranges.

#include <doctest/doctest.h>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <thread>
#include <vector>

#include "zahir/core/parallel.hpp"

using namespace zahir;

namespace {
/// Counts how often each index of [0, n) was visited by parallel_for with `threads`.
std::vector<int> visits(std::size_t n, unsigned threads, std::size_t serial_below = 64) {
    std::vector<std::atomic<int>> hits(n);
    parallel_for(
        n, threads,
        [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
        },
        serial_below);
    std::vector<int> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = hits[i].load();
    return out;
}
}  // namespace

TEST_CASE("parallel_for covers every index exactly once for 1 to 8 threads and many calls") {
    for (unsigned threads = 1; threads <= 8; ++threads)
        for (std::size_t n : {0u, 1u, 63u, 64u, 1000u, 4097u}) {
            const auto hits = visits(n, threads);
            for (std::size_t i = 0; i < n; ++i) REQUIRE(hits[i] == 1);
        }
    // The same pool serves a long run of calls (workers are reused, not restarted).
    for (int call = 0; call < 500; ++call) {
        const auto hits = visits(300, 4);
        for (int h : hits) REQUIRE(h == 1);
    }
}

TEST_CASE("parallel_for hands each thread one contiguous block, the blocks in index order") {
    const std::size_t n = 10000;
    std::vector<std::pair<std::size_t, std::size_t>> blocks(4, {0, 0});
    std::atomic<int> calls{0};
    parallel_for(
        n, 4,
        [&](std::size_t b, std::size_t e) {
            blocks[b * 4 / n] = {b, e};  // block k starts at n k / 4
            calls.fetch_add(1);
        },
        64);
    CHECK(calls.load() == 4);
    std::size_t expect = 0;
    for (const auto& [b, e] : blocks) {
        CHECK(b == expect);
        CHECK(e > b);
        expect = e;
    }
    CHECK(expect == n);
}

TEST_CASE("parallel_for rethrows a block's exception after every block has run, and the pool stays usable") {
    std::atomic<int> finished{0};
    CHECK_THROWS_AS(parallel_for(
                        4000, 4,
                        [&](std::size_t b, std::size_t) {
                            if (b == 1000) throw std::runtime_error("block 1 fails");
                            finished.fetch_add(1);
                        },
                        64),
                    std::runtime_error);
    CHECK(finished.load() == 3);
    const auto hits = visits(4000, 4);
    for (int h : hits) REQUIRE(h == 1);
}

TEST_CASE("nested parallel_for and calls from two user threads at once each cover their range") {
    // Nested: the outer call holds the pool, so the inner calls start their own threads.
    std::vector<std::atomic<int>> hits(64 * 256);
    parallel_for(
        64, 4,
        [&](std::size_t b, std::size_t e) {
            for (std::size_t row = b; row < e; ++row)
                parallel_for(
                    256, 2,
                    [&](std::size_t c0, std::size_t c1) {
                        for (std::size_t c = c0; c < c1; ++c) hits[row * 256 + c].fetch_add(1);
                    },
                    16);
        },
        4);
    for (auto& h : hits) REQUIRE(h.load() == 1);

    // Concurrent: two user threads call at the same time, many times over.
    std::atomic<int> bad{0};
    auto caller = [&] {
        for (int call = 0; call < 200; ++call)
            for (int h : visits(2000, 3))
                if (h != 1) bad.fetch_add(1);
    };
    std::thread a(caller), b(caller);
    a.join();
    b.join();
    CHECK(bad.load() == 0);
}
