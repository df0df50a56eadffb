#pragma once
// zahir pose: a skinned glTF mesh deformed at one time of one clip, written as PLY, OBJ or OFF.

#include <span>
#include <string_view>

namespace zahir::cli {

inline constexpr std::string_view pose_help =
    R"(usage: zahir pose FILE.gltf|FILE.glb -o OUT.ply|OUT.obj|OUT.off [options]

Deforms the file's skinned mesh (all primitives of the first skinned mesh node, merged in order) with its
skeleton at one time of one animation, and writes it. Vertices are in the order of the merged glTF
primitives (one per glTF vertex), unless --weld merges those with identical position and skin.

options:
  -o, --output PATH        the mesh to write (.ply with normals, .obj with normals and UVs, .off)
  --animation NAME|INDEX   the clip (default 0; clips without a name are chosen by index)
  --time SECONDS           time in the clip (default 0); past the end the clip loops (see --clamp)
  --clamp                  hold the clip's last pose past its end instead of looping
  --skinning lbs|dqs       linear blend (default) or dual-quaternion skinning
  --bind                   write the bind-pose mesh exactly as stored (ignores --animation and --time)
  --weld                   merge vertices with identical position, joints and weights (a connected mesh)
  --force                  replace OUT if it exists
  --orient MODE            auto (default): reverse closed components wound inward; keep; flip
  --up-axis AXIS           the model's up axis, turned to +Y (default y, glTF's own); OUT is written Y-up
  -h, --help               this text
)";

/// zahir pose: the exit code.
int run_pose(std::span<const std::string_view> argv);

}  // namespace zahir::cli
