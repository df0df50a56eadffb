#pragma once
// Lines as JSON: {"eye", "feature_size", "bounding_sphere", "lines": [{"type", "closed", "points", "visible"}]},
// points in object space.

#include <filesystem>
#include <span>
#include <sstream>

#include "zahir/contour/polyline.hpp"
#include "zahir/core/bounding_sphere.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/io/json.hpp"

namespace zahir::io {

inline void write_lines_json(std::ostream& out, std::span<const Polyline> lines, Vec3 eye, float feature_size,
                             const BoundingSphere& sphere) {
    JsonWriter json(out);
    json.begin_object();
    json.field("eye", eye).field("feature_size", feature_size);
    json.key("bounding_sphere")
        .begin_object()
        .field("center", sphere.center)
        .field("radius", sphere.radius)
        .end_object();
    json.key("lines").begin_array();
    for (const auto& line : lines) {
        json.begin_object().field("type", name(line.family)).field("closed", line.closed);
        json.key("points").begin_array();
        for (const auto& p : line.points) json.value(p.position);
        json.end_array();
        json.key("visible").begin_array();
        for (const auto& p : line.points) json.value(p.visible);
        json.end_array();
        json.end_object();
    }
    json.end_array();
    json.end_object();
}

inline void write_lines_json(const std::filesystem::path& path, std::span<const Polyline> lines, Vec3 eye,
                             float feature_size, const BoundingSphere& sphere) {
    std::ostringstream out;
    write_lines_json(out, lines, eye, feature_size, sphere);
    detail::write_file_atomically(path, out.str());
}

}  // namespace zahir::io
