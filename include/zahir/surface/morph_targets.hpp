#pragma once
// Morph targets (glTF 2.0 sec. 3.7.2.2): per-vertex displacements blended by weights, p = p0 + sum_i w_i d_i, added
// to a skinned mesh's bind pose before skinning (for a rigid node, before its node transform); MorphTargets is
// one morphing mesh node as a file stores it, MorphedBind the same after welding, writing the skinning inputs.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/skinning/arrays.hpp"

namespace zahir {

/// The morph targets of one mesh node: `targets` displacement sets over the file vertices [first, first +
/// vertices) of a SkinnedMesh, weighted by `weights` unless a clip animates them. Position and normal deltas are
/// target-major (target t, vertex v at t * vertices + v); `normals` is empty when no target moves normals.
/// Tangent deltas are not kept: Zahir reads no tangents.
struct MorphTargets {
    std::string name;  // the node's, for messages
    std::size_t first = 0, vertices = 0, targets = 0;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<float> weights;  // default weights, one per target (the node's, else the mesh's, else 0)

    /// Throws std::invalid_argument when the arrays do not have the sizes above or lie beyond `file_vertices`.
    void validate(std::size_t file_vertices) const {
        const std::string what = "MorphTargets '" + name + "': ";
        if (first > file_vertices || vertices > file_vertices - first)
            throw std::invalid_argument(what + "vertices " + std::to_string(first) + " + " + std::to_string(vertices) +
                                        " lie beyond the mesh's " + std::to_string(file_vertices));
        if (positions.size() != targets * vertices || (!normals.empty() && normals.size() != targets * vertices))
            throw std::invalid_argument(what + "deltas are not targets x vertices");
        if (weights.size() != targets) throw std::invalid_argument(what + "not one weight per target");
    }
};

/// Morph targets after welding: for each set, its surface vertices and their deltas (a surface vertex's normal
/// delta is the sum of those of the file vertices merged into it, as its bind normal is the normalised sum of
/// their normals), the rest pose, and the current weights. apply() writes the morphed bind pose into the
/// skinning arrays; where every weight of a set is 0 it writes the rest pose itself, so an unmorphed shape is
/// bit for bit the shape without targets.
class MorphedBind {
public:
    MorphedBind() = default;

    /// `vertex_of_file` maps file vertices to surface vertices; file vertices merged into one surface vertex must
    /// have the same position deltas (welding keys them). `file_normals`: empty when the bind normals are computed
    /// from the mesh, in which case apply() recomputes them from the morphed positions.
    MorphedBind(std::span<const MorphTargets> sets, std::span<const Index> vertex_of_file,
                std::span<const Vec3> file_normals, const SkinningArrays& rest)
        : computed_normals_(file_normals.empty()) {
        if (sets.empty()) return;
        const std::size_t nv = rest.num_vertices();
        rest_ = {rest.px, rest.py, rest.pz, rest.nx, rest.ny, rest.nz};
        std::vector<Index> local(nv, invalid_index);
        for (const MorphTargets& m : sets) {
            m.validate(vertex_of_file.size());
            Set s;
            s.targets = m.targets;
            s.defaults = m.weights;
            s.weights = m.weights;
            for (std::size_t f = m.first; f < m.first + m.vertices; ++f) {
                const Index v = vertex_of_file[f];
                if (local[v] == invalid_index)
                    local[v] = static_cast<Index>(s.vertices.size()), s.vertices.push_back(v);
            }
            const std::size_t n = s.vertices.size();
            s.dp.assign(3 * n * s.targets, 0.0f);
            if (!m.normals.empty() && !computed_normals_)
                s.dn.assign(3 * n * s.targets, 0.0f), s.normal_sum.assign(3 * n, 0.0f);
            std::vector<char> seen(n, 0);
            for (std::size_t f = m.first; f < m.first + m.vertices; ++f) {
                const std::size_t i = local[vertex_of_file[f]], df = f - m.first;
                for (std::size_t t = 0; t < s.targets; ++t)
                    for (int c = 0; c < 3; ++c) {
                        if (!seen[i]) s.dp[3 * (t * n + i) + c] = m.positions[t * m.vertices + df][c];
                        if (!s.dn.empty()) s.dn[3 * (t * n + i) + c] += m.normals[t * m.vertices + df][c];
                    }
                if (!s.normal_sum.empty())
                    for (int c = 0; c < 3; ++c) s.normal_sum[3 * i + c] += file_normals[f][c];
                seen[i] = 1;
            }
            for (const Index v : s.vertices) local[v] = invalid_index;
            targets_ += s.targets;
            sets_.push_back(std::move(s));
        }
    }

    std::size_t num_sets() const { return sets_.size(); }
    /// Targets over all sets.
    std::size_t num_targets() const { return targets_; }
    std::span<const float> weights(std::size_t set) const { return sets_.at(set).weights; }
    std::span<const float> default_weights(std::size_t set) const { return sets_.at(set).defaults; }

    /// One weight per target of `set`, finite (glTF allows any real weight, negative or above 1).
    void set_weights(std::size_t set, std::span<const float> w) {
        Set& s = sets_.at(set);
        if (w.size() != s.targets)
            throw std::invalid_argument("MorphedBind: " + std::to_string(w.size()) + " weights for " +
                                        std::to_string(s.targets) + " targets");
        for (const float x : w)
            if (!std::isfinite(x)) throw std::invalid_argument("MorphedBind: a weight is not finite");
        s.weights.assign(w.begin(), w.end());
    }
    void reset_weights() {
        for (Set& s : sets_) s.weights = s.defaults;
    }
    /// Every set's weights, for a clip to overwrite the ones it animates (Clip::apply_weights).
    std::vector<std::vector<float>*> weight_slots() {
        std::vector<std::vector<float>*> out;
        for (Set& s : sets_) out.push_back(&s.weights);
        return out;
    }

    /// Writes the bind pose of the current weights into `a` (the rest pose where no weight is set); `triangles`
    /// for recomputed normals. Returns whether `a` changed since the last call could have left it.
    void apply(SkinningArrays& a, std::span<const Triangle> triangles) {
        bool any = false;
        for (Set& s : sets_) {
            const bool active = std::any_of(s.weights.begin(), s.weights.end(), [](float w) { return w != 0.0f; });
            any = any || active;
            if (!active && !s.morphed) continue;  // still the rest pose
            morph(s, a, active);
            s.morphed = active;
        }
        if (!computed_normals_ || (!any && !normals_morphed_)) return;
        // Normals computed from the mesh: recomputed from the morphed positions, as at construction.
        const std::size_t nv = a.num_vertices();
        if (any) {
            scratch_p_.resize(nv), scratch_n_.resize(nv);
            for (std::size_t v = 0; v < nv; ++v) scratch_p_[v] = Vec3(a.px[v], a.py[v], a.pz[v]);
            compute_vertex_normals(scratch_p_, triangles, scratch_n_);
            for (std::size_t v = 0; v < nv; ++v)
                a.nx[v] = scratch_n_[v].x, a.ny[v] = scratch_n_[v].y, a.nz[v] = scratch_n_[v].z;
        } else {
            a.nx = rest_[3], a.ny = rest_[4], a.nz = rest_[5];
        }
        normals_morphed_ = any;
    }

private:
    struct Set {
        std::size_t targets = 0;
        std::vector<Index> vertices;    // surface vertices
        std::vector<float> dp, dn;      // targets x vertices x 3; dn empty when no normal moves
        std::vector<float> normal_sum;  // per vertex, the unnormalised sum of its file normals (with dn)
        std::vector<float> defaults, weights;
        bool morphed = false;  // the arrays hold a morphed shape of this set
    };

    void morph(const Set& s, SkinningArrays& a, bool active) const {
        const std::size_t n = s.vertices.size();
        float* const out[6] = {a.px.data(), a.py.data(), a.pz.data(), a.nx.data(), a.ny.data(), a.nz.data()};
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 6; ++c) out[c][s.vertices[i]] = rest_[static_cast<std::size_t>(c)][s.vertices[i]];
        if (!active) return;
        // p = p0 + sum_i w_i d_i in float, targets in file order (what a GPU morpher does); zero weights skipped.
        for (std::size_t t = 0; t < s.targets; ++t) {
            const float w = s.weights[t];
            if (w == 0.0f) continue;
            const float* d = s.dp.data() + 3 * t * n;
            for (std::size_t i = 0; i < n; ++i) {
                const Index v = s.vertices[i];
                out[0][v] += w * d[3 * i], out[1][v] += w * d[3 * i + 1], out[2][v] += w * d[3 * i + 2];
            }
        }
        if (s.dn.empty()) return;
        // Normals: normalise(sum of file normals + sum_i w_i sum of their deltas), glTF's n0 + sum w_i dn_i per
        // file vertex, summed over the vertices welded together.
        for (std::size_t i = 0; i < n; ++i) {
            float x = s.normal_sum[3 * i], y = s.normal_sum[3 * i + 1], z = s.normal_sum[3 * i + 2];
            for (std::size_t t = 0; t < s.targets; ++t) {
                const float w = s.weights[t];
                const float* d = s.dn.data() + 3 * (t * n + i);
                x += w * d[0], y += w * d[1], z += w * d[2];
            }
            const Vec3 u = detail::unit_or_placeholder(x, y, z);
            const Index v = s.vertices[i];
            out[3][v] = u.x, out[4][v] = u.y, out[5][v] = u.z;
        }
    }

    bool computed_normals_ = false, normals_morphed_ = false;
    std::size_t targets_ = 0;
    std::vector<std::vector<float>> rest_;  // px py pz nx ny nz of every surface vertex (only when there are sets)
    std::vector<Set> sets_;
    std::vector<Vec3> scratch_p_, scratch_n_;
};

}  // namespace zahir
