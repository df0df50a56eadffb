#pragma once
// The definitions of io/load_api.hpp (see core/compiled.hpp for where they are compiled).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "zahir/core/parallel.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/io/load_api.hpp"
#include "zahir/io/obj.hpp"
#include "zahir/io/off.hpp"
#include "zahir/io/ply.hpp"
#include "zahir/io/stl.hpp"
#include "zahir/mesh/weld.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/orientation.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::io {

ZAHIR_CORE_INLINE MeshFormat detect_format(const std::filesystem::path& path, std::string_view data) {
    const std::string ext = detail::lowercase(path.extension().string());
    if (ext == ".obj") return MeshFormat::obj;
    if (ext == ".off") return MeshFormat::off;
    if (ext == ".ply") return MeshFormat::ply;
    if (ext == ".stl") return MeshFormat::stl;
    const std::string_view head = detail::trim(data.substr(0, std::min<std::size_t>(data.size(), 64)));
    if (head.starts_with("ply")) return MeshFormat::ply;
    if (head.starts_with("OFF") || head.starts_with("COFF") || head.starts_with("NOFF") || head.starts_with("STOFF"))
        return MeshFormat::off;
    if (head.starts_with("solid")) return MeshFormat::stl;
    if (head.starts_with("v ") || head.starts_with("#") || head.starts_with("mtllib")) return MeshFormat::obj;
    throw LoadError(path.string(),
                    "unknown mesh format (extension '" + ext + "'; Zahir reads .obj, .off, .ply and .stl)");
}

ZAHIR_CORE_INLINE mesh::PolygonSoup load_polygons(const std::filesystem::path& path) {
    const detail::FileBytes bytes = detail::read_file_bytes(path);
    const std::string_view data = bytes.view();
    const std::string name = path.string();
    if (data.empty()) throw LoadError(name, "empty file");
    switch (detect_format(path, data)) {
        case MeshFormat::obj: return parse_obj(data, name, path.parent_path().empty() ? "." : path.parent_path());
        case MeshFormat::off: return parse_off(data, name);
        case MeshFormat::ply: return parse_ply(data, name);
        case MeshFormat::stl: return parse_stl(data, name);
    }
    throw LoadError(name, "unknown mesh format");
}

ZAHIR_CORE_INLINE LoadedSurface surface_from_polygons(mesh::PolygonSoup soup, const std::string& name,
                                                      const LoadOptions& options) {
    to_y_up(options.up_axis, soup.positions);
    std::size_t welded = 0;
    if (options.weld) welded = mesh::weld_duplicate_vertices(soup);
    std::vector<std::string> warnings = std::move(soup.warnings);
    StaticSurface surface(soup, options.normals);
    // build_mesh's neighbours are symmetric and wound oppositely (orientation need not check them again).
    // The orientation and the report's duplicate vertices (a hash of the positions, which a reversal below keeps)
    // on two threads: each its own result, the same for any thread count.
    std::size_t degenerate = 0, duplicates = 0;
    OrientationReport orient;
    parallel_for(
        2, 0,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t task = begin; task < end; ++task) {
                if (task == 0)
                    orient = orientation(surface.positions(), surface.triangles(), surface.face_neighbors(), true,
                                         &degenerate);
                else duplicates = mesh::count_duplicate_vertices(surface.positions());
            }
        },
        1);
    const std::vector<char> flip = faces_to_flip(orient, options.orient);
    const auto reversed = static_cast<std::size_t>(std::count(flip.begin(), flip.end(), char{1}));
    if (reversed) {
        // Reversed in the polygons, so that OpenMesh's half-edges, the corner UVs and every cache follow.
        std::vector<char> polygon(soup.num_polygons(), 0);
        for (std::size_t f = 0; f < flip.size(); ++f)
            if (flip[f]) polygon[surface.face_polygons()[f]] = 1;
        for (std::size_t k = 0; k < polygon.size(); ++k)
            if (polygon[k]) reverse_polygon(soup, k);
        surface = StaticSurface(soup, options.normals);
        warnings.push_back(describe_flips(orient, flip, options.orient));
    }
    const auto& b = surface.build_report();
    if (surface.num_faces() == 0)
        throw LoadError(
            name, "no faces left: all " + std::to_string(b.polygons) + " polygons were degenerate or non-manifold");
    if (b.dropped_repeated_vertex)
        warnings.push_back(std::to_string(b.dropped_repeated_vertex) +
                           " triangles dropped: they name the same vertex twice");
    if (b.dropped_non_manifold)
        warnings.push_back(std::to_string(b.dropped_non_manifold) +
                           " triangles dropped: OpenMesh refused them (complex edge or non-manifold vertex)");
    if (welded) warnings.push_back(std::to_string(welded) + " duplicate vertices welded");
    // The orientation's components and degenerate faces are the report's (the same union of faces across
    // neighbours, the same test) unless faces were reversed: the surface was then built again, and OpenMesh may
    // have kept other faces of a dirty one. build_mesh counted the boundary edges and isolated vertices of the
    // surface it built, when it made the neighbour table itself.
    KnownCounts known{.duplicate_vertices = duplicates};
    if (!reversed) known.components = orient.components.size(), known.degenerate_faces = degenerate;
    if (b.boundary_edges != mesh::BuildReport::not_counted)
        known.boundary_edges = b.boundary_edges, known.isolated_vertices = b.isolated_vertices;
    for (auto& w : describe_problems(analyze(surface, known))) warnings.push_back(std::move(w));
    return {std::move(surface), std::move(warnings), welded, std::move(orient), reversed};
}

ZAHIR_CORE_INLINE LoadedSurface load_surface(const std::filesystem::path& path, const LoadOptions& options) {
    return surface_from_polygons(load_polygons(path), path.string(), options);
}

}  // namespace zahir::io
