#pragma once
// The OpenMesh adapter: the only header that includes OpenMesh. It turns a PolygonSoup into an OpenMesh
// triangle mesh plus the flat arrays (triangles, corner UVs, face materials, face neighbours) that algorithms use.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "zahir/core/huge_pages.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/mesh/corner_normals.hpp"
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
    // Counted beside the neighbour table when build_mesh made it (a manifold mesh), for the dirty-mesh report;
    // not_counted when OpenMesh decided.
    static constexpr std::size_t not_counted = static_cast<std::size_t>(-1);
    std::size_t boundary_edges = not_counted;     // face edges with no face on the other side
    std::size_t isolated_vertices = not_counted;  // vertices no triangle uses
};

/// A triangle mesh's flat arrays; `neighbors[f][i]` is the face across edge (v_i, v_{i+1}) of triangle f.
/// `mesh` is the OpenMesh half-edge copy when building needed it (a dirty mesh, where OpenMesh decides which
/// triangles stay), else empty: to_openmesh makes it from the arrays when something asks (StaticSurface::mesh()).
struct BuiltMesh {
    std::shared_ptr<TriMesh> mesh;
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;
    std::vector<Vec2> corner_uvs;      // 3 per triangle, or empty
    std::vector<Index> face_material;  // one per triangle
    std::vector<Index> face_polygon;   // the polygon of the file each triangle came from
    std::vector<FaceNeighbors> neighbors;
    std::vector<Vec3> normals;  // Max 1999 vertex normals when build_mesh was asked for them and made them, else empty
    BuildReport report;
};

/// For each face corner i, the face across edge (v_i, v_{i+1}), or invalid_index at a boundary.
inline std::vector<FaceNeighbors> face_neighbors(const TriMesh& m, std::span<const Triangle> triangles) {
    std::vector<FaceNeighbors> out(triangles.size(), FaceNeighbors{invalid_index, invalid_index, invalid_index});
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            const auto heh =
                m.find_halfedge(m.vertex_handle(triangles[f][i]), m.vertex_handle(triangles[f][(i + 1) % 3]));
            if (!heh.is_valid()) continue;
            const auto opposite = m.face_handle(m.opposite_halfedge_handle(heh));
            if (opposite.is_valid()) out[f][i] = static_cast<Index>(opposite.idx());
        }
    }
    return out;
}

/// The OpenMesh half-edge mesh of triangles every one of which OpenMesh accepts (what build_mesh kept), with
/// positions, normals (when given) and corner UVs (when given) on its vertices and half-edges. Face f is
/// triangles[f]. Throws std::logic_error if OpenMesh refuses one: that is a bug in build_mesh's manifold test.
inline TriMesh to_openmesh(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           std::span<const Triangle> triangles, std::span<const Vec2> corner_uvs) {
    TriMesh m;
    m.reserve(positions.size(), 3 * triangles.size(), triangles.size());
    for (const Vec3& p : positions) m.add_vertex(TriMesh::Point(p.x, p.y, p.z));
    for (std::size_t v = 0; v < normals.size() && v < positions.size(); ++v)
        m.set_normal(m.vertex_handle(static_cast<int>(v)), TriMesh::Normal(normals[v].x, normals[v].y, normals[v].z));
    const bool was_enabled = omerr().is_enabled();
    omerr().disable();
    for (const Triangle& t : triangles) {
        const auto fh = m.add_face(m.vertex_handle(static_cast<int>(t[0])), m.vertex_handle(static_cast<int>(t[1])),
                                   m.vertex_handle(static_cast<int>(t[2])));
        if (!fh.is_valid()) {
            if (was_enabled) omerr().enable();
            throw std::logic_error("to_openmesh: OpenMesh refused triangle " + std::to_string(m.n_faces()) +
                                   " of a mesh build_mesh judged manifold");
        }
    }
    if (was_enabled) omerr().enable();
    // Keep the UVs on OpenMesh's halfedges too, for users who walk the half-edge structure.
    if (!corner_uvs.empty()) {
        for (std::size_t f = 0; f < triangles.size(); ++f) {
            for (auto heh : m.fh_range(m.face_handle(static_cast<int>(f)))) {
                const Index v = static_cast<Index>(m.to_vertex_handle(heh).idx());
                for (int c = 0; c < 3; ++c)
                    if (triangles[f][c] == v) {
                        const Vec2 uv = corner_uvs[3 * f + c];
                        m.set_texcoord2D(heh, TriMesh::TexCoord2D(uv.x, uv.y));
                    }
            }
        }
    }
    return m;
}

namespace detail {

/// The corners of a triangle mesh grouped by vertex (compressed rows): corner 3f + i of vertex v = t_i is an
/// entry {next = t_i+1, prev = t_i+2, corner}, so the edge v -> next leaves v and prev -> v enters it; the
/// entries of v are entry[first[v] .. first[v + 1]).
struct CornerTable {
    struct Entry {
        Index next, prev, corner;
    };
    std::vector<Index> first;
    std::vector<Entry> entry;

    /// Counted and scattered in blocks of faces, one per thread: block b's corners of a vertex follow those of
    /// the blocks before it, so each vertex's entries are in face order for any thread count.
    CornerTable(std::span<const Triangle> triangles, std::size_t num_vertices) {
        const std::size_t nf = triangles.size();
        const std::size_t blocks = nf < 65536 ? 1 : std::min<std::size_t>(default_threads(), 8);
        // fill[b * num_vertices + v]: block b's corners of v, then where block b writes its next one.
        std::vector<Index> fill = huge_vector<Index>(blocks * num_vertices, 0);
        const auto in_blocks = [&](auto&& faces) {  // faces(f0, f1, block b's fill), for each block, in threads
            parallel_for(
                blocks, static_cast<unsigned>(blocks),
                [&](std::size_t b0, std::size_t b1) {
                    for (std::size_t b = b0; b < b1; ++b)
                        faces(nf * b / blocks, nf * (b + 1) / blocks, fill.data() + b * num_vertices);
                },
                1);
        };
        in_blocks([&](std::size_t f0, std::size_t f1, Index* count) {
            for (std::size_t f = f0; f < f1; ++f)
                for (Index v : triangles[f]) ++count[v];
        });
        first = huge_vector<Index>(num_vertices + 1, 0);
        Index at = 0;
        for (std::size_t v = 0; v < num_vertices; ++v) {
            first[v] = at;
            for (std::size_t b = 0; b < blocks; ++b) {
                const Index n = fill[b * num_vertices + v];
                fill[b * num_vertices + v] = at;
                at += n;
            }
        }
        first[num_vertices] = at;
        reserve_huge(entry, 3 * nf);
        entry.resize(3 * nf);
        in_blocks([&](std::size_t f0, std::size_t f1, Index* next) {
            // The entries a face writes are anywhere in the table: those of a face a few ahead are fetched early
            // (where its vertices' next slots are now: near enough).
            constexpr std::size_t ahead = 16;
            for (std::size_t f = f0; f < f1; ++f) {
                if (f + ahead < f1)
                    for (Index v : triangles[f + ahead]) __builtin_prefetch(entry.data() + next[v], 1);
                const Triangle& t = triangles[f];
                entry[next[t[0]]++] = {t[1], t[2], static_cast<Index>(3 * f)};
                entry[next[t[1]]++] = {t[2], t[0], static_cast<Index>(3 * f + 1)};
                entry[next[t[2]]++] = {t[0], t[1], static_cast<Index>(3 * f + 2)};
            }
        });
    }
    std::span<const Entry> of(std::size_t v) const { return {entry.data() + first[v], entry.data() + first[v + 1]}; }
};

/// The largest valence the per-vertex tests handle (they are quadratic in it); past it (no real mesh, but hostile
/// files) OpenMesh decides, as it did before these tests existed.
inline constexpr std::size_t max_fan_valence = 256;

/// Whether the corners around one vertex (at most max_fan_valence) form one fan, open or closed, with no two
/// sharing a `next` (every directed edge once): turning from a corner to the one whose `next` is its `prev`
/// visits them all. An open fan starts at the corner no other leads to (its next is nobody's prev: the edge
/// v -> next is a boundary). One pass over the pairs of corners also gives what the neighbour table needs:
/// `across[k]`, the first corner whose prev is corner k's next (the face across v -> next), or around.size().
inline bool one_fan_across(std::span<const CornerTable::Entry> around, std::uint16_t* across) {
    const std::size_t n = around.size();
    std::uint16_t turn[max_fan_valence];  // the first corner whose next is corner k's prev (one_fan's with_next)
    bool distinct = true;
    std::size_t start = 0, starts = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const Index next = around[k].next, prev = around[k].prev;
        std::size_t a = n, t = n;
        for (std::size_t j = n; j-- > 0;) {
            if (around[j].prev == next) a = j;
            if (around[j].next == prev) t = j;
            distinct &= j >= k || around[j].next != next;
        }
        across[k] = static_cast<std::uint16_t>(a);
        turn[k] = static_cast<std::uint16_t>(t);
        if (a == n) start = k, ++starts;
    }
    if (!distinct || starts > 1) return false;
    if (n == 0) return true;
    std::size_t visited = 0;
    for (std::size_t k = start; k < n && visited <= n;) {
        ++visited;
        k = turn[k];
        if (k == start) break;
    }
    return visited == n;
}

/// The neighbour table of `triangles` when OpenMesh would accept every one of them in any order: every directed
/// edge is used once (so an edge has at most two faces, wound oppositely) and the faces around each vertex form
/// one fan (open or closed). Empty when that does not hold; then build_mesh lets OpenMesh decide.
/// With `normals`, also the Max 1999 vertex normals of `positions` (as compute_vertex_normals makes them, bit for
/// bit: each vertex's corners are in face order here), while each vertex's corners are at hand; left empty
/// when the table is.
/// With `report`, its boundary edges and isolated vertices are counted too (left alone when the table is empty).
inline std::vector<FaceNeighbors> manifold_neighbors(std::span<const Triangle> triangles, std::size_t num_vertices,
                                                     std::span<const Vec3> positions = {},
                                                     std::vector<Vec3>* normals = nullptr,
                                                     BuildReport* report = nullptr) {
    const CornerTable table(triangles, num_vertices);
    for (std::size_t v = 0; v < num_vertices; ++v)
        if (table.first[v + 1] - table.first[v] > max_fan_valence) return {};
    std::vector<FaceNeighbors> nb;
    reserve_huge(nb, triangles.size());
    nb.resize(triangles.size());  // every corner is one vertex's entry: each of nb's entries is set below
    if (normals) {
        reserve_huge(*normals, num_vertices);
        normals->resize(num_vertices);
    }
    // Vertices in blocks, one per thread: each writes only its own vertices' corners' entries and normals, so
    // the result is the same for any thread count.
    std::atomic<bool> manifold{true};
    std::atomic<std::size_t> boundary{0}, isolated{0};
    parallel_for(num_vertices, 0, [&](std::size_t begin, std::size_t end) {
        std::uint16_t across[max_fan_valence];
        std::size_t block_boundary = 0, block_isolated = 0;
        for (std::size_t v = begin; v < end; ++v) {
            if (!manifold.load(std::memory_order_relaxed)) return;
            const auto around = table.of(v);
            if (!one_fan_across(around, across)) {
                manifold.store(false, std::memory_order_relaxed);
                return;
            }
            block_isolated += around.empty();
            // The face across v -> next is the one whose edge runs next -> v: the corner of v whose prev is
            // next (only one, since no directed edge is used twice; found among v's own corners, not next's).
            for (std::size_t k = 0; k < around.size(); ++k) {
                block_boundary += across[k] == around.size();
                nb[around[k].corner / 3][around[k].corner % 3] =
                    across[k] == around.size() ? invalid_index : around[across[k]].corner / 3;
            }
        }
        boundary += block_boundary;
        isolated += block_isolated;
        // The positions a vertex's corners name are anywhere in the array: fetched a few vertices ahead.
        constexpr std::size_t ahead = 4;
        for (std::size_t v = begin; normals && v < end; ++v) {
            if (v + ahead < end)
                for (const auto& e : table.of(v + ahead)) {
                    __builtin_prefetch(&positions[e.next]);
                    __builtin_prefetch(&positions[e.prev]);
                }
            // Corner i of a face holds v; next and prev are corners i + 1 and i + 2.
            const DVec3 here(positions[v]);
            DVec3 sum(0.0);
            for (const auto& e : table.of(v)) {
                const DVec3 a(positions[e.next]), b(positions[e.prev]);
                const Index i = e.corner % 3;
                if (i == 0) add_max1999_corner(here, a, b, 0, sum);
                else if (i == 1) add_max1999_corner(b, here, a, 1, sum);
                else add_max1999_corner(a, b, here, 2, sum);
            }
            (*normals)[v] = finish_max1999(sum);
        }
    });
    if (!manifold) {
        if (normals) normals->clear();
        return {};
    }
    if (report) report->boundary_edges = boundary, report->isolated_vertices = isolated;
    return nb;
}

}  // namespace detail

/// Triangulates every polygon, in file order, keeping vertex order and isolated vertices, and drops triangles
/// that name a vertex twice. When the rest is manifold (detail::manifold_neighbors), that is the mesh and no
/// OpenMesh copy is made; otherwise the triangles are inserted into OpenMesh in order and those it refuses
/// (complex edge or vertex) are dropped and counted, as OpenMesh's half-edge mesh cannot hold them.
/// With `max1999_normals`, a manifold mesh's vertex normals come too (BuiltMesh::normals, detail::manifold_neighbors).
inline BuiltMesh build_mesh(const PolygonSoup& soup, bool max1999_normals = false) {
    BuiltMesh out;
    reserve_huge(out.positions, soup.positions.size());
    out.positions.assign(soup.positions.begin(), soup.positions.end());
    const bool has_uv = !soup.corner_uv.empty();
    const bool has_material = !soup.polygon_material.empty();
    out.report.polygons = soup.num_polygons();
    // Candidate triangles, and for each its polygon and the polygon corners it uses.
    std::vector<Triangle> candidates;
    std::vector<Index> polygon_of;
    std::vector<std::array<Index, 3>> corner_of;
    const std::size_t most = soup.corner_vertex.size();  // a polygon of n corners gives n - 2 triangles
    reserve_huge(candidates, most / 3 + 1);
    reserve_huge(polygon_of, most / 3 + 1);
    if (has_uv) reserve_huge(corner_of, most / 3 + 1);
    std::vector<std::array<Index, 3>> local;
    const bool all_triangles = !has_uv && soup.corner_vertex.size() == 3 * soup.num_polygons() &&
                               std::adjacent_find(soup.offsets.begin(), soup.offsets.end(),
                                                  [](Index a, Index b) { return b - a != 3; }) == soup.offsets.end();
    for (std::size_t k = 0; all_triangles && k < soup.num_polygons(); ++k) {
        // The loop below, for a soup of triangles only (most files): the same triangles, without the ring.
        const Triangle tri{soup.corner_vertex[3 * k], soup.corner_vertex[3 * k + 1], soup.corner_vertex[3 * k + 2]};
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
            ++out.report.dropped_repeated_vertex;
            continue;
        }
        candidates.push_back(tri);
        polygon_of.push_back(static_cast<Index>(k));
    }
    for (std::size_t k = 0; !all_triangles && k < soup.num_polygons(); ++k) {
        const std::span<const Index> corners(soup.corner_vertex.data() + soup.offsets[k], soup.polygon_size(k));
        local.clear();
        if (corners.size() == 3) {
            local.push_back({0, 1, 2});
        } else {
            if (corners.size() > 3) ++out.report.non_triangles;
            triangulate_polygon(soup.positions, corners, local);
        }
        for (const auto& t : local) {
            const Triangle tri{corners[t[0]], corners[t[1]], corners[t[2]]};
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
                ++out.report.dropped_repeated_vertex;
                continue;
            }
            candidates.push_back(tri);
            polygon_of.push_back(static_cast<Index>(k));
            if (has_uv) corner_of.push_back({soup.offsets[k] + t[0], soup.offsets[k] + t[1], soup.offsets[k] + t[2]});
        }
    }

    std::vector<char> kept;  // empty: all kept
    out.neighbors = detail::manifold_neighbors(candidates, soup.positions.size(), out.positions,
                                               max1999_normals ? &out.normals : nullptr, &out.report);
    if (out.neighbors.empty() && !candidates.empty()) {
        // Not manifold: OpenMesh decides which triangles stay, in file order.
        out.mesh = std::make_shared<TriMesh>();
        auto& m = *out.mesh;
        m.reserve(soup.positions.size(), soup.corner_vertex.size(), soup.corner_vertex.size());
        for (const Vec3& p : soup.positions) m.add_vertex(TriMesh::Point(p.x, p.y, p.z));
        kept.assign(candidates.size(), 0);
        const bool was_enabled = omerr().is_enabled();
        omerr().disable();  // OpenMesh reports refused faces on its error stream; we count them instead
        for (std::size_t c = 0; c < candidates.size(); ++c) {
            const Triangle& tri = candidates[c];
            kept[c] = m.add_face(m.vertex_handle(tri[0]), m.vertex_handle(tri[1]), m.vertex_handle(tri[2])).is_valid();
            if (!kept[c]) ++out.report.dropped_non_manifold;
        }
        if (was_enabled) omerr().enable();
    }
    const std::size_t total = candidates.size();
    const std::size_t n = total - out.report.dropped_non_manifold;
    reserve_huge(out.face_material, n);
    if (has_uv) reserve_huge(out.corner_uvs, 3 * n);
    if (kept.empty()) {
        out.triangles = std::move(candidates);
        out.face_polygon = std::move(polygon_of);
    } else {
        reserve_huge(out.triangles, n);
        reserve_huge(out.face_polygon, n);
    }
    if (!has_material && !has_uv && kept.empty()) {
        out.face_material.assign(total, 0);
        return out;  // no OpenMesh copy either: nothing else to set per face
    }
    for (std::size_t c = 0; c < total; ++c) {
        if (!kept.empty()) {
            if (!kept[c]) continue;
            out.triangles.push_back(candidates[c]);
            out.face_polygon.push_back(polygon_of[c]);
        }
        const Index polygon = kept.empty() ? out.face_polygon[c] : polygon_of[c];
        out.face_material.push_back(has_material ? soup.polygon_material[polygon] : 0);
        if (has_uv)
            for (int k = 0; k < 3; ++k) {
                const Index uv = soup.corner_uv[corner_of[c][k]];
                out.corner_uvs.push_back(uv == invalid_index ? Vec2(0.0f) : soup.uvs[uv]);
            }
    }
    if (out.mesh) {
        out.neighbors = face_neighbors(*out.mesh, out.triangles);
        // The UVs on OpenMesh's halfedges too, for users who walk the half-edge structure.
        if (has_uv) {
            auto& m = *out.mesh;
            for (std::size_t f = 0; f < out.triangles.size(); ++f)
                for (auto heh : m.fh_range(m.face_handle(static_cast<int>(f)))) {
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

/// Copies positions into the OpenMesh mesh (after a deformation), keeping the two views in step.
inline void write_points(TriMesh& m, std::span<const Vec3> positions) {
    for (std::size_t v = 0; v < positions.size(); ++v)
        m.set_point(m.vertex_handle(static_cast<int>(v)),
                    TriMesh::Point(positions[v].x, positions[v].y, positions[v].z));
}

inline void write_normals(TriMesh& m, std::span<const Vec3> normals) {
    for (std::size_t v = 0; v < normals.size(); ++v)
        m.set_normal(m.vertex_handle(static_cast<int>(v)), TriMesh::Normal(normals[v].x, normals[v].y, normals[v].z));
}

}  // namespace zahir::mesh
