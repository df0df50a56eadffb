#pragma once
// The ComputeBackend concept: what the GPU frame path (include/zahir/gpu/) asks of a backend beyond GlBackend:
// shader storage buffers written and read back as bytes, compute programs, dispatch (direct and indirect),
// memory barriers and GPU timer queries. EglBackend runs them on GL 4.5; NullBackend records them (its
// storage buffers keep the bytes written, so read-back returns them; dispatch computes nothing).
// This header includes no GL header.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "zahir/gl/backend.hpp"

namespace zahir::gl {

/// Which later reads a memory barrier orders after the shader writes before it (bits; GL's
/// glMemoryBarrier): storage-buffer reads by shaders, indirect dispatch arguments, buffer read-back or update,
/// vertex attributes drawn from the buffers.
enum class Barrier : std::uint32_t { storage = 1, command = 2, buffer_update = 4, vertex_attrib = 8, all = 15 };

constexpr Barrier operator|(Barrier a, Barrier b) {
    return static_cast<Barrier>(static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b));
}
constexpr bool has(Barrier set, Barrier bit) {
    return (static_cast<std::uint32_t>(set) & static_cast<std::uint32_t>(bit)) != 0;
}

/// What the GPU frame path may ask of a backend. Storage buffers are plain buffers (BufferId, destroyed with
/// destroy(BufferId)) made zero-filled with a size in bytes; write_buffer and read_buffer take a byte offset and
/// throw GlError outside the buffer (read_buffer waits for the GPU work before it). Programs made by
/// create_compute_program are ProgramIds (their uniforms set with set_uniform). A timer (QueryId) measures the
/// GPU time between begin_timer and end_timer (one at a time); timer_ns waits for it.
/// BackendTraits<B>::computes says whether dispatches run (false: recorded only).
template <class B>
concept ComputeBackend = GlBackend<B> &&
    requires(B& b, std::span<const std::byte> bytes, std::span<std::byte> out, std::size_t n, BufferId buf,
             ProgramId prog, QueryId q, std::string_view text, int i, std::uint32_t u, Barrier bar, VertexArrayId vao,
             const DrawState& state) {
    { b.create_storage_buffer(n) } -> std::same_as<BufferId>;
    b.write_buffer(buf, n, bytes);
    b.read_buffer(buf, n, out);
    { b.buffer_bytes(buf) } -> std::same_as<std::size_t>;
    { b.create_compute_program(text, text) } -> std::same_as<ProgramId>;
    b.bind_storage_buffer(i, buf);
    b.dispatch(prog, u, u, u);
    b.dispatch_indirect(prog, buf, n);  // the three group counts as uint32 at byte offset n of buf
    // Triangles whose count the GPU wrote: glDrawArraysIndirect's four uint32 (count, instances, first, base
    // instance) at byte offset n of buf; the vertex shader reads its inputs from storage buffers by gl_VertexID.
    b.draw_indirect(prog, vao, buf, n, state);
    b.memory_barrier(bar);
    { b.create_timer() } -> std::same_as<QueryId>;
    b.destroy(q);
    b.begin_timer(q);
    b.end_timer(q);
    { b.timer_ns(q) } -> std::same_as<std::uint64_t>;
    { BackendTraits<B>::computes } -> std::convertible_to<bool>;
};

}  // namespace zahir::gl
