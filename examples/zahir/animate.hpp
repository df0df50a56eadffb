#pragma once
// zahir animate: steps an animated surface (MD2, a folder of frames, one mesh, or a skinned glTF) through time and
// renders each frame to PNG (one GL context for all of them), into an animated PNG, or writes it as a mesh.
// The loop is run_frames (frame_steps.hpp); each frame is drawn by render_frame below, the one place a later
// pass (e.g. lines) joins the picture.

#include <span>
#include <string>
#include <string_view>

#include "render.hpp"

namespace zahir::cli {

inline const std::string animate_help =
    std::string(R"(usage: zahir animate FILE (-o DIR | --apng OUT.png | --gif OUT.gif) [options]
       zahir animate FILE -o DIR --mesh ply|obj|off [options]

Steps FILE through time and renders each frame offscreen (EGL) in one style: DIR/frame_0000.png,
frame_0001.png, ..., and/or one animated PNG (APNG) or GIF with every frame. With --mesh each frame is written as a
mesh instead. A progress bar goes to stderr when it is a terminal.
FILE is a .md2 model, a .gltf/.glb with a skinned mesh, a folder of frame files with identical connectivity
(.obj/.off/.ply/.stl in name order), or a single mesh file (one keyframe).

The camera stays fixed over the animation: it frames the smallest sphere found around the bounding spheres of
all the frames written (so the model stays in the picture as it moves), seen from --azimuth/--elevation, or
--eye/--target/--up. An MD2 (Z-up by format, facing +X) is turned Y-up, so it stands facing +X (--azimuth 90
looks at its front); --up-axis names another file's up. --mesh frames are written turned the same way (a note
says so), so they load standing as the pictures show them. An MD2 skin beside the model and a glTF base-colour texture (a file or embedded) are
used by --style textured.

options:
  -o, --output DIR            folder for the frames (created when missing)
  --apng OUT.png              also (or instead of DIR) write the frames as one animated PNG that loops
  --gif OUT.gif               also (or instead of DIR) write the frames as one looping GIF: 256 colours a
                              frame (median cut when a frame has more), delays in 1/100 s (browsers slow
                              rates above 50 fps)
  --style STYLE               phong (default), gooch, toon, textured, normals, depth, edges, lines, hatching
                              (as render)
  --mesh EXT                  write each frame as a .ply, .obj or .off mesh instead of rendering
  --animation NAME            MD2: one of the model's animations (default: every frame);
                              glTF: a clip's name or 0-based index (default 0)
  --fps N                     frames per second to write (default: the animation's; 10 for MD2, 30 for glTF)
  --duration S | --frames N   how much to write (default: one pass of the animation)
  --interpolation KIND        keyframes: linear (default) or catmull-rom
  --skinning lbs|dqs          glTF: linear blend (default) or dual-quaternion skinning
  --clamp                     hold the last key instead of looping
  --source-fps N              frame rate of a folder of frame files (default 24)
  --force                     replace existing frame files, OUT.png and OUT.gif
  --print-pipeline            print the pipeline file (zahir run) that writes the same files, and write nothing
)") +
    std::string(render_common_help);

/// zahir animate: the exit code.
int run_animate(std::span<const std::string_view> argv);

}  // namespace zahir::cli
