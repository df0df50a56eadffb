#pragma once
// UpAxis: which axis of a file points up, and the rotation that turns points and keyframe models so that it
// points up along +Y, the axis Zahir's cameras orbit about (skinned models: surface/skinned_up_axis.hpp).

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/surface/keyframes.hpp"

namespace zahir {

/// The axis of a model's file that points up. MD2 is Z-up by format (X forward, Y left); glTF is Y-up by its
/// specification; OBJ, OFF, PLY and STL say nothing, and Y-up is the usual convention (many scans are Z-up).
enum class UpAxis { y, z, neg_z, x, neg_x, neg_y };

inline constexpr std::array<std::string_view, 6> up_axis_names = {"y", "z", "-z", "x", "-x", "-y"};

inline std::string_view up_axis_name(UpAxis a) { return up_axis_names[static_cast<std::size_t>(a)]; }

/// "y", "z", "-z", "x", "-x" or "-y" (also "+y" and so on); nullopt for anything else.
inline std::optional<UpAxis> parse_up_axis(std::string_view text) {
    if (text.size() == 2 && text[0] == '+') text.remove_prefix(1);
    for (std::size_t i = 0; i < up_axis_names.size(); ++i)
        if (text == up_axis_names[i]) return static_cast<UpAxis>(i);
    return std::nullopt;
}

/// The rotation taking `up` to +Y, applied to a point or a direction. Each is a signed permutation of the
/// coordinates (so exact in floating point, and a rotation: determinant +1, windings and volumes kept):
/// z and -z turn about X, x and -x about Z, -y half a turn about X.
inline Vec3 to_y_up(UpAxis up, Vec3 p) {
    switch (up) {
        case UpAxis::y: return p;
        case UpAxis::z: return {p.x, p.z, -p.y};
        case UpAxis::neg_z: return {p.x, -p.z, p.y};
        case UpAxis::x: return {-p.y, p.x, p.z};
        case UpAxis::neg_x: return {p.y, -p.x, p.z};
        case UpAxis::neg_y: return {p.x, -p.y, -p.z};
    }
    return p;
}

/// The inverse rotation (+Y back to `up`).
inline Vec3 from_y_up(UpAxis up, Vec3 p) {
    switch (up) {
        case UpAxis::y: return p;
        case UpAxis::z: return {p.x, -p.z, p.y};
        case UpAxis::neg_z: return {p.x, p.z, -p.y};
        case UpAxis::x: return {p.y, -p.x, p.z};
        case UpAxis::neg_x: return {-p.y, p.x, p.z};
        case UpAxis::neg_y: return {p.x, -p.y, -p.z};
    }
    return p;
}

/// The conversion as the tool states it: "(x, y, z) -> (x, z, -y)", or "none" for y.
inline std::string describe_conversion(UpAxis up) {
    switch (up) {
        case UpAxis::y: return "none";
        case UpAxis::z: return "(x, y, z) -> (x, z, -y)";
        case UpAxis::neg_z: return "(x, y, z) -> (x, -z, y)";
        case UpAxis::x: return "(x, y, z) -> (-y, x, z)";
        case UpAxis::neg_x: return "(x, y, z) -> (y, -x, z)";
        case UpAxis::neg_y: return "(x, y, z) -> (x, -y, -z)";
    }
    return "none";
}

inline void to_y_up(UpAxis up, std::span<Vec3> points) {
    if (up == UpAxis::y) return;
    for (Vec3& p : points) p = to_y_up(up, p);
}

/// Every keyframe's positions and normals, and the connectivity's positions (the first keyframe's).
inline void to_y_up(UpAxis up, KeyframeModel& model) {
    if (up == UpAxis::y) return;
    to_y_up(up, model.connectivity.positions);
    for (Keyframe& k : model.frames) to_y_up(up, k.positions), to_y_up(up, k.normals);
}

}  // namespace zahir
