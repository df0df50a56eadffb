#pragma once
// The parallel skinning driver, templated on the method.

#include <span>
#include <vector>

#include "zahir/core/parallel.hpp"
#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/dual_quaternion.hpp"
#include "zahir/surface/skinning/linear_blend.hpp"

namespace zahir {

static_assert(SkinningMethod<LinearBlend>);
static_assert(SkinningMethod<DualQuaternion>);

/// Deforms every vertex of `in` with the per-joint data of method M, on `threads` threads (0: all), writing
/// positions and normals. Vertices are split into contiguous ranges, so the result does not depend on threads.
/// Each range runs M::skin, i.e. for LinearBlend and DualQuaternion default_skin_path(): the result depends on
/// whether the CPU has AVX2 + FMA (rounding only; see the tests' tolerances; the AVX-512 LBS loop gives bitwise
/// the AVX2 one's results), not on threads.
template <SkinningMethod M>
void skin_vertices(const SkinningArrays& in, std::span<const typename M::JointData> joints, std::span<Vec3> positions,
                   std::span<Vec3> normals, unsigned threads = 0) {
    const std::size_t n = in.num_vertices();
    if (positions.size() != n || normals.size() != n)
        throw std::invalid_argument("skin_vertices: output size differs from the vertex count");
    // Below ~16k vertices per thread, a thread's start-up (tens of microseconds) costs more than it saves.
    parallel_for(
        n, threads, [&](std::size_t b, std::size_t e) { M::skin(in, joints, b, e, positions.data(), normals.data()); },
        2 * 16384);
}

/// The same on a chosen path (for methods whose skin() takes one, as LinearBlend and DualQuaternion do).
template <SkinningMethod M>
requires requires(const SkinningArrays& in, std::span<const typename M::JointData> d, Vec3* p, SkinPath path) {
    M::skin(in, d, std::size_t{0}, std::size_t{0}, p, p, path);
}
void skin_vertices(const SkinningArrays& in, std::span<const typename M::JointData> joints, std::span<Vec3> positions,
                   std::span<Vec3> normals, unsigned threads, SkinPath path) {
    const std::size_t n = in.num_vertices();
    if (positions.size() != n || normals.size() != n)
        throw std::invalid_argument("skin_vertices: output size differs from the vertex count");
    parallel_for(
        n, threads,
        [&](std::size_t b, std::size_t e) { M::skin(in, joints, b, e, positions.data(), normals.data(), path); },
        2 * 16384);
}

}  // namespace zahir
