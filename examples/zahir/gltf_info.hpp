#pragma once
// zahir info on .gltf/.glb: the skinned mesh, its skeleton and its animations, as one JSON object.

#include <filesystem>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "summary.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/io/json.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/skinned_up_axis.hpp"

namespace zahir::cli {

inline bool is_gltf_path(const std::filesystem::path& path) {
    const std::string ext = io::detail::lowercase(path.extension().string());
    return ext == ".gltf" || ext == ".glb";
}

inline int run_gltf_info(const std::string& file, UpAxis up) {
    io::GltfFile f = io::load_gltf(file);
    to_y_up(up, f.model);
    const io::GltfInfo info = f.info;
    const std::vector<std::string> warnings = f.model.warnings;
    const SkinnedSurface<LinearBlend> welded(std::move(f.model), Welding::exact);
    const MeshReport report = analyze(welded);

    io::JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", file).field("format", info.format);
    json.field("nodes", info.nodes).field("meshes", info.meshes).field("skins", info.skins);
    json.field("materials", info.materials).field("textures", info.textures).field("images", info.images);
    json.field("mesh_node", info.mesh_node).field("mesh_nodes", info.mesh_nodes).field("skins_used", info.skins_used);
    json.field("primitives", info.primitives).field("morph_targets", info.morph_targets);
    json.field("morph_meshes", info.morph_meshes).field("animates_weights", info.animates_weights);
    json.field("vertices", info.vertices).field("faces", info.triangles);
    json.field("welded_vertices", welded.num_vertices()).field("components", report.components);
    write_orientation(json, orientation(welded));
    write_up_axis(json, up);
    json.field("has_normals", info.has_normals).field("has_uvs", info.has_uvs);
    json.field("skinned", info.skinned).field("joints", info.joints).field("influences", info.influences);
    json.key("joint_names").begin_array();
    for (const auto& n : info.joint_names) json.value(n);
    json.end_array();
    json.key("animations").begin_array();
    for (std::size_t i = 0; i < info.animations.size(); ++i) {
        const auto& a = info.animations[i];
        json.begin_object().field("index", i).field("name", a.name).field("duration", a.duration);
        json.field("channels", a.channels).field("samplers", a.samplers).field("weight_channels", a.weight_channels);
        json.field("ignored_channels", a.ignored_channels);
        json.end_object();
    }
    json.end_array();
    json.key("warnings").begin_array();
    for (const auto& w : warnings) json.value(w);
    json.end_array();
    json.end_object();
    return exit_ok;
}

}  // namespace zahir::cli
