// The backend's compute operations on a real context (gl/compute.hpp): storage buffers written and read back,
// a compute dispatch with a barrier, an indirect dispatch whose group count a shader wrote, timer queries, and
// the errors a bad shader or an out-of-range access gives.

#include <cstdint>
#include <numeric>
#include <vector>

#include <doctest/doctest.h>

#include "gl_support.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/timer.hpp"

using namespace zahir;

namespace {

/// out[i] = 3 in[i] + 1 for i < n: one pass that reads one buffer and writes another.
constexpr const char* affine = R"(#version 450 core
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { uint in_[]; };
layout(std430, binding = 1) writeonly buffer Out { uint out_[]; };
uniform int n;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < uint(n)) out_[i] = 3u * in_[i] + 1u;
}
)";

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "gl compute: a storage buffer reads back what was written, at an offset too") {
    REQUIRE(b.capabilities().compute_shaders);
    std::vector<std::uint32_t> data(1000);
    std::iota(data.begin(), data.end(), 7u);
    auto buf = gpu::make_storage(b, std::span<const std::uint32_t>(data));
    CHECK(b.buffer_bytes(buf.get()) == 4000);
    CHECK(gpu::read<std::uint32_t>(b, buf.get(), 1000) == data);
    const std::uint32_t patch[2] = {1u, 2u};
    gpu::write(b, buf.get(), std::span<const std::uint32_t>(patch), 500);
    const auto back = gpu::read<std::uint32_t>(b, buf.get(), 3, 499);
    CHECK(back == std::vector<std::uint32_t>{506u, 1u, 2u});
    // A new buffer is zero-filled.
    auto zero = gpu::make_storage(b, 64);
    CHECK(gpu::read<std::uint32_t>(b, zero.get(), 16) == std::vector<std::uint32_t>(16, 0u));
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: reads and writes outside a buffer are refused with its size") {
    auto buf = gpu::make_storage(b, 16);
    std::vector<std::uint32_t> five(5, 1u);
    CHECK_THROWS_WITH_AS(gpu::write(b, buf.get(), std::span<const std::uint32_t>(five)),
                         "write_buffer: bytes [0, 20) outside a buffer of 16", gl::GlError);
    CHECK_THROWS_AS(gpu::read<std::uint32_t>(b, buf.get(), 2, 3), gl::GlError);
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: a dispatch computes every element, the last partial group too") {
    const std::size_t n = 1000;  // not a multiple of 64
    std::vector<std::uint32_t> in(n);
    std::iota(in.begin(), in.end(), 0u);
    auto src = gpu::make_storage(b, std::span<const std::uint32_t>(in));
    auto dst = gpu::make_storage(b, n * 4 + 4);  // one word more, which the pass must leave alone
    auto program = gpu::make_compute_program(b, "affine", affine);
    b.set_uniform(program.get(), "n", static_cast<int>(n));
    b.bind_storage_buffer(0, src.get());
    b.bind_storage_buffer(1, dst.get());
    b.dispatch(program.get(), gpu::groups(n, 64), 1, 1);
    b.memory_barrier(gl::Barrier::buffer_update);
    const auto out = gpu::read<std::uint32_t>(b, dst.get(), n + 1);
    for (std::size_t i = 0; i < n; ++i) REQUIRE(out[i] == 3 * i + 1);
    CHECK(out[n] == 0u);
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: an indirect dispatch runs the group count a shader wrote") {
    // A first pass writes (2, 1, 1) as the arguments; the second pass, dispatched from them, covers 128 elements
    // of 200: the rest stay zero.
    constexpr const char* args = R"(#version 450 core
layout(local_size_x = 1) in;
layout(std430, binding = 2) writeonly buffer Args { uvec3 groups_; };
void main() { groups_ = uvec3(2u, 1u, 1u); }
)";
    std::vector<std::uint32_t> in(200, 5u);
    auto src = gpu::make_storage(b, std::span<const std::uint32_t>(in));
    auto dst = gpu::make_storage(b, 200 * 4);
    auto arg = gpu::make_storage(b, 16);
    auto first = gpu::make_compute_program(b, "args", args);
    auto second = gpu::make_compute_program(b, "affine", affine);
    b.set_uniform(second.get(), "n", 200);
    b.bind_storage_buffer(0, src.get());
    b.bind_storage_buffer(1, dst.get());
    b.bind_storage_buffer(2, arg.get());
    b.dispatch(first.get(), 1, 1, 1);
    b.memory_barrier(gl::Barrier::command);
    b.dispatch_indirect(second.get(), arg.get(), 0);
    b.memory_barrier(gl::Barrier::buffer_update);
    const auto out = gpu::read<std::uint32_t>(b, dst.get(), 200);
    CHECK(std::count(out.begin(), out.end(), 16u) == 128);
    CHECK(std::count(out.begin(), out.end(), 0u) == 72);
    CHECK_THROWS_AS(b.dispatch_indirect(second.get(), arg.get(), 8), gl::GlError);  // 12 bytes from 8 of 16
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: a timer query measures GPU time") {
    REQUIRE(b.capabilities().timer_queries);
    const std::size_t n = 1 << 16;
    auto src = gpu::make_storage(b, n * 4);
    auto dst = gpu::make_storage(b, n * 4);
    auto program = gpu::make_compute_program(b, "affine", affine);
    b.set_uniform(program.get(), "n", static_cast<int>(n));
    b.bind_storage_buffer(0, src.get());
    b.bind_storage_buffer(1, dst.get());
    gpu::GpuTimer<gl::EglBackend> timer(b);
    timer.start();
    b.dispatch(program.get(), gpu::groups(n, 64), 1, 1);
    timer.stop();
    // Some time passes (the exact figure is not checked: speed is never measured in tests); under a second.
    const std::uint64_t ns = timer.nanoseconds();
    CHECK(ns > 0);
    CHECK(ns < 1000000000u);
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: a compute shader that does not compile names the program and stage") {
    try {
        (void)gpu::make_compute_program(b, "broken",
                                        "#version 450 core\nlayout(local_size_x = 1) in;\nvoid main() { x; }\n");
        FAIL("no ShaderError");
    } catch (const gl::ShaderError& e) {
        CHECK(e.program() == "broken");
        CHECK(e.stage() == "compute");
        CHECK(!e.log().empty());
    }
}

TEST_CASE_FIXTURE(test::GlTest, "gl compute: a pass over more than 65535 groups runs as a grid and covers every item") {
    // 65535 groups of 64 along x is the most GL guarantees; one item more needs a second row.
    const std::size_t n = std::size_t{gpu::glsl::max_groups_x} * gpu::glsl::group_size + 100;
    const gpu::Grid g = gpu::grid(n);
    CHECK(g.y == 2);
    const std::string source = gpu::glsl::header() + R"(
layout(std430, binding = 0) writeonly buffer Out { uint out_[]; };
uniform int n;
void main() { uint i = zahir_index(); if (i < uint(n)) out_[i] = i + 1u; }
)";
    auto out = gpu::make_storage(b, (n + 1) * 4);
    auto program = gpu::make_compute_program(b, "grid", source);
    b.set_uniform(program.get(), "n", static_cast<int>(n));
    b.bind_storage_buffer(0, out.get());
    gpu::dispatch_items(b, program.get(), n);
    b.memory_barrier(gl::Barrier::buffer_update);
    const auto v = gpu::read<std::uint32_t>(b, out.get(), n + 1);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < n; ++i) wrong += v[i] != i + 1;
    CHECK(wrong == 0);
    CHECK(v[n] == 0u);
}
