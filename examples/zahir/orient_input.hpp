#pragma once
// --orient and --up-axis for every input of the zahir tool: a mesh file through load_surface, and the bare
// triangles of an animated model (glTF, MD2, a folder of frames) before its surface is built.

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "model_cache.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/keyframes.hpp"
#include "zahir/surface/orientation.hpp"
#include "zahir/surface/skinned_surface.hpp"
#include "zahir/surface/skinned_up_axis.hpp"
#include "zahir/surface/up_axis.hpp"

namespace zahir::cli {

inline constexpr std::string_view up_axis_help =
    R"(  --up-axis AXIS          the model's up axis, turned to +Y on load (the model turns, not the camera): y, z,
                          -z, x, -x or -y (default: z for .md2, which is Z-up by format, y for other files);
                          a negative axis is written --up-axis=-z
)";

inline bool is_md2_path(const std::filesystem::path& p) {
    return io::detail::lowercase(p.extension().string()) == ".md2";
}

/// How a command reads its model: --orient and --up-axis.
struct InputOptions {
    Orient orient = Orient::automatic;
    std::optional<UpAxis> up_axis;  // --up-axis; nullopt: the format's own (up_axis_of)

    InputOptions() = default;
    InputOptions(Orient o) : orient(o) {}  // implicit on purpose: a caller that chooses only --orient
};

inline InputOptions parse_input_options(Args& args) {
    InputOptions o(parse_orient(args));
    if (const auto v = args.value("--up-axis")) {
        o.up_axis = parse_up_axis(*v);
        if (!o.up_axis)
            throw UsageError(args.command() + ": --up-axis must be y, z, -z, x, -x or -y, got '" + *v + "'");
    }
    return o;
}

/// FILE's up axis: --up-axis, else its format's (MD2: z by format; every other file y).
inline UpAxis up_axis_of(const std::filesystem::path& file, const InputOptions& o) {
    return o.up_axis.value_or(is_md2_path(file) ? UpAxis::z : UpAxis::y);
}

/// The one line a command that writes coordinates (a mesh, line points) prints when they are not the file's.
inline void note_up_axis(const std::filesystem::path& file, const InputOptions& o) {
    const UpAxis up = up_axis_of(file, o);
    if (up == UpAxis::y) return;
    std::cerr << "zahir: " << file.string() << ": note: " << (o.up_axis ? "--up-axis " : "Z-up by format, ")
              << up_axis_name(up) << " turned to +Y: " << describe_conversion(up) << "\n";
}

/// A mesh file loaded with `input`'s orientation and up axis; the line saying what was reversed, if anything
/// was, goes to stderr (the other warnings stay with the caller, as before).
inline io::LoadedSurface load_oriented(const std::filesystem::path& file, const InputOptions& input,
                                       io::LoadOptions options = {}) {
    options.orient = input.orient;
    options.up_axis = up_axis_of(file, input);
    auto loaded = cached_surface(file, options);
    if (loaded.reversed_faces)
        for (const auto& w : loaded.warnings)
            if (w.starts_with("orientation: ")) std::cerr << "zahir: " << file.string() << ": warning: " << w << "\n";
    return loaded;
}

namespace detail {

/// Which of `triangles` (at `positions`) `orient` reverses, reversed in place; the warning line, or "".
inline std::string orient_triangles(std::span<const Vec3> positions, std::vector<Triangle>& triangles, Orient orient,
                                    std::vector<char>& flipped_vertex) {
    if (orient == Orient::keep) return {};
    const OrientationReport r = orientation_by_position(positions, triangles);
    const std::vector<char> flip = faces_to_flip(r, orient);
    flipped_vertex.assign(positions.size(), 0);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        if (flip[f]) {
            reverse(triangles[f]);
            for (Index v : triangles[f])
                if (v < flipped_vertex.size()) flipped_vertex[v] = 1;
        }
    return describe_flips(r, flip, orient);
}

/// File normals follow their faces: negated at the vertices of reversed faces.
inline void negate_flipped(std::vector<Vec3>& normals, const std::vector<char>& flipped_vertex) {
    if (normals.size() != flipped_vertex.size()) return;
    for (std::size_t v = 0; v < normals.size(); ++v)
        if (flipped_vertex[v]) normals[v] = -normals[v];
}

}  // namespace detail

/// A skinned model's bind-pose triangles oriented as `orient` asks; the warning joins the model's.
inline void orient_model(SkinnedModel& model, Orient orient) {
    std::vector<char> flipped;
    const std::string w = detail::orient_triangles(model.mesh.positions, model.mesh.triangles, orient, flipped);
    if (w.empty()) return;
    detail::negate_flipped(model.mesh.normals, flipped);
    for (MorphTargets& m : model.mesh.morphs)  // a normal's deltas follow the normal
        for (std::size_t t = 0; t < m.targets && !m.normals.empty(); ++t)
            for (std::size_t v = 0; v < m.vertices; ++v)
                if (flipped[m.first + v]) m.normals[t * m.vertices + v] = -m.normals[t * m.vertices + v];
    model.warnings.push_back(w);
}

/// A keyframe model's triangles (first keyframe's positions) oriented as `orient` asks; the warning joins the
/// model's. Polygons of more than three corners are left as they are (MD2 and glTF have none).
inline void orient_model(KeyframeModel& model, Orient orient) {
    auto& soup = model.connectivity;
    if (orient == Orient::keep || model.frames.empty()) return;
    std::vector<Triangle> triangles;
    std::vector<std::size_t> polygon;
    for (std::size_t k = 0; k < soup.num_polygons(); ++k)
        if (soup.polygon_size(k) == 3) {
            const Index* c = soup.corner_vertex.data() + soup.offsets[k];
            triangles.push_back({c[0], c[1], c[2]});
            polygon.push_back(k);
        }
    std::vector<char> flipped;
    const std::string w = detail::orient_triangles(model.frames[0].positions, triangles, orient, flipped);
    if (w.empty()) return;
    for (std::size_t i = 0; i < triangles.size(); ++i)
        if (triangles[i][1] != soup.corner_vertex[soup.offsets[polygon[i]] + 1]) reverse_polygon(soup, polygon[i]);
    for (auto& frame : model.frames) detail::negate_flipped(frame.normals, flipped);
    model.warnings.push_back(w);
}

/// A loaded model (glTF, keyframes) turned to `file`'s up axis, then oriented: what every command does with one.
template <class Model>
void apply_input_options(Model& model, const InputOptions& input, const std::filesystem::path& file) {
    to_y_up(up_axis_of(file, input), model);
    orient_model(model, input.orient);
}

}  // namespace zahir::cli
