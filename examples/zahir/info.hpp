#pragma once
// zahir info: what a mesh file holds, as one JSON object.

#include <span>
#include <string>
#include <string_view>

#include "orient_input.hpp"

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

/// zahir info: the exit code.
int run_info(std::span<const std::string_view> argv);

}  // namespace zahir::cli
