#pragma once
// Linear blend skinning on the GPU: surface/skinning/linear_blend.hpp's blend, transform, cofactor normal and
// normalisation, one invocation per vertex, writing positions and normals into storage buffers the other
// passes (sign pass, face scan, segments) and renderers read without a round trip through the CPU.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/glsl.hpp"
#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/linear_blend.hpp"

namespace zahir::gpu {

namespace detail {

/// Bindings: 0 bind pose (px py pz nx ny nz per vertex), 1 joints and 2 weights (influences per vertex),
/// 3 joint rows (LinearBlend::JointData: rows 0-2 of each joint matrix, then padding), 4 positions, 5 normals
/// (xyz per vertex).
inline std::string linear_blend_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Bind { float bind_[]; };
layout(std430, binding = 1) readonly buffer Joints { uint joint_[]; };
layout(std430, binding = 2) readonly buffer Weights { float weight_[]; };
layout(std430, binding = 3) readonly buffer Rows { vec4 row_[]; };
layout(std430, binding = 4) writeonly buffer Positions { float pos_[]; };
layout(std430, binding = 5) writeonly buffer Normals { float nrm_[]; };
uniform int vertices;
uniform int influences;

void main() {
    uint v = zahir_index();
    if (v >= uint(vertices)) return;
    uint K = uint(influences);
    vec4 a0 = vec4(0.0), a1 = vec4(0.0), a2 = vec4(0.0);
    for (uint k = 0u; k < K; ++k) {
        float w = weight_[v * K + k];
        uint j = 4u * joint_[v * K + k];
        a0 += w * row_[j];
        a1 += w * row_[j + 1u];
        a2 += w * row_[j + 2u];
    }
    uint b = 6u * v;
    float x = bind_[b], y = bind_[b + 1u], z = bind_[b + 2u];
    pos_[3u * v] = a0.x * x + a0.y * y + a0.z * z + a0.w;
    pos_[3u * v + 1u] = a1.x * x + a1.y * y + a1.z * z + a1.w;
    pos_[3u * v + 2u] = a2.x * x + a2.y * y + a2.z * z + a2.w;
    // Columns c0, c1, c2 of the blended 3x3; cof = [c1 x c2, c2 x c0, c0 x c1] = det A^-T (linear_blend.hpp).
    vec3 c0 = vec3(a0.x, a1.x, a2.x), c1 = vec3(a0.y, a1.y, a2.y), c2 = vec3(a0.z, a1.z, a2.z);
    vec3 k0 = cross(c1, c2), k1 = cross(c2, c0), k2 = cross(c0, c1);
    float det = dot(c0, k0);
    float s = det < 0.0 ? -1.0 : 1.0;
    vec3 m = s * (k0 * bind_[b + 3u] + k1 * bind_[b + 4u] + k2 * bind_[b + 5u]);
    float len2 = dot(m, m);
    vec3 n = (len2 > 0.0 && !isinf(len2)) ? m * (1.0 / sqrt(len2)) : vec3(0.0, 0.0, 1.0);
    nrm_[3u * v] = n.x;
    nrm_[3u * v + 1u] = n.y;
    nrm_[3u * v + 2u] = n.z;
}
)";
}

}  // namespace detail

/// The bind pose and influences of `in` uploaded once; skin() blends the joints of one frame on the GPU.
/// positions() and normals() are the outputs, 3 floats per vertex.
template <gl::ComputeBackend B>
class GpuLinearBlend {
public:
    GpuLinearBlend(B& b, const SkinningArrays& in, std::size_t num_joints)
        : b_(&b), vertices_(in.num_vertices()), influences_(in.influences), joints_count_(num_joints) {
        in.validate(num_joints);
        if (vertices_ > 0x7fffffffu / 6 || influences_ > 64)
            throw std::invalid_argument("GpuLinearBlend: " + std::to_string(vertices_) + " vertices with " +
                                        std::to_string(influences_) + " influences is more than the GPU pass indexes");
        std::vector<float> bind(6 * vertices_);
        for (std::size_t v = 0; v < vertices_; ++v) {
            const float f[6] = {in.px[v], in.py[v], in.pz[v], in.nx[v], in.ny[v], in.nz[v]};
            std::copy(f, f + 6, bind.begin() + static_cast<std::ptrdiff_t>(6 * v));
        }
        const std::vector<std::uint32_t> joints(in.joints.begin(), in.joints.end());
        bind_ = make_storage(b, std::span<const float>(bind));
        joints_ = make_storage(b, std::span<const std::uint32_t>(joints));
        weights_ = make_storage(b, std::span<const float>(in.weights));
        rows_ = make_storage(b, num_joints * sizeof(LinearBlend::JointData));
        positions_ = make_storage(b, 3 * vertices_ * sizeof(float));
        normals_ = make_storage(b, 3 * vertices_ * sizeof(float));
        program_ = make_compute_program(b, "gpu linear blend", detail::linear_blend_source());
        b.set_uniform(program_.get(), "vertices", static_cast<int>(vertices_));
        b.set_uniform(program_.get(), "influences", static_cast<int>(influences_));
    }

    /// Skins every vertex with one frame's joint data (LinearBlend::prepare of the joint matrices).
    void skin(std::span<const LinearBlend::JointData> joints) {
        if (joints.size() != joints_count_)
            throw std::invalid_argument("GpuLinearBlend::skin: " + std::to_string(joints.size()) + " joints, the mesh has " +
                                        std::to_string(joints_count_));
        write(*b_, rows_.get(), joints);
        b_->memory_barrier(gl::Barrier::buffer_update);
        const gl::BufferId bindings[] = {bind_.get(), joints_.get(), weights_.get(), rows_.get(), positions_.get(),
                                         normals_.get()};
        for (int i = 0; i < 6; ++i) b_->bind_storage_buffer(i, bindings[i]);
        dispatch_items(*b_, program_.get(), vertices_);
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::vertex_attrib | gl::Barrier::buffer_update);
    }

    gl::BufferId positions() const { return positions_.get(); }
    gl::BufferId normals() const { return normals_.get(); }
    std::size_t vertices() const { return vertices_; }

    std::vector<Vec3> read_positions() const { return read<Vec3>(*b_, positions_.get(), vertices_); }
    std::vector<Vec3> read_normals() const { return read<Vec3>(*b_, normals_.get(), vertices_); }

private:
    B* b_;
    std::size_t vertices_, influences_, joints_count_;
    StorageBuffer<B> bind_, joints_, weights_, rows_, positions_, normals_;
    gl::Program<B> program_;
};

}  // namespace zahir::gpu
