#pragma once
// Step 4 of load_gltf: every primitive of every mesh node (triangle lists, strips, fans; indexed or not) merged
// in scene order with its material, attributes, skin weights and morph targets (io/gltf/morph.hpp).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/gltf/images.hpp"
#include "zahir/io/gltf/info.hpp"
#include "zahir/io/gltf/morph.hpp"
#include "zahir/io/gltf/parse.hpp"
#include "zahir/io/gltf/reader.hpp"
#include "zahir/io/gltf/scene.hpp"
#include "zahir/io/gltf/skeleton.hpp"
#include "zahir/surface/skinned_surface.hpp"

namespace zahir::io {

namespace detail {

/// Returns, per glTF node, the index of its morph targets in the model's SkinnedMesh::morphs (invalid_index
/// where it has none).
inline std::vector<Index> gltf_mesh(const ParsedGltf& parsed, const std::filesystem::path& path, const GltfReader& rd,
                                    const GltfSceneNodes& scene, const GltfJoints& joints, GltfFile& out) {
    const tinygltf::Model& m = parsed.model;
    const std::string& file = parsed.file;
    const auto& data_uri_images = parsed.data_uri_images;
    GltfInfo& info = out.info;
    auto& warnings = out.model.warnings;
    const std::vector<Index>& mesh_nodes = scene.mesh_nodes;
    const std::vector<Index>& skin_base = joints.skin_base;
    const std::vector<Index>& rigid_joint = joints.rigid_joint;
    // The mesh: every primitive of every mesh node, in scene order, merged; no vertex is shared between
    // primitives, so each keeps its own components.
    struct Part {
        Index node;  // invalid_index: mesh 0 outside the scene
        std::size_t mesh;
    };
    std::vector<Part> parts;
    for (const Index v : mesh_nodes) parts.push_back({v, static_cast<std::size_t>(m.nodes[v].mesh)});
    if (parts.empty()) parts.push_back({invalid_index, 0});
    SkinnedMesh& sm = out.model.mesh;
    std::size_t sets = 0;
    bool all_normals = true, any_uvs = false;
    for (const Part& part : parts)
        for (const auto& p : m.meshes[part.mesh].primitives) {
            std::size_t s = 0;
            while (p.attributes.count("JOINTS_" + std::to_string(s)) &&
                   p.attributes.count("WEIGHTS_" + std::to_string(s)))
                ++s;
            if (part.node != invalid_index && m.nodes[part.node].skin >= 0) sets = std::max(sets, s);
            all_normals = all_normals && p.attributes.count("NORMAL");
            any_uvs = any_uvs || p.attributes.count("TEXCOORD_0");
        }
    const std::size_t K = info.skinned ? std::max<std::size_t>(1, 4 * sets) : 1;
    sm.influences = K;
    std::vector<Index> material_slot(m.materials.size() + 1, invalid_index);
    std::map<std::size_t, std::shared_ptr<const Image>> decoded_images;  // image index -> pixels (or none)
    std::vector<std::string> image_warnings;
    const auto material_of = [&](int mi) -> Index {
        const std::size_t key = mi >= 0 && static_cast<std::size_t>(mi) < m.materials.size()
                                    ? static_cast<std::size_t>(mi)
                                    : m.materials.size();
        if (mi >= 0 && key == m.materials.size())
            rd.fail("primitive material " + std::to_string(mi) + " does not exist (" +
                    std::to_string(m.materials.size()) + " materials)");
        if (material_slot[key] != invalid_index) return material_slot[key];
        Material mat;
        if (key < m.materials.size()) {
            const auto& g = m.materials[key];
            mat.name = g.name.empty() ? "material " + std::to_string(key) : g.name;
            const auto& f = g.pbrMetallicRoughness.baseColorFactor;
            if (f.size() == 4) mat.diffuse = Vec3(float(f[0]), float(f[1]), float(f[2])), mat.opacity = float(f[3]);
            const int tex = g.pbrMetallicRoughness.baseColorTexture.index;
            if (tex >= 0 && static_cast<std::size_t>(tex) < m.textures.size()) {
                const int img = m.textures[static_cast<std::size_t>(tex)].source;
                if (img >= 0 && static_cast<std::size_t>(img) < m.images.size()) {
                    const auto& im = m.images[static_cast<std::size_t>(img)];
                    // A file texture keeps its path (the renderer reads it); an embedded one (a buffer view or a
                    // data URI) is decoded here, once per image.
                    if (!im.uri.empty() && !im.uri.starts_with("data:")) {
                        mat.diffuse_texture = (path.parent_path() / im.uri).string();
                    } else {
                        const auto ii = static_cast<std::size_t>(img);
                        if (!decoded_images.count(ii))
                            decoded_images[ii] = decode_embedded_image(m, ii, data_uri_images, file, image_warnings);
                        mat.diffuse_image = decoded_images[ii];
                        mat.diffuse_texture.clear();
                    }
                }
            }
        }
        material_slot[key] = static_cast<Index>(sm.materials.size());
        sm.materials.push_back(mat);
        return material_slot[key];
    };
    std::map<std::string, std::size_t> skipped;  // primitive mode -> count
    std::vector<Index> morph_of_node(m.nodes.size(), invalid_index);
    for (const Part& part : parts) {
        const auto& mesh = m.meshes[part.mesh];
        const int skin_index = part.node == invalid_index ? -1 : m.nodes[part.node].skin;
        const std::size_t skin_joints =
            skin_index >= 0 ? m.skins[static_cast<std::size_t>(skin_index)].joints.size() : 0;
        const Index joint_base = skin_index >= 0 ? skin_base[static_cast<std::size_t>(skin_index)] : 0;
        const Index rigid = part.node == invalid_index ? 0 : rigid_joint[part.node];
        GltfMorphBuilder morph(m, rd, part.node, part.mesh, sm.positions.size());
        for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const auto& p = mesh.primitives[pi];
            const std::string where =
                (part.node == invalid_index ? std::string() : "node " + std::to_string(part.node) + " ") + "mesh " +
                std::to_string(part.mesh) + " primitive " + std::to_string(pi);
            const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                static constexpr const char* names[] = {"points", "lines", "line loops", "line strips"};
                ++skipped[mode >= 0 && mode < 4 ? names[mode] : "mode " + std::to_string(mode)];
                continue;
            }
            const auto attr = [&](const char* name) {
                const auto it = p.attributes.find(name);
                return it == p.attributes.end() ? -1 : it->second;
            };
            if (attr("POSITION") < 0) rd.fail(where + ": no POSITION attribute");
            const auto pos = rd.floats(attr("POSITION"), where + " POSITION", 3);
            const std::size_t nv = pos.size() / 3, base = sm.positions.size();
            if (base + nv > (std::size_t{1} << 31)) rd.fail(where + ": too many vertices");
            for (std::size_t v = 0; v < nv; ++v) sm.positions.emplace_back(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
            const auto same_count = [&](const std::vector<float>& f, std::size_t comps, const char* name) {
                if (f.size() != nv * comps)
                    rd.fail(where + " " + name + ": " + std::to_string(f.size() / comps) + " elements for " +
                            std::to_string(nv) + " vertices");
            };
            if (all_normals) {
                const auto n = rd.floats(attr("NORMAL"), where + " NORMAL", 3);
                same_count(n, 3, "NORMAL");
                for (std::size_t v = 0; v < nv; ++v) sm.normals.emplace_back(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
            }
            morph.add(m, p, where, nv, all_normals);
            if (any_uvs) {
                if (attr("TEXCOORD_0") >= 0) {
                    const auto uv = rd.floats(attr("TEXCOORD_0"), where + " TEXCOORD_0", 2);
                    same_count(uv, 2, "TEXCOORD_0");
                    // glTF's v runs down the image; Zahir (like OBJ and OpenGL) has v up.
                    for (std::size_t v = 0; v < nv; ++v) sm.uvs.emplace_back(uv[2 * v], 1.0f - uv[2 * v + 1]);
                } else {
                    sm.uvs.resize(sm.uvs.size() + nv, Vec2(0.0f));
                }
            }
            sm.joints.resize((base + nv) * K, 0);
            sm.weights.resize((base + nv) * K, 0.0f);
            if (skin_index >= 0) {
                for (std::size_t s = 0; 4 * s < K; ++s) {
                    const int ja = attr(("JOINTS_" + std::to_string(s)).c_str());
                    const int wa = attr(("WEIGHTS_" + std::to_string(s)).c_str());
                    if (ja < 0 || wa < 0) break;
                    const auto j = rd.uints(ja, where + " JOINTS_" + std::to_string(s), 4);
                    const auto w = rd.floats(wa, where + " WEIGHTS_" + std::to_string(s), 4);
                    if (j.size() != 4 * nv || w.size() != 4 * nv)
                        rd.fail(where + ": JOINTS_" + std::to_string(s) + "/WEIGHTS_" + std::to_string(s) +
                                " do not have one element per vertex");
                    for (std::size_t v = 0; v < nv; ++v)
                        for (std::size_t k = 0; k < 4; ++k) {
                            const std::uint32_t joint = j[4 * v + k];
                            const float weight = w[4 * v + k];
                            if (joint >= skin_joints && weight != 0.0f)
                                rd.fail(where + " JOINTS_" + std::to_string(s) + ": vertex " + std::to_string(v) +
                                        " names joint " + std::to_string(joint) + ", the skin has " +
                                        std::to_string(skin_joints));
                            sm.joints[(base + v) * K + 4 * s + k] = joint_base + (joint < skin_joints ? joint : 0);
                            sm.weights[(base + v) * K + 4 * s + k] = weight;
                        }
                }
            } else {
                for (std::size_t v = 0; v < nv; ++v)
                    sm.joints[(base + v) * K] = rigid, sm.weights[(base + v) * K] = 1.0f;
            }
            const Index mat = material_of(p.material);
            std::vector<std::uint32_t> idx;
            if (p.indices >= 0) {
                idx = rd.uints(p.indices, where + " indices", 1);
                for (std::size_t i = 0; i < idx.size(); ++i)
                    if (idx[i] >= nv)
                        rd.fail(where + " indices: index " + std::to_string(idx[i]) + " at position " +
                                std::to_string(i) + " is out of range (" + std::to_string(nv) + " vertices)");
            } else {
                idx.resize(nv);
                std::iota(idx.begin(), idx.end(), std::uint32_t{0});
            }
            const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                sm.triangles.push_back(
                    {static_cast<Index>(base + a), static_cast<Index>(base + b), static_cast<Index>(base + c)});
                sm.triangle_material.push_back(mat);
            };
            if (mode == TINYGLTF_MODE_TRIANGLES) {
                if (idx.size() % 3)
                    rd.fail(where + ": " + std::to_string(idx.size()) +
                            (p.indices >= 0 ? " indices" : " non-indexed vertices") + " is not a multiple of 3");
                for (std::size_t i = 0; i < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
            } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                // glTF 2.0 sec. 3.7.2.1: triangle i is (i, i+1, i+2), its first two swapped for odd i.
                for (std::size_t i = 0; i + 2 < idx.size(); ++i)
                    add(idx[i + (i % 2)], idx[i + 1 - (i % 2)], idx[i + 2]);
            } else {
                for (std::size_t i = 1; i + 1 < idx.size(); ++i) add(idx[i], idx[i + 1], idx[0]);
            }
            ++info.primitives;
        }
        MorphTargets targets = morph.finish(warnings);
        if (targets.targets) {
            if (part.node != invalid_index) morph_of_node[part.node] = static_cast<Index>(sm.morphs.size());
            info.morph_targets += targets.targets;
            ++info.morph_meshes;
            sm.morphs.push_back(std::move(targets));
        }
    }
    if (sm.triangles.empty())
        rd.fail(parts.size() == 1 ? "mesh " + std::to_string(parts[0].mesh) + " has no triangles"
                                  : "the scene's meshes have no triangles");
    if (!all_normals) sm.normals.clear();
    info.vertices = sm.positions.size(), info.triangles = sm.triangles.size();
    info.influences = K, info.has_normals = !sm.normals.empty(), info.has_uvs = !sm.uvs.empty();
    warnings.insert(warnings.end(), image_warnings.begin(), image_warnings.end());
    for (const auto& [what, count] : skipped)
        warnings.push_back(std::to_string(count) + " primitives skipped: " + what + " (not triangles)");
    if (info.skinned) {
        const WeightReport wr = normalize_weights(K, sm.joints, sm.weights);
        if (wr.renormalised)
            warnings.push_back(std::to_string(wr.renormalised) +
                               " vertices had weights not summing to 1 (off by more than " +
                               std::to_string(weight_sum_tolerance) + "): normalised");
        if (wr.negative) warnings.push_back(std::to_string(wr.negative) + " vertices had negative weights: set to 0");
        if (wr.unweighted)
            warnings.push_back(std::to_string(wr.unweighted) + " vertices had no weight: bound to joint " +
                               "of their first slot");
    }
    return morph_of_node;
}

}  // namespace detail

}  // namespace zahir::io
