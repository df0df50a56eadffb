#pragma once
// Any input of the zahir tool as one surface at one instant: a static mesh as it is, an MD2 model or a folder
// of frames at --time of --animation, a skinned glTF at --time of its clip. Commands that draw one picture
// (zahir lines) take what they need from the surface and never ask which kind it was.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "cli.hpp"
#include "gltf_info.hpp"
#include "keyframe_input.hpp"
#include "orient_input.hpp"
#include "skinned_input.hpp"
#include "zahir/io/load.hpp"

namespace zahir::cli {

/// Which instant of an animated input: --animation NAME|INDEX and --time SECONDS (looping past the end), or
/// --frame N (a keyframe of an MD2 or a folder of frames, exactly).
struct Instant {
    std::optional<std::string> animation;
    std::optional<double> time;
    std::optional<long long> frame;

    static Instant parse(Args& args) {
        Instant i;
        i.animation = args.value("--animation");
        i.time = args.number<double>("--time");
        i.frame = args.number<long long>("--frame");
        if (i.time && !std::isfinite(*i.time)) throw UsageError(args.command() + ": --time must be finite");
        if (i.time && i.frame) throw UsageError(args.command() + ": give --time or --frame, not both");
        if (i.frame && *i.frame < 0) throw UsageError(args.command() + ": --frame must be 0 or more");
        return i;
    }
    bool given() const { return animation || time || frame; }
};

inline constexpr std::string_view instant_help =
    R"(  --animation NAME|INDEX  for an .md2 or a .gltf/.glb: the animation (see zahir info; default: an MD2's
                          frames in order, a glTF's clip 0); a folder of frame files is an animation too
  --time SECONDS          for an animated input: seconds into the animation (default 0), looping
  --frame N               for an .md2 or a folder of frames: keyframe N of the animation (0-based), exactly
)";

/// Calls f(surface) with FILE's surface at `at`: a StaticSurface for a mesh file, a KeyframeSurface (linear
/// interpolation) for .md2 or a folder, a linear-blend SkinnedSurface (vertices of identical position and skin
/// welded, so lines chain across UV seams) for .gltf/.glb, each turned to its up axis (an MD2 Z-up by format
/// unless --up-axis says otherwise) and oriented as `input` says. Warnings of the loaders go to stderr, naming
/// the file.
template <class F>
void visit_instant(const std::filesystem::path& file, const Instant& at, const std::string& command,
                   const InputOptions& input, F&& f) {
    const auto warn = [&](const std::vector<std::string>& ws) {
        for (const auto& w : ws) print_warning(file.string() + ": warning: " + w);
    };
    std::error_code ec;
    if (is_gltf_path(file)) {
        if (at.frame) throw UsageError(command + ": --frame is for keyframe files; give a glTF clip --time");
        io::GltfFile g = cached_gltf(file);
        const std::size_t clip = find_clip(g.model, at.animation, command, file.string());
        apply_input_options(g.model, input, file);
        warn(clip_warnings(g.model.warnings, clip));  // after the usage checks: a refused command prints one line
        const bool has_clips = !g.model.clips.empty();
        SkinnedSurface<LinearBlend> s(std::move(g.model), Welding::exact);
        if (has_clips) s.select_clip(clip);
        s.set_time(at.time.value_or(0.0));
        f(s);
    } else if (is_md2_path(file) || std::filesystem::is_directory(file, ec)) {
        std::vector<std::string> warnings;
        LinearKeyframes s(load_keyframe_input(file, 24.0, warnings, input));
        select_animation(s, at.animation, command, file);
        if (at.frame && static_cast<unsigned long long>(*at.frame) >= s.animation().frame_count)
            throw UsageError(command + ": --frame " + std::to_string(*at.frame) + " is beyond the " +
                             std::to_string(s.animation().frame_count) + " frames of '" + s.animation().name + "'");
        warn(warnings);  // after the usage checks: a refused command prints one line
        if (at.frame) s.set_frame(static_cast<Index>(*at.frame));
        else s.set_time(at.time.value_or(0.0));
        f(s);
    } else {
        if (at.given())
            throw UsageError(command +
                             ": --animation and --time are for animated inputs (.md2, .gltf, .glb, a "
                             "folder of frames; --frame for the keyframe ones); " +
                             file.string() + " is one mesh");
        const auto loaded = load_oriented(file, input);
        f(loaded.surface);
    }
}

/// A surface at its current instant as a StaticSurface: the same positions, triangles, corner UVs and materials
/// (a posed glTF keeps its base-colour texture); normals are recomputed from the positions.
template <class S>
StaticSurface static_copy(const S& s) {
    mesh::PolygonSoup soup;
    soup.positions.assign(s.positions().begin(), s.positions().end());
    const auto t = s.triangles();
    for (std::size_t f = 0; f < t.size(); ++f) soup.add_polygon(t[f]);
    if (s.has_uvs()) {
        soup.uvs.assign(s.corner_uvs().begin(), s.corner_uvs().end());
        for (std::size_t c = 0; c < 3 * t.size(); ++c) soup.corner_uv.push_back(static_cast<Index>(c));
    }
    soup.materials.assign(s.materials().begin(), s.materials().end());
    soup.polygon_material.assign(s.face_materials().begin(), s.face_materials().end());
    return StaticSurface(soup);
}

/// FILE at `at` (see visit_instant) as one StaticSurface, for the commands that draw a still picture.
inline StaticSurface surface_at(const std::filesystem::path& file, const Instant& at, const std::string& command,
                                const InputOptions& input) {
    std::optional<StaticSurface> out;
    visit_instant(file, at, command, input, [&](const auto& s) {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, StaticSurface>) out.emplace(s);
        else out.emplace(static_copy(s));
    });
    return std::move(*out);
}

}  // namespace zahir::cli
