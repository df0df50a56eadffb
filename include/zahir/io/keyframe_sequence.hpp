#pragma once
// Keyframes from a sequence of mesh files with identical connectivity (frame_0000.obj, frame_0001.obj, ...).

#include <algorithm>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "zahir/io/load.hpp"
#include "zahir/surface/keyframes.hpp"

namespace zahir::io {

/// Loads each file with load_polygons (no triangulation, no welding) and checks that every one has the first
/// file's vertex count and the same polygons, corner for corner; the first file also gives UVs and materials.
/// Keyframes are named after the file stems; all of them form one animation ("frames") at `fps`.
/// Throws LoadError naming the first file that differs and how. `load` reads a file's polygons (a caller that
/// has read them already passes its cache).
template <class Load>
KeyframeModel load_keyframe_sequence(std::span<const std::filesystem::path> files, double fps, Load&& load) {
    if (files.empty()) throw LoadError("(no files)", "a keyframe sequence needs at least one file");
    KeyframeModel model;
    model.fps = fps;
    for (const auto& path : files) {
        mesh::PolygonSoup soup = load(path);
        for (auto& w : soup.warnings) model.warnings.push_back(path.filename().string() + ": " + w);
        if (model.frames.empty()) {
            model.connectivity = std::move(soup);
            model.frames.push_back({path.stem().string(), model.connectivity.positions, {}});
            continue;
        }
        const auto& first = model.connectivity;
        if (soup.positions.size() != first.positions.size())
            throw LoadError(path.string(), "has " + std::to_string(soup.positions.size()) + " vertices, " +
                                               files.front().string() + " has " +
                                               std::to_string(first.positions.size()));
        if (soup.offsets != first.offsets || soup.corner_vertex != first.corner_vertex) {
            std::size_t k = 0;
            while (k < std::min(soup.num_polygons(), first.num_polygons()) &&
                   soup.offsets[k + 1] == first.offsets[k + 1] &&
                   std::equal(soup.corner_vertex.begin() + soup.offsets[k],
                              soup.corner_vertex.begin() + soup.offsets[k + 1],
                              first.corner_vertex.begin() + first.offsets[k]))
                ++k;
            throw LoadError(path.string(), "connectivity differs from " + files.front().string() + " at polygon " +
                                               std::to_string(k) + " (every keyframe must have the same polygons)");
        }
        model.frames.push_back({path.stem().string(), std::move(soup.positions), {}});
    }
    model.animations.push_back({"frames", 0, static_cast<Index>(model.frames.size()), fps});
    return model;
}

inline KeyframeModel load_keyframe_sequence(std::span<const std::filesystem::path> files, double fps = 24.0) {
    return load_keyframe_sequence(files, fps, [](const std::filesystem::path& p) { return load_polygons(p); });
}

/// The files of a folder whose names start with `prefix` and have a mesh extension, in name order
/// (frame_2 sorts after frame_10 unless the numbers are zero-padded, as they should be).
inline std::vector<std::filesystem::path> keyframe_files(const std::filesystem::path& dir, const std::string& prefix) {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        const std::string ext = detail::lowercase(e.path().extension().string());
        if (e.path().filename().string().starts_with(prefix) &&
            (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl"))
            out.push_back(e.path());
    }
    if (ec) throw LoadError(dir.string(), "cannot list the folder: " + ec.message());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace zahir::io
