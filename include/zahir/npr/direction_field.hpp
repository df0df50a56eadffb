#pragma once
// Globally optimal direction fields (Knöppel, Crane, Pinkall and Schröder 2013), on a mesh's vertices.
//
// A direction with n-fold symmetry (n = 1 a vector, 2 a line as hatching wants, 4 a cross) at vertex i is the
// complex number u_i = r e^{i n theta}, theta its angle in the vertex's tangent frame (e1_i, e2_i = n_i x e1_i).
// The discrete Levi-Civita connection carries a direction along edge ij by keeping its angle to the edge: with
// theta_ij the angle of the edge's projection into i's tangent plane, rho_ij = theta_ji + pi - theta_ij, and the
// smoothness energy is E(u) = sum_ij w_ij |u_j - e^{i n rho_ij} u_i|^2 (w_ij the cotangent weights, clamped
// at a small positive value so a scan's obtuse triangles cannot make it indefinite).
//
// Alignment. The field follows the principal direction of larger |k| (strokes round a cylinder) where the
// surface has that form at the scale of `feature` L: each vertex's target q_i = e^{i n phi_i} is weighted by
// c_i = a L / (1 + a L), a = ||k1| - |k2||, so umbilics, flats and saddles with |k1| = |k2| have little say, and
// the field minimises E(u) + (s / L^2) sum_i M_i c_i |u_i - q_i|^2 (M_i a third of the vertex's faces' area): one
// sparse Hermitian system (A + (s / L^2) C M) u = (s / L^2) C M q, solved by npr/connection_solver.hpp (LDLT
// on small meshes, multigrid-preconditioned conjugate gradients on large ones). It is a
// screened Poisson smoothing of the curvature field at length L: wrinkles smaller than L average out, so the
// singularities are few and sit where the form itself has them. Where nothing is anisotropic (a sphere) the
// smoothest field is used instead, the eigenvector of A u = lambda M u of smallest lambda (inverse iteration).
//
// Singularities (index in 1/n turns) are found per face: the angle changes of u along its three edges relative
// to the transport, plus n times the face's curvature Omega_f (the corner angles in the vertices' tangent planes
// minus pi), over 2 pi n. Summed over a closed surface they give its Euler characteristic.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCore>
#include <glm/geometric.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/npr/connection_solver.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir::npr {

struct DirectionFieldOptions {
    int symmetry = 2;                  // 1 vector field, 2 line field, 4 cross field
    float feature = 0.0f;              // model units: the smallest form the field follows; 0: 0.15 x bounding radius
    float alignment = 0.1f;            // weight s of the curvature alignment; 0: the smoothest field
    int eigen_iterations = 20;         // inverse-iteration steps of the smoothest field
    ConnectionSolverOptions solver{};  // LDLT up to solver.direct_limit vertices, multigrid CG beyond
};

/// A vertex direction field: the complex value per vertex in its frame, the frames, and one unit direction per
/// vertex (angle arg(u) / n: one of the n the symmetry makes equal).
struct DirectionField {
    int symmetry = 2;
    std::vector<std::complex<double>> value;  // per vertex, in its intrinsic angles (see field_mesh)
    std::vector<Vec3> direction;
};

struct FieldSingularity {
    Index face = 0;
    int index = 0;  // in 1/n turns
};

namespace detail {

/// An edge with its two vertices, cotangent weight and transport angle rho_ij (i < j).
struct FieldEdge {
    Index i = 0, j = 0;
    double weight = 0.0, rho = 0.0;
};

inline Vec3 any_tangent(const Vec3& n) {
    const Vec3 a = std::abs(n.x) < 0.6f ? Vec3(1, 0, 0) : (std::abs(n.y) < 0.6f ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    const Vec3 t = a - glm::dot(a, n) * n;
    const float l = glm::length(t);
    return l > 0.0f ? t / l : Vec3(1, 0, 0);
}

inline double wrap_angle(double a) {
    constexpr double tau = 2.0 * std::numbers::pi;
    a = std::fmod(a, tau);
    if (a > std::numbers::pi) a -= tau;
    else if (a <= -std::numbers::pi) a += tau;
    return a;
}

/// The intrinsic angles (Knöppel 2013, sec. 5): at each vertex the corners of its faces are walked in order
/// round it, and the angle of each edge is the sum of the 3D corner angles before it, scaled so an interior
/// vertex's add to 2 pi (a boundary vertex keeps its own). Per corner c = 3 f + k (vertex t[k]): `theta[c]` the
/// angle of edge t[k] -> t[k+1] and `alpha[c]` the scaled angle to edge t[k] -> t[k+2]. Unlike angles of edges
/// projected into a tangent plane these cannot fold (a spike's plane can see its star wind 0 times), so the
/// indices of a closed surface sum to its Euler characteristic on any mesh, and being intrinsic they move with
/// the surface when it bends.
struct FieldMesh {
    std::vector<double> theta, alpha;
    std::vector<FieldEdge> edges;
    std::vector<double> area;
    std::vector<std::uint32_t> first;  // CSR: the corners of vertex v are corner_of[first[v] .. first[v + 1])
    std::vector<std::uint32_t> corner_of;
};

inline double corner_angle(std::span<const Vec3> p, Index i, Index j, Index k) {
    const glm::dvec3 a = glm::dvec3(p[j]) - glm::dvec3(p[i]), b = glm::dvec3(p[k]) - glm::dvec3(p[i]);
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

inline FieldMesh field_mesh(std::span<const Vec3> p, std::span<const Triangle> tris) {
    const std::size_t n = p.size(), corners = tris.size() * 3;
    FieldMesh m;
    m.theta.assign(corners, 0.0);
    m.alpha.assign(corners, 0.0);
    m.area.assign(n, 0.0);
    m.first.assign(n + 1, 0);
    for (const auto& t : tris)
        for (Index v : t) ++m.first[v + 1];
    for (std::size_t v = 0; v < n; ++v) m.first[v + 1] += m.first[v];
    m.corner_of.resize(corners);
    {
        std::vector<std::uint32_t> fill(m.first.begin(), m.first.end() - 1);
        for (std::size_t c = 0; c < corners; ++c) m.corner_of[fill[tris[c / 3][c % 3]]++] = std::uint32_t(c);
    }
    const auto vert = [&](std::size_t c, int step) { return tris[c / 3][(c % 3 + std::size_t(step)) % 3]; };
    std::vector<std::uint8_t> done(corners, 0);
    // Each vertex writes only its own corners: in parallel blocks of vertices, the same for any thread count.
    parallel_for(n, 0, [&](std::size_t begin, std::size_t end) {
        std::vector<std::uint32_t> fan;
        for (std::size_t v = begin; v < end; ++v) {
            const auto b = m.first[v], e = m.first[v + 1];
            double total = 0.0;
            bool closed_single = true;
            std::size_t seen = 0;
            // Corners of v keyed by their next and previous vertex, to walk from one face to the next round v.
            const auto find = [&](Index next) -> std::int64_t {
                for (auto q = b; q < e; ++q)
                    if (!done[m.corner_of[q]] && vert(m.corner_of[q], 1) == next) return m.corner_of[q];
                return -1;
            };
            while (seen < e - b) {
                // Start a fan: at a corner no undone corner precedes (a boundary), else at any undone corner.
                std::int64_t start = -1;
                for (auto q = b; q < e && start < 0; ++q) {
                    const auto c = m.corner_of[q];
                    if (done[c]) continue;
                    bool preceded = false;
                    for (auto r = b; r < e; ++r)
                        if (!done[m.corner_of[r]] && m.corner_of[r] != c && vert(m.corner_of[r], 2) == vert(c, 1))
                            preceded = true;
                    if (!preceded) start = c;
                }
                if (start < 0)
                    for (auto q = b; q < e && start < 0; ++q)
                        if (!done[m.corner_of[q]]) start = m.corner_of[q];
                fan.clear();
                for (std::int64_t c = start; c >= 0; c = find(vert(std::size_t(c), 2))) {
                    done[std::size_t(c)] = 1;
                    fan.push_back(std::uint32_t(c));
                }
                const bool closed = vert(fan.back(), 2) == vert(fan.front(), 1);
                if (!closed || seen > 0) closed_single = false;
                for (auto c : fan) {
                    m.theta[c] = total;
                    m.alpha[c] = corner_angle(p, Index(v), vert(c, 1), vert(c, 2));
                    if (!std::isfinite(m.alpha[c])) m.alpha[c] = 0.0;
                    total += m.alpha[c];
                }
                seen += fan.size();
            }
            if (closed_single && seen == e - b && total > 0.0) {
                const double scale = 2.0 * std::numbers::pi / total;
                for (auto q = b; q < e; ++q) {
                    m.theta[m.corner_of[q]] *= scale;
                    m.alpha[m.corner_of[q]] *= scale;
                }
            }
        }
    });
    std::vector<FieldEdge> half;
    half.reserve(corners);
    for (std::size_t f = 0; f < tris.size(); ++f) {
        const auto& t = tris[f];
        const glm::dvec3 a(p[t[0]]), bb(p[t[1]]), c(p[t[2]]);
        const double area = 0.5 * glm::length(glm::cross(bb - a, c - a));
        if (!(area > 0.0) || !std::isfinite(area)) continue;
        for (int k = 0; k < 3; ++k) {
            const Index i = t[std::size_t(k)], j = t[std::size_t((k + 1) % 3)], o = t[std::size_t((k + 2) % 3)];
            m.area[i] += area / 3.0;
            const glm::dvec3 u = glm::dvec3(p[i]) - glm::dvec3(p[o]), w = glm::dvec3(p[j]) - glm::dvec3(p[o]);
            const double cot = glm::dot(u, w) / (2.0 * area);  // cot of the angle opposite ij
            // rho of the directed edge i -> j: theta of j -> i (corner k + 1's previous edge) + pi - theta of i -> j.
            const std::size_t ci = 3 * f + std::size_t(k), cj = 3 * f + std::size_t((k + 1) % 3);
            double rho = m.theta[cj] + m.alpha[cj] + std::numbers::pi - m.theta[ci];
            if (i > j) rho = -rho;
            half.push_back({std::min(i, j), std::max(i, j), 0.5 * cot, rho});
        }
    }
    std::sort(half.begin(), half.end(),
              [](const FieldEdge& x, const FieldEdge& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
    for (const auto& h : half) {
        if (h.i == h.j) continue;
        if (!m.edges.empty() && m.edges.back().i == h.i && m.edges.back().j == h.j) m.edges.back().weight += h.weight;
        else m.edges.push_back(h);
    }
    for (auto& e : m.edges) e.weight = std::clamp(e.weight, 0.01, 1e3);
    return m;
}

/// The intrinsic angle of tangent `d` at vertex v (projected into the corner it points into). At a boundary
/// vertex, whose corners span less than a turn, -d is tried when d points out of the surface (its angle + pi
/// encodes the same line).
inline double intrinsic_angle(const FieldMesh& m, std::span<const Vec3> p, std::span<const Triangle> tris, Index v,
                              const Vec3& nrm, const Vec3& d) {
    const Vec3 dt0 = d - glm::dot(d, nrm) * nrm;
    if (!(glm::length(dt0) > 0.0f)) return 0.0;
    for (int flip = 0; flip < 2; ++flip) {
        const Vec3 dt = flip ? -dt0 : dt0;
        for (auto q = m.first[v]; q < m.first[v + 1]; ++q) {
            const auto c = m.corner_of[q];
            const auto& t = tris[c / 3];
            const Vec3 a = p[t[(c % 3 + 1) % 3]] - p[v], b = p[t[(c % 3 + 2) % 3]] - p[v];
            const Vec3 fn = glm::cross(a, b);
            // d lies in this corner's wedge: on a's left and b's right (seen from the face's normal).
            if (glm::dot(glm::cross(a, dt), fn) >= 0.0f && glm::dot(glm::cross(dt, b), fn) >= 0.0f) {
                const double real = corner_angle(p, v, t[(c % 3 + 1) % 3], t[(c % 3 + 2) % 3]);
                const Vec3 un = glm::normalize(fn);
                const Vec3 dp = dt - glm::dot(dt, un) * un;
                const double part = std::atan2(double(glm::length(glm::cross(a, dp))), double(glm::dot(a, dp)));
                return m.theta[c] + (real > 0.0 ? m.alpha[c] * std::min(part / real, 1.0) : 0.0) +
                       (flip ? std::numbers::pi : 0.0);
            }
        }
    }
    return 0.0;
}

/// The unit 3D tangent at intrinsic angle psi at vertex v, for a field of n-fold symmetry: of the n equal
/// angles psi + 2 pi k / n, the first that lies in a corner's wedge (a boundary vertex's corners span less than
/// a turn), rotated from the corner's first edge by the unscaled part of the angle, in the face's plane, then
/// projected into the normal's plane.
inline Vec3 intrinsic_direction(const FieldMesh& m, std::span<const Vec3> p, std::span<const Triangle> tris, Index v,
                                const Vec3& nrm, double psi, int n = 1) {
    constexpr double tau = 2.0 * std::numbers::pi;
    for (int pass = 0; pass < 2; ++pass)
        for (int k = 0; k < n; ++k)
            for (auto q = m.first[v]; q < m.first[v + 1]; ++q) {
                const auto c = m.corner_of[q];
                double x = std::fmod(psi + tau * k / n - m.theta[c], tau);
                if (x < 0.0) x += tau;
                if (x > tau - 1e-6) x = 0.0;  // on the corner's first edge, up to rounding (a boundary's own edge)
                if (x > m.alpha[c] + 1e-6 && pass == 0) continue;  // the second pass takes the first corner, clamped
                const auto& t = tris[c / 3];
                const Vec3 a = p[t[(c % 3 + 1) % 3]] - p[v], b = p[t[(c % 3 + 2) % 3]] - p[v];
                const Vec3 fn = glm::cross(a, b);
                if (!(glm::length(fn) > 0.0f)) continue;
                const Vec3 ua = glm::normalize(a), side = glm::normalize(glm::cross(glm::normalize(fn), ua));
                const double real = corner_angle(p, v, t[(c % 3 + 1) % 3], t[(c % 3 + 2) % 3]);
                const double r = m.alpha[c] > 0.0 ? std::min(x / m.alpha[c], 1.0) * real : 0.0;
                const Vec3 d = float(std::cos(r)) * ua + float(std::sin(r)) * side;
                const Vec3 dt = d - glm::dot(d, nrm) * nrm;
                const float l = glm::length(dt);
                if (l > 1e-12f) return dt / l;
            }
    return any_tangent(nrm);
}

/// The Hermitian energy matrix A (+ diagonal `extra` per vertex).
inline ComplexMatrix field_energy(const FieldMesh& m, int n, const std::vector<double>& extra) {
    return connection_matrix(
        m.area.size(), m.edges.size(),
        [&](std::size_t k) {
            const FieldEdge& e = m.edges[k];
            // conj(u_j) A_ji u_i + conj(u_i) A_ij u_j = -2 w Re(conj(u_j) r u_i)
            return ConnectionEdge{e.i, e.j, e.weight, std::polar(1.0, double(n) * e.rho)};
        },
        extra);
}

}  // namespace detail

namespace detail {

/// direction_field on a field mesh already built (hatch_field reuses its edges); `m`'s areas get a floor.
inline DirectionField direction_field_on(FieldMesh& m, std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const PrincipalCurvatures& curv,
                                         float radius, const DirectionFieldOptions& o) {
    const std::size_t n = positions.size();
    if (normals.size() != n || curv.size() != n)
        throw std::invalid_argument("direction_field: normals or curvature have a different vertex count");
    if (o.symmetry < 1 || o.symmetry > 6) throw std::invalid_argument("direction_field: symmetry must be 1 to 6");
    if (!(radius > 0.0f) || !std::isfinite(radius))
        throw std::invalid_argument("direction_field: the radius must be positive");
    const double L = o.feature > 0.0f ? double(o.feature) : 0.15 * double(radius);
    const int sym = o.symmetry;
    DirectionField f;
    f.symmetry = sym;
    double total_area = 0.0;
    for (double a : m.area) total_area += a;
    const double mean_area = n > 0 ? total_area / double(n) : 1.0;
    for (double& a : m.area) a = std::max(a, 1e-3 * mean_area);  // isolated vertices keep a mass

    // Alignment target and weight.
    const double s = double(o.alignment) / (L * L);
    std::vector<std::complex<double>> rhs(n, 0.0);
    std::vector<double> extra(n, 0.0);
    double strongest = 0.0;
    std::vector<double> weight(n, 0.0);
    parallel_for(n, 0, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const double a1 = std::abs(curv.k1[i]), a2 = std::abs(curv.k2[i]);
            const double an = std::abs(a1 - a2) * L;
            const double c = std::isfinite(an) ? an / (1.0 + an) : 0.0;
            const Vec3 d = a1 >= a2 ? curv.d1[i] : curv.d2[i];
            const double phi = intrinsic_angle(m, positions, triangles, Index(i), normals[i], d);
            extra[i] = s * c * m.area[i];
            rhs[i] = extra[i] * std::polar(1.0, double(sym) * phi);
            weight[i] = c;
        }
    });
    for (const double c : weight) strongest = std::max(strongest, c);
    // A small shift (a millionth of the feature scale's stiffness) keeps the matrix definite on a torus,
    // whose connection admits a parallel field.
    const double shift = 1e-6 / (L * L);
    for (std::size_t i = 0; i < n; ++i) extra[i] += shift * m.area[i];

    Eigen::VectorXcd u(static_cast<Eigen::Index>(n));
    ConnectionSolver solver(field_energy(m, sym, extra), o.solver);
    if (o.alignment > 0.0f && strongest > 1e-3) {
        Eigen::VectorXcd b(static_cast<Eigen::Index>(n));
        for (std::size_t i = 0; i < n; ++i) b[Eigen::Index(i)] = rhs[i];
        u = solver.solve(b);
    } else {
        u = solver.smallest_eigenvector(m.area, o.eigen_iterations);
    }
    f.value.resize(n);
    f.direction.resize(n);
    parallel_for(n, 0, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::complex<double> z = u[Eigen::Index(i)];
            f.value[i] = std::isfinite(z.real()) && std::isfinite(z.imag()) ? z : std::complex<double>(0.0);
            const double psi = std::arg(f.value[i]) / double(sym);
            f.direction[i] = intrinsic_direction(m, positions, triangles, Index(i), normals[i], psi, sym);
        }
    });
    return f;
}

}  // namespace detail

/// The field (see the header comment). `radius` sets the default feature size.
inline DirectionField direction_field(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                      std::span<const Triangle> triangles, const PrincipalCurvatures& curv,
                                      float radius, const DirectionFieldOptions& o = {}) {
    detail::FieldMesh m = detail::field_mesh(positions, triangles);
    return detail::direction_field_on(m, positions, normals, triangles, curv, radius, o);
}

/// The directions of a field on the same mesh in another pose (`positions`, `normals`): the values are kept in
/// intrinsic angles, so the directions follow the surface as it bends.
inline std::vector<Vec3> field_directions(const DirectionField& f, std::span<const Vec3> positions,
                                          std::span<const Vec3> normals, std::span<const Triangle> triangles) {
    const detail::FieldMesh m = detail::field_mesh(positions, triangles);
    std::vector<Vec3> out(positions.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = detail::intrinsic_direction(m, positions, triangles, Index(i), normals[i],
                                             std::arg(f.value[i]) / double(f.symmetry), f.symmetry);
    return out;
}

/// The faces around which the field turns, with their index (see the header comment).
inline std::vector<FieldSingularity> field_singularities(const DirectionField& f, std::span<const Vec3> p,
                                                         std::span<const Triangle> triangles) {
    std::vector<FieldSingularity> out;
    const int n = f.symmetry;
    constexpr double tau = 2.0 * std::numbers::pi;
    const detail::FieldMesh m = detail::field_mesh(p, triangles);
    for (std::size_t fi = 0; fi < triangles.size(); ++fi) {
        const auto& t = triangles[fi];
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
        double turn = 0.0, corners = 0.0;
        for (int k = 0; k < 3; ++k) {
            const std::size_t ci = 3 * fi + std::size_t(k), cj = 3 * fi + std::size_t((k + 1) % 3);
            const Index i = t[std::size_t(k)], j = t[std::size_t((k + 1) % 3)];
            corners += m.alpha[ci];
            const double rho = m.theta[cj] + m.alpha[cj] + std::numbers::pi - m.theta[ci];
            turn += detail::wrap_angle(std::arg(f.value[j]) - std::arg(f.value[i]) - double(n) * rho);
        }
        const double omega = corners - std::numbers::pi;
        const int index = int(std::lround((turn + double(n) * omega) / tau));
        if (index != 0) out.push_back({Index(fi), index});
    }
    return out;
}

}  // namespace zahir::npr
