#pragma once
// zahir info for MD2 models: frames, animations, skins and OpenGL commands beside the usual mesh facts.

#include <filesystem>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "keyframe_input.hpp"
#include "summary.hpp"
#include "zahir/io/json.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/surface/mesh_report.hpp"

namespace zahir::cli {

/// Prints the JSON object of `zahir info` for an MD2 file.
inline int run_info_md2(const std::string& file, UpAxis up) {
    io::Md2Options options;
    options.up_axis = up;
    const io::LoadedMd2 loaded = io::load_md2(file, options);
    const auto& f = loaded.file;
    const LinearKeyframes s(loaded.model);
    const MeshReport report = analyze(s);
    const auto& build = s.build_report();
    std::vector<std::string> warnings = loaded.warnings;
    if (build.dropped_non_manifold)
        warnings.push_back(std::to_string(build.dropped_non_manifold) +
                           " triangles dropped: OpenMesh refused them (complex edge or non-manifold vertex)");
    if (build.dropped_repeated_vertex)
        warnings.push_back(std::to_string(build.dropped_repeated_vertex) +
                           " triangles dropped: they name the same vertex twice");
    for (auto& w : describe_problems(report)) warnings.push_back(std::move(w));

    io::JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", file).field("format", "md2");
    json.field("vertices", report.vertices).field("faces", report.faces);
    // Vertices beyond the file's are copies made so that no triangle is dropped (their count is in warnings).
    json.field("file_vertices", std::size_t(f.header.num_xyz));
    json.field("duplicated_vertices", loaded.model.source_vertex.empty()
                                          ? std::size_t{0}
                                          : loaded.model.source_vertex.size() - std::size_t(f.header.num_xyz));
    json.field("file_triangles", f.triangles.size());
    json.field("boundary_edges", report.boundary_edges).field("components", report.components);
    write_orientation(json, orientation(s));
    json.field("has_uvs", s.has_uvs()).field("texture_coordinates", f.st.size());
    write_up_axis(json, up);
    json.field("frames", f.frames.size());
    json.key("frame_names").begin_array();
    for (const auto& fr : f.frames) json.value(fr.name);
    json.end_array();
    json.key("animations").begin_array();
    for (const auto& a : s.animations()) {
        json.begin_object().field("name", a.name).field("first_frame", std::size_t{a.first_frame});
        json.field("frames", std::size_t{a.frame_count}).field("fps", a.fps).end_object();
    }
    json.end_array();
    json.key("skins").begin_array();
    for (const auto& k : f.skins) json.value(k);
    json.end_array();
    json.key("skin_size").begin_array().value(int{f.header.skin_width}).value(int{f.header.skin_height}).end_array();
    if (loaded.skin_path) json.field("skin_image", loaded.skin_path->string());
    json.field("skin_decoded", loaded.skin.has_value());
    std::size_t strips = 0, fans = 0;
    for (const auto& c : f.gl_commands) ++(c.fan ? fans : strips);
    json.key("gl_commands").begin_object().field("words", std::size_t(f.header.num_glcmds));
    json.field("strips", strips).field("fans", fans).end_object();
    write_geometry_summary(json, s, report);
    write_dirty(json, report, build, [] {});
    json.key("warnings").begin_array();
    for (const auto& w : warnings) json.value(w);
    json.end_array();
    json.end_object();
    return exit_ok;
}

}  // namespace zahir::cli
