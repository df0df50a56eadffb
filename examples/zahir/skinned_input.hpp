#pragma once
// Skinned glTF inputs of the zahir tool: the clip named on the command line (by name, else by index), and the
// skinning method as a std::variant over the two compiled surfaces.

#include <algorithm>
#include <charconv>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "cli.hpp"
#include "zahir/io/gltf.hpp"

namespace zahir::cli {

using AnySkinned = std::variant<SkinnedSurface<LinearBlend>, SkinnedSurface<DualQuaternion>>;

/// The clip --animation names: a clip's name first, then a 0-based index (clips without a name are chosen so).
/// Default 0. Throws UsageError naming `file` when no clip matches.
inline std::size_t find_clip(const SkinnedModel& model, const std::optional<std::string>& animation,
                             const std::string& command, const std::string& file) {
    const std::size_t clips = model.clips.size();
    if (!animation) return 0;
    for (std::size_t i = 0; i < clips; ++i)
        if (model.clips[i].name == *animation) return i;
    std::size_t index = 0;
    const auto [end, ec] = std::from_chars(animation->data(), animation->data() + animation->size(), index);
    if (ec != std::errc() || end != animation->data() + animation->size() || index >= clips)
        throw UsageError(command + ": " + file + " has no animation '" + *animation + "' (" + std::to_string(clips) +
                         " animations; see zahir info)");
    return index;
}

/// The loader's warnings that concern the run of `clip`, each once: a warning about another animation (the
/// loader starts those with "animation N") is left out, as is a repeat of one already kept.
inline std::vector<std::string> clip_warnings(const std::vector<std::string>& warnings, std::size_t clip) {
    const std::string mine = "animation " + std::to_string(clip);
    std::vector<std::string> out;
    for (const auto& w : warnings) {
        if (w.starts_with("animation ") &&
            !(w.starts_with(mine) && w.size() > mine.size() && (w[mine.size()] == ' ' || w[mine.size()] == ':')))
            continue;
        if (std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
    }
    return out;
}

/// The surface for --skinning lbs|dqs.
inline AnySkinned make_skinned_surface(SkinnedModel model, const std::string& method, Welding welding,
                                       const std::string& command) {
    if (method == "dqs") return AnySkinned(std::in_place_index<1>, std::move(model), welding);
    if (method == "lbs") return AnySkinned(std::in_place_index<0>, std::move(model), welding);
    throw UsageError(command + ": --skinning must be lbs or dqs, got '" + method + "'");
}

}  // namespace zahir::cli
