#pragma once
// What a glTF file holds (GltfInfo, for `zahir info` and for users choosing a clip) and what load_gltf returns.

#include <cstddef>
#include <string>
#include <vector>

#include "zahir/surface/skinned_surface.hpp"

namespace zahir::io {

/// What the file holds, for `zahir info` and for users choosing a clip.
struct GltfInfo {
    struct Animation {
        std::string name;
        float duration = 0.0f;     // seconds, the latest key time
        std::size_t channels = 0;  // in the file
        std::size_t samplers = 0;
        std::size_t weight_channels = 0;   // morph weights applied
        std::size_t ignored_channels = 0;  // nodes that move no mesh, or weights of nodes without morph targets
    };
    std::string format;  // "gltf" or "glb"
    std::size_t nodes = 0, meshes = 0, skins = 0, materials = 0, textures = 0, images = 0;
    std::size_t primitives = 0;  // loaded (triangles, strips, fans), merged in scene order
    std::size_t vertices = 0, triangles = 0;
    std::size_t mesh_nodes = 0;     // nodes of the default scene with a mesh, all loaded
    std::size_t skins_used = 0;     // skins of those nodes
    std::size_t morph_targets = 0;  // in the loaded mesh nodes, applied (summed over the nodes)
    std::size_t morph_meshes = 0;   // mesh nodes with morph targets
    bool animates_weights = false;  // some clip animates the weights of a node with morph targets
    bool skinned = false;           // some mesh node has a skin (rigid mesh nodes follow their node's transform)
    std::string mesh_node;          // name of the first mesh node
    std::size_t joints = 0, influences = 0;
    bool has_normals = false, has_uvs = false;
    std::vector<std::string> joint_names;
    std::vector<Animation> animations;
};

struct GltfFile {
    SkinnedModel model;
    GltfInfo info;
};

}  // namespace zahir::io
