#pragma once
// Step 2 of load_gltf: the node tree (one parent each, children in range) and the default scene's mesh nodes,
// depth first; and a node's rest transform.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/gltf/info.hpp"
#include "zahir/io/gltf/reader.hpp"
#include "zahir/surface/skeleton.hpp"

namespace zahir::io {

namespace detail {

inline Trs node_trs(const tinygltf::Node& n) {
    Trs t;
    if (n.matrix.size() == 16) {
        // A matrix node: T * R * S recovered by columns (a shear, which glTF forbids in node matrices, is lost).
        glm::mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(n.matrix[static_cast<std::size_t>(4 * c + r)]);
        t.translation = Vec3(m[3]);
        Vec3 s(glm::length(Vec3(m[0])), glm::length(Vec3(m[1])), glm::length(Vec3(m[2])));
        if (glm::determinant(glm::mat3(m)) < 0.0f) s.x = -s.x;
        glm::mat3 r;
        for (int c = 0; c < 3; ++c) r[c] = s[c] != 0.0f ? Vec3(m[c]) / s[c] : Vec3(c == 0, c == 1, c == 2);
        t.rotation = glm::normalize(glm::quat_cast(r));
        t.scale = s;
        return t;
    }
    if (n.translation.size() == 3)
        t.translation = Vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
    if (n.rotation.size() == 4)  // glTF stores XYZW
        t.rotation = glm::normalize(
            glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) t.scale = Vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2]));
    return t;
}

/// The node tree and the mesh nodes of the default scene, in scene order.
struct GltfSceneNodes {
    std::vector<Index> parent;      // per node; invalid_index for a root
    std::vector<Index> mesh_nodes;  // depth first from the scene's roots
};

inline GltfSceneNodes gltf_scene_nodes(const tinygltf::Model& m, const GltfReader& rd, GltfFile& out) {
    const std::size_t nn = m.nodes.size();
    GltfInfo& info = out.info;
    // The node tree: each node has at most one parent, children in range.
    std::vector<Index> parent(nn, invalid_index);
    for (std::size_t i = 0; i < nn; ++i)
        for (const int c : m.nodes[i].children) {
            if (c < 0 || static_cast<std::size_t>(c) >= nn)
                rd.fail("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist (" +
                        std::to_string(nn) + " nodes)");
            if (parent[static_cast<std::size_t>(c)] != invalid_index)
                rd.fail("node " + std::to_string(c) + " has two parents (nodes " +
                        std::to_string(parent[static_cast<std::size_t>(c)]) + " and " + std::to_string(i) + ")");
            parent[static_cast<std::size_t>(c)] = static_cast<Index>(i);
        }

    // The default scene (every root node when the file has no scene), walked depth first: its mesh nodes.
    std::vector<std::vector<Index>> children(nn);
    for (std::size_t i = 0; i < nn; ++i)
        for (const int c : m.nodes[i].children) children[i].push_back(static_cast<Index>(c));
    std::vector<Index> roots;
    if (!m.scenes.empty()) {
        const std::size_t si = m.defaultScene >= 0 ? static_cast<std::size_t>(m.defaultScene) : 0;
        if (si >= m.scenes.size())
            rd.fail("default scene " + std::to_string(si) + " does not exist (" + std::to_string(m.scenes.size()) +
                    " scenes)");
        for (const int r : m.scenes[si].nodes) {
            if (r < 0 || static_cast<std::size_t>(r) >= nn)
                rd.fail("scene " + std::to_string(si) + ": node " + std::to_string(r) + " does not exist (" +
                        std::to_string(nn) + " nodes)");
            roots.push_back(static_cast<Index>(r));
        }
    } else {
        for (std::size_t i = 0; i < nn; ++i)
            if (parent[i] == invalid_index) roots.push_back(static_cast<Index>(i));
    }
    std::vector<Index> mesh_nodes;
    {
        std::vector<char> seen(nn, 0);  // a node twice in the scene (listed as a root and as a child) counts once
        std::vector<Index> stack(roots.rbegin(), roots.rend());
        while (!stack.empty()) {
            const Index v = stack.back();
            stack.pop_back();
            if (seen[v]) continue;
            seen[v] = 1;
            const auto& node = m.nodes[v];
            if (node.mesh >= 0) {
                if (static_cast<std::size_t>(node.mesh) >= m.meshes.size())
                    rd.fail("node " + std::to_string(v) + ": mesh " + std::to_string(node.mesh) + " does not exist (" +
                            std::to_string(m.meshes.size()) + " meshes)");
                if (node.skin >= 0 && static_cast<std::size_t>(node.skin) >= m.skins.size())
                    rd.fail("node " + std::to_string(v) + ": skin " + std::to_string(node.skin) + " does not exist (" +
                            std::to_string(m.skins.size()) + " skins)");
                mesh_nodes.push_back(v);
            }
            for (auto it = children[v].rbegin(); it != children[v].rend(); ++it) stack.push_back(*it);
        }
    }
    auto& warnings = out.model.warnings;
    if (mesh_nodes.empty() && m.meshes.empty()) rd.fail("no mesh");
    if (mesh_nodes.empty())
        warnings.push_back("no node of the default scene has a mesh: mesh 0 loaded as it is stored, unanimated");
    info.mesh_node = mesh_nodes.empty() ? std::string() : m.nodes[mesh_nodes[0]].name;
    info.mesh_nodes = mesh_nodes.size();
    return {std::move(parent), std::move(mesh_nodes)};
}

}  // namespace detail

}  // namespace zahir::io
