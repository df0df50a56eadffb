#pragma once
// The geometric part of `zahir info`'s JSON, shared by every format: box, sphere, feature size, dirt.

#include "zahir/io/json.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/orientation.hpp"
#include "zahir/surface/up_axis.hpp"

namespace zahir::cli {

inline constexpr const char* feature_size_definition =
    "min(0.01 / p10(|k1|, |k2| over 500 LCG-sampled vertices), 0.05 * bounding radius) (RTSC)";

/// bbox, bounding_sphere, feature_size (and its definition); the caller opens and closes the object.
template <class S>
void write_geometry_summary(io::JsonWriter& json, const S& s, const MeshReport& report) {
    json.key("bbox").begin_object().field("min", report.bbox_min).field("max", report.bbox_max).end_object();
    const auto& sphere = s.bounding_sphere();
    json.key("bounding_sphere")
        .begin_object()
        .field("center", sphere.center)
        .field("radius", sphere.radius)
        .end_object();
    json.field("feature_size", s.feature_size());
    json.field("feature_size_definition", feature_size_definition);
}

/// The "dirty" fields every loaded mesh has; `extra` writes format-specific ones before the object closes.
/// info's orientation fields: the summary ("outward" | "inward" | "mixed" | "open") and the component counts.
inline void write_orientation(io::JsonWriter& json, const OrientationReport& o) {
    json.field("orientation", o.summary());
    json.key("orientation_components").begin_object();
    json.field("outward", o.outward).field("inward", o.inward).field("open", o.open).end_object();
}

/// info's axis fields: the file's up axis and the conversion that turned it to +Y on load.
inline void write_up_axis(io::JsonWriter& json, UpAxis up) {
    json.field("up_axis", std::string(up_axis_name(up))).field("axis_conversion", describe_conversion(up));
}

template <class Extra>
void write_dirty(io::JsonWriter& json, const MeshReport& report, const mesh::BuildReport& build, Extra&& extra) {
    json.key("dirty").begin_object();
    json.field("degenerate_faces", report.degenerate_faces);
    json.field("duplicate_vertices", report.duplicate_vertices);
    json.field("isolated_vertices", report.isolated_vertices);
    json.field("non_manifold_triangles_dropped", build.dropped_non_manifold);
    json.field("repeated_vertex_triangles_dropped", build.dropped_repeated_vertex);
    extra();
    json.end_object();
}

}  // namespace zahir::cli
