#pragma once
// The per-vertex sign pass on the GPU: contour/sign_pass.hpp's n.v bits (ndotv_nonnegative, front) of every
// vertex, from positions and normals in storage buffers, four vertices' bytes to a 32-bit word (the CPU's byte
// array as it lies in memory, little-endian), so the buffer read back is the CPU's sign bytes.

#include <cstdint>
#include <string>

#include "zahir/contour/sign_pass.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/glsl.hpp"

namespace zahir::gpu {

/// 32-bit words of a sign buffer for `vertices` (one more word than the bytes need: the CPU's face scan reads
/// detail::sign_padding bytes past the last vertex).
inline std::size_t sign_words(std::size_t vertices) { return vertices / 4 + 1; }

namespace detail {

/// Bindings: 0 positions, 1 normals (xyz floats per vertex), 2 sign words.
inline std::string sign_pass_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Positions { float pos_[]; };
layout(std430, binding = 1) readonly buffer Normals { float nrm_[]; };
layout(std430, binding = 2) writeonly buffer Signs { uint sign_[]; };
uniform int vertices;
uniform vec3 eye;
)" + glsl::packed_vec3_reader("position", "pos_") +
           glsl::packed_vec3_reader("normal", "nrm_") + std::string(glsl::ndotv) + R"(
void main() {
    uint w = zahir_index();
    uint first = 4u * w;
    if (first > uint(vertices)) return;
    uint word = 0u;
    for (uint i = 0u; i < 4u; ++i) {
        uint v = first + i;
        if (v >= uint(vertices)) break;
        float nv = zahir_ndotv(position(v), normal(v), eye);
        uint b = (nv >= 0.0 ? )" +
           std::to_string(sign_bits::ndotv_nonnegative) + R"(u : 0u) | (nv > 0.0 ? )" +
           std::to_string(sign_bits::front) + R"(u : 0u);
        word |= b << (8u * i);
    }
    sign_[w] = word;
}
)";
}

}  // namespace detail

/// The sign pass's program; run() fills `signs` (sign_words(vertices) words) for one eye.
template <gl::ComputeBackend B>
class GpuSignPass {
public:
    explicit GpuSignPass(B& b)
        : b_(&b), program_(make_compute_program(b, "gpu sign pass", detail::sign_pass_source())) {}

    void run(gl::BufferId positions, gl::BufferId normals, std::size_t vertices, Vec3 eye, gl::BufferId signs) {
        b_->set_uniform(program_.get(), "vertices", static_cast<int>(vertices));
        b_->set_uniform(program_.get(), "eye", eye);
        bind_storage(*b_, {positions, normals, signs});
        dispatch_items(*b_, program_.get(), sign_words(vertices));
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::buffer_update);
    }

private:
    B* b_;
    gl::Program<B> program_;
};

}  // namespace zahir::gpu
