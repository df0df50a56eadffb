#pragma once
// GpuSkinningMethod<M>: what the GPU skinner (skinning.hpp) needs of a CPU skinning method M: `name` (the
// program's), `vec4s_per_joint`, `pack(joints, out)` (M::JointData as the shader reads it; returns the `flags`
// uniform) and `source()` (the shader's main(), reading skinning.hpp's buffers). Specialised beside each method's
// shader (linear_blend_shader.hpp, dual_quaternion_shader.hpp).

namespace zahir::gpu {

template <class M>
struct GpuSkinningMethod;

}  // namespace zahir::gpu
