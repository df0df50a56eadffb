#pragma once
// A skinned model turned so that its file's up axis points up along +Y (surface/up_axis.hpp for the axes).

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "zahir/surface/skinned_surface.hpp"
#include "zahir/surface/up_axis.hpp"

namespace zahir {

/// A skinned model turned as a whole: the bind mesh and its morph targets' deltas are rotated (R p, R d), each
/// inverse bind matrix becomes IB R^-1, and a new root node holding R is put above the skeleton's roots, so every
/// global transform becomes R G and every joint matrix R G IB R^-1: the posed mesh is the original's turned by R,
/// at any time of any clip. The new root is not animated; clip channels are moved to the nodes' new indices. The
/// skeleton's source_node() then maps to the previous skeleton's node indices (the new root has index num_nodes()
/// of that one).
inline void to_y_up(UpAxis up, SkinnedModel& model) {
    if (up == UpAxis::y) return;
    to_y_up(up, model.mesh.positions);
    to_y_up(up, model.mesh.normals);
    for (MorphTargets& m : model.mesh.morphs) to_y_up(up, m.positions), to_y_up(up, m.normals);
    const Skeleton& old = model.skeleton;
    const std::size_t n = old.num_nodes();
    const auto column = [&](int c) { return to_y_up(up, Vec3(c == 0, c == 1, c == 2)); };
    glm::mat4 r(1.0f), r_inverse(1.0f);
    for (int c = 0; c < 3; ++c) r[c] = glm::vec4(column(c), 0.0f);
    for (int c = 0; c < 3; ++c) r_inverse[c] = glm::vec4(from_y_up(up, Vec3(c == 0, c == 1, c == 2)), 0.0f);
    std::vector<Index> parents(old.parents().begin(), old.parents().end());
    for (Index& p : parents)
        if (p == invalid_index) p = static_cast<Index>(n);
    parents.push_back(invalid_index);
    std::vector<Trs> rest(old.rest_pose().begin(), old.rest_pose().end());
    Trs root;
    root.rotation = glm::normalize(glm::quat_cast(glm::mat3(r)));
    rest.push_back(root);
    std::vector<std::string> names(old.names().begin(), old.names().end());
    names.emplace_back("(up axis " + std::string(up_axis_name(up)) + " to +Y)");
    std::vector<glm::mat4> inverse_bind(old.inverse_bind().begin(), old.inverse_bind().end());
    for (glm::mat4& m : inverse_bind) m = m * r_inverse;
    Skeleton turned(parents, std::move(rest), std::move(names), old.joints(), std::move(inverse_bind));
    for (Clip& clip : model.clips)
        for (Channel& c : clip.channels)
            c.node = c.node < n ? turned.node_of_source(c.node) : invalid_index;  // out of range stays ignored
    model.skeleton = std::move(turned);
}

}  // namespace zahir
