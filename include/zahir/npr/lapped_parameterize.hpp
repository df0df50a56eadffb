#pragma once
// The flattening of one lapped-texture patch (Praun 2000, sec. 4.2): the least-squares map of its faces to uv
// aligned with the tangent field, and the per-face stretch that bounds its distortion.

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir::npr {

/// The map's singular values on a face (smallest, largest), in units of `scale`, and its orientation (> 0 kept).
struct FaceStretch {
    float sigma_min = 0.0f, sigma_max = 0.0f, det = 0.0f;
    bool within(float bound) const { return det > 0.0f && sigma_max <= bound && sigma_min >= 1.0f / bound; }
};

inline FaceStretch face_stretch(const Vec3& pa, const Vec3& pb, const Vec3& pc, const Vec2& ua, const Vec2& ub,
                                const Vec2& uc, float scale) {
    const Vec3 e1 = pb - pa, e2 = pc - pa;
    const Vec3 n = glm::cross(e1, e2);
    const double l1 = glm::length(e1), ln = glm::length(n);
    FaceStretch s;
    if (!(l1 > 0.0) || !(ln > 0.0)) return s;
    // Face coordinates: q_b = (l1, 0), q_c = (x, y); J = U Q^-1 with U = [ub - ua, uc - ua].
    const Vec3 x1 = e1 / float(l1), y1 = glm::cross(n / float(ln), x1);
    const double qx = glm::dot(e2, x1), qy = glm::dot(e2, y1);
    const double u1 = ub.x - ua.x, v1 = ub.y - ua.y, u2 = uc.x - ua.x, v2 = uc.y - ua.y;
    // Q = [[l1, qx], [0, qy]], Q^-1 = [[1/l1, -qx/(l1 qy)], [0, 1/qy]].
    const double a = scale * (u1 / l1), b = scale * ((u2 - u1 * qx / l1) / qy);
    const double c = scale * (v1 / l1), d = scale * ((v2 - v1 * qx / l1) / qy);
    const double e = a * a + b * b + c * c + d * d, det = a * d - b * c;
    const double disc = std::sqrt(std::max(0.0, e * e - 4.0 * det * det));
    s.sigma_max = float(std::sqrt(0.5 * (e + disc)));
    s.sigma_min = float(std::sqrt(std::max(0.0, 0.5 * (e - disc))));
    s.det = float(det);
    return s;
}

/// Praun 2000, sec. 4.2: the patch's uv minimise sum over faces f of area_f * (|phi_f(S_f) - (1, 0)|^2 +
/// |phi_f(T_f) - (0, 1)|^2), phi_f the linear map of face f to uv, T_f = t[k] (its length the scale) and
/// S_f = T_f x n_f. The field fixes rotation and scale, so only a translation is free: the seed point is put at
/// (0.5, 0.5). u and v share the normal matrix (one Cholesky factorisation, two right-hand sides).
/// `faces` must be edge-connected and non-degenerate; returns three uv per face, in corner order. `local_of`
/// is scratch, one entry per vertex, all invalid_index (and left so).
inline std::vector<Vec2> parameterize_patch(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                            std::span<const Index> faces, std::span<const Vec3> t, Index seed_local,
                                            Vec3 seed_point, std::vector<Index>& local_of) {
    if (faces.empty()) return {};
    if (t.size() != faces.size()) throw std::invalid_argument("parameterize_patch: one field vector per face needed");
    if (seed_local >= faces.size()) throw std::invalid_argument("parameterize_patch: seed outside the patch");
    // Local numbers in order of first appearance, through `local_of` (invalid_index everywhere on entry and
    // again on return), so the work is linear in the patch, not in the mesh.
    std::vector<Index> verts;
    verts.reserve(faces.size() + 2);
    for (Index f : faces)
        for (Index v : triangles[f])
            if (local_of[v] == invalid_index) local_of[v] = Index(verts.size()), verts.push_back(v);
    struct Restore {
        std::vector<Index>& map;
        const std::vector<Index>& verts;
        ~Restore() {
            for (Index v : verts) map[v] = invalid_index;
        }
    } restore{local_of, verts};
    const auto local = [&](Index v) { return local_of[v]; };

    // Unknown k is vertex k + 1: vertex 0 is pinned at uv 0 (removing the translation), then all move.
    const Eigen::Index n = Eigen::Index(verts.size()) - 1;
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(faces.size() * 18);
    Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(std::max<Eigen::Index>(n, 0), 2);
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const Triangle& tri = triangles[faces[k]];
        const Vec3 pa = positions[tri[0]];
        const glm::dvec3 e1(positions[tri[1]] - pa), e2(positions[tri[2]] - pa);
        const glm::dvec3 nn = glm::cross(e1, e2);
        const double area2 = glm::length(nn);
        if (!(area2 > 0.0)) continue;
        const glm::dvec3 normal = nn / area2;
        const glm::dvec3 tv(t[k]);
        const double scale2 = glm::dot(tv, tv);
        if (!(scale2 > 0.0)) continue;
        const glm::dvec3 sv = glm::cross(tv, normal);
        // X = alpha e1 + beta e2 -> phi(X) = alpha (u_b - u_a) + beta (u_c - u_a); solve the 2x2 Gram system.
        const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
        const double det = g11 * g22 - g12 * g12;
        const double w = std::sqrt(0.5 * area2);
        const Index idx[3] = {local(tri[0]), local(tri[1]), local(tri[2])};
        for (int axis = 0; axis < 2; ++axis) {
            const glm::dvec3 x = axis == 0 ? sv : tv;
            const double r1 = glm::dot(x, e1), r2 = glm::dot(x, e2);
            const double alpha = (g22 * r1 - g12 * r2) / det, beta = (g11 * r2 - g12 * r1) / det;
            const double coef[3] = {-(alpha + beta) * w, alpha * w, beta * w};
            // |S| = |T| = scale, so phi(S) = (1, 0) and phi(T) = (0, 1) put one texture width in `scale` units.
            const double target_u = (axis == 0 ? 1.0 : 0.0) * w, target_v = (axis == 0 ? 0.0 : 1.0) * w;
            for (int i = 0; i < 3; ++i) {
                if (idx[i] == 0) continue;
                const Eigen::Index ri = Eigen::Index(idx[i]) - 1;
                for (int j = 0; j < 3; ++j)
                    if (idx[j] != 0) entries.emplace_back(ri, Eigen::Index(idx[j]) - 1, coef[i] * coef[j]);
                rhs(ri, 0) += coef[i] * target_u;
                rhs(ri, 1) += coef[i] * target_v;
            }
        }
    }
    std::vector<Vec2> uv_of(verts.size(), Vec2(0.0f));
    if (n > 0) {
        Eigen::SparseMatrix<double> m(n, n);
        m.setFromTriplets(entries.begin(), entries.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
        if (solver.info() != Eigen::Success)
            throw std::runtime_error(
                "parameterize_patch: the normal matrix is singular (is the patch edge-connected?)");
        const Eigen::MatrixX2d x = solver.solve(rhs);
        for (Eigen::Index k = 0; k < n; ++k) uv_of[std::size_t(k) + 1] = Vec2(float(x(k, 0)), float(x(k, 1)));
    }
    // Translate so the seed point, at barycentric (1/3, 1/3, 1/3) of the seed face if it is the centroid (or
    // wherever it projects), lands at (0.5, 0.5).
    const Triangle& st = triangles[faces[seed_local]];
    const glm::dvec3 a(positions[st[0]]), e1 = glm::dvec3(positions[st[1]]) - a, e2 = glm::dvec3(positions[st[2]]) - a;
    const glm::dvec3 q = glm::dvec3(seed_point) - a;
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2), d = g11 * g22 - g12 * g12;
    const double r1 = glm::dot(q, e1), r2 = glm::dot(q, e2);
    const double beta = d > 0.0 ? (g22 * r1 - g12 * r2) / d : 1.0 / 3.0,
                 gamma = d > 0.0 ? (g11 * r2 - g12 * r1) / d : 1.0 / 3.0;
    const glm::dvec2 ua(uv_of[local(st[0])]), ub(uv_of[local(st[1])]), uc(uv_of[local(st[2])]);
    const glm::dvec2 at = ua + beta * (ub - ua) + gamma * (uc - ua);
    const Vec2 shift = Vec2(glm::dvec2(0.5) - at);
    std::vector<Vec2> out;
    out.reserve(faces.size() * 3);
    for (Index f : faces)
        for (Index v : triangles[f]) out.push_back(uv_of[local(v)] + shift);
    return out;
}

/// parameterize_patch with its own scratch (linear in the mesh's vertex count: for one-off calls).
inline std::vector<Vec2> parameterize_patch(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                            std::span<const Index> faces, std::span<const Vec3> t, Index seed_local,
                                            Vec3 seed_point) {
    std::vector<Index> local_of(positions.size(), invalid_index);
    return parameterize_patch(positions, triangles, faces, t, seed_local, seed_point, local_of);
}

}  // namespace zahir::npr
