#pragma once
// Per-vertex curvature: corner areas, principal curvatures and directions, the derivative tensor, smoothing,
// and the view-dependent radial curvature kr and its derivative Dw kr.
//
// Method: Rusinkiewicz 2004, "Estimating curvatures and their derivatives on triangle meshes" (3DPVT): a
// second fundamental form per face, fitted by least squares to the normal differences along its edges, moved
// into each vertex's tangent frame and averaged with Voronoi / mixed corner areas (Meyer, Desbrun, Schroeder
// and Barr 2003, with the obtuse-triangle split of the fact sheet, sec. 1.1). The derivative tensor C = grad II
// is fitted the same way to differences of II. Radial curvature: DeCarlo, Finkelstein, Rusinkiewicz and
// Santella 2003, "Suggestive contours for conveying shape".
//
// Conventions: with outward normals a convex surface is positive (unit sphere: k1 = k2 = +1). k1 >= k2 by value
// (not by magnitude); d1, d2 are unit, tangent, and d2 = n x d1. The derivative coefficients (a, b, c, d) =
// (C111, C112, C122, C222) are in the (d1, d2) frame, so C(x, x, x) = a x1^3 + 3b x1^2 x2 + 3c x1 x2^2 + d x2^3;
// flipping d1 (and d2) flips all four.
//
// Shape: plain cores over flat arrays (positions, normals, triangles, a vertex-to-corner table) that run in
// parallel over faces or vertices with no shared reductions, so results are identical for any thread count;
// thin templates at the end take any zahir::Surface.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/surface/view_terms.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

// ---------------------------------------------------------------------------------------------------------------
// Results

/// For each vertex, the face corners that touch it, in face order: corner 3f + j is corner j of face f.
/// Depends on the triangles only, so it survives a change of positions.
struct VertexCorners {
    std::vector<Index> offsets;  // size num_vertices + 1; vertex v owns corners[offsets[v] .. offsets[v + 1])
    std::vector<Index> corners;  // size 3 * num_faces

    std::span<const Index> of(std::size_t v) const {
        return std::span<const Index>(corners).subspan(offsets[v], offsets[v + 1] - offsets[v]);
    }
};

/// Mixed Voronoi areas: one per face corner (3f + j) and their sum per vertex. The vertex areas sum to the
/// surface's area.
struct PointAreas {
    std::vector<float> corner;
    std::vector<float> vertex;
};

/// Per-vertex marks for places where the estimate is a documented placeholder rather than a fit.
enum CurvatureFlag : std::uint8_t {
    curvature_ok = 0,
    curvature_no_area = 1,  // no face of positive area touches the vertex (isolated, or only degenerate faces):
                            // k1 = k2 = 0 and derivatives 0; d1, d2 are some tangent frame of the normal
    curvature_no_fit = 2,   // faces touch it, but none could be fitted (all singular): k1 = k2 = 0
    curvature_repaired = 4, // a non-finite intermediate (never expected) was replaced by 0
};

/// Principal curvatures and directions per vertex.
struct PrincipalCurvatures {
    std::vector<float> k1, k2;    // k1 >= k2
    std::vector<Vec3> d1, d2;     // unit, tangent, d2 = n x d1
    std::vector<std::uint8_t> flags;  // CurvatureFlag bits

    std::size_t size() const { return k1.size(); }
    float mean(std::size_t v) const { return 0.5f * (k1[v] + k2[v]); }
    float gaussian(std::size_t v) const { return k1[v] * k2[v]; }
};

/// The derivative tensor C = grad II per vertex: (a, b, c, d) = (C111, C112, C122, C222) in (d1, d2).
struct CurvatureDerivatives {
    std::vector<std::array<float, 4>> c;

    std::size_t size() const { return c.size(); }
    /// sqrt(a^2 + 3b^2 + 3c^2 + d^2): independent of the directions' signs.
    float magnitude(std::size_t v) const {
        const auto& x = c[v];
        return std::sqrt(x[0] * x[0] + 3.0f * x[1] * x[1] + 3.0f * x[2] * x[2] + x[3] * x[3]);
    }
};

// View-dependent terms for one eye point, per vertex (DeCarlo et al. 2003), in ViewTerms
// (surface/view_terms.hpp). With v = normalize(eye - p),
// cos(theta) = n.v and w = the unit projection of v into the tangent plane:
//   kr   = II(w, w) = k1 cos^2(phi) + k2 sin^2(phi), phi the angle from d1 to w,
//   dwkr = D_w kr = C(w, w, w) - 2 tau_r^2 cot(theta), tau_r = II(w, n x w) (the perspective term drops out).
// Where v is along the normal (sin(theta) <= 1e-6) w is undefined: kr is set to the mean curvature (the mean of
// kr over all w) and dwkr to 0, finite by construction.

struct CurvatureOptions {
    unsigned threads = 0;  // 0: default_threads()
    /// Width sigma (model units) of the diffusion filter applied to curvature and then to its derivatives
    /// (fact sheet sec. 1.7); 0 keeps the raw per-vertex estimates.
    float smoothing_sigma = 0.0f;
};

// ---------------------------------------------------------------------------------------------------------------
// Small math, in the open for the tests (zahir::detail).

namespace detail {

/// A face's second fundamental form [[e, f], [f, g]] in its own frame (t, b), t along edge 0.
struct FaceTensor {
    Vec3 t{0.0f}, b{0.0f}, n{0.0f};  // n = t x b, the unit face normal
    float e = 0.0f, f = 0.0f, g = 0.0f;
    bool ok = false;  // false: degenerate face or singular fit; it then takes no part in any average
};

/// Solves the symmetric tridiagonal system (diag d, off-diagonal o) in place into x by LDL^T, every entry
/// read only after it is written (the bug the fact sheet warns about read L entries first). Returns false if a
/// pivot is not positive relative to `scale` (a singular or indefinite matrix): the caller skips the face.
template <int N>
bool solve_tridiagonal_spd(std::array<double, N> d, std::array<double, N - 1> o, std::array<double, N> rhs,
                           std::array<double, N>& x, double scale) {
    const double tiny = 1e-12 * scale;
    std::array<double, N - 1> l{};
    if (!(d[0] > tiny)) return false;
    for (int i = 1; i < N; ++i) {
        l[i - 1] = o[i - 1] / d[i - 1];
        d[i] -= l[i - 1] * o[i - 1];
        if (!(d[i] > tiny)) return false;
        rhs[i] -= l[i - 1] * rhs[i - 1];
    }
    x[N - 1] = rhs[N - 1] / d[N - 1];
    for (int i = N - 2; i >= 0; --i) x[i] = rhs[i] / d[i] - l[i] * x[i + 1];
    return true;
}

/// Minimal rotation of the orthonormal pair (u, v) that takes its normal u x v onto the unit normal nt.
inline void rotate_frame(Vec3& u, Vec3& v, const Vec3& nt) {
    const Vec3 no = glm::cross(u, v);
    const float c = glm::dot(no, nt);
    if (c <= -0.99999f) {  // opposite normals: the rotation is ill-defined; a half turn about v is one choice
        u = -u;
        return;
    }
    const Vec3 perp = nt - c * no;
    const Vec3 dir = (no + nt) / (1.0f + c);
    u -= glm::dot(u, perp) * dir;
    v -= glm::dot(v, perp) * dir;
}

/// Coordinates, in the basis (a, b), of the target basis (ta, tb) after rotating it into the plane of (a, b).
inline void basis_change(const Vec3& a, const Vec3& b, Vec3 ta, Vec3 tb, float r1[2], float r2[2]) {
    rotate_frame(ta, tb, glm::cross(a, b));
    r1[0] = glm::dot(ta, a), r1[1] = glm::dot(ta, b);
    r2[0] = glm::dot(tb, a), r2[1] = glm::dot(tb, b);
}

/// basis_change(t, b, u, w, r1, r2) for a source frame whose normal n = u x w and a target whose normal
/// nf = t x b are known: the rotation folded into nine dot products (t . nf = 0 removes the rest).
inline void project_frame(const Vec3& u, const Vec3& w, const Vec3& n, const Vec3& t, const Vec3& b, const Vec3& nf,
                          float r1[2], float r2[2]) {
    const float c = glm::dot(n, nf);
    if (c <= -0.99999f) {  // as rotate_frame: a half turn about w
        r1[0] = -glm::dot(u, t), r1[1] = -glm::dot(u, b);
        r2[0] = glm::dot(w, t), r2[1] = glm::dot(w, b);
        return;
    }
    const float k = 1.0f / (1.0f + c);
    const float nt = glm::dot(n, t) * k, nb = glm::dot(n, b) * k;
    const float un = glm::dot(u, nf), wn = glm::dot(w, nf);
    r1[0] = glm::dot(u, t) - un * nt, r1[1] = glm::dot(u, b) - un * nb;
    r2[0] = glm::dot(w, t) - wn * nt, r2[1] = glm::dot(w, b) - wn * nb;
}

/// A face's derivative tensor in its frame (t, b), normal n.
struct FaceDerivative {
    Vec3 t{0.0f}, b{0.0f}, n{0.0f};
    std::array<float, 4> c{};
    bool ok = false;
};

/// II(x, y) for II = [[e, f], [f, g]].
inline float form2(float e, float f, float g, const float x[2], const float y[2]) {
    return e * x[0] * y[0] + f * (x[0] * y[1] + x[1] * y[0]) + g * x[1] * y[1];
}

/// C(x, y, z) for the symmetric cubic form with coefficients (C111, C112, C122, C222).
inline float form3(const std::array<float, 4>& c, const float x[2], const float y[2], const float z[2]) {
    return c[0] * x[0] * y[0] * z[0] +
           c[1] * (x[0] * y[0] * z[1] + x[0] * y[1] * z[0] + x[1] * y[0] * z[0]) +
           c[2] * (x[0] * y[1] * z[1] + x[1] * y[0] * z[1] + x[1] * y[1] * z[0]) + c[3] * x[1] * y[1] * z[1];
}

/// Some unit tangent of n (for vertices with no usable edge).
inline Vec3 any_tangent(const Vec3& n) {
    const Vec3 axis = std::abs(n.x) < 0.6f ? Vec3(1, 0, 0) : (std::abs(n.y) < 0.6f ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    return glm::normalize(glm::cross(n, axis));
}

/// Mixed corner areas of one face (fact sheet sec. 1.1; Meyer et al. 2003 for the Voronoi part). The obtuse
/// split gives each acute corner j its Voronoi share (1/8)|e_oj|^2 tan(angle_j), not Meyer's A/4.
inline std::array<float, 3> corner_areas(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    const DVec3 p[3] = {DVec3(p0), DVec3(p1), DVec3(p2)};
    const DVec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const double area = 0.5 * glm::length(glm::cross(e[0], e[1]));
    std::array<float, 3> out{0.0f, 0.0f, 0.0f};
    if (!(area > 0.0) || !std::isfinite(area)) return out;
    const double l[3] = {glm::dot(e[0], e[0]), glm::dot(e[1], e[1]), glm::dot(e[2], e[2])};
    const double bw[3] = {l[0] * (l[1] + l[2] - l[0]), l[1] * (l[2] + l[0] - l[1]), l[2] * (l[0] + l[1] - l[2])};
    for (int o = 0; o < 3; ++o) {
        if (bw[o] > 0.0) continue;
        // Corner o is right or obtuse; j = o+1, o+2 are acute. The edge from j to o, and the other edge at j:
        double sum = 0.0;
        for (int k = 1; k <= 2; ++k) {
            const int j = (o + k) % 3, m = (o + 3 - k) % 3;  // m: the third corner
            const DVec3 ejo = p[o] - p[j], ejm = p[m] - p[j];
            const double dot = glm::dot(ejo, ejm);
            const double a = dot > 0.0 ? 0.125 * glm::dot(ejo, ejo) * (2.0 * area / dot) : 0.0;
            out[j] = static_cast<float>(a);
            sum += a;
        }
        out[o] = static_cast<float>(std::max(0.0, area - sum));
        return out;
    }
    const double total = bw[0] + bw[1] + bw[2];
    for (int j = 0; j < 3; ++j) out[j] = static_cast<float>(0.5 * area * (bw[(j + 1) % 3] + bw[(j + 2) % 3]) / total);
    return out;
}

/// Fits II to one face: the three edges e_j (opposite corner j) and normal differences n_{j-1} - n_{j+1}
/// give six equations in (e, f, g), solved through their normal equations (Rusinkiewicz 2004, sec. 3).
inline FaceTensor fit_face_tensor(const Vec3 p[3], const Vec3 n[3]) {
    FaceTensor ft;
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const float len0 = glm::length(e[0]);
    const Vec3 nf = glm::cross(e[0], e[1]);
    const float lnf = glm::length(nf);
    if (!(len0 > 0.0f) || !(lnf > 0.0f) || !std::isfinite(lnf)) return ft;
    ft.t = e[0] / len0;
    ft.n = nf / lnf;
    ft.b = glm::cross(ft.n, ft.t);
    double suu = 0, suv = 0, svv = 0, r0 = 0, r1 = 0, r2 = 0;
    for (int j = 0; j < 3; ++j) {
        const double u = glm::dot(e[j], ft.t), v = glm::dot(e[j], ft.b);
        const Vec3 dn = n[(j + 2) % 3] - n[(j + 1) % 3];
        const double al = glm::dot(dn, ft.t), be = glm::dot(dn, ft.b);
        suu += u * u, suv += u * v, svv += v * v;
        r0 += u * al, r1 += v * al + u * be, r2 += v * be;
    }
    std::array<double, 3> x{};
    if (!solve_tridiagonal_spd<3>({suu, suu + svv, svv}, {suv, suv}, {r0, r1, r2}, x, suu + svv)) return ft;
    ft.e = static_cast<float>(x[0]), ft.f = static_cast<float>(x[1]), ft.g = static_cast<float>(x[2]);
    ft.ok = std::isfinite(ft.e) && std::isfinite(ft.f) && std::isfinite(ft.g);
    return ft;
}

/// One Jacobi rotation diagonalises [[ku, kuv], [kuv, kv]] in the frame (u, v); returns k1 >= k2 and d1 (unit),
/// with d2 = n x d1 left to the caller.
inline void diagonalize(float ku, float kuv, float kv, const Vec3& u, const Vec3& v, float& k1, float& k2, Vec3& d1) {
    double tau = 0.0;
    if (kuv != 0.0f) {
        const double h = 0.5 * (static_cast<double>(kv) - ku) / kuv;
        tau = (h < 0.0) ? 1.0 / (h - std::sqrt(1.0 + h * h)) : 1.0 / (h + std::sqrt(1.0 + h * h));
        if (!std::isfinite(tau)) tau = 0.0;
    }
    const double c = 1.0 / std::sqrt(1.0 + tau * tau), s = tau * c;
    k1 = static_cast<float>(ku - tau * kuv);
    k2 = static_cast<float>(kv + tau * kuv);
    d1 = static_cast<float>(c) * u - static_cast<float>(s) * v;
    if (k1 < k2) {  // order by value; the other eigenvector is s u + c v
        std::swap(k1, k2);
        d1 = static_cast<float>(s) * u + static_cast<float>(c) * v;
    }
}

inline float finite_or_zero(float x, std::uint8_t& flags) {
    if (std::isfinite(x)) return x;
    flags |= curvature_repaired;
    return 0.0f;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------------------------
// Cores over flat arrays

/// Per-face buffers the cores need between their face and vertex passes. Passing the same scratch to
/// repeated calls (every frame of an animation) saves allocating and faulting in fresh pages each time.
struct CurvatureScratch {
    std::vector<detail::FaceTensor> faces;
    std::vector<detail::FaceDerivative> face_derivatives;
};

/// Vertex-to-corner table by counting sort, corners in face order.
inline VertexCorners build_vertex_corners(std::size_t num_vertices, std::span<const Triangle> triangles) {
    VertexCorners vc;
    vc.offsets.assign(num_vertices + 1, 0);
    for (const Triangle& t : triangles)
        for (Index v : t) ++vc.offsets[v + 1];
    for (std::size_t v = 0; v < num_vertices; ++v) vc.offsets[v + 1] += vc.offsets[v];
    vc.corners.resize(3 * triangles.size());
    std::vector<Index> fill(vc.offsets.begin(), vc.offsets.end() - 1);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int j = 0; j < 3; ++j) vc.corners[fill[triangles[f][j]]++] = static_cast<Index>(3 * f + j);
    return vc;
}

/// Max 1999 vertex normals, gathered per vertex (so parallel and deterministic): sum over corners of
/// (e_a x e_b) / (|e_a|^2 |e_b|^2), normalised; corners with a zero-length edge are skipped and a vertex with
/// nothing to sum gets (0, 0, 1), as compute_vertex_normals does.
inline void vertex_normals_max1999(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                   const VertexCorners& vc, std::span<Vec3> out, unsigned threads = 0) {
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        // Float. The weight 1/(|a|^2 |b|^2) scales as length^-4, which over- or underflows a float for edges
        // far from 1, so the edges are first divided by one edge length of the vertex (the direction, the only
        // thing kept, does not change).
        for (std::size_t v = begin; v < end; ++v) {
            Vec3 sum(0.0f);
            const Vec3 p = positions[v];
            float inv = 0.0f;
            for (Index c : vc.of(v)) {
                const Triangle& t = triangles[c / 3];
                const Index j = c % 3;
                Vec3 a = positions[t[j == 2 ? 0 : j + 1]] - p, b = positions[t[j == 0 ? 2 : j - 1]] - p;
                if (inv == 0.0f) {
                    const float l = glm::length(a);
                    if (l > 0.0f && std::isfinite(l)) inv = 1.0f / l;
                }
                a *= inv, b *= inv;
                const float la = glm::dot(a, a), lb = glm::dot(b, b);
                if (la > 0.0f && lb > 0.0f) sum += glm::cross(a, b) * ((1.0f / la) * (1.0f / lb));
            }
            float len = glm::length(sum);
            if (!std::isfinite(len)) {  // a needle next to a normal edge can still overflow: rescale first
                const float m = std::max({std::abs(sum.x), std::abs(sum.y), std::abs(sum.z)});
                if (m > 0.0f && std::isfinite(m)) sum /= m;
                len = glm::length(sum);
            }
            out[v] = (len > 0.0f && std::isfinite(len)) ? sum / len : Vec3(0.0f, 0.0f, 1.0f);
        }
    });
}

/// Corner areas (per face, parallel) and their per-vertex sums (per vertex, parallel).
inline void compute_point_areas(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                const VertexCorners& vc, PointAreas& out, unsigned threads = 0) {
    out.corner.resize(3 * triangles.size());
    out.vertex.resize(positions.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) {
            const Triangle& t = triangles[f];
            const auto a = detail::corner_areas(positions[t[0]], positions[t[1]], positions[t[2]]);
            out.corner[3 * f] = a[0], out.corner[3 * f + 1] = a[1], out.corner[3 * f + 2] = a[2];
        }
    });
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            float sum = 0.0f;
            for (Index c : vc.of(v)) sum += out.corner[c];
            out.vertex[v] = sum;
        }
    });
}

/// Principal curvatures and directions (Rusinkiewicz 2004, sec. 3-4): per-face II fits, moved into each
/// vertex's frame and averaged with weights corner area / vertex area, then diagonalised.
inline void compute_principal_curvatures(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const VertexCorners& vc,
                                         const PointAreas& areas, PrincipalCurvatures& out, unsigned threads = 0,
                                         CurvatureScratch* scratch = nullptr) {
    const std::size_t nv = positions.size();
    CurvatureScratch local;
    std::vector<detail::FaceTensor>& faces = (scratch ? *scratch : local).faces;
    faces.resize(triangles.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) {
            const Triangle& t = triangles[f];
            const Vec3 p[3] = {positions[t[0]], positions[t[1]], positions[t[2]]};
            const Vec3 n[3] = {normals[t[0]], normals[t[1]], normals[t[2]]};
            faces[f] = detail::fit_face_tensor(p, n);
        }
    });
    out.k1.resize(nv), out.k2.resize(nv), out.d1.resize(nv), out.d2.resize(nv), out.flags.resize(nv);
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const Vec3 n = normals[v];
            const auto corners = vc.of(v);
            std::uint8_t flags = curvature_ok;
            // Initial frame: the outgoing edge of the vertex's last corner (fact sheet sec. 1.2), crossed with n.
            Vec3 u(0.0f);
            if (!corners.empty()) {
                const Index c = corners.back();
                const Triangle& t = triangles[c / 3];
                u = glm::cross(positions[t[(c % 3 + 1) % 3]] - positions[v], n);
            }
            const float lu = glm::length(u);
            u = (lu > 0.0f && std::isfinite(lu)) ? u / lu : detail::any_tangent(n);
            const Vec3 w = glm::cross(n, u);
            float ku = 0.0f, kuv = 0.0f, kv = 0.0f;
            bool fitted = false;
            const float area = areas.vertex[v];
            if (area > 0.0f) {
                for (Index c : corners) {
                    const detail::FaceTensor& ft = faces[c / 3];
                    const float wt = areas.corner[c] / area;
                    if (!ft.ok || wt == 0.0f) continue;
                    float r1[2], r2[2];
                    detail::project_frame(u, w, n, ft.t, ft.b, ft.n, r1, r2);
                    ku += wt * detail::form2(ft.e, ft.f, ft.g, r1, r1);
                    kuv += wt * detail::form2(ft.e, ft.f, ft.g, r1, r2);
                    kv += wt * detail::form2(ft.e, ft.f, ft.g, r2, r2);
                    fitted = true;
                }
            } else {
                flags |= curvature_no_area;
            }
            if (area > 0.0f && !fitted) flags |= curvature_no_fit;
            float k1, k2;
            Vec3 d1;
            detail::diagonalize(ku, kuv, kv, u, w, k1, k2, d1);
            const float ld = glm::length(d1);
            d1 = (ld > 0.0f && std::isfinite(ld)) ? d1 / ld : u;
            out.k1[v] = detail::finite_or_zero(k1, flags);
            out.k2[v] = detail::finite_or_zero(k2, flags);
            out.d1[v] = d1;
            out.d2[v] = glm::cross(n, d1);
            out.flags[v] = flags;
        }
    });
}

/// The derivative tensor (Rusinkiewicz 2004, sec. 5): per face, the differences of the corners' II along the
/// edges fitted by (a, b, c, d) with the F residual counted twice, then moved into each vertex's (d1, d2) and
/// averaged like II (no re-diagonalisation).
inline void compute_curvature_derivatives(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                          std::span<const Triangle> triangles, const VertexCorners& vc,
                                          const PointAreas& areas, const PrincipalCurvatures& curv,
                                          CurvatureDerivatives& out, unsigned threads = 0,
                                          CurvatureScratch* scratch = nullptr) {
    using FaceC = detail::FaceDerivative;
    CurvatureScratch local;
    std::vector<FaceC>& faces = (scratch ? *scratch : local).face_derivatives;
    faces.resize(triangles.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) {
            const Triangle& tri = triangles[f];
            FaceC& fc = faces[f];
            fc.ok = false;
            const Vec3 p[3] = {positions[tri[0]], positions[tri[1]], positions[tri[2]]};
            const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
            const float len0 = glm::length(e[0]);
            const Vec3 nf = glm::cross(e[0], e[1]);
            const float lnf = glm::length(nf);
            if (!(len0 > 0.0f) || !(lnf > 0.0f) || !std::isfinite(lnf)) continue;
            fc.t = e[0] / len0;
            fc.n = nf / lnf;
            fc.b = glm::cross(fc.n, fc.t);
            // Each corner's II in the face frame (t, b): (k1, 0, k2) in (d1, d2) moved by basis_change.
            float E[3], F[3], G[3];
            for (int j = 0; j < 3; ++j) {
                const Index v = tri[j];
                float r1[2], r2[2];
                detail::project_frame(fc.t, fc.b, fc.n, curv.d1[v], curv.d2[v], normals[v], r1, r2);
                const float k1 = curv.k1[v], k2 = curv.k2[v];
                E[j] = k1 * r1[0] * r1[0] + k2 * r1[1] * r1[1];
                F[j] = k1 * r1[0] * r2[0] + k2 * r1[1] * r2[1];
                G[j] = k1 * r2[0] * r2[0] + k2 * r2[1] * r2[1];
            }
            double suu = 0, suv = 0, svv = 0, q0 = 0, q1 = 0, q2 = 0, q3 = 0;
            for (int j = 0; j < 3; ++j) {
                const double u = glm::dot(e[j], fc.t), v = glm::dot(e[j], fc.b);
                const int a = (j + 2) % 3, b = (j + 1) % 3;
                const double dE = E[a] - E[b], dF = F[a] - F[b], dG = G[a] - G[b];
                suu += u * u, suv += u * v, svv += v * v;
                q0 += u * dE, q1 += v * dE + 2.0 * u * dF, q2 += 2.0 * v * dF + u * dG, q3 += v * dG;
            }
            std::array<double, 4> x{};
            if (!detail::solve_tridiagonal_spd<4>({suu, 2 * suu + svv, suu + 2 * svv, svv}, {suv, 2 * suv, suv},
                                                  {q0, q1, q2, q3}, x, suu + svv))
                continue;
            fc.c = {static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]),
                    static_cast<float>(x[3])};
            fc.ok = std::isfinite(fc.c[0]) && std::isfinite(fc.c[1]) && std::isfinite(fc.c[2]) &&
                    std::isfinite(fc.c[3]);
        }
    });
    out.c.resize(positions.size());
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            std::array<float, 4> acc{0.0f, 0.0f, 0.0f, 0.0f};
            const float area = areas.vertex[v];
            if (area > 0.0f)
                for (Index c : vc.of(v)) {
                    const FaceC& fc = faces[c / 3];
                    const float wt = areas.corner[c] / area;
                    if (!fc.ok || wt == 0.0f) continue;
                    float r1[2], r2[2];
                    detail::project_frame(curv.d1[v], curv.d2[v], normals[v], fc.t, fc.b, fc.n, r1, r2);
                    acc[0] += wt * detail::form3(fc.c, r1, r1, r1);
                    acc[1] += wt * detail::form3(fc.c, r1, r1, r2);
                    acc[2] += wt * detail::form3(fc.c, r1, r2, r2);
                    acc[3] += wt * detail::form3(fc.c, r2, r2, r2);
                }
            for (float& a : acc)
                if (!std::isfinite(a)) a = 0.0f;
            out.c[v] = acc;
        }
    });
}

namespace detail {

/// Visits the vertices the diffusion filter of width sigma around v reaches (fact sheet sec. 1.7): a flood
/// fill through mesh neighbours that does not expand past a vertex whose normal faces away (n_v . n_n <= 0)
/// or that lies 2.5 sigma or more from v. visit(n, weight) sees every accepted vertex, v itself first with
/// weight A_v; the weight is (1 - 0.16 x)^2 (n_v . n_n) A_n with x = |p_n - p_v|^2 / sigma^2.
template <class Visit>
void diffusion_neighbourhood(std::size_t v, float sigma, std::span<const Vec3> positions, std::span<const Vec3> normals,
                             std::span<const Triangle> triangles, const VertexCorners& vc, const PointAreas& areas,
                             std::vector<std::uint32_t>& stamp, std::uint32_t mark, std::vector<Index>& queue,
                             Visit&& visit) {
    const float inv_s2 = 1.0f / (sigma * sigma);
    const Vec3 pv = positions[v], nv = normals[v];
    queue.clear();
    queue.push_back(static_cast<Index>(v));
    stamp[v] = mark;
    visit(static_cast<Index>(v), areas.vertex[v]);
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const Index x = queue[head];
        for (Index c : vc.of(x)) {
            const Triangle& t = triangles[c / 3];
            for (int k = 1; k <= 2; ++k) {
                const Index n = t[(c % 3 + k) % 3];
                if (stamp[n] == mark) continue;
                stamp[n] = mark;
                const float dot = glm::dot(nv, normals[n]);
                if (!(dot > 0.0f)) continue;
                const Vec3 d = positions[n] - pv;
                const float xx = glm::dot(d, d) * inv_s2;
                if (!(xx < 6.25f)) continue;
                const float h = 1.0f - 0.16f * xx;
                const float wt = h * h * dot * areas.vertex[n];
                if (!(wt > 0.0f)) continue;
                visit(n, wt);
                queue.push_back(n);
            }
        }
    }
}

}  // namespace detail

/// Diffusion-smoothed principal curvatures (fact sheet sec. 1.7): each neighbour's tensor is moved into v's
/// frame, averaged with the filter's weights, and re-diagonalised. Reads `in`, writes `out` (distinct).
inline void smooth_principal_curvatures(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                        std::span<const Triangle> triangles, const VertexCorners& vc,
                                        const PointAreas& areas, float sigma, const PrincipalCurvatures& in,
                                        PrincipalCurvatures& out, unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.k1.resize(nv), out.k2.resize(nv), out.d1.resize(nv), out.d2.resize(nv), out.flags = in.flags;
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        std::vector<std::uint32_t> stamp(nv, 0);
        std::vector<Index> queue;
        std::uint32_t mark = 0;
        for (std::size_t v = begin; v < end; ++v) {
            const Vec3 u = in.d1[v], w = in.d2[v];
            double ku = 0, kuv = 0, kv = 0, total = 0;
            detail::diffusion_neighbourhood(v, sigma, positions, normals, triangles, vc, areas, stamp, ++mark, queue,
                                            [&](Index n, float wt) {
                float r1[2], r2[2];
                detail::basis_change(in.d1[n], in.d2[n], u, w, r1, r2);
                ku += wt * detail::form2(in.k1[n], 0.0f, in.k2[n], r1, r1);
                kuv += wt * detail::form2(in.k1[n], 0.0f, in.k2[n], r1, r2);
                kv += wt * detail::form2(in.k1[n], 0.0f, in.k2[n], r2, r2);
                total += wt;
            });
            if (!(total > 0.0)) {
                out.k1[v] = in.k1[v], out.k2[v] = in.k2[v], out.d1[v] = in.d1[v], out.d2[v] = in.d2[v];
                continue;
            }
            float k1, k2;
            Vec3 d1;
            detail::diagonalize(static_cast<float>(ku / total), static_cast<float>(kuv / total),
                                static_cast<float>(kv / total), u, w, k1, k2, d1);
            const float ld = glm::length(d1);
            d1 = (ld > 0.0f && std::isfinite(ld)) ? d1 / ld : u;
            out.k1[v] = detail::finite_or_zero(k1, out.flags[v]);
            out.k2[v] = detail::finite_or_zero(k2, out.flags[v]);
            out.d1[v] = d1;
            out.d2[v] = glm::cross(normals[v], d1);
        }
    }, 256);
}

/// Diffusion-smoothed derivative tensor: neighbours' C moved into v's (d1, d2) and averaged (not re-fitted).
inline void smooth_curvature_derivatives(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const VertexCorners& vc,
                                         const PointAreas& areas, float sigma, const PrincipalCurvatures& curv,
                                         const CurvatureDerivatives& in, CurvatureDerivatives& out,
                                         unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.c.resize(nv);
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        std::vector<std::uint32_t> stamp(nv, 0);
        std::vector<Index> queue;
        std::uint32_t mark = 0;
        for (std::size_t v = begin; v < end; ++v) {
            std::array<double, 4> acc{0, 0, 0, 0};
            double total = 0;
            detail::diffusion_neighbourhood(v, sigma, positions, normals, triangles, vc, areas, stamp, ++mark, queue,
                                            [&](Index n, float wt) {
                float r1[2], r2[2];
                detail::basis_change(curv.d1[n], curv.d2[n], curv.d1[v], curv.d2[v], r1, r2);
                acc[0] += wt * detail::form3(in.c[n], r1, r1, r1);
                acc[1] += wt * detail::form3(in.c[n], r1, r1, r2);
                acc[2] += wt * detail::form3(in.c[n], r1, r2, r2);
                acc[3] += wt * detail::form3(in.c[n], r2, r2, r2);
                total += wt;
            });
            if (!(total > 0.0)) {
                out.c[v] = in.c[v];
                continue;
            }
            for (int k = 0; k < 4; ++k) {
                const float x = static_cast<float>(acc[k] / total);
                out.c[v][k] = std::isfinite(x) ? x : 0.0f;
            }
        }
    }, 256);
}

/// kr, Dw kr and n.v for an eye point, per vertex (see ViewTerms). Cheap enough to run every frame.
inline void compute_view_terms(std::span<const Vec3> positions, std::span<const Vec3> normals,
                               const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv, const Vec3& eye,
                               ViewTerms& out, unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.eye = eye;
    out.ndotv.resize(nv), out.kr.resize(nv), out.dwkr.resize(nv);
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            Vec3 view = eye - positions[i];
            const float lv = glm::length(view);
            view = lv > 0.0f ? view / lv : normals[i];
            const float ndotv = glm::dot(normals[i], view);
            // In (d1, d2): w = (a, b) / sin(theta).
            const float a = glm::dot(view, curv.d1[i]), b = glm::dot(view, curv.d2[i]);
            const float s2 = a * a + b * b;
            const float k1 = curv.k1[i], k2 = curv.k2[i];
            out.ndotv[i] = ndotv;
            if (!(s2 > 1e-12f)) {
                out.kr[i] = 0.5f * (k1 + k2);
                out.dwkr[i] = 0.0f;
                continue;
            }
            const float s = std::sqrt(s2);
            const float wa = a / s, wb = b / s;
            const auto& c = deriv.c[i];
            const float cwww = wa * wa * (wa * c[0] + 3.0f * wb * c[1]) + wb * wb * (3.0f * wa * c[2] + wb * c[3]);
            const float tau = (k2 - k1) * wa * wb;
            out.kr[i] = k1 * wa * wa + k2 * wb * wb;
            out.dwkr[i] = cwww - 2.0f * tau * tau * ndotv / s;
        }
    });
}

// ---------------------------------------------------------------------------------------------------------------
// Templates over the Surface concept

/// Everything curvature-related for one surface at one time.
struct SurfaceCurvature {
    VertexCorners corners;
    PointAreas areas;
    PrincipalCurvatures curvature;
    CurvatureDerivatives derivatives;
};

/// Computes areas, curvature and derivatives (smoothed when options.smoothing_sigma > 0: curvature is smoothed,
/// derivatives are fitted to the smoothed curvature and smoothed in turn, as RTSC does).
template <Surface S>
SurfaceCurvature compute_curvature(const S& surface, const CurvatureOptions& options = {}) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Vec3> n = surface.normals();
    const std::span<const Triangle> t = surface.triangles();
    SurfaceCurvature out;
    out.corners = build_vertex_corners(p.size(), t);
    compute_point_areas(p, t, out.corners, out.areas, options.threads);
    compute_principal_curvatures(p, n, t, out.corners, out.areas, out.curvature, options.threads);
    if (options.smoothing_sigma > 0.0f) {
        PrincipalCurvatures smoothed;
        smooth_principal_curvatures(p, n, t, out.corners, out.areas, options.smoothing_sigma, out.curvature, smoothed,
                                    options.threads);
        out.curvature = std::move(smoothed);
    }
    compute_curvature_derivatives(p, n, t, out.corners, out.areas, out.curvature, out.derivatives, options.threads);
    if (options.smoothing_sigma > 0.0f) {
        CurvatureDerivatives smoothed;
        smooth_curvature_derivatives(p, n, t, out.corners, out.areas, options.smoothing_sigma, out.curvature,
                                     out.derivatives, smoothed, options.threads);
        out.derivatives = std::move(smoothed);
    }
    return out;
}

/// View terms for any Surface, given its curvature.
template <Surface S>
ViewTerms view_terms(const S& surface, const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv,
                     const Vec3& eye, unsigned threads = 0) {
    ViewTerms out;
    compute_view_terms(surface.positions(), surface.normals(), curv, deriv, eye, out, threads);
    return out;
}

}  // namespace zahir
