#pragma once
// The face scan on the GPU: contour/face_scan.hpp's face_mask for one family at every face, the crossed faces
// compacted into a list (face id and edge mask) by one atomic add per workgroup on a global counter (and one
// on a shared counter per crossed face), then the counter turned into indirect dispatch arguments for the
// passes that run once per crossed face. The list's order depends on scheduling; its set is the CPU's.

#include <cstdint>
#include <string>

#include "zahir/contour/face_scan.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/glsl.hpp"

namespace zahir::gpu {

/// The counter buffer a scan writes: the crossed-face count, then (at byte counter_groups_offset) the
/// indirect dispatch arguments (the grid of groups of glsl::group_size that covers the crossed faces).
inline constexpr std::size_t counter_bytes = 32;
inline constexpr std::size_t counter_groups_offset = 16;

namespace detail {

/// Bindings: 0 triangles (3 uint per face), 1 sign words, 2 counter, 3 crossed face ids, 4 their masks.
inline std::string face_scan_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Triangles { uint tri_[]; };
layout(std430, binding = 1) readonly buffer Signs { uint sign_[]; };
layout(std430, binding = 2) buffer Counter { uint count_; uint pad_[3]; uvec3 groups_; };
layout(std430, binding = 3) writeonly buffer Faces { uint face_[]; };
layout(std430, binding = 4) writeonly buffer Masks { uint mask_[]; };
uniform int faces;
uniform int positive;
uniform int cull;
shared uint group_count;
shared uint group_base;

uint sign_of(uint v) { return (sign_[v >> 2u] >> (8u * (v & 3u))) & 255u; }

void main() {
    if (gl_LocalInvocationIndex == 0u) group_count = 0u;
    barrier();
    uint f = zahir_index();
    uint mask = 0u;
    if (f < uint(faces)) {
        uint s0 = sign_of(tri_[3u * f]), s1 = sign_of(tri_[3u * f + 1u]), s2 = sign_of(tri_[3u * f + 2u]);
        uint sel = uint(positive);
        uint p0 = s0 & sel, p1 = s1 & sel, p2 = s2 & sel;
        bool crossed = !(p0 == p1 && p1 == p2);
        if (crossed && cull != 0 && ((s0 | s1 | s2) & )" +
           std::to_string(sign_bits::front) + R"(u) == 0u) crossed = false;
        if (crossed) mask = (p0 != p1 ? 1u : 0u) | (p1 != p2 ? 2u : 0u) | (p2 != p0 ? 4u : 0u);
    }
    uint local = 0u;
    if (mask != 0u) local = atomicAdd(group_count, 1u);
    barrier();
    if (gl_LocalInvocationIndex == 0u) group_base = group_count == 0u ? 0u : atomicAdd(count_, group_count);
    barrier();
    if (mask != 0u) {
        face_[group_base + local] = f;
        mask_[group_base + local] = mask;
    }
}
)";
}

/// One invocation: the counter's indirect dispatch arguments (the grid of buffers.hpp's grid() for the count).
inline std::string face_scan_groups_source() {
    return R"(#version 450 core
layout(local_size_x = 1) in;
layout(std430, binding = 2) buffer Counter { uint count_; uint pad_[3]; uvec3 groups_; };
void main() {
    uint g = max((count_ + )" +
           std::to_string(glsl::group_size - 1) + R"(u) / )" + std::to_string(glsl::group_size) + R"(u, 1u);
    uint rows = (g + )" +
           std::to_string(glsl::max_groups_x - 1) + R"(u) / )" + std::to_string(glsl::max_groups_x) + R"(u;
    groups_ = uvec3((g + rows - 1u) / rows, rows, 1u);
}
)";
}

}  // namespace detail

/// The scan's programs; run() lists one family's crossed faces into `faces` and `masks` (one uint each per
/// face of the mesh at most) and their number into `counter` (counter_bytes).
template <gl::ComputeBackend B>
class GpuFaceScan {
public:
    explicit GpuFaceScan(B& b)
        : b_(&b),
          scan_(make_compute_program(b, "gpu face scan", detail::face_scan_source())),
          groups_(make_compute_program(b, "gpu face scan groups", detail::face_scan_groups_source())) {}

    void run(gl::BufferId triangles, std::size_t num_faces, gl::BufferId signs, const SignSelect& select,
             gl::BufferId counter, gl::BufferId faces, gl::BufferId masks) {
        const std::uint32_t zero[counter_bytes / 4] = {};
        write(*b_, counter, std::span<const std::uint32_t>(zero));
        b_->set_uniform(scan_.get(), "faces", static_cast<int>(num_faces));
        b_->set_uniform(scan_.get(), "positive", static_cast<int>(select.positive));
        b_->set_uniform(scan_.get(), "cull", select.cull_back_faces ? 1 : 0);
        bind_storage(*b_, {triangles, signs, counter, faces, masks});
        dispatch_items(*b_, scan_.get(), num_faces);
        b_->memory_barrier(gl::Barrier::storage);
        b_->dispatch(groups_.get(), 1, 1, 1);
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::command | gl::Barrier::buffer_update);
    }

private:
    B* b_;
    gl::Program<B> scan_, groups_;
};

}  // namespace zahir::gpu
