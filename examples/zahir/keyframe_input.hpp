#pragma once
// Keyframe inputs of the zahir tool: an MD2 file, a folder of frame files, or one mesh (a single keyframe),
// as a KeyframeSurface whose interpolation the command line picks (a std::variant over the compiled ones).

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "cli.hpp"
#include "model_cache.hpp"
#include "orient_input.hpp"
#include "zahir/io/keyframe_sequence.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/surface/keyframe_surface.hpp"

namespace zahir::cli {

using LinearKeyframes = KeyframeSurface<LinearInterpolation>;
using SplineKeyframes = KeyframeSurface<CatmullRomInterpolation>;
using AnyKeyframes = std::variant<LinearKeyframes, SplineKeyframes>;

/// Loads FILE: .md2 (with its animations), a folder (every mesh file in it, in name order, one keyframe each,
/// at `sequence_fps`), or any mesh file (one keyframe). Warnings go to `warnings`; `input` is --orient's choice
/// (the first keyframe decides which components are inward) and --up-axis's (an MD2 is Z-up unless it says).
inline KeyframeModel load_keyframe_input(const std::filesystem::path& file, double sequence_fps,
                                         std::vector<std::string>& warnings, const InputOptions& input = {}) {
    if (is_md2_path(file)) {
        io::Md2Options md2;
        md2.up_axis = up_axis_of(file, input);
        auto loaded = cached_md2(file, md2);
        warnings = std::move(loaded.warnings);
        const std::size_t before = loaded.model.warnings.size();
        orient_model(loaded.model, input.orient);  // its line joins the model's warnings, which the loader's repeat
        warnings.insert(warnings.end(), loaded.model.warnings.begin() + static_cast<std::ptrdiff_t>(before),
                        loaded.model.warnings.end());
        return std::move(loaded.model);
    }
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) {
        const auto files = io::keyframe_files(file, "");
        if (files.empty()) throw LoadError(file.string(), "folder holds no .obj, .off, .ply or .stl frames");
        auto model = io::load_keyframe_sequence(files, sequence_fps, cached_polygons);
        apply_input_options(model, input, file);
        warnings = std::move(model.warnings);
        return model;
    }
    auto model = io::load_keyframe_sequence(std::span(&file, 1), sequence_fps, cached_polygons);
    apply_input_options(model, input, file);
    warnings = std::move(model.warnings);
    return model;
}

/// The surface with the interpolation named on the command line ("linear" or "catmull-rom").
inline AnyKeyframes make_keyframe_surface(KeyframeModel model, std::string_view interpolation) {
    if (interpolation == "linear") return AnyKeyframes(std::in_place_type<LinearKeyframes>, std::move(model));
    if (interpolation == "catmull-rom") return AnyKeyframes(std::in_place_type<SplineKeyframes>, std::move(model));
    throw UsageError("--interpolation must be linear or catmull-rom, got '" + std::string(interpolation) + "'");
}

/// Selects --animation NAME (or every frame), turning the surface's range errors into usage errors that name
/// the command and the file.
template <class S>
void select_animation(S& surface, const std::optional<std::string>& name, const std::string& command,
                      const std::filesystem::path& file) {
    if (!name) return surface.select_all_frames();
    try {
        surface.select_animation(*name);
    } catch (const std::out_of_range& e) {
        throw UsageError(command + ": " + file.string() + ": --animation: " + e.what());
    }
}

}  // namespace zahir::cli
