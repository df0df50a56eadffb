#pragma once
// Step 3 of load_gltf: the joints (every used skin's, then one per rigid mesh node) and the skeleton of
// those joints and all their ancestors.

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/gltf/info.hpp"
#include "zahir/io/gltf/reader.hpp"
#include "zahir/io/gltf/scene.hpp"
#include "zahir/surface/skeleton.hpp"

namespace zahir::io {

namespace detail {

/// Where the scene's nodes went in the skeleton.
struct GltfJoints {
    std::vector<Index> skin_base;    // per skin: its first joint, or invalid_index when unused
    std::vector<Index> rigid_joint;  // per node: the joint of a rigid mesh node, else invalid_index
    std::vector<Index> local;        // per node: its skeleton input index, or invalid_index
    std::vector<Index> members;      // the skeleton's nodes, in input order
};

inline GltfJoints gltf_skeleton(const tinygltf::Model& m, const GltfReader& rd, const GltfSceneNodes& scene,
                                GltfFile& out) {
    const std::size_t nn = m.nodes.size();
    GltfInfo& info = out.info;
    const std::vector<Index>& parent = scene.parent;
    const std::vector<Index>& mesh_nodes = scene.mesh_nodes;
    // The joints: every used skin's, in order of first use (skinned vertices follow their joints; a skinned
    // mesh node's own transform does not apply, glTF 2.0 sec. 3.7.3), then one per rigid mesh node, with an
    // identity inverse bind matrix, so that its vertices follow the node's global transform (animated or not).
    std::vector<Index> joint_nodes;  // glTF node of each joint
    std::vector<glm::mat4> ibm;
    std::vector<Index> skin_base(m.skins.size(), invalid_index);
    std::vector<Index> rigid_joint(nn, invalid_index);
    for (const Index v : mesh_nodes) {
        const int skin_index = m.nodes[v].skin;
        if (skin_index < 0 || skin_base[static_cast<std::size_t>(skin_index)] != invalid_index) continue;
        const auto& skin = m.skins[static_cast<std::size_t>(skin_index)];
        if (skin.joints.empty()) rd.fail("skin " + std::to_string(skin_index) + " has no joints");
        skin_base[static_cast<std::size_t>(skin_index)] = static_cast<Index>(joint_nodes.size());
        for (std::size_t j = 0; j < skin.joints.size(); ++j) {
            const int node = skin.joints[j];
            if (node < 0 || static_cast<std::size_t>(node) >= nn)
                rd.fail("skin " + std::to_string(skin_index) + ": joint " + std::to_string(j) + " is node " +
                        std::to_string(node) + ", which is not in the node tree (" + std::to_string(nn) + " nodes)");
            joint_nodes.push_back(static_cast<Index>(node));
        }
        std::vector<glm::mat4> skin_ibm(skin.joints.size(), glm::mat4(1.0f));
        if (skin.inverseBindMatrices >= 0) {
            const auto f =
                rd.floats(skin.inverseBindMatrices, "skin " + std::to_string(skin_index) + " inverseBindMatrices", 16);
            if (f.size() / 16 < skin.joints.size())
                rd.fail("skin " + std::to_string(skin_index) + ": " + std::to_string(f.size() / 16) +
                        " inverse bind matrices for " + std::to_string(skin.joints.size()) + " joints");
            for (std::size_t j = 0; j < skin.joints.size(); ++j) std::memcpy(&skin_ibm[j][0][0], f.data() + 16 * j, 64);
        }
        ibm.insert(ibm.end(), skin_ibm.begin(), skin_ibm.end());
        ++info.skins_used;
    }
    info.skinned = info.skins_used > 0;
    for (const Index v : mesh_nodes)
        if (m.nodes[v].skin < 0) {
            rigid_joint[v] = static_cast<Index>(joint_nodes.size());
            joint_nodes.push_back(v);
            ibm.emplace_back(1.0f);
        }
    if (joint_nodes.size() > 65536)
        rd.fail(std::to_string(joint_nodes.size()) +
                " joints in the scene (skins and rigid mesh nodes; 65536 supported)");

    // The skeleton: every joint and all its ancestors.
    std::vector<Index> local(nn, invalid_index);  // glTF node -> skeleton input index
    std::vector<Index> members;
    for (const Index j : joint_nodes) {
        std::size_t steps = 0;
        for (Index v = j; v != invalid_index && local[v] == invalid_index; v = parent[v]) {
            if (++steps > nn) rd.fail("the node tree has a cycle through node " + std::to_string(j));
            local[v] = static_cast<Index>(members.size());
            members.push_back(v);
        }
    }
    std::vector<Index> sk_parent;
    std::vector<Trs> sk_rest;
    std::vector<std::string> sk_names;
    std::vector<Index> sk_joints;
    if (members.empty()) {  // mesh 0 outside the scene: one identity joint
        sk_parent = {invalid_index}, sk_rest = {Trs{}}, sk_names = {"(mesh)"}, sk_joints = {0};
        ibm = {glm::mat4(1.0f)};
    } else {
        for (const Index v : members) {
            sk_parent.push_back(parent[v] == invalid_index ? invalid_index : local[parent[v]]);
            sk_rest.push_back(node_trs(m.nodes[v]));
            sk_names.push_back(m.nodes[v].name.empty() ? "node " + std::to_string(v) : m.nodes[v].name);
        }
        for (const Index j : joint_nodes) sk_joints.push_back(local[j]);
    }
    try {
        out.model.skeleton = Skeleton(sk_parent, sk_rest, sk_names, sk_joints, ibm);
    } catch (const std::invalid_argument& e) {
        rd.fail(e.what());
    }
    const Skeleton& sk = out.model.skeleton;
    info.joints = sk.num_joints();
    for (const Index j : sk.joints()) info.joint_names.push_back(sk.names()[j]);
    return {std::move(skin_base), std::move(rigid_joint), std::move(local), std::move(members)};
}

}  // namespace detail

}  // namespace zahir::io
