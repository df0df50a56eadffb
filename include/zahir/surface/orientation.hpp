#pragma once
// Orientation of a triangle mesh per edge-connected component: closed components wound outward or inward
// (the sign of their enclosed volume), open ones, and the flips that turn inward components outward.

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/huge_pages.hpp"
#include "zahir/core/types.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/mesh/weld.hpp"

namespace zahir {

/// What --orient does with a model: auto flips inward closed components (open ones keep their winding),
/// keep leaves every face as the file winds it, flip reverses every face.
enum class Orient { automatic, keep, flip };

struct ComponentOrientation {
    std::size_t faces = 0;
    bool closed = false;  // no boundary edge, every shared edge wound oppositely by its two faces
    double volume = 0.0;  // signed, about the component's bounding-box centre (for an open one, a convention)
    /// +1 when the component's normals point away from its inside (outward, or, open, away from its centre),
    /// -1 otherwise. Ray casts offset their start along sign * normal, off the surface on the outside.
    int outward_sign() const { return volume < 0.0 ? -1 : 1; }
};

struct OrientationReport {
    std::vector<Index> face_component;              // component of each face
    std::vector<ComponentOrientation> components;   // in order of their first face
    std::size_t outward = 0, inward = 0, open = 0;  // closed outward, closed inward, open components

    /// "outward" or "inward" when every closed component is, "mixed" when closed ones disagree, "open" when
    /// none is closed. Open components beside closed ones do not change the word (their counts say so).
    std::string summary() const {
        if (outward && inward) return "mixed";
        if (inward) return "inward";
        if (outward) return "outward";
        return "open";
    }
    /// Per face: +1 or -1, the outward sign of its component.
    std::vector<std::int8_t> face_signs() const {
        std::vector<std::int8_t> s(face_component.size());
        for (std::size_t f = 0; f < s.size(); ++f)
            s[f] = static_cast<std::int8_t>(components[face_component[f]].outward_sign());
        return s;
    }
};

/// Components by face adjacency (`neighbors[f][i]` across edge (v_i, v_{i+1})), each one's closedness and
/// signed volume (divergence theorem: sum of det(p0 - c, p1 - c, p2 - c) / 6, in double). A mesh and its copy
/// with every face reversed get volumes of opposite sign, bit for bit when the reversal keeps the first corner.
/// `opposite_wound`: the caller knows that the table is symmetric and that every neighbour runs the shared edge
/// the other way (build_mesh's tables, so a loaded surface's), which is then not checked again.
/// `degenerate_faces`, when given, receives the number of faces of zero area in floating point, counted as
/// analyze counts them while the volume pass has each face's corners at hand (the dirty-mesh report's count).
inline OrientationReport orientation(std::span<const Vec3> p, std::span<const Triangle> t,
                                     std::span<const FaceNeighbors> neighbors, bool opposite_wound = false,
                                     std::size_t* degenerate_faces = nullptr) {
    OrientationReport r;
    const std::size_t nf = t.size();
    std::vector<Index> parent;
    reserve_huge(parent, nf);
    parent.resize(nf);
    std::iota(parent.begin(), parent.end(), Index{0});
    const auto root = [&](Index x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<char> open_face = huge_vector<char>(nf, 0);
    for (std::size_t f = 0; f < nf; ++f)
        for (int i = 0; i < 3; ++i) {
            const Index g = neighbors[f][i];
            if (g == invalid_index || g >= nf) {
                open_face[f] = 1;
                continue;
            }
            if (opposite_wound) {
                if (g < f) continue;  // joined from g's side
                const Index ra = root(static_cast<Index>(f)), rb = root(g);
                if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
                continue;
            }
            // A consistent neighbour runs the shared edge the other way: it holds (v_{i+1}, v_i) in order.
            const Index a = t[f][i], b = t[f][(i + 1) % 3];
            bool reversed = false;
            for (int k = 0; k < 3; ++k) reversed |= t[g][k] == b && t[g][(k + 1) % 3] == a;
            if (!reversed) open_face[f] = 1;
            const Index ra = root(static_cast<Index>(f)), rb = root(g);
            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
    reserve_huge(r.face_component, nf);
    r.face_component.assign(nf, invalid_index);
    std::vector<std::array<Vec3, 2>> box;
    // The corners' positions are anywhere in the array: those of the faces a few ahead are fetched early.
    constexpr std::size_t ahead = 8;
    const auto prefetch = [&](std::size_t f) {
        if (f + ahead < nf)
            for (Index v : t[f + ahead]) __builtin_prefetch(&p[v]);
    };
    for (std::size_t f = 0; f < nf; ++f) {
        prefetch(f);
        // A root is its component's smallest face (unions keep the smaller): met first, before its other faces.
        const Index c = root(static_cast<Index>(f));
        if (c == f) {
            r.face_component[f] = static_cast<Index>(r.components.size());
            r.components.push_back({0, true, 0.0});
            box.push_back({p[t[f][0]], p[t[f][0]]});
        }
        const Index k = r.face_component[c];
        r.face_component[f] = k;
        ++r.components[k].faces;
        r.components[k].closed = r.components[k].closed && !open_face[f];
        for (Index v : t[f]) box[k][0] = glm::min(box[k][0], p[v]), box[k][1] = glm::max(box[k][1], p[v]);
    }
    std::size_t degenerate = 0;
    for (std::size_t f = 0; f < nf; ++f) {
        prefetch(f);
        const Index k = r.face_component[f];
        const DVec3 c = 0.5 * (DVec3(box[k][0]) + DVec3(box[k][1]));
        const Vec3 p0 = p[t[f][0]], p1 = p[t[f][1]], p2 = p[t[f][2]];
        const DVec3 a = DVec3(p0) - c, b = DVec3(p1) - c, d = DVec3(p2) - c;
        r.components[k].volume += glm::dot(a, glm::cross(b, d)) / 6.0;
        if (degenerate_faces) {
            const Vec3 n = glm::cross(p1 - p0, p2 - p0);  // as analyze tests it
            degenerate += glm::dot(n, n) == 0.0f;
        }
    }
    if (degenerate_faces) *degenerate_faces = degenerate;
    for (const auto& c : r.components) {
        if (!c.closed) ++r.open;
        else if (c.volume < 0.0) ++r.inward;
        else ++r.outward;
    }
    return r;
}

template <class S>
OrientationReport orientation(const S& surface) {
    return orientation(surface.positions(), surface.triangles(), surface.face_neighbors());
}

/// The orientation of bare triangles (an animated model's, before any surface is built): vertices at
/// bit-identical positions are one (UV seams and non-indexed files split them), and two faces are neighbours
/// across an edge that exactly those two use.
inline OrientationReport orientation_by_position(std::span<const Vec3> p, std::span<const Triangle> t) {
    const std::vector<Index> same = mesh::first_at_same_position(p);
    std::vector<Triangle> welded(t.size());
    for (std::size_t f = 0; f < t.size(); ++f)
        for (int c = 0; c < 3; ++c) welded[f][c] = t[f][c] < same.size() ? same[t[f][c]] : t[f][c];
    const auto key = [](Index a, Index b) { return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b); };
    std::unordered_map<std::uint64_t, std::array<Index, 3>> uses;  // undirected edge -> (count, face, face)
    uses.reserve(3 * t.size());
    for (std::size_t f = 0; f < t.size(); ++f)
        for (int i = 0; i < 3; ++i) {
            auto& u = uses.try_emplace(key(welded[f][i], welded[f][(i + 1) % 3]), std::array<Index, 3>{0, 0, 0})
                          .first->second;
            if (u[0] < 2) u[1 + u[0]] = static_cast<Index>(f);
            ++u[0];
        }
    std::vector<FaceNeighbors> nb(t.size(), FaceNeighbors{invalid_index, invalid_index, invalid_index});
    for (std::size_t f = 0; f < t.size(); ++f)
        for (int i = 0; i < 3; ++i) {
            const auto& u = uses.at(key(welded[f][i], welded[f][(i + 1) % 3]));
            if (u[0] == 2) nb[f][i] = u[1] == f ? u[2] : u[1];
        }
    std::vector<Vec3> q(p.begin(), p.end());
    return orientation(q, welded, nb);
}

/// Which faces `mode` reverses: every one for flip, those of inward closed components for automatic.
inline std::vector<char> faces_to_flip(const OrientationReport& r, Orient mode) {
    std::vector<char> out(r.face_component.size(), 0);
    for (std::size_t f = 0; f < out.size(); ++f) {
        const auto& c = r.components[r.face_component[f]];
        out[f] = mode == Orient::flip || (mode == Orient::automatic && c.closed && c.volume < 0.0);
    }
    return out;
}

/// Reverses a triangle keeping its first corner, (a, b, c) -> (a, c, b): its normal is then the exact negation.
inline void reverse(Triangle& t) { std::swap(t[1], t[2]); }

/// Reverses polygon k of a soup keeping its first corner (v0, v1, ..., vn) -> (v0, vn, ..., v1), UVs with it.
inline void reverse_polygon(mesh::PolygonSoup& soup, std::size_t k) {
    const auto first = soup.corner_vertex.begin() + soup.offsets[k] + 1,
               last = soup.corner_vertex.begin() + soup.offsets[k + 1];
    std::reverse(first, last);
    if (!soup.corner_uv.empty())
        std::reverse(soup.corner_uv.begin() + soup.offsets[k] + 1, soup.corner_uv.begin() + soup.offsets[k + 1]);
}

/// One line for the user: what `mode` reversed ("" when nothing).
inline std::string describe_flips(const OrientationReport& r, const std::vector<char>& flipped, Orient mode) {
    std::size_t faces = 0;
    std::vector<char> comp(r.components.size(), 0);
    for (std::size_t f = 0; f < flipped.size(); ++f)
        if (flipped[f]) ++faces, comp[r.face_component[f]] = 1;
    if (!faces) return {};
    const std::size_t comps = static_cast<std::size_t>(std::count(comp.begin(), comp.end(), char{1}));
    return "orientation: " + std::to_string(faces) + " faces of " + std::to_string(comps) + " of " +
           std::to_string(r.components.size()) + " components reversed (" +
           (mode == Orient::flip ? std::string("--orient flip")
                                 : std::string("inward closed components turned outward; "
                                               "--orient keep leaves them")) +
           ")";
}

}  // namespace zahir
