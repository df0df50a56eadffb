#pragma once
// Typed storage buffers for the GPU frame path: made, written and read back as arrays of T (floats, uint32
// words, Vec3 as three packed floats: std430 arrays of float or uint, never vec3, whose stride is 16 bytes).

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "zahir/gl/compute.hpp"
#include "zahir/gl/resources.hpp"
#include "zahir/gpu/glsl.hpp"

namespace zahir::gpu {

template <gl::ComputeBackend B>
using StorageBuffer = gl::Buffer<B>;

/// A zero-filled storage buffer of `bytes` bytes.
template <gl::ComputeBackend B>
StorageBuffer<B> make_storage(B& b, std::size_t bytes) {
    return {b, b.create_storage_buffer(bytes)};
}

/// A storage buffer holding `data`.
template <gl::ComputeBackend B, class T>
requires std::is_trivially_copyable_v<T> StorageBuffer<B> make_storage(B& b, std::span<const T> data) {
    StorageBuffer<B> out = make_storage(b, data.size_bytes());
    b.write_buffer(out.get(), 0, std::as_bytes(data));
    return out;
}

/// Writes `data` at element `first` (a T index) of `buf`.
template <gl::ComputeBackend B, class T>
requires std::is_trivially_copyable_v<T>
void write(B& b, gl::BufferId buf, std::span<const T> data, std::size_t first = 0) {
    b.write_buffer(buf, first * sizeof(T), std::as_bytes(data));
}

/// Reads `count` elements of T from element `first` of `buf` (waits for the GPU work that writes it).
template <class T, gl::ComputeBackend B>
requires std::is_trivially_copyable_v<T> std::vector<T> read(B& b, gl::BufferId buf, std::size_t count,
                                                             std::size_t first = 0) {
    std::vector<T> out(count);
    b.read_buffer(buf, first * sizeof(T), std::as_writable_bytes(std::span<T>(out)));
    return out;
}

template <gl::ComputeBackend B>
gl::Program<B> make_compute_program(B& b, std::string_view name, std::string_view source) {
    return {b, b.create_compute_program(name, source)};
}

/// Workgroups of `group` invocations covering `items` (at least one group).
inline std::uint32_t groups(std::size_t items, std::size_t group) {
    return static_cast<std::uint32_t>(items == 0 ? 1 : (items + group - 1) / group);
}

/// The dispatch grid for `items` items of glsl::group_size: rows of at most glsl::max_groups_x groups (GL
/// refuses more along x), as many rows as needed; shaders number items with zahir_index().
struct Grid {
    std::uint32_t x = 1, y = 1;
};
inline Grid grid(std::size_t items) {
    const std::uint32_t g = groups(items, glsl::group_size);
    const std::uint32_t rows = (g + glsl::max_groups_x - 1) / glsl::max_groups_x;
    return {(g + rows - 1) / rows, rows};
}

/// Binds `buffers` to storage bindings 0, 1, ... in order.
template <gl::ComputeBackend B>
void bind_storage(B& b, std::initializer_list<gl::BufferId> buffers) {
    int i = 0;
    for (const gl::BufferId buf : buffers) b.bind_storage_buffer(i++, buf);
}

/// Runs `program` over `items` items (a grid dispatch).
template <gl::ComputeBackend B>
void dispatch_items(B& b, gl::ProgramId program, std::size_t items) {
    const Grid g = grid(items);
    b.dispatch(program, g.x, g.y, 1);
}

}  // namespace zahir::gpu
