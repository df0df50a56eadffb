#pragma once
// Skinning on the GPU, templated on the method (LinearBlend, DualQuaternion: their shaders are in
// linear_blend_shader.hpp and dual_quaternion_shader.hpp): one invocation per vertex, writing positions and
// normals into storage buffers the other passes (sign pass, face scan, segments) and renderers read without a
// round trip through the CPU.

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/dual_quaternion_shader.hpp"
#include "zahir/gpu/glsl.hpp"
#include "zahir/gpu/linear_blend_shader.hpp"
#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/dual_quaternion.hpp"
#include "zahir/surface/skinning/linear_blend.hpp"

namespace zahir::gpu {

namespace detail {

/// The buffers every skinning shader reads and writes: 0 bind pose (px py pz nx ny nz per vertex), 1 joints and
/// 2 weights (influences per vertex), 3 the joints' data (GpuSkinningMethod<M>::pack), 4 positions, 5 normals
/// (xyz per vertex); then the method's main().
template <class M>
std::string skinning_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Bind { float bind_[]; };
layout(std430, binding = 1) readonly buffer Joints { uint joint_[]; };
layout(std430, binding = 2) readonly buffer Weights { float weight_[]; };
layout(std430, binding = 3) readonly buffer Rows { vec4 row_[]; };
layout(std430, binding = 4) writeonly buffer Positions { float pos_[]; };
layout(std430, binding = 5) writeonly buffer Normals { float nrm_[]; };
uniform int vertices;
uniform int influences;
uniform int flags;
)" + GpuSkinningMethod<M>::source();
}

}  // namespace detail

/// The bind pose and influences of `in` uploaded once (so arrays with morph targets, whose bind pose changes from
/// frame to frame, are refused: std::invalid_argument); skin() blends the joints of one frame (M::prepare of the
/// joint matrices) on the GPU. positions() and normals() are the outputs, 3 floats per vertex.
template <gl::ComputeBackend B, class M>
class GpuSkinning {
public:
    using JointData = typename M::JointData;

    GpuSkinning(B& b, const SkinningArrays& in, std::size_t num_joints)
        : b_(&b), vertices_(in.num_vertices()), influences_(in.influences), joints_count_(num_joints) {
        in.validate(num_joints);
        if (in.morph_targets)
            throw std::invalid_argument(std::string(GpuSkinningMethod<M>::name) + ": the mesh has " +
                                        std::to_string(in.morph_targets) +
                                        " morph targets, which the GPU skinner does not apply (it uploads the bind "
                                        "pose once); skin it on the CPU (SkinnedSurface)");
        if (vertices_ > 0x7fffffffu / 6 || influences_ > 64)
            throw std::invalid_argument(std::string(GpuSkinningMethod<M>::name) + ": " + std::to_string(vertices_) +
                                        " vertices with " + std::to_string(influences_) +
                                        " influences is more than the GPU pass indexes");
        std::vector<float> bind(6 * vertices_);
        for (std::size_t v = 0; v < vertices_; ++v) {
            const float f[6] = {in.px[v], in.py[v], in.pz[v], in.nx[v], in.ny[v], in.nz[v]};
            std::copy(f, f + 6, bind.begin() + static_cast<std::ptrdiff_t>(6 * v));
        }
        const std::vector<std::uint32_t> joints(in.joints.begin(), in.joints.end());
        bind_ = make_storage(b, std::span<const float>(bind));
        joints_ = make_storage(b, std::span<const std::uint32_t>(joints));
        weights_ = make_storage(b, std::span<const float>(in.weights));
        rows_ = make_storage(
            b, std::max<std::size_t>(num_joints, 1) * GpuSkinningMethod<M>::vec4s_per_joint * 4 * sizeof(float));
        positions_ = make_storage(b, 3 * vertices_ * sizeof(float));
        normals_ = make_storage(b, 3 * vertices_ * sizeof(float));
        program_ = make_compute_program(b, GpuSkinningMethod<M>::name, detail::skinning_source<M>());
        b.set_uniform(program_.get(), "vertices", static_cast<int>(vertices_));
        b.set_uniform(program_.get(), "influences", static_cast<int>(influences_));
    }

    /// Skins every vertex with one frame's joint data.
    void skin(std::span<const JointData> joints) {
        if (joints.size() != joints_count_)
            throw std::invalid_argument(std::string(GpuSkinningMethod<M>::name) +
                                        ": skin: " + std::to_string(joints.size()) + " joints, the mesh has " +
                                        std::to_string(joints_count_));
        const int flags = GpuSkinningMethod<M>::pack(joints, packed_);
        write(*b_, rows_.get(), std::span<const float>(packed_));
        b_->set_uniform(program_.get(), "flags", flags);
        b_->memory_barrier(gl::Barrier::buffer_update);
        bind_storage(*b_, {bind_.get(), joints_.get(), weights_.get(), rows_.get(), positions_.get(), normals_.get()});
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
    std::vector<float> packed_;
};

template <gl::ComputeBackend B>
using GpuLinearBlend = GpuSkinning<B, LinearBlend>;
template <gl::ComputeBackend B>
using GpuDualQuaternion = GpuSkinning<B, DualQuaternion>;

}  // namespace zahir::gpu
