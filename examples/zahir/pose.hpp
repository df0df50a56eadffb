#pragma once
// zahir pose: a skinned glTF mesh deformed at one time of one clip, written as PLY, OBJ or OFF.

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

inline int run_pose(std::span<const std::string_view> argv) {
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
