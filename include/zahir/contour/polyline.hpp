#pragma once
// Line families and the polylines an extraction returns: owning, ordered points with their attributes.

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "zahir/core/types.hpp"

namespace zahir {

/// The line families Zahir extracts; names are the same in the CLI and the JSON output.
enum class LineFamily {
    silhouette,
    suggestive,
    ridge,
    valley,
    suggestive_highlight,
    principal_highlight,
    isophote,
    boundary,
    crease,
    apparent_ridge,
};

inline constexpr std::array<std::pair<LineFamily, std::string_view>, 10> line_family_names{{
    {LineFamily::silhouette, "silhouette"},
    {LineFamily::suggestive, "suggestive"},
    {LineFamily::ridge, "ridge"},
    {LineFamily::valley, "valley"},
    {LineFamily::suggestive_highlight, "suggestive_highlight"},
    {LineFamily::principal_highlight, "principal_highlight"},
    {LineFamily::isophote, "isophote"},
    {LineFamily::boundary, "boundary"},
    {LineFamily::crease, "crease"},
    {LineFamily::apparent_ridge, "apparent_ridge"},
}};

inline constexpr std::string_view name(LineFamily f) {
    for (const auto& [family, text] : line_family_names)
        if (family == f) return text;
    return "unknown";
}

/// One point of a line. A point of a zero set lies on the mesh edge (edge[0], edge[1]) at parameter t from
/// edge[0]; a point of an edge-based family (boundary, crease) is a vertex, with t = 0 and edge[1] = edge[0].
struct LinePoint {
    Vec3 position{0.0f};
    Vec3 normal{0.0f, 0.0f, 1.0f};  // interpolated vertex normal, unit length
    Index face = invalid_index;     // the face whose segment reaches this point
    std::array<Index, 2> edge{invalid_index, invalid_index};
    float t = 0.0f;
    float value = 0.0f;  // the family's function, interpolated (about 0 on a zero set)
    float test = 0.0f;   // the family's test, interpolated (kept where >= 0); 0 when the family has none
    float ndotv = 0.0f;  // n.v at the point, v towards the eye
    float depth = 0.0f;  // distance from the eye
    bool visible = true; // set by a visibility policy
    unsigned char invisibility = 0;  // quantitative invisibility: occluders between the point and the eye (capped)
};

struct Polyline {
    LineFamily family = LineFamily::silhouette;
    bool closed = false;  // the last point connects back to the first
    std::vector<LinePoint> points;
};

/// The number of points of a set of polylines.
inline std::size_t count_points(std::span<const Polyline> lines) {
    std::size_t n = 0;
    for (const Polyline& l : lines) n += l.points.size();
    return n;
}

}  // namespace zahir
