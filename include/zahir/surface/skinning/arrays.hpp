#pragma once
// What skinning reads (the bind-pose mesh and its influences as flat arrays), the SkinningMethod concept and
// the choice of loop (instruction set, kind of store).

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/mat4x4.hpp>

#include "zahir/core/arch/isa.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

/// The bind-pose mesh and its influences as flat arrays: what the hot loop reads. Vertex v has `influences`
/// slots, `joints[v * influences + k]` with weight `weights[...]`; weights of a vertex sum to 1 and are sorted
/// largest first (DQS takes the first as its pivot), unused slots have weight 0 and joint 0.
struct SkinningArrays {
    std::vector<float> px, py, pz;  // bind positions
    std::vector<float> nx, ny, nz;  // bind unit normals
    std::size_t influences = 0;
    std::vector<std::uint16_t> joints;
    std::vector<float> weights;
    /// Morph targets that move the bind arrays between frames (SkinnedSurface rewrites them before each skinning):
    /// 0 for a fixed bind pose. A skinner that uploads the bind pose once must refuse arrays where this is not 0.
    std::size_t morph_targets = 0;

    std::size_t num_vertices() const { return px.size(); }

    /// Throws std::invalid_argument when sizes disagree or a joint index is not below `num_joints`.
    void validate(std::size_t num_joints) const {
        const std::size_t n = px.size();
        if (py.size() != n || pz.size() != n || nx.size() != n || ny.size() != n || nz.size() != n)
            throw std::invalid_argument("SkinningArrays: position and normal arrays differ in length");
        if (joints.size() != n * influences || weights.size() != n * influences)
            throw std::invalid_argument("SkinningArrays: joints/weights are not vertices x influences");
        for (std::size_t i = 0; i < joints.size(); ++i)
            if (joints[i] >= num_joints)
                throw std::invalid_argument("SkinningArrays: joint " + std::to_string(joints[i]) + " of vertex " +
                                            std::to_string(i / std::max<std::size_t>(1, influences)) +
                                            " is not below " + std::to_string(num_joints));
    }
};

/// A skinning method: per-frame joint data made from the joint matrices, then a loop over a vertex range.
template <class M>
concept SkinningMethod = requires(std::span<const glm::mat4> mats, std::vector<typename M::JointData>& data,
                                  const SkinningArrays& in, Vec3* p, Vec3* n) {
    M::prepare(mats, data);
    M::skin(in, std::span<const typename M::JointData>(data), std::size_t{0}, std::size_t{0}, p, n);
};

namespace detail {

/// Unit vector, or the documented placeholder (0, 0, 1) when the length is zero or not finite (never NaN).
inline Vec3 unit_or_placeholder(float x, float y, float z) {
    const float len2 = x * x + y * y + z * z;
    if (!(len2 > 0.0f) || !std::isfinite(len2)) return Vec3(0.0f, 0.0f, 1.0f);
    const float inv = 1.0f / std::sqrt(len2);
    return Vec3(x * inv, y * inv, z * inv);
}

}  // namespace detail

/// Which vector loop a skinning method runs (one Isa, core/arch/isa.hpp): the baseline target's 4-wide loop
/// (Isa::scalar: SSE without FMA at the release preset's x86-64-v2; the one-vertex loop where vector extensions are
/// missing), an 8-wide loop with FMA (Isa::avx2), or a 16-wide one (Isa::avx512), each run only where the CPU has
/// the instructions (else the next narrower one). DualQuaternion has no 16-wide loop: `avx512` runs its AVX2 loop.
using SkinIsa = Isa;

/// How the loop writes positions and normals: plain stores, or non-temporal ones, which send each output line to
/// memory without reading it first (a plain store to a line that is not cached reads it for ownership: 48 B of
/// traffic for the 24 B a vertex writes). Streaming is not the default: on this project's machine kind it measured
/// slower than plain stores at 1M vertices (benchmarks/README.md, Skinning), since plain stores leave the outputs
/// in the large last-level cache for the next frame and for the passes that read them; it is there for outputs far
/// beyond the caches that nothing reads soon.
enum class SkinStores { plain, streaming };

struct SkinPath {
    SkinIsa isa = SkinIsa::scalar;
    SkinStores stores = SkinStores::plain;
};

/// What skin() runs: the widest loop the CPU has (AVX-512, else AVX2 + FMA, else the baseline), plain stores.
/// The same for every call in a process, so every thread of a frame takes the same path.
inline SkinPath default_skin_path() { return {runnable_isa(SkinIsa::avx512), SkinStores::plain}; }

}  // namespace zahir
