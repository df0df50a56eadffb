// zahir pose: the command (its help and entry point are declared in pose.hpp).

#include "pose.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <variant>
#include "cli.hpp"
#include "gltf_info.hpp"
#include "orient_input.hpp"
#include "skinned_input.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/io/write_mesh.hpp"

namespace zahir::cli {

int run_pose(std::span<const std::string_view> argv) {
    Args args("pose", argv);
    if (args.help()) {
        std::cout << pose_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto animation = args.value("--animation");
    const double time = args.number<double>("--time").value_or(0.0);
    const std::string method = args.value("--skinning").value_or("lbs");
    const bool clamp = args.flag("--clamp"), bind = args.flag("--bind"), weld = args.flag("--weld");
    const bool force = args.flag("--force");
    const InputOptions input_options = parse_input_options(args);
    const auto files = args.finish();
    if (files.empty()) throw UsageError("pose: missing FILE");
    if (files.size() > 1) throw UsageError("pose: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("pose: missing -o OUT.ply|OUT.obj|OUT.off");
    if (method != "lbs" && method != "dqs")
        throw UsageError("pose: --skinning must be lbs or dqs, got '" + method + "'");
    if (!std::isfinite(time)) throw UsageError("pose: --time must be finite");
    const std::filesystem::path in = files[0], output = *out;
    if (!is_gltf_path(in))
        throw UsageError("pose: " + in.string() +
                         ": needs a glTF file (.gltf or .glb) with a skin; 'zahir export' "
                         "writes an MD2 or a folder of frames at one time");
    const std::filesystem::path inputs[] = {in};
    check_output(output, inputs, force);
    check_mesh_output("pose", output);

    io::GltfFile f = io::load_gltf(in);
    apply_input_options(f.model, input_options, in);
    const std::size_t clips = f.model.clips.size();
    const std::size_t clip = find_clip(f.model, animation, "pose", in.string());
    for (const auto& w : clip_warnings(f.model.warnings, bind ? clips : clip))
        print_warning(in.string() + ": warning: " + w);
    // The run-time choice picks one of two compiled surfaces; nothing inside dispatches virtually.
    AnySkinned surface =
        make_skinned_surface(std::move(f.model), method, weld ? Welding::exact : Welding::none, "pose");
    std::visit(
        [&](auto& s) {
            if (bind) {
                s.set_bind_pose();
            } else {
                if (clips > 0) s.select_clip(clip);
                s.set_playback(clamp ? Playback::clamp : Playback::loop);
                s.set_time(time);
            }
            check_coordinates(in.string(), s.positions());
            check_not_inputs(std::span(&output, 1), material_files(s.materials()));
            io::write_mesh(output, s);
        },
        surface);
    note_up_axis(in, input_options);
    return exit_ok;
}

}  // namespace zahir::cli
