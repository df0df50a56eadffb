#pragma once
// The stroke direction field for hatching and the stroke coordinates it induces (Praun 2001, sec. 5, done
// without a lapped-texture parameterisation): per-vertex principal directions, smoothed into a coherent line
// field, oriented, and integrated into one global stroke parameterisation (u along the strokes of the first
// tones, v across them) by least squares.
//
// Choices (the paper fits quadrics on a simplified mesh, smooths with Hertzmann-Zorin's global non-linear
// energy and lets lapped patches absorb what cannot be integrated; we test what matters: the field follows
// curvature where curvature is anisotropic, has few singularities, and the coordinates follow the field):
// - Field: the globally optimal line field of npr/direction_field.hpp (Knöppel et al. 2013): smooth over the
//   whole surface, aligned to the principal direction of larger |k| (strokes go round a cylinder, as
//   cross-contour hatching does) where |k1| - |k2| is large at the feature size, with few singularities.
// - Orientation: a maximum spanning tree on |t_i . t_j| fixes signs, so the flips a line field cannot avoid
//   (around its singularities) sit on edges where the field turns most.
// - Coordinates: u and v are each a phase modulo one tile (the map is toroidal), per vertex, from the
//   stripe-pattern eigenproblem of Knoppel et al. 2015 over edges whose directions agree within 60 degrees,
//   with the edge projected on the mean frame (t, n x t) of its ends as the wanted change. Strokes that close
//   into loops (round a leg) then need no cut; only the field's integrable part is followed, so where it curls
//   strokes bend away a little and their spacing changes, which the map's mip levels absorb (they keep tone
//   across scales). Faces beside a flip or a stripe singularity get a planar chart of their own.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <queue>
#include <span>
#include <stdexcept>
#include <vector>

#include <Eigen/SparseCore>
#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/npr/direction_field.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir::npr {

struct HatchFieldOptions {
    DirectionFieldOptions field{};  // the stroke direction: a line field (symmetry 2)
    float tile = 0.0f;              // model units one tonal-art-map tile spans; 0: 0.5 x the bounding radius
    int eigen_iterations = 30;      // inverse-iteration steps for the stroke coordinates
};

/// Per-vertex unit stroke directions and stroke coordinates (see the header comment).
struct HatchField {
    std::vector<Vec3> direction;
    std::vector<Vec2> uv;  // in tiles: one tile is one copy of the tonal art map
    float tile = 1.0f;     // model units per tile
};

/// Per-corner stroke coordinates (corner 3f + j of face f), in tiles, and how many faces got their own chart.
struct HatchCoordinates {
    std::vector<Vec2> uv;
    std::size_t own_charts = 0;
};

namespace detail {

inline Vec3 tangent_or(const Vec3& t, const Vec3& n, const Vec3& fallback) {
    const Vec3 p = t - glm::dot(t, n) * n;
    const float l = glm::length(p);
    return l > 1e-12f ? p / l : fallback;
}

}  // namespace detail

/// The smoothed, oriented direction field and stroke coordinates of a surface with its curvature.
inline HatchField hatch_field(std::span<const Vec3> positions, std::span<const Vec3> normals,
                              std::span<const Triangle> triangles, const PrincipalCurvatures& curv, float radius,
                              const HatchFieldOptions& o = {}) {
    const std::size_t n = positions.size();
    if (curv.size() != n) throw std::invalid_argument("hatch_field: curvature has a different vertex count");
    if (!(radius > 0.0f)) throw std::invalid_argument("hatch_field: the bounding radius must be positive");
    HatchField f;
    f.tile = o.tile > 0.0f ? o.tile : 0.5f * radius;
    // The field mesh's edges (i < j, sorted) serve the orientation and the stripes too.
    detail::FieldMesh m = detail::field_mesh(positions, triangles);
    std::vector<Vec3> t = detail::direction_field_on(m, positions, normals, triangles, curv, radius, o.field).direction;
    const std::vector<detail::FieldEdge> edges = std::move(m.edges);
    m = {};
    // Each vertex's neighbours, ascending (CSR): the edges to lower vertices, then to higher ones.
    std::vector<std::uint32_t> first(n + 1, 0), nb(edges.size() * 2);
    for (const auto& e : edges) ++first[e.i + 1], ++first[e.j + 1];
    for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
    {
        std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
        for (const auto& e : edges) nb[fill[e.j]++] = e.i;
        for (const auto& e : edges) nb[fill[e.i]++] = e.j;
    }

    // Orientation: Prim's maximum spanning tree on |t_i . t_j|.
    std::vector<char> done(n, 0);
    using Item = std::pair<float, std::pair<Index, Index>>;  // (|dot|, (from, to))
    for (std::size_t root = 0; root < n; ++root) {
        if (done[root]) continue;
        std::priority_queue<Item> q;
        done[root] = 1;
        const auto push = [&](Index i) {
            for (auto k = first[i]; k < first[i + 1]; ++k)
                if (const Index j = nb[k]; !done[j]) q.push({std::abs(glm::dot(t[i], t[j])), {i, j}});
        };
        push(Index(root));
        while (!q.empty()) {
            const auto [from, to] = q.top().second;
            q.pop();
            if (done[to]) continue;
            done[to] = 1;
            if (glm::dot(t[from], t[to]) < 0.0f) t[to] = -t[to];
            push(to);
        }
    }
    f.direction = t;

    // Stroke coordinates, modulo one tile: for u and for v, the phase field psi (a unit complex number per
    // vertex) that best satisfies psi_j = exp(2 pi i d_ij) psi_i on agreeing edges, d_ij the edge in tiles:
    // the smallest eigenvector of the connection Laplacian (Knoppel, Crane, Pinkall, Schroder 2015, "Stripe
    // patterns on surfaces"), found by inverse iteration (npr/connection_solver.hpp: LDLT, or multigrid on a
    // large mesh). The two axes are independent: one thread each (the result does not depend on it).
    f.uv.assign(n, Vec2(0.0f));
    const auto frame_delta = [&](Index i, Index j) {
        const Vec3 e = positions[j] - positions[i];
        const Vec3 tm = glm::normalize(t[i] + t[j]);
        const Vec3 bm = glm::normalize(glm::cross(normals[i], t[i]) + glm::cross(normals[j], t[j]));
        return Vec2(glm::dot(e, tm), glm::dot(e, bm)) / f.tile;
    };
    const auto stripes = [&](int axis) {
        // |psi_j - e^{i a} psi_i|^2, a = 2 pi d_ij, weight 1 on the edges whose directions agree within 60
        // degrees: a connection matrix (npr/connection_solver.hpp), with a small shift so it is strictly positive.
        ConnectionSolver solver(detail::connection_matrix(
                                    n, edges.size(),
                                    [&](std::size_t k) {
                                        const detail::FieldEdge& e = edges[k];
                                        if (glm::dot(t[e.i], t[e.j]) < 0.5f)
                                            return detail::ConnectionEdge{e.i, e.j, 0.0, 1.0};
                                        const double angle =
                                            2.0 * std::numbers::pi * double(frame_delta(e.i, e.j)[axis]);
                                        return detail::ConnectionEdge{e.i, e.j, 1.0, std::polar(1.0, angle)};
                                    },
                                    std::vector<double>(n, 1e-6)),
                                o.field.solver);
        const Eigen::VectorXcd x = solver.smallest_eigenvector(std::vector<double>(n, 1.0), o.eigen_iterations);
        for (std::size_t i = 0; i < n; ++i)
            f.uv[i][axis] = float(std::arg(x[Eigen::Index(i)]) / (2.0 * std::numbers::pi));
    };
    parallel_for(
        2, 0,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t axis = begin; axis < end; ++axis) stripes(int(axis));
        },
        1);
    return f;
}

/// Per-corner stroke coordinates: the vertices' phases, each corner's shifted by whole tiles to lie nearest
/// its first corner's plus the edge between them (invisible: the map repeats). A face the field flips across,
/// or whose phases wind (a singularity of the stripes: shifting cannot make all three edges agree within half
/// a tile), gets its first vertex's planar chart instead.
inline HatchCoordinates hatch_coordinates(const HatchField& f, std::span<const Vec3> positions,
                                          std::span<const Vec3> normals, std::span<const Triangle> triangles) {
    HatchCoordinates out;
    out.uv.reserve(triangles.size() * 3);
    const auto& t = f.direction;
    const auto delta = [&](Index i, Index j) {
        const Vec3 e = positions[j] - positions[i];
        const Vec3 tm = glm::normalize(t[i] + t[j]);
        const Vec3 bm = glm::normalize(glm::cross(normals[i], t[i]) + glm::cross(normals[j], t[j]));
        return Vec2(glm::dot(e, tm), glm::dot(e, bm)) / f.tile;
    };
    const auto near = [](Vec2 phase, Vec2 want) { return phase + glm::round(want - phase); };
    for (const auto& tri : triangles) {
        const Index a = tri[0], b = tri[1], c = tri[2];
        const bool agree = glm::dot(t[a], t[b]) >= 0.5f && glm::dot(t[b], t[c]) >= 0.5f && glm::dot(t[c], t[a]) >= 0.5f;
        if (agree) {
            const Vec2 qa = f.uv[a];
            const Vec2 qb = near(f.uv[b], qa + delta(a, b)), qc = near(f.uv[c], qa + delta(a, c));
            const Vec2 miss = glm::abs(qc - qb - delta(b, c));
            if (miss.x < 0.5f && miss.y < 0.5f) {
                out.uv.insert(out.uv.end(), {qa, qb, qc});
                continue;
            }
        }
        ++out.own_charts;
        const Vec3 p0 = positions[a], ta = t[a], ba = glm::cross(normals[a], ta);
        for (const Index v : tri) {
            const Vec3 d = positions[v] - p0;
            out.uv.push_back(f.uv[a] + Vec2(glm::dot(d, ta), glm::dot(d, ba)) / f.tile);
        }
    }
    return out;
}

/// The same from a parameterisation the mesh already has (its corner UVs, or a lapped-texture patch's):
/// strokes follow its u axis, `repeat` tiles per unit of uv.
inline HatchCoordinates hatch_coordinates_from_uvs(std::span<const Vec2> corner_uvs, float repeat = 1.0f) {
    HatchCoordinates out;
    out.uv.reserve(corner_uvs.size());
    for (const Vec2& uv : corner_uvs) out.uv.push_back(uv * repeat);
    return out;
}

/// The field and coordinates of any Surface with SurfaceBase's caches (curvature, bounding sphere).
template <Surface S>
HatchCoordinates hatch_coordinates(const S& s, const HatchFieldOptions& o = {}) {
    const HatchField f =
        hatch_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius, o);
    return hatch_coordinates(f, s.positions(), s.normals(), s.triangles());
}

}  // namespace zahir::npr
