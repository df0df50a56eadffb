#pragma once
// zahir animate: steps a keyframe surface through time and writes one file per frame.
// Until the renderer is on this branch, the frames are meshes (--mesh EXT); the PNG pass plugs into the same
// run_frames callback (frame_steps.hpp).

#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include <unistd.h>

#include "cli.hpp"
#include "frame_steps.hpp"
#include "keyframe_input.hpp"
#include "zahir/io/write_mesh.hpp"

namespace zahir::cli {

inline constexpr std::string_view animate_help = R"(usage: zahir animate FILE -o DIR [--animation NAME] [--fps N] [--duration S | --frames N]
                     [--interpolation linear|catmull-rom] [--clamp] --mesh ply|obj|off

Steps FILE (.md2, a folder of frame files, or one mesh) through time and writes DIR/frame_0000.EXT,
frame_0001.EXT, ... with a progress bar on stderr when it is a terminal.
Rendered PNG frames arrive with the renderer; today each frame is written as a mesh (--mesh).

options:
  -o, --output DIR            folder for the frames (created when missing)
  --animation NAME            one of the model's animations; default: every frame
  --fps N                     frames per second to write (default: the animation's, 10 for MD2)
  --duration S | --frames N   how much to write (default: one pass of the animation)
  --interpolation KIND        linear (default) or catmull-rom
  --clamp                     hold the last key instead of looping
  --mesh EXT                  write each frame as a .ply, .obj or .off mesh
  --source-fps N              frame rate of a folder of frame files (default 24)
  --force                     replace existing frame files
  -h, --help                  this text
)";

inline int run_animate(std::span<const std::string_view> argv) {
    Args args("animate", argv);
    if (args.help()) {
        std::cout << animate_help;
        return exit_ok;
    }
    auto out = args.value("-o");
    if (const auto o = args.value("--output")) out = o;
    const auto animation = args.value("--animation");
    const auto fps = args.number<double>("--fps");
    const auto duration = args.number<double>("--duration");
    const auto frames = args.number<long long>("--frames");
    const std::string interpolation = args.value("--interpolation").value_or("linear");
    const bool clamp = args.flag("--clamp");
    const auto mesh = args.value("--mesh");
    const double source_fps = args.number<double>("--source-fps").value_or(24.0);
    const bool force = args.flag("--force");
    const auto files = args.finish();
    if (files.empty()) throw UsageError("animate: missing FILE");
    if (files.size() > 1) throw UsageError("animate: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("animate: missing -o DIR");
    if (!mesh) throw UsageError("animate: rendered frames need the renderer; for now pass --mesh ply|obj|off");
    if (*mesh != "ply" && *mesh != "obj" && *mesh != "off")
        throw UsageError("animate: --mesh must be ply, obj or off, got '" + *mesh + "'");
    if (!(source_fps > 0.0) || !std::isfinite(source_fps)) throw UsageError("animate: --source-fps must be positive");
    const std::filesystem::path inputs[] = {files[0]};

    std::vector<std::string> warnings;
    AnyKeyframes any = make_keyframe_surface(load_keyframe_input(files[0], source_fps, warnings), interpolation);
    std::visit(
        [&](auto& s) {
            select_animation(s, animation);
            s.set_time_mode(clamp ? TimeMode::clamp : TimeMode::loop);
            const FrameSchedule schedule = make_schedule(s.duration(), clamp, s.animation().fps, fps, duration, frames);
            ProgressBar progress(std::cerr, schedule.count, isatty(STDERR_FILENO) == 1);
            run_frames(schedule, *out, *mesh, inputs, force, progress,
                       [&](std::size_t, double t, const std::filesystem::path& path) {
                           s.set_time(t);
                           io::write_mesh(path, s);
                       });
            std::cout << "wrote " << schedule.count << " frames of '" << s.animation().name << "' to " << *out
                      << " (" << schedule.fps << " fps)\n";
        },
        any);
    for (const auto& w : warnings) std::cerr << "zahir: warning: " << w << "\n";
    return exit_ok;
}

}  // namespace zahir::cli
