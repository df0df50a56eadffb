#pragma once
// Part of step 4 of load_gltf: the morph targets of one mesh node (glTF 2.0 sec. 3.7.2.2), gathered primitive by
// primitive as the node's primitives are merged: POSITION and NORMAL deltas, and the default weights.
// TANGENT deltas are not read (Zahir reads no tangents); other target attributes are left out with a warning.

#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/gltf/reader.hpp"
#include "zahir/surface/morph_targets.hpp"

namespace zahir::io {

namespace detail {

class GltfMorphBuilder {
public:
    /// The node's mesh (`node` invalid_index: mesh 0 outside the scene) and its first merged vertex. Throws
    /// LoadError when its primitives have different numbers of targets or its weights are not one per target.
    GltfMorphBuilder(const tinygltf::Model& m, const GltfReader& rd, Index node, std::size_t mesh, std::size_t first)
        : rd_(rd) {
        const auto& me = m.meshes[mesh];
        where_ = (node == invalid_index ? std::string() : "node " + std::to_string(node) + " ") + "mesh " +
                 std::to_string(mesh);
        const std::size_t targets = me.primitives.empty() ? 0 : me.primitives[0].targets.size();
        for (std::size_t p = 1; p < me.primitives.size(); ++p)
            if (me.primitives[p].targets.size() != targets)
                rd.fail(where_ + " primitive " + std::to_string(p) + ": " +
                        std::to_string(me.primitives[p].targets.size()) + " morph targets, primitive 0 has " +
                        std::to_string(targets) + " (every primitive of a mesh has the same targets)");
        set_.name = node == invalid_index        ? "mesh " + std::to_string(mesh)
                    : m.nodes[node].name.empty() ? "node " + std::to_string(node)
                                                 : m.nodes[node].name;
        set_.first = first, set_.targets = targets;
        if (!targets) return;
        const std::vector<double>& nw = node == invalid_index ? me.weights : m.nodes[node].weights;
        const std::vector<double>& w = nw.empty() ? me.weights : nw;
        if (!w.empty() && w.size() != targets)
            rd.fail((&w == &me.weights ? "mesh " + std::to_string(mesh) : "node " + std::to_string(node)) + ": " +
                    std::to_string(w.size()) + " weights for " + std::to_string(targets) + " morph targets");
        set_.weights.assign(targets, 0.0f);
        for (std::size_t t = 0; t < w.size(); ++t) {
            set_.weights[t] = static_cast<float>(w[t]);
            if (!std::isfinite(set_.weights[t]))
                rd.fail(where_ + ": morph weight " + std::to_string(t) + " is not a finite float");
        }
        dp_.resize(targets), dn_.resize(targets);
    }

    /// Appends the deltas of one merged primitive of `nv` vertices (zeros where a target gives none); normal
    /// deltas only when the file's normals are kept (`normals`: else they are computed from the morphed mesh).
    void add(const tinygltf::Model& m, const tinygltf::Primitive& p, const std::string& where, std::size_t nv,
             bool normals) {
        if (!set_.targets) return;
        for (std::size_t t = 0; t < set_.targets; ++t) {
            const auto& target = p.targets[t];
            read(m, target, "POSITION", where, t, nv, dp_[t]);
            if (normals) read(m, target, "NORMAL", where, t, nv, dn_[t]);
            for (const auto& kv : target)
                if (kv.first != "POSITION" && kv.first != "NORMAL" && kv.first != "TANGENT") ++dropped_[kv.first];
        }
        any_normals_ = any_normals_ || (normals && has(p, "NORMAL"));
        set_.vertices += nv;
    }

    /// The node's targets (none when it has none, or when they were left out), and the warnings for what was.
    MorphTargets finish(std::vector<std::string>& warnings) {
        if (!set_.targets || !set_.vertices) return {};
        for (const auto& [name, count] : dropped_)
            warnings.push_back(where_ + ": " + std::to_string(count) + " morph target " + name +
                               " deltas left out (only POSITION and NORMAL deltas are applied)");
        for (std::size_t t = 0; t < set_.targets; ++t) {
            set_.positions.insert(set_.positions.end(), dp_[t].begin(), dp_[t].end());
            if (any_normals_) set_.normals.insert(set_.normals.end(), dn_[t].begin(), dn_[t].end());
        }
        return std::move(set_);
    }

private:
    static bool has(const tinygltf::Primitive& p, const char* name) {
        for (const auto& target : p.targets)
            if (target.count(name)) return true;
        return false;
    }

    void read(const tinygltf::Model& m, const std::map<std::string, int>& target, const char* name,
              const std::string& where, std::size_t t, std::size_t nv, std::vector<Vec3>& out) const {
        const auto it = target.find(name);
        const std::string what = where + " morph target " + std::to_string(t) + " " + name;
        // An accessor without a buffer view holds zeros (glTF 2.0 sec. 3.6.2.1), unless it is sparse; exporters
        // often write targets as sparse accessors over such a base.
        const bool in_range =
            it != target.end() && it->second >= 0 && static_cast<std::size_t>(it->second) < m.accessors.size();
        if (it == target.end() || (in_range && m.accessors[static_cast<std::size_t>(it->second)].bufferView < 0 &&
                                   !m.accessors[static_cast<std::size_t>(it->second)].sparse.isSparse)) {
            const std::size_t n = it == target.end() ? nv : rd_.count(it->second);
            if (n != nv)
                rd_.fail(what + ": " + std::to_string(n) + " elements for " + std::to_string(nv) + " vertices");
            out.resize(out.size() + nv, Vec3(0.0f));
            return;
        }
        if (in_range && rd_.count(it->second) != nv)
            rd_.fail(what + ": " + std::to_string(rd_.count(it->second)) + " elements for " + std::to_string(nv) +
                     " vertices");
        const std::vector<float> d = rd_.floats(it->second, what, 3, nv);
        if (d.size() != 3 * nv)
            rd_.fail(what + ": " + std::to_string(d.size() / 3) + " elements for " + std::to_string(nv) + " vertices");
        for (std::size_t v = 0; v < nv; ++v) out.emplace_back(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
    }

    const GltfReader& rd_;
    std::string where_;
    MorphTargets set_;
    std::vector<std::vector<Vec3>> dp_, dn_;
    std::map<std::string, std::size_t> dropped_;
    bool any_normals_ = false;
};

}  // namespace detail

}  // namespace zahir::io
