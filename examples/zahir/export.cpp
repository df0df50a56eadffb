// zahir export: the command (its help and entry point are declared in export.hpp).

#include "export.hpp"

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

int run_export(std::span<const std::string_view> argv) {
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
