#pragma once
// zahir info: what a mesh file holds, as one JSON object.

#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "gltf_info.hpp"
#include "md2_info.hpp"
#include "orient_input.hpp"
#include "summary.hpp"
#include "zahir/io/json.hpp"
#include "zahir/io/load.hpp"

namespace zahir::cli {

inline const std::string info_help =
    std::string(R"(usage: zahir info [options] FILE

Loads FILE (.obj with .mtl, .off, .ply ASCII or binary, .stl ASCII or binary, .md2, .gltf, .glb) and prints
one JSON object:
  file, format, vertices, faces, boundary_edges, components, materials (names), has_uvs,
  bbox {min, max}, bounding_sphere {center, radius} (smallest enclosing sphere, Welzl),
  feature_size (RTSC: min(0.01 / 10th-percentile |k|, 0.05 * bounding radius), model units),
  feature_size_definition,
  dirty {degenerate_faces, duplicate_vertices, isolated_vertices, non_manifold_triangles_dropped,
         repeated_vertex_triangles_dropped, polygons_triangulated, welded_vertices},
  orientation ("outward" | "inward" | "mixed" | "open": closed components by the sign of their volume, as
  the file winds them; "open" when none is closed), orientation_components {outward, inward, open},
  reversed_faces (by --orient),
  up_axis (the file's: y unless --up-axis says), axis_conversion (what turned it to +Y on load: none, or
  for z the text (x, y, z) -> (x, z, -y); the geometry is reported after it),
  warnings (list of strings: problems that did not stop the load).
Vertex order is the file's; polygons are triangulated; OpenMesh refuses non-manifold triangles,
which are counted and reported.
For .md2 models the object adds frames, frame_names, animations [{name, first_frame, frames, fps}],
skins, skin_size, skin_image, skin_decoded, texture_coordinates, file_triangles, gl_commands; geometry is frame 0's
(orientation too, of the triangles as Zahir winds them after loading). An MD2 is Z-up by format: up_axis "z",
turned Y-up on load (axis_conversion: (x, y, z) -> (x, z, -y)), so it stands as the pictures show it.

options:
  --weld     merge vertices at identical positions before building the mesh
)") +
    std::string(orient_help) + std::string(up_axis_help) +
    R"(  -h, --help this text
)"
    "\nFor .gltf and .glb (glTF 2.0) the object holds instead: file, format, nodes, meshes, skins, materials,\n"
    "textures, images, mesh_node (the first), mesh_nodes and skins_used (of the default scene, all loaded),\n"
    "primitives, morph_targets and morph_meshes (applied: the targets summed over the mesh nodes that have them),\n"
    "animates_weights (some clip animates morph weights), vertices and faces (glTF primitives merged),\n"
    "welded_vertices and components (vertices with identical position, skin and morph deltas merged), orientation\n"
    "and orientation_components (of the welded bind pose, as for other formats), up_axis and axis_conversion,\n"
    "has_normals, has_uvs, skinned, joints, influences, joint_names, animations [{index, name, duration, channels,\n"
    "samplers, weight_channels, ignored_channels}], warnings.\n";

inline int run_info(std::span<const std::string_view> argv) {
    Args args("info", argv);
    if (args.help()) {
        std::cout << info_help;
        return exit_ok;
    }
    io::LoadOptions options;
    options.weld = args.flag("--weld");
    const InputOptions input = parse_input_options(args);
    options.orient = input.orient;
    const auto files = args.finish();
    if (files.empty()) throw UsageError("info: missing FILE");
    if (files.size() > 1) throw UsageError("info: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    const std::string& file = files[0];
    options.up_axis = up_axis_of(file, input);
    if (is_md2_path(file)) return run_info_md2(file, options.up_axis);
    if (is_gltf_path(file)) return run_gltf_info(file, options.up_axis);

    const auto loaded = io::load_surface(file, options);
    const auto& s = loaded.surface;
    const MeshReport report = analyze(s);
    const auto& build = s.build_report();
    const std::string ext = io::detail::lowercase(std::filesystem::path(file).extension().string());

    io::JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", file).field("format", ext.empty() ? std::string("unknown") : ext.substr(1));
    json.field("vertices", report.vertices).field("faces", report.faces);
    json.field("boundary_edges", report.boundary_edges).field("components", report.components);
    json.key("materials").begin_array();
    for (const auto& m : s.materials()) json.value(m.name);
    json.end_array();
    json.field("has_uvs", s.has_uvs());
    write_up_axis(json, options.up_axis);
    // As the file winds its faces (before --orient): closed components by the sign of their volume.
    write_orientation(json, loaded.orientation);
    json.field("reversed_faces", loaded.reversed_faces);
    write_geometry_summary(json, s, report);
    write_dirty(json, report, build, [&] {
        json.field("polygons_triangulated", build.non_triangles);
        json.field("welded_vertices", loaded.welded);
    });
    json.key("warnings").begin_array();
    for (const auto& w : loaded.warnings) json.value(w);
    json.end_array();
    json.end_object();
    return exit_ok;
}

}  // namespace zahir::cli
