#pragma once
// Skeleton: a joint hierarchy with rest transforms and inverse bind matrices; global transforms in one pass.

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/core/types.hpp"

namespace zahir {

/// A local transform as glTF stores it: M = T * R * S (glTF 2.0 spec, sec. 3.5.3 "Transformations").
struct Trs {
    Vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm's constructor takes (w, x, y, z)
    Vec3 scale{1.0f};

    glm::mat4 matrix() const {
        const glm::mat3 r = glm::mat3_cast(rotation);
        glm::mat4 m(1.0f);
        for (int c = 0; c < 3; ++c) m[c] = glm::vec4(r[c] * scale[c], 0.0f);
        m[3] = glm::vec4(translation, 1.0f);
        return m;
    }
};

/// The nodes that drive a skin: every joint and every ancestor of one (ancestors that are not joints still move
/// their children: glTF's joint transforms are global in the node tree). Nodes are stored parents first
/// (`parent[i] < i`), so global transforms need one forward pass. Joint j of the skin is node `joints[j]`, with
/// `inverse_bind[j]` taking the bind-pose mesh into that joint's space.
class Skeleton {
public:
    Skeleton() = default;

    /// Nodes in any order: `parents[i]` is node i's parent or invalid_index. Throws std::invalid_argument when the
    /// parents do not form a forest (a cycle) or an index is out of range. Nodes are reordered parents first;
    /// `source_node(i)` tells where node i came from.
    Skeleton(std::span<const Index> parents, std::vector<Trs> rest, std::vector<std::string> names,
             std::span<const Index> joint_nodes, std::vector<glm::mat4> inverse_bind) {
        const std::size_t n = parents.size();
        if (rest.size() != n || names.size() != n)
            throw std::invalid_argument("Skeleton: parents, rest transforms and names differ in length");
        if (inverse_bind.size() != joint_nodes.size())
            throw std::invalid_argument("Skeleton: " + std::to_string(joint_nodes.size()) + " joints but " +
                                        std::to_string(inverse_bind.size()) + " inverse bind matrices");
        for (std::size_t i = 0; i < n; ++i)
            if (parents[i] != invalid_index && parents[i] >= n)
                throw std::invalid_argument("Skeleton: node " + std::to_string(i) + " has parent " +
                                            std::to_string(parents[i]) + " out of range");
        // Topological order by depth-first walks from the roots; a node never reached lies on a cycle.
        std::vector<std::vector<Index>> children(n);
        for (std::size_t i = 0; i < n; ++i)
            if (parents[i] != invalid_index) children[parents[i]].push_back(static_cast<Index>(i));
        std::vector<Index> new_index(n, invalid_index);
        std::vector<Index> stack;
        for (std::size_t r = 0; r < n; ++r) {
            if (parents[r] != invalid_index) continue;
            stack.push_back(static_cast<Index>(r));
            while (!stack.empty()) {
                const Index v = stack.back();
                stack.pop_back();
                new_index[v] = static_cast<Index>(source_.size());
                source_.push_back(v);
                for (auto it = children[v].rbegin(); it != children[v].rend(); ++it) stack.push_back(*it);
            }
        }
        if (source_.size() != n) throw std::invalid_argument("Skeleton: the node parents form a cycle");
        parent_.resize(n);
        rest_.resize(n);
        names_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Index s = source_[i];
            parent_[i] = parents[s] == invalid_index ? invalid_index : new_index[parents[s]];
            rest_[i] = rest[s];
            names_[i] = std::move(names[s]);
        }
        joints_.reserve(joint_nodes.size());
        for (const Index j : joint_nodes) {
            if (j >= n) throw std::invalid_argument("Skeleton: joint node " + std::to_string(j) + " out of range");
            joints_.push_back(new_index[j]);
        }
        inverse_bind_ = std::move(inverse_bind);
        node_of_source_ = std::move(new_index);
    }

    std::size_t num_nodes() const { return parent_.size(); }
    std::size_t num_joints() const { return joints_.size(); }
    std::span<const Index> parents() const { return parent_; }
    std::span<const Trs> rest_pose() const { return rest_; }
    std::span<const std::string> names() const { return names_; }
    std::span<const Index> joints() const { return joints_; }
    std::span<const glm::mat4> inverse_bind() const { return inverse_bind_; }
    /// The caller's index of node i (e.g. the glTF node), and the reverse map.
    Index source_node(Index i) const { return source_[i]; }
    Index node_of_source(Index s) const { return s < node_of_source_.size() ? node_of_source_[s] : invalid_index; }

    /// Global transform of every node for the local transforms `local` (one per node): one pass, parents first.
    void global_transforms(std::span<const Trs> local, std::span<glm::mat4> out) const {
        check_size(local.size(), "local transforms");
        check_size(out.size(), "global transforms");
        for (std::size_t i = 0; i < parent_.size(); ++i)
            out[i] = parent_[i] == invalid_index ? local[i].matrix() : out[parent_[i]] * local[i].matrix();
    }

    /// jointMatrix_j = global(joint_j) * inverseBind_j (glTF 2.0 spec, sec. 3.7.3 "Skins"): the bind-pose mesh
    /// is taken into joint space first, then out with the joint's current global transform.
    void joint_matrices(std::span<const glm::mat4> globals, std::span<glm::mat4> out) const {
        check_size(globals.size(), "global transforms");
        if (out.size() != joints_.size()) throw std::invalid_argument("Skeleton: joint matrix output has wrong size");
        for (std::size_t j = 0; j < joints_.size(); ++j) out[j] = globals[joints_[j]] * inverse_bind_[j];
    }

private:
    void check_size(std::size_t got, const char* what) const {
        if (got != parent_.size())
            throw std::invalid_argument(std::string("Skeleton: ") + std::to_string(got) + " " + what + " for " +
                                        std::to_string(parent_.size()) + " nodes");
    }

    std::vector<Index> parent_;
    std::vector<Trs> rest_;
    std::vector<std::string> names_;
    std::vector<Index> joints_;
    std::vector<glm::mat4> inverse_bind_;
    std::vector<Index> source_;
    std::vector<Index> node_of_source_;
};

}  // namespace zahir
