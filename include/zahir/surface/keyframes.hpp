#pragma once
// KeyframeModel: what a vertex-animation loader produces (one connectivity, many keyframes, named animations).

#include <string>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir {

/// One keyframe: a position per vertex and, when the file has them, a normal per vertex (else empty: computed).
struct Keyframe {
    std::string name;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
};

/// A named run of consecutive keyframes played at `fps` keyframes per second.
struct Animation {
    std::string name;
    Index first_frame = 0;
    Index frame_count = 0;
    double fps = 10.0;
};

/// The loader's result. `connectivity` holds the polygons, corner UVs and materials (its positions are the first
/// keyframe's); every keyframe has one entry per connectivity vertex. Texture coordinates stay per corner, so a
/// format that indexes positions and UVs separately (MD2) keeps one vertex per position and a connected surface;
/// split_uv_seams (surface/uv_seams.hpp) makes the per-vertex-UV copy a GL vertex array needs, with its map back.
struct KeyframeModel {
    mesh::PolygonSoup connectivity;
    std::vector<Keyframe> frames;
    std::vector<Animation> animations;
    double fps = 10.0;  // of the whole frame sequence, and of animations formed from it
    std::vector<std::string> warnings;
    // For each vertex, the file's vertex it is (or copies), when the loader duplicated some (MD2 triangles a
    // half-edge mesh cannot join); empty when the vertices are the file's own, in order.
    std::vector<Index> source_vertex;
};

namespace detail {

/// A frame name without its trailing frame number: "stand01" -> "stand", "pain101" -> "pain", "run" -> "run".
inline std::string animation_base_name(const std::string& frame) {
    std::size_t end = frame.size();
    while (end > 0 && frame[end - 1] >= '0' && frame[end - 1] <= '9') --end;
    return frame.substr(0, end);
}

}  // namespace detail

/// Groups consecutive frames whose names agree once their trailing digits are removed (the Quake II convention:
/// stand01..stand40 form "stand"). A frame with an empty base name joins the previous run.
inline std::vector<Animation> animations_from_frame_names(const std::vector<Keyframe>& frames, double fps) {
    std::vector<Animation> out;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const std::string base = detail::animation_base_name(frames[f].name);
        if (out.empty() || (!base.empty() && base != out.back().name))
            out.push_back({base.empty() ? std::string("frames") : base, static_cast<Index>(f), 0, fps});
        ++out.back().frame_count;
    }
    return out;
}

}  // namespace zahir
