#pragma once
// Line families and the polylines an extraction returns: owning, ordered points with their attributes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "zahir/core/types.hpp"

namespace zahir {

/// A family of lines, named by the type that extracts it: its name (the SVG group id, the JSON "type", the CLI's
/// --lines), its default stroke colour (8-bit sRGB, 0xRRGGBB, for strokes and SVG alike) and whether it is an
/// outline (drawn above interior lines where they meet, as silhouettes and boundaries are). The built-in families
/// are LineFamily::silhouette, ::suggestive, ...; a family of your own names itself in its policy type:
///   static constexpr zahir::LineFamily family{"angle_contour", 0x2060c0};
/// and is drawn, written and labelled as that, after the built-ins. Two families are the same when their names and
/// built-in ranks are: a user family called "ridge" is not the built-in ridge.
struct LineFamily {
    std::string_view name = "unnamed";
    std::uint32_t rgb = 0x505050;
    bool outline = false;
    int builtin = -1;  // the built-in family's index (their order in drawing and in files); -1 for a user's

    static const LineFamily silhouette, suggestive, ridge, valley, suggestive_highlight, principal_highlight, isophote,
        boundary, crease, apparent_ridge;

    /// The default colour as linear-scaled floats in [0, 1] (channel / 255).
    Vec3 color() const {
        return Vec3(static_cast<float>((rgb >> 16) & 0xffu) / 255.0f, static_cast<float>((rgb >> 8) & 0xffu) / 255.0f,
                    static_cast<float>(rgb & 0xffu) / 255.0f);
    }
    friend constexpr bool operator==(const LineFamily& a, const LineFamily& b) {
        return a.builtin == b.builtin && a.name == b.name;
    }
    /// Built-ins first, in their order; then users' families by name.
    friend constexpr bool operator<(const LineFamily& a, const LineFamily& b) {
        const unsigned ra = static_cast<unsigned>(a.builtin), rb = static_cast<unsigned>(b.builtin);  // -1 last
        return ra != rb ? ra < rb : a.name < b.name;
    }
};

// Black outlines, dark grey interior lines, colours for the curvature lines (as in most line-drawing figures).
inline constexpr LineFamily LineFamily::silhouette{"silhouette", 0x000000, true, 0};
inline constexpr LineFamily LineFamily::suggestive{"suggestive", 0x202020, false, 1};
inline constexpr LineFamily LineFamily::ridge{"ridge", 0xa02020, false, 2};
inline constexpr LineFamily LineFamily::valley{"valley", 0x2040a0, false, 3};
inline constexpr LineFamily LineFamily::suggestive_highlight{"suggestive_highlight", 0xc07010, false, 4};
inline constexpr LineFamily LineFamily::principal_highlight{"principal_highlight", 0x108050, false, 5};
inline constexpr LineFamily LineFamily::isophote{"isophote", 0x808080, false, 6};
inline constexpr LineFamily LineFamily::boundary{"boundary", 0x000000, true, 7};
inline constexpr LineFamily LineFamily::crease{"crease", 0x303030, false, 8};
inline constexpr LineFamily LineFamily::apparent_ridge{"apparent_ridge", 0x505050, false, 9};

/// The built-in families in their order, with their names (what the CLI accepts).
inline constexpr std::array<std::pair<LineFamily, std::string_view>, 10> line_family_names{{
    {LineFamily::silhouette, LineFamily::silhouette.name},
    {LineFamily::suggestive, LineFamily::suggestive.name},
    {LineFamily::ridge, LineFamily::ridge.name},
    {LineFamily::valley, LineFamily::valley.name},
    {LineFamily::suggestive_highlight, LineFamily::suggestive_highlight.name},
    {LineFamily::principal_highlight, LineFamily::principal_highlight.name},
    {LineFamily::isophote, LineFamily::isophote.name},
    {LineFamily::boundary, LineFamily::boundary.name},
    {LineFamily::crease, LineFamily::crease.name},
    {LineFamily::apparent_ridge, LineFamily::apparent_ridge.name},
}};
static_assert(
    [] {
        for (std::size_t i = 0; i < line_family_names.size(); ++i)
            if (line_family_names[i].first.builtin != static_cast<int>(i)) return false;
        return true;
    }(),
    "line_family_names: each built-in's index is its place in the list");

inline constexpr std::string_view name(const LineFamily& f) { return f.name; }

/// One point of a line. A point of a zero set lies on the mesh edge (edge[0], edge[1]) at parameter t from
/// edge[0]; a point of an edge-based family (boundary, crease) is a vertex, with t = 0 and edge[1] = edge[0].
struct LinePoint {
    Vec3 position{0.0f};
    Vec3 normal{0.0f, 0.0f, 1.0f};  // interpolated vertex normal, unit length
    Index face = invalid_index;     // the face whose segment reaches this point
    std::array<Index, 2> edge{invalid_index, invalid_index};
    float t = 0.0f;
    float value = 0.0f;              // the family's function, interpolated (about 0 on a zero set)
    float test = 0.0f;               // the family's test, interpolated (kept where >= 0); 0 when the family has none
    float ndotv = 0.0f;              // n.v at the point, v towards the eye
    float depth = 0.0f;              // distance from the eye
    bool visible = true;             // set by a visibility policy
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
