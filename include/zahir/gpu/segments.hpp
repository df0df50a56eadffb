#pragma once
// Per-face segments on the GPU: for each crossed face of the scan's list, the zero crossings of n.v on its two
// crossed edges, as contour/chaining.hpp places them: from the edge's lower-numbered vertex a towards b,
// t = clamp(fa / (fa - fb), 0, 1) (LinearCrossing) and p = pa + t (pb - pa), with fa and fb vertex_ndotv's
// n.v (glsl.hpp). Run by an indirect dispatch over the scan's count: no read-back between the passes.

#include <cstdint>
#include <string>

#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/face_scan.hpp"
#include "zahir/gpu/glsl.hpp"

namespace zahir::gpu {

/// One segment as the GPU writes it: its end points, and the edges (lower vertex first) they lie on, in the
/// order of the face's crossed edges (edge e runs from corner e to corner e + 1).
struct GpuSegment {
    Vec3 p0{0.0f}, p1{0.0f};
};
struct GpuSegmentEdges {
    std::uint32_t a0 = 0, b0 = 0, a1 = 0, b1 = 0;
};
static_assert(sizeof(GpuSegment) == 6 * sizeof(float) && sizeof(GpuSegmentEdges) == 4 * sizeof(std::uint32_t));

namespace detail {

/// Bindings: 0 positions, 1 normals, 2 triangles, 3 counter, 4 crossed faces, 5 masks, 6 points (6 floats a
/// segment), 7 edges (4 uint a segment).
inline std::string segments_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Positions { float pos_[]; };
layout(std430, binding = 1) readonly buffer Normals { float nrm_[]; };
layout(std430, binding = 2) readonly buffer Triangles { uint tri_[]; };
layout(std430, binding = 3) readonly buffer Counter { uint count_; };
layout(std430, binding = 4) readonly buffer Faces { uint face_[]; };
layout(std430, binding = 5) readonly buffer Masks { uint mask_[]; };
layout(std430, binding = 6) writeonly buffer Points { float point_[]; };
layout(std430, binding = 7) writeonly buffer Edges { uint edge_[]; };
uniform vec3 eye;
)" + glsl::packed_vec3_reader("position", "pos_") +
           glsl::packed_vec3_reader("normal", "nrm_") + std::string(glsl::ndotv) + R"(
void crossing(uint f, uint e, uint slot) {
    uint a = tri_[3u * f + e], b = tri_[3u * f + (e + 1u) % 3u];
    if (a > b) { uint s = a; a = b; b = s; }
    vec3 pa = position(a), pb = position(b);
    precise float fa = zahir_ndotv(pa, normal(a), eye);
    precise float fb = zahir_ndotv(pb, normal(b), eye);
    precise float t = clamp(fa / (fa - fb), 0.0, 1.0);
    precise vec3 p = pa + t * (pb - pa);
    uint i = zahir_index();
    point_[6u * i + 3u * slot] = p.x;
    point_[6u * i + 3u * slot + 1u] = p.y;
    point_[6u * i + 3u * slot + 2u] = p.z;
    edge_[4u * i + 2u * slot] = a;
    edge_[4u * i + 2u * slot + 1u] = b;
}

void main() {
    uint i = zahir_index();
    if (i >= count_) return;
    uint m = mask_[i];
    uint e0 = (m & 1u) != 0u ? 0u : 1u;
    uint e1 = (m & 4u) != 0u ? 2u : 1u;
    crossing(face_[i], e0, 0u);
    crossing(face_[i], e1, 1u);
}
)";
}

}  // namespace detail

/// The segment pass's program; run() writes one GpuSegment and one GpuSegmentEdges per crossed face of the
/// scan's list (`points`, `edges` sized for as many faces as the list can hold).
template <gl::ComputeBackend B>
class GpuSegments {
public:
    explicit GpuSegments(B& b) : b_(&b), program_(make_compute_program(b, "gpu segments", detail::segments_source())) {}

    void run(gl::BufferId positions, gl::BufferId normals, gl::BufferId triangles, gl::BufferId counter,
             gl::BufferId faces, gl::BufferId masks, Vec3 eye, gl::BufferId points, gl::BufferId edges) {
        b_->set_uniform(program_.get(), "eye", eye);
        bind_storage(*b_, {positions, normals, triangles, counter, faces, masks, points, edges});
        b_->dispatch_indirect(program_.get(), counter, counter_groups_offset);
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::vertex_attrib | gl::Barrier::buffer_update);
    }

private:
    B* b_;
    gl::Program<B> program_;
};

}  // namespace zahir::gpu
