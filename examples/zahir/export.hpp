#pragma once
// zahir export: a keyframe surface as it is at one time (or one keyframe), written as PLY, OBJ or OFF.

#include <span>
#include <string_view>

namespace zahir::cli {

inline constexpr std::string_view export_help =
    R"(usage: zahir export FILE [--animation NAME] [--time S | --frame N] -o OUT

Writes FILE's surface as it is at one instant: positions and normals after interpolation (.ply carries
nx ny nz, .obj writes vn and, when FILE has texture coordinates, vt per corner; .off has positions only).
FILE is a .md2 model, a folder of frame files with identical connectivity (.obj/.off/.ply/.stl, taken in
name order: frame_0000.obj, frame_0001.obj, ...), a single mesh file (one keyframe), or a .gltf/.glb with a
skinned mesh (linear-blend skinned; vertices in the order of its merged primitives, as 'zahir pose' writes).

options:
  -o, --output OUT            .ply, .obj or .off (by extension)
  --animation NAME            one of the model's animations (see 'zahir info'); default: every frame;
                              glTF: a clip's name or 0-based index (default 0)
  --time S                    seconds into the animation (default 0); loops unless --clamp
  --frame N                   keyframe N of the animation (0-based), exactly
  --interpolation KIND        linear (default) or catmull-rom
  --clamp                     hold the first and last keys instead of looping
  --fps N                     frame rate of a folder of frames (default 24; MD2 animates at 10)
  --force                     replace OUT if it exists
  --print-pipeline            print the pipeline file (zahir run) that writes the same bytes, and write nothing
  --orient MODE               auto (default): reverse closed components wound inward; keep; flip
  --up-axis AXIS              the model's up axis, turned to +Y (default: z for .md2, y otherwise); OUT is
                              written Y-up, so it loads standing as the pictures of FILE show it
  -h, --help                  this text
)";

/// zahir export: the exit code.
int run_export(std::span<const std::string_view> argv);

}  // namespace zahir::cli
