#pragma once
// The OpenMesh adapter: the only header that includes OpenMesh. It turns a PolygonSoup into an OpenMesh
// triangle mesh plus the flat arrays (triangles, corner UVs, face materials, face neighbours) that algorithms use.

#include <span>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "zahir/core/types.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/mesh/triangulate.hpp"

namespace zahir::mesh {

struct OpenMeshTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3f;
    using Normal = OpenMesh::Vec3f;
    using TexCoord2D = OpenMesh::Vec2f;
    VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::TexCoord2D);
    FaceAttributes(OpenMesh::Attributes::Status);
};

/// The half-edge mesh behind every Zahir surface.
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

/// What building the mesh did to the file's polygons.
struct BuildReport {
    std::size_t polygons = 0;                 // in the file
    std::size_t non_triangles = 0;            // polygons with more than 3 corners, triangulated
    std::size_t dropped_repeated_vertex = 0;  // triangles naming one vertex twice: no area, no topology
    std::size_t dropped_non_manifold = 0;     // triangles OpenMesh refused (complex edge or vertex)
};

/// A triangle mesh and its flat arrays; face f of `mesh` is `triangles[f]`.
struct BuiltMesh {
    TriMesh mesh;
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;
    std::vector<Vec2> corner_uvs;        // 3 per triangle, or empty
    std::vector<Index> face_material;    // one per triangle
    std::vector<Index> face_polygon;     // the polygon of the file each triangle came from
    BuildReport report;
};

/// Triangulates and inserts every polygon, in file order, keeping vertex order and isolated vertices.
inline BuiltMesh build_mesh(const PolygonSoup& soup) {
    BuiltMesh out;
    out.positions = soup.positions;
    auto& m = out.mesh;
    m.reserve(soup.positions.size(), soup.corner_vertex.size(), soup.corner_vertex.size());
    for (const Vec3& p : soup.positions) m.add_vertex(TriMesh::Point(p.x, p.y, p.z));

    const bool has_uv = !soup.corner_uv.empty();
    const bool has_material = !soup.polygon_material.empty();
    out.report.polygons = soup.num_polygons();
    std::vector<std::array<Index, 3>> local;
    // OpenMesh reports refused faces on its error stream; we count them instead.
    const bool was_enabled = omerr().is_enabled();
    omerr().disable();
    for (std::size_t k = 0; k < soup.num_polygons(); ++k) {
        const std::span<const Index> corners(soup.corner_vertex.data() + soup.offsets[k], soup.polygon_size(k));
        local.clear();
        if (corners.size() > 3) ++out.report.non_triangles;
        triangulate_polygon(soup.positions, corners, local);
        for (const auto& t : local) {
            const Triangle tri{corners[t[0]], corners[t[1]], corners[t[2]]};
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
                ++out.report.dropped_repeated_vertex;
                continue;
            }
            const auto fh = m.add_face(m.vertex_handle(tri[0]), m.vertex_handle(tri[1]), m.vertex_handle(tri[2]));
            if (!fh.is_valid()) {
                ++out.report.dropped_non_manifold;
                continue;
            }
            out.triangles.push_back(tri);
            out.face_polygon.push_back(static_cast<Index>(k));
            out.face_material.push_back(has_material ? soup.polygon_material[k] : 0);
            if (has_uv) {
                for (int c = 0; c < 3; ++c) {
                    const Index uv = soup.corner_uv[soup.offsets[k] + t[c]];
                    out.corner_uvs.push_back(uv == invalid_index ? Vec2(0.0f) : soup.uvs[uv]);
                }
            }
        }
    }
    if (was_enabled) omerr().enable();

    // Keep the UVs on OpenMesh's halfedges too, for users who walk the half-edge structure.
    if (has_uv) {
        for (std::size_t f = 0; f < out.triangles.size(); ++f) {
            const auto fh = m.face_handle(static_cast<int>(f));
            for (auto heh : m.fh_range(fh)) {
                const Index v = static_cast<Index>(m.to_vertex_handle(heh).idx());
                for (int c = 0; c < 3; ++c)
                    if (out.triangles[f][c] == v) {
                        const Vec2 uv = out.corner_uvs[3 * f + c];
                        m.set_texcoord2D(heh, TriMesh::TexCoord2D(uv.x, uv.y));
                    }
            }
        }
    }
    return out;
}

/// For each face corner i, the face across edge (v_i, v_{i+1}), or invalid_index at a boundary.
inline std::vector<FaceNeighbors> face_neighbors(const TriMesh& m, std::span<const Triangle> triangles) {
    std::vector<FaceNeighbors> out(triangles.size(), FaceNeighbors{invalid_index, invalid_index, invalid_index});
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            const auto heh = m.find_halfedge(m.vertex_handle(triangles[f][i]), m.vertex_handle(triangles[f][(i + 1) % 3]));
            if (!heh.is_valid()) continue;
            const auto opposite = m.face_handle(m.opposite_halfedge_handle(heh));
            if (opposite.is_valid()) out[f][i] = static_cast<Index>(opposite.idx());
        }
    }
    return out;
}

/// Copies positions into the OpenMesh mesh (after a deformation), keeping the two views in step.
inline void write_points(TriMesh& m, std::span<const Vec3> positions) {
    for (std::size_t v = 0; v < positions.size(); ++v)
        m.set_point(m.vertex_handle(static_cast<int>(v)), TriMesh::Point(positions[v].x, positions[v].y, positions[v].z));
}

inline void write_normals(TriMesh& m, std::span<const Vec3> normals) {
    for (std::size_t v = 0; v < normals.size(); ++v)
        m.set_normal(m.vertex_handle(static_cast<int>(v)), TriMesh::Normal(normals[v].x, normals[v].y, normals[v].z));
}

}  // namespace zahir::mesh
