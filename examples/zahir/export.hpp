#pragma once
// zahir export: a keyframe surface as it is at one time (or one keyframe), written as PLY, OBJ or OFF.

#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include "cli.hpp"
#include "gltf_info.hpp"
#include "keyframe_input.hpp"
#include "print_pipeline.hpp"
#include "skinned_input.hpp"
#include "zahir/io/write_mesh.hpp"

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

/// export on a skinned glTF: the clip --animation names (name or index, default 0) at --time, vertices in the
/// order of the merged glTF primitives (as `pose` writes them), linear-blend skinned.
inline int export_gltf(const std::filesystem::path& input, const std::filesystem::path& output,
                       const std::optional<std::string>& animation, std::optional<double> time,
                       std::optional<long long> frame, bool clamp, const InputOptions& options) {
    if (frame) throw UsageError("export: --frame is for keyframe files; give a glTF clip --time");
    io::GltfFile f = cached_gltf(input);
    apply_input_options(f.model, options, input);
    const std::size_t clip = find_clip(f.model, animation, "export", input.string());
    for (const auto& w : clip_warnings(f.model.warnings, clip)) print_warning(input.string() + ": warning: " + w);
    const bool has_clips = !f.model.clips.empty();
    SkinnedSurface<LinearBlend> s(std::move(f.model), Welding::none);
    if (has_clips) s.select_clip(clip);
    s.set_playback(clamp ? Playback::clamp : Playback::loop);
    s.set_time(time.value_or(0.0));
    check_coordinates(input.string(), s.positions());
    check_not_inputs(std::span(&output, 1), material_files(s.materials()));
    io::write_mesh(output, s);
    const std::string name = !has_clips                     ? std::string("the bind pose")
                             : s.clips()[clip].name.empty() ? "clip " + std::to_string(clip)
                                                            : s.clips()[clip].name;
    std::cout << "wrote " << output.string() << ": " << s.num_vertices() << " vertices, " << s.num_faces()
              << " faces, '" << name << "' at t = " << s.time() << " s\n";
    note_up_axis(input, options);
    return exit_ok;
}

inline int run_export(std::span<const std::string_view> argv) {
    Args args("export", argv);
    if (args.help()) {
        std::cout << export_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto animation = args.value("--animation");
    const auto time = args.number<double>("--time");
    const auto frame = args.number<long long>("--frame");
    const std::string interpolation = args.value("--interpolation").value_or("linear");
    const bool clamp = args.flag("--clamp");
    const double fps = args.number<double>("--fps").value_or(24.0);
    const bool force = args.flag("--force");
    const InputOptions options = parse_input_options(args);
    const bool print_pipeline = args.flag("--print-pipeline");
    const auto files = args.finish();
    if (files.empty()) throw UsageError("export: missing FILE");
    if (files.size() > 1) throw UsageError("export: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("export: missing -o OUT");
    if (time && frame) throw UsageError("export: give --time or --frame, not both");
    if (time && !std::isfinite(*time)) throw UsageError("export: --time must be finite");
    if (frame && *frame < 0) throw UsageError("export: --frame must be 0 or more");
    if (!(fps > 0.0) || !std::isfinite(fps)) throw UsageError("export: --fps must be positive");
    // zahir run checks an [[export]] table's options with options_only (prints nothing).
    if (print_pipeline || pipeline::options_only()) return pipeline::print_pipeline("export", args, files[0]);
    const std::filesystem::path input = files[0], output = *out;
    check_output(output, input_files(input), force);
    check_mesh_output("export", output);

    if (is_gltf_path(input)) return export_gltf(input, output, animation, time, frame, clamp, options);
    std::vector<std::string> warnings;
    AnyKeyframes any = make_keyframe_surface(load_keyframe_input(input, fps, warnings, options), interpolation);
    std::visit(
        [&](auto& s) {
            select_animation(s, animation, "export", input);
            s.set_time_mode(clamp ? TimeMode::clamp : TimeMode::loop);
            if (frame) {
                if (static_cast<unsigned long long>(*frame) >= s.animation().frame_count)
                    throw UsageError("export: --frame " + std::to_string(*frame) + " is beyond the " +
                                     std::to_string(s.animation().frame_count) + " frames of '" + s.animation().name +
                                     "'");
                s.set_frame(static_cast<Index>(*frame));
            } else {
                s.set_time(time.value_or(0.0));
            }
            check_coordinates(input.string(), s.positions());
            check_not_inputs(std::span(&output, 1), material_files(s.materials()));
            io::write_mesh(output, s);
            std::cout << "wrote " << output.string() << ": " << s.num_vertices() << " vertices, " << s.num_faces()
                      << " faces, '" << s.animation().name << "' at t = " << s.time() << " s\n";
        },
        any);
    for (const auto& w : warnings) print_warning(input.string() + ": warning: " + w);
    note_up_axis(input, options);
    return exit_ok;
}

}  // namespace zahir::cli
