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
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/surface/view_terms.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/simd.hpp"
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
    std::array<double, N> inv{};  // 1 / pivot: one division per row
    if (!(d[0] > tiny)) return false;
    inv[0] = 1.0 / d[0];
    for (int i = 1; i < N; ++i) {
        l[i - 1] = o[i - 1] * inv[i - 1];
        d[i] -= l[i - 1] * o[i - 1];
        if (!(d[i] > tiny)) return false;
        inv[i] = 1.0 / d[i];
        rhs[i] -= l[i - 1] * rhs[i - 1];
    }
    x[N - 1] = rhs[N - 1] * inv[N - 1];
    for (int i = N - 2; i >= 0; --i) x[i] = rhs[i] * inv[i] - l[i] * x[i + 1];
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

/// The cubic form c (C111, C112, C122, C222) in the basis whose vectors have coordinates r1, r2 in c's basis:
/// (C(r1,r1,r1), C(r1,r1,r2), C(r1,r2,r2), C(r2,r2,r2)), i.e. form3 four times, through C(x, y, z) = y^T M(x) z
/// with M(x) = [[a x0 + b x1, b x0 + c x1], [b x0 + c x1, c x0 + d x1]] (about a third of the products).
inline std::array<float, 4> change_basis3(const std::array<float, 4>& c, const float r1[2], const float r2[2]) {
    const float m11 = c[0] * r1[0] + c[1] * r1[1], m12 = c[1] * r1[0] + c[2] * r1[1], m22 = c[2] * r1[0] + c[3] * r1[1];
    const float n11 = c[0] * r2[0] + c[1] * r2[1], n12 = c[1] * r2[0] + c[2] * r2[1], n22 = c[2] * r2[0] + c[3] * r2[1];
    const float e = m11 * r2[0] + m12 * r2[1], f = m12 * r2[0] + m22 * r2[1];  // M(r1) r2
    return {r1[0] * (m11 * r1[0] + m12 * r1[1]) + r1[1] * (m12 * r1[0] + m22 * r1[1]), r1[0] * e + r1[1] * f,
            r2[0] * e + r2[1] * f, r2[0] * (n11 * r2[0] + n12 * r2[1]) + r2[1] * (n12 * r2[0] + n22 * r2[1])};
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
    ft.t = e[0] * (1.0f / len0);
    ft.n = nf * (1.0f / lnf);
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

namespace detail {

/// A vertex's normal from its summed Max 1999 terms: normalised, rescaled first if the sum overflowed, or the
/// placeholder (0, 0, 1).
inline Vec3 finish_normal(Vec3 sum) {
    float len = glm::length(sum);
    if (!std::isfinite(len)) {  // a needle next to a normal edge can still overflow: rescale first
        const float m = std::max({std::abs(sum.x), std::abs(sum.y), std::abs(sum.z)});
        if (m > 0.0f && std::isfinite(m)) sum /= m;
        len = glm::length(sum);
    }
    return (len > 0.0f && std::isfinite(len)) ? sum / len : Vec3(0.0f, 0.0f, 1.0f);
}

/// The corner's two edges from its vertex: to the next and to the previous corner of the face.
inline Index next_of(const Triangle& t, Index j) { return t[j == 2 ? 0 : j + 1]; }
inline Index prev_of(const Triangle& t, Index j) { return t[j == 0 ? 2 : j - 1]; }

#if ZAHIR_HAS_SIMD
/// vertex_normals_max1999 over vertices [begin, end) with the per-corner terms on four corners at once (same
/// operations per corner, so the same normals bit for bit).
inline void normals_max1999_simd(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                 const VertexCorners& vc, std::span<Vec3> out, std::size_t begin, std::size_t end) {
    using simd::F4;
    using simd::I4;
    constexpr std::size_t chunk = 256;
    std::vector<F4> terms;
    std::vector<float> inv(chunk);
    std::vector<std::size_t> first(chunk);  // the corner whose edge sets the scale; earlier ones count for 0
    const Vec3* P = positions.data();
    for (std::size_t v0 = begin; v0 < end; v0 += chunk) {
        const std::size_t v1 = std::min(end, v0 + chunk);
        for (std::size_t v = v0; v < v1; ++v) {
            inv[v - v0] = 0.0f, first[v - v0] = vc.offsets[v + 1];
            for (std::size_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
                const Index c = vc.corners[i];
                const float l = glm::length(P[next_of(triangles[c / 3], c % 3)] - P[v]);
                if (l > 0.0f && std::isfinite(l)) {
                    inv[v - v0] = 1.0f / l, first[v - v0] = i;
                    break;
                }
            }
        }
        const std::size_t o0 = vc.offsets[v0], o1 = vc.offsets[v1];
        terms.resize(o1 - o0 + 3);
        std::size_t v = v0;
        for (std::size_t i = o0; i < o1; i += 4) {
            Index vs[4], ns[4], ps[4];
            float s_[4];
            for (std::size_t l = 0; l < 4; ++l) {
                const std::size_t idx = std::min(i + l, o1 - 1);  // past the end: repeat the last corner
                while (vc.offsets[v + 1] <= idx) ++v;
                const Index c = vc.corners[idx];
                const Triangle& t = triangles[c / 3];
                vs[l] = static_cast<Index>(v), ns[l] = next_of(t, c % 3), ps[l] = prev_of(t, c % 3);
                s_[l] = idx >= first[v - v0] ? inv[v - v0] : 0.0f;
            }
            F4 px, py, pz, ax, ay, az, bx, by, bz;
            simd::gather3(P, vs, px, py, pz);
            simd::gather3(P, ns, ax, ay, az);
            simd::gather3(P, ps, bx, by, bz);
            const F4 sc{s_[0], s_[1], s_[2], s_[3]};
            ax = (ax - px) * sc, ay = (ay - py) * sc, az = (az - pz) * sc;
            bx = (bx - px) * sc, by = (by - py) * sc, bz = (bz - pz) * sc;
            const F4 la = ax * ax + ay * ay + az * az, lb = bx * bx + by * by + bz * bz;
            const I4 use = (la > 0.0f) & (lb > 0.0f);
            const F4 w = simd::splat(1.0f) / (la * lb);
            F4 cx = simd::select(use, (ay * bz - az * by) * w, F4{});
            F4 cy = simd::select(use, (az * bx - ax * bz) * w, F4{});
            F4 cz = simd::select(use, (ax * by - ay * bx) * w, F4{});
            F4 pad{};
            simd::transpose(cx, cy, cz, pad);
            F4* dst = terms.data() + (i - o0);
            dst[0] = cx, dst[1] = cy, dst[2] = cz, dst[3] = pad;
        }
        for (std::size_t u = v0; u < v1; ++u) {
            Vec3 sum(0.0f);
            for (std::size_t i = vc.offsets[u] - o0, e = vc.offsets[u + 1] - o0; i < e; ++i)
                sum += Vec3(terms[i][0], terms[i][1], terms[i][2]);
            out[u] = finish_normal(sum);
        }
    }
}
#endif

}  // namespace detail

/// Max 1999 vertex normals, gathered per vertex (so parallel and deterministic): sum over corners of
/// (e_a x e_b) / (|e_a|^2 |e_b|^2), normalised; corners with a zero-length edge are skipped and a vertex with
/// nothing to sum gets (0, 0, 1), as compute_vertex_normals does.
inline void vertex_normals_max1999(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                   const VertexCorners& vc, std::span<Vec3> out, unsigned threads = 0) {
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        // Float. The weight 1/(|a|^2 |b|^2) scales as length^-4, which over- or underflows a float for edges
        // far from 1, so the edges are first divided by one edge length of the vertex (the direction, the only
        // thing kept, does not change).
#if ZAHIR_HAS_SIMD
        detail::normals_max1999_simd(positions, triangles, vc, out, begin, end);
#else
        for (std::size_t v = begin; v < end; ++v) {
            Vec3 sum(0.0f);
            const Vec3 p = positions[v];
            float inv = 0.0f;
            for (Index c : vc.of(v)) {
                const Triangle& t = triangles[c / 3];
                Vec3 a = positions[detail::next_of(t, c % 3)] - p, b = positions[detail::prev_of(t, c % 3)] - p;
                if (inv == 0.0f) {
                    const float l = glm::length(a);
                    if (l > 0.0f && std::isfinite(l)) inv = 1.0f / l;
                }
                a *= inv, b *= inv;
                const float la = glm::dot(a, a), lb = glm::dot(b, b);
                // One division: the edges are near unit length after the scaling, so la * lb stays in range.
                if (la > 0.0f && lb > 0.0f) sum += glm::cross(a, b) * (1.0f / (la * lb));
            }
            out[v] = detail::finish_normal(sum);
        }
#endif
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

namespace detail {

/// The frame (u, w) a vertex's curvature tensor is accumulated in: u along the outgoing edge of the vertex's
/// last corner (fact sheet sec. 1.2) crossed with n, w = n x u.
inline void vertex_frame(std::span<const Vec3> positions, std::span<const Triangle> triangles, const VertexCorners& vc,
                         std::size_t v, const Vec3& n, Vec3& u, Vec3& w) {
    const auto corners = vc.of(v);
    u = Vec3(0.0f);
    if (!corners.empty()) {
        const Index c = corners.back();
        const Triangle& t = triangles[c / 3];
        u = glm::cross(positions[t[(c % 3 + 1) % 3]] - positions[v], n);
    }
    const float lu = glm::length(u);
    u = (lu > 0.0f && std::isfinite(lu)) ? u * (1.0f / lu) : any_tangent(n);
    w = glm::cross(n, u);
}

/// The end of a vertex's curvature: the area-weighted sums (ku, kuv, kv) divided by the area, diagonalised,
/// flagged.
inline void finish_curvature(std::size_t v, const Vec3& n, const Vec3& u, const Vec3& w, float ku, float kuv, float kv,
                             float area, bool fitted, PrincipalCurvatures& out) {
    std::uint8_t flags = curvature_ok;
    if (area > 0.0f) {
        const float inv = 1.0f / area;
        ku *= inv, kuv *= inv, kv *= inv;
        if (!fitted) flags |= curvature_no_fit;
    } else {
        ku = kuv = kv = 0.0f;
        flags |= curvature_no_area;
    }
    float k1, k2;
    Vec3 d1;
    diagonalize(ku, kuv, kv, u, w, k1, k2, d1);
    const float ld = glm::length(d1);
    d1 = (ld > 0.0f && std::isfinite(ld)) ? d1 * (1.0f / ld) : u;
    out.k1[v] = finite_or_zero(k1, flags);
    out.k2[v] = finite_or_zero(k2, flags);
    out.d1[v] = d1;
    out.d2[v] = glm::cross(n, d1);
    out.flags[v] = flags;
}

/// The vertex pass of the principal curvatures over [begin, end): each face's II moved into the vertex's
/// frame, summed with its corner area as weight, divided by the vertex area, diagonalised. SumAreas: the
/// vertex area is the sum of the corner areas in corner order and is written to `area_out`; otherwise it is
/// read from `area_in` (the same number: compute_point_areas sums the same corners in the same order).
template <bool SumAreas>
void curvature_vertices(std::span<const Vec3> positions, std::span<const Vec3> normals,
                        std::span<const Triangle> triangles, const VertexCorners& vc, const float* corner_area,
                        const float* area_in, float* area_out, const FaceTensor* faces, PrincipalCurvatures& out,
                        std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
        const Vec3 n = normals[v];
        Vec3 u, w;
        vertex_frame(positions, triangles, vc, v, n, u, w);
        float ku = 0.0f, kuv = 0.0f, kv = 0.0f, sum = 0.0f;
        bool fitted = false;
        for (Index c : vc.of(v)) {
            const float ca = corner_area[c];
            sum += ca;
            const FaceTensor& ft = faces[c / 3];
            if (!ft.ok || ca == 0.0f) continue;
            float r1[2], r2[2];
            project_frame(u, w, n, ft.t, ft.b, ft.n, r1, r2);
            ku += ca * form2(ft.e, ft.f, ft.g, r1, r1);
            kuv += ca * form2(ft.e, ft.f, ft.g, r1, r2);
            kv += ca * form2(ft.e, ft.f, ft.g, r2, r2);
            fitted = true;
        }
        if constexpr (SumAreas) area_out[v] = sum;
        finish_curvature(v, n, u, w, ku, kuv, kv, SumAreas ? sum : area_in[v], fitted, out);
    }
}

#if ZAHIR_HAS_SIMD
/// curvature_vertices with the per-corner work (project_frame and the three form2) on four corners at once,
/// as derivative_vertices_simd does it: the same results, bit for bit.
template <bool SumAreas>
void curvature_vertices_simd(std::span<const Vec3> positions, std::span<const Vec3> normals,
                             std::span<const Triangle> triangles, const VertexCorners& vc, const float* corner_area,
                             const float* area_in, float* area_out, const FaceTensor* faces, PrincipalCurvatures& out,
                             std::size_t begin, std::size_t end) {
    using simd::F4;
    using simd::I4;
    constexpr std::size_t chunk = 256;
    std::vector<F4> terms;                 // per corner: (ca ku, ca kuv, ca kv, ca)
    std::vector<std::uint8_t> used;        // per corner: it took part (a fitted face of positive corner area)
    std::vector<Vec3> fu(chunk), fw(chunk);  // the chunk's vertex frames
    const Vec3* nv = normals.data();
    const auto dot = [](F4 ax, F4 ay, F4 az, F4 bx, F4 by, F4 bz) { return ax * bx + ay * by + az * bz; };
    for (std::size_t v0 = begin; v0 < end; v0 += chunk) {
        const std::size_t v1 = std::min(end, v0 + chunk);
        for (std::size_t v = v0; v < v1; ++v) vertex_frame(positions, triangles, vc, v, nv[v], fu[v - v0], fw[v - v0]);
        const std::size_t o0 = vc.offsets[v0], o1 = vc.offsets[v1];
        terms.resize(o1 - o0 + 3);
        used.resize(o1 - o0 + 3);
        std::size_t v = v0;
        for (std::size_t i = o0; i < o1; i += 4) {
            Index vs[4], ls[4];
            const FaceTensor* f[4];
            float ca_[4];
            int ok_[4];
            for (std::size_t l = 0; l < 4; ++l) {
                const std::size_t idx = std::min(i + l, o1 - 1);  // past the end: repeat the last corner
                while (vc.offsets[v + 1] <= idx) ++v;
                const Index c = vc.corners[idx];
                vs[l] = static_cast<Index>(v), ls[l] = static_cast<Index>(v - v0), f[l] = faces + c / 3;
                ca_[l] = corner_area[c];
                ok_[l] = f[l]->ok && ca_[l] != 0.0f ? -1 : 0;
                used[i - o0 + l] = ok_[l] != 0;
            }
            F4 ux, uy, uz, wx, wy, wz, nx, ny, nz;
            simd::gather3(fu.data(), ls, ux, uy, uz);
            simd::gather3(fw.data(), ls, wx, wy, wz);
            simd::gather3(nv, vs, nx, ny, nz);
            const F4 tx{f[0]->t.x, f[1]->t.x, f[2]->t.x, f[3]->t.x}, ty{f[0]->t.y, f[1]->t.y, f[2]->t.y, f[3]->t.y},
                tz{f[0]->t.z, f[1]->t.z, f[2]->t.z, f[3]->t.z};
            const F4 bx{f[0]->b.x, f[1]->b.x, f[2]->b.x, f[3]->b.x}, by{f[0]->b.y, f[1]->b.y, f[2]->b.y, f[3]->b.y},
                bz{f[0]->b.z, f[1]->b.z, f[2]->b.z, f[3]->b.z};
            const F4 mx{f[0]->n.x, f[1]->n.x, f[2]->n.x, f[3]->n.x}, my{f[0]->n.y, f[1]->n.y, f[2]->n.y, f[3]->n.y},
                mz{f[0]->n.z, f[1]->n.z, f[2]->n.z, f[3]->n.z};
            const F4 e{f[0]->e, f[1]->e, f[2]->e, f[3]->e}, ff{f[0]->f, f[1]->f, f[2]->f, f[3]->f},
                g{f[0]->g, f[1]->g, f[2]->g, f[3]->g};
            // project_frame(u, w, n, t, b, nf), lane by lane.
            const F4 cn = dot(nx, ny, nz, mx, my, mz);
            const F4 k = simd::splat(1.0f) / (1.0f + cn);
            const F4 nt = dot(nx, ny, nz, tx, ty, tz) * k, nb = dot(nx, ny, nz, bx, by, bz) * k;
            const F4 un = dot(ux, uy, uz, mx, my, mz), wn = dot(wx, wy, wz, mx, my, mz);
            const F4 ut = dot(ux, uy, uz, tx, ty, tz), ub = dot(ux, uy, uz, bx, by, bz);
            const F4 wt = dot(wx, wy, wz, tx, ty, tz), wb = dot(wx, wy, wz, bx, by, bz);
            const I4 opposite = cn <= -0.99999f;
            const F4 p = simd::select(opposite, -ut, ut - un * nt), q = simd::select(opposite, -ub, ub - un * nb);
            const F4 s_ = simd::select(opposite, wt, wt - wn * nt), t_ = simd::select(opposite, wb, wb - wn * nb);
            // form2(e, f, g, x, y) = e x0 y0 + f (x0 y1 + x1 y0) + g x1 y1 for (r1, r1), (r1, r2), (r2, r2).
            const I4 use = I4{ok_[0], ok_[1], ok_[2], ok_[3]};
            const F4 ca{ca_[0], ca_[1], ca_[2], ca_[3]};
            F4 a = simd::select(use, ca * (e * p * p + ff * (p * q + q * p) + g * q * q), F4{});
            F4 b = simd::select(use, ca * (e * p * s_ + ff * (p * t_ + q * s_) + g * q * t_), F4{});
            F4 c = simd::select(use, ca * (e * s_ * s_ + ff * (s_ * t_ + t_ * s_) + g * t_ * t_), F4{});
            F4 d = ca;
            simd::transpose(a, b, c, d);
            F4* dst = terms.data() + (i - o0);
            dst[0] = a, dst[1] = b, dst[2] = c, dst[3] = d;
        }
        for (std::size_t u = v0; u < v1; ++u) {
            float ku = 0.0f, kuv = 0.0f, kv = 0.0f, sum = 0.0f;
            bool fitted = false;
            for (std::size_t i = vc.offsets[u] - o0, e = vc.offsets[u + 1] - o0; i < e; ++i) {
                const F4 t = terms[i];
                sum += t[3];
                if (!used[i]) continue;
                ku += t[0], kuv += t[1], kv += t[2];
                fitted = true;
            }
            if constexpr (SumAreas) area_out[u] = sum;
            finish_curvature(u, nv[u], fu[u - v0], fw[u - v0], ku, kuv, kv, SumAreas ? sum : area_in[u], fitted, out);
        }
    }
}
#endif

/// The vertex pass, by SIMD where the compiler has vector extensions.
template <bool SumAreas>
void curvature_vertex_pass(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           std::span<const Triangle> triangles, const VertexCorners& vc, const float* corner_area,
                           const float* area_in, float* area_out, const FaceTensor* faces, PrincipalCurvatures& out,
                           std::size_t begin, std::size_t end) {
#if ZAHIR_HAS_SIMD
    curvature_vertices_simd<SumAreas>(positions, normals, triangles, vc, corner_area, area_in, area_out, faces, out,
                                      begin, end);
#else
    curvature_vertices<SumAreas>(positions, normals, triangles, vc, corner_area, area_in, area_out, faces, out, begin,
                                 end);
#endif
}

inline void resize_curvatures(PrincipalCurvatures& out, std::size_t nv) {
    out.k1.resize(nv), out.k2.resize(nv), out.d1.resize(nv), out.d2.resize(nv), out.flags.resize(nv);
}

inline void fit_face(std::span<const Vec3> positions, std::span<const Vec3> normals, const Triangle& t,
                     FaceTensor& out) {
    const Vec3 p[3] = {positions[t[0]], positions[t[1]], positions[t[2]]};
    const Vec3 n[3] = {normals[t[0]], normals[t[1]], normals[t[2]]};
    out = fit_face_tensor(p, n);
}

}  // namespace detail

namespace detail {

#if ZAHIR_HAS_SIMD
/// Solves N symmetric tridiagonal systems lane by lane (solve_tridiagonal_spd in float, four at once); `ok`
/// clears the lanes whose pivot is not above tiny (float rounding, ~1e-7 relative, is the floor here, so tiny
/// is 1e-6 of the scale: a pivot below that is rounding noise, a numerically singular fit).
template <int N>
simd::I4 solve_tridiagonal_spd4(simd::F4 (&d)[N], const simd::F4 (&o)[N - 1], simd::F4 (&rhs)[N], simd::F4 (&x)[N],
                                simd::F4 tiny) {
    using simd::F4;
    F4 l[N - 1], inv[N];
    simd::I4 ok = d[0] > tiny;
    inv[0] = simd::splat(1.0f) / d[0];
    for (int i = 1; i < N; ++i) {
        l[i - 1] = o[i - 1] * inv[i - 1];
        d[i] -= l[i - 1] * o[i - 1];
        ok &= d[i] > tiny;
        inv[i] = simd::splat(1.0f) / d[i];
        rhs[i] -= l[i - 1] * rhs[i - 1];
    }
    x[N - 1] = rhs[N - 1] * inv[N - 1];
    for (int i = N - 2; i >= 0; --i) x[i] = rhs[i] * inv[i] - l[i] * x[i + 1];
    return ok;
}


/// The derivative tensor's face pass over faces [begin, end), four faces at a time in float: the face frame,
/// each corner's II moved into it, and the (a, b, c, d) fit, as the scalar loop of compute_curvature_derivatives
/// does them (that loop sums and solves in double; here float, accurate to ~1e-6 relative on faces of
/// reasonable shape, far below the estimate's own error). A last partial block repeats its last face.
inline void derivative_faces_simd(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                  std::span<const Triangle> triangles, const PrincipalCurvatures& curv,
                                  FaceDerivative* faces, std::size_t begin, std::size_t end) {
    using simd::F4;
    using simd::I4;
    const auto dot = [](F4 ax, F4 ay, F4 az, F4 bx, F4 by, F4 bz) { return ax * bx + ay * by + az * bz; };
    for (std::size_t f0 = begin; f0 < end; f0 += 4) {
        const std::size_t count = std::min<std::size_t>(4, end - f0);
        Index id[3][4];
        for (std::size_t l = 0; l < 4; ++l) {
            const Triangle& t = triangles[f0 + std::min(l, count - 1)];
            id[0][l] = t[0], id[1][l] = t[1], id[2][l] = t[2];
        }
        F4 px[3], py[3], pz[3];
        for (int j = 0; j < 3; ++j) simd::gather3(positions.data(), id[j], px[j], py[j], pz[j]);
        const F4 ex[3] = {px[2] - px[1], px[0] - px[2], px[1] - px[0]};
        const F4 ey[3] = {py[2] - py[1], py[0] - py[2], py[1] - py[0]};
        const F4 ez[3] = {pz[2] - pz[1], pz[0] - pz[2], pz[1] - pz[0]};
        const F4 len0 = simd::sqrt(dot(ex[0], ey[0], ez[0], ex[0], ey[0], ez[0]));
        const F4 cx = ey[0] * ez[1] - ez[0] * ey[1], cy = ez[0] * ex[1] - ex[0] * ez[1],
                 cz = ex[0] * ey[1] - ey[0] * ex[1];
        const F4 lnf = simd::sqrt(dot(cx, cy, cz, cx, cy, cz));
        I4 ok = (len0 > 0.0f) & (lnf > 0.0f) & (lnf < std::numeric_limits<float>::infinity());
        const F4 il = simd::splat(1.0f) / len0, inf_ = simd::splat(1.0f) / lnf;
        const F4 tx = ex[0] * il, ty = ey[0] * il, tz = ez[0] * il;
        const F4 nx = cx * inf_, ny = cy * inf_, nz = cz * inf_;
        const F4 bx = ny * tz - nz * ty, by = nz * tx - nx * tz, bz = nx * ty - ny * tx;
        F4 E[3], F[3], G[3];
        for (int j = 0; j < 3; ++j) {
            F4 ux, uy, uz, wx, wy, wz, mx, my, mz;
            simd::gather3(curv.d1.data(), id[j], ux, uy, uz);
            simd::gather3(curv.d2.data(), id[j], wx, wy, wz);
            simd::gather3(normals.data(), id[j], mx, my, mz);
            const F4 k1{curv.k1[id[j][0]], curv.k1[id[j][1]], curv.k1[id[j][2]], curv.k1[id[j][3]]};
            const F4 k2{curv.k2[id[j][0]], curv.k2[id[j][1]], curv.k2[id[j][2]], curv.k2[id[j][3]]};
            // project_frame(t, b, n, d1, d2, n_v).
            const F4 cn = dot(nx, ny, nz, mx, my, mz);
            const F4 k = simd::splat(1.0f) / (1.0f + cn);
            const F4 nt = dot(nx, ny, nz, ux, uy, uz) * k, nb = dot(nx, ny, nz, wx, wy, wz) * k;
            const F4 un = dot(tx, ty, tz, mx, my, mz), wn = dot(bx, by, bz, mx, my, mz);
            const F4 ut = dot(tx, ty, tz, ux, uy, uz), ub = dot(tx, ty, tz, wx, wy, wz);
            const F4 wt = dot(bx, by, bz, ux, uy, uz), wb = dot(bx, by, bz, wx, wy, wz);
            const I4 opposite = cn <= -0.99999f;
            const F4 r10 = simd::select(opposite, -ut, ut - un * nt), r11 = simd::select(opposite, -ub, ub - un * nb);
            const F4 r20 = simd::select(opposite, wt, wt - wn * nt), r21 = simd::select(opposite, wb, wb - wn * nb);
            E[j] = k1 * r10 * r10 + k2 * r11 * r11;
            F[j] = k1 * r10 * r20 + k2 * r11 * r21;
            G[j] = k1 * r20 * r20 + k2 * r21 * r21;
        }
        F4 suu{}, suv{}, svv{}, q[4] = {};
        for (int j = 0; j < 3; ++j) {
            const F4 u = dot(ex[j], ey[j], ez[j], tx, ty, tz), v = dot(ex[j], ey[j], ez[j], bx, by, bz);
            const int a = (j + 2) % 3, b = (j + 1) % 3;
            const F4 dE = E[a] - E[b], dF = F[a] - F[b], dG = G[a] - G[b];
            suu += u * u, suv += u * v, svv += v * v;
            q[0] += u * dE, q[1] += v * dE + 2.0f * u * dF, q[2] += 2.0f * v * dF + u * dG, q[3] += v * dG;
        }
        F4 dd[4] = {suu, 2.0f * suu + svv, suu + 2.0f * svv, svv};
        const F4 oo[3] = {suv, 2.0f * suv, suv};
        F4 x[4];
        ok &= solve_tridiagonal_spd4<4>(dd, oo, q, x, 1e-6f * (suu + svv));
        for (int i = 0; i < 4; ++i) ok &= (x[i] == x[i]) & (x[i] - x[i] == 0.0f);  // finite
        for (std::size_t l = 0; l < count; ++l) {
            FaceDerivative& fc = faces[f0 + l];
            fc.ok = ok[l] != 0;
            fc.t = Vec3(tx[l], ty[l], tz[l]), fc.b = Vec3(bx[l], by[l], bz[l]), fc.n = Vec3(nx[l], ny[l], nz[l]);
            fc.c = {x[0][l], x[1][l], x[2][l], x[3][l]};
        }
    }
}
#endif

}  // namespace detail

namespace detail {

#if ZAHIR_HAS_SIMD
/// fit_face_tensor for faces [begin, end), four at a time in float (fit_face_tensor sums and solves in
/// double; float is accurate to ~1e-6 relative on faces of reasonable shape; the unit tests compare the two on
/// skewed faces). With `corner_area`, also writes each face's corner areas (scalar, in double, as
/// compute_point_areas does). A last partial block repeats its last face.
inline void fit_faces_simd(std::span<const Vec3> positions, std::span<const Vec3> normals,
                           std::span<const Triangle> triangles, FaceTensor* faces, float* corner_area,
                           std::size_t begin, std::size_t end) {
    using simd::F4;
    using simd::I4;
    const auto dot = [](F4 ax, F4 ay, F4 az, F4 bx, F4 by, F4 bz) { return ax * bx + ay * by + az * bz; };
    for (std::size_t f0 = begin; f0 < end; f0 += 4) {
        const std::size_t count = std::min<std::size_t>(4, end - f0);
        Index id[3][4];
        for (std::size_t l = 0; l < 4; ++l) {
            const Triangle& t = triangles[f0 + std::min(l, count - 1)];
            id[0][l] = t[0], id[1][l] = t[1], id[2][l] = t[2];
        }
        F4 px[3], py[3], pz[3], mx[3], my[3], mz[3];
        for (int j = 0; j < 3; ++j) {
            simd::gather3(positions.data(), id[j], px[j], py[j], pz[j]);
            simd::gather3(normals.data(), id[j], mx[j], my[j], mz[j]);
        }
        const F4 ex[3] = {px[2] - px[1], px[0] - px[2], px[1] - px[0]};
        const F4 ey[3] = {py[2] - py[1], py[0] - py[2], py[1] - py[0]};
        const F4 ez[3] = {pz[2] - pz[1], pz[0] - pz[2], pz[1] - pz[0]};
        const F4 len0 = simd::sqrt(dot(ex[0], ey[0], ez[0], ex[0], ey[0], ez[0]));
        const F4 cx = ey[0] * ez[1] - ez[0] * ey[1], cy = ez[0] * ex[1] - ex[0] * ez[1],
                 cz = ex[0] * ey[1] - ey[0] * ex[1];
        const F4 lnf = simd::sqrt(dot(cx, cy, cz, cx, cy, cz));
        I4 ok = (len0 > 0.0f) & (lnf > 0.0f) & (lnf < std::numeric_limits<float>::infinity());
        const F4 il = simd::splat(1.0f) / len0, inf_ = simd::splat(1.0f) / lnf;
        const F4 tx = ex[0] * il, ty = ey[0] * il, tz = ez[0] * il;
        const F4 nx = cx * inf_, ny = cy * inf_, nz = cz * inf_;
        const F4 bx = ny * tz - nz * ty, by = nz * tx - nx * tz, bz = nx * ty - ny * tx;
        F4 suu{}, suv{}, svv{}, r[3] = {};
        for (int j = 0; j < 3; ++j) {
            const F4 u = dot(ex[j], ey[j], ez[j], tx, ty, tz), v = dot(ex[j], ey[j], ez[j], bx, by, bz);
            const int a = (j + 2) % 3, b = (j + 1) % 3;
            const F4 dx = mx[a] - mx[b], dy = my[a] - my[b], dz = mz[a] - mz[b];
            const F4 al = dot(dx, dy, dz, tx, ty, tz), be = dot(dx, dy, dz, bx, by, bz);
            suu += u * u, suv += u * v, svv += v * v;
            r[0] += u * al, r[1] += v * al + u * be, r[2] += v * be;
        }
        F4 dd[3] = {suu, suu + svv, svv};
        const F4 oo[2] = {suv, suv};
        F4 x[3];
        ok &= solve_tridiagonal_spd4<3>(dd, oo, r, x, 1e-6f * (suu + svv));
        for (int i = 0; i < 3; ++i) ok &= (x[i] == x[i]) & (x[i] - x[i] == 0.0f);  // finite
        for (std::size_t l = 0; l < count; ++l) {
            FaceTensor& ft = faces[f0 + l];
            ft.ok = ok[l] != 0;
            ft.t = Vec3(tx[l], ty[l], tz[l]), ft.b = Vec3(bx[l], by[l], bz[l]), ft.n = Vec3(nx[l], ny[l], nz[l]);
            ft.e = x[0][l], ft.f = x[1][l], ft.g = x[2][l];
            if (corner_area) {
                const Triangle& t = triangles[f0 + l];
                const auto a = corner_areas(positions[t[0]], positions[t[1]], positions[t[2]]);
                float* out = corner_area + 3 * (f0 + l);
                out[0] = a[0], out[1] = a[1], out[2] = a[2];
            }
        }
    }
}
#endif

}  // namespace detail

/// Principal curvatures and directions (Rusinkiewicz 2004, sec. 3-4): per-face II fits, moved into each
/// vertex's frame and averaged with weights corner area / vertex area, then diagonalised.
inline void compute_principal_curvatures(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const VertexCorners& vc,
                                         const PointAreas& areas, PrincipalCurvatures& out, unsigned threads = 0,
                                         CurvatureScratch* scratch = nullptr) {
    CurvatureScratch local;
    std::vector<detail::FaceTensor>& faces = (scratch ? *scratch : local).faces;
    faces.resize(triangles.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
#if ZAHIR_HAS_SIMD
        detail::fit_faces_simd(positions, normals, triangles, faces.data(), nullptr, begin, end);
#else
        for (std::size_t f = begin; f < end; ++f) detail::fit_face(positions, normals, triangles[f], faces[f]);
#endif
    });
    detail::resize_curvatures(out, positions.size());
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        detail::curvature_vertex_pass<false>(positions, normals, triangles, vc, areas.corner.data(),
                                             areas.vertex.data(), nullptr, faces.data(), out, begin, end);
    });
}

/// compute_point_areas and compute_principal_curvatures in one face pass and one vertex pass (the corner
/// areas are made beside each face's fit, the vertex areas summed while the tensors are): the same results,
/// with the mesh read once less. What SurfaceBase and compute_curvature use.
inline void compute_areas_and_curvatures(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const VertexCorners& vc,
                                         PointAreas& areas, PrincipalCurvatures& out, unsigned threads = 0,
                                         CurvatureScratch* scratch = nullptr) {
    CurvatureScratch local;
    std::vector<detail::FaceTensor>& faces = (scratch ? *scratch : local).faces;
    faces.resize(triangles.size());
    areas.corner.resize(3 * triangles.size());
    areas.vertex.resize(positions.size());
    parallel_for(triangles.size(), threads, [&](std::size_t begin, std::size_t end) {
#if ZAHIR_HAS_SIMD
        detail::fit_faces_simd(positions, normals, triangles, faces.data(), areas.corner.data(), begin, end);
#else
        for (std::size_t f = begin; f < end; ++f) {
            const Triangle& t = triangles[f];
            const auto a = detail::corner_areas(positions[t[0]], positions[t[1]], positions[t[2]]);
            areas.corner[3 * f] = a[0], areas.corner[3 * f + 1] = a[1], areas.corner[3 * f + 2] = a[2];
            detail::fit_face(positions, normals, t, faces[f]);
        }
#endif
    });
    detail::resize_curvatures(out, positions.size());
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        detail::curvature_vertex_pass<true>(positions, normals, triangles, vc, areas.corner.data(), nullptr,
                                            areas.vertex.data(), faces.data(), out, begin, end);
    });
}

namespace detail {

/// The derivative tensor's vertex pass over [begin, end), one corner at a time: each face's C moved into the
/// vertex's (d1, d2), summed with its corner area as weight, divided by the vertex area.
inline void derivative_vertices(std::span<const Vec3> normals, const VertexCorners& vc, const PointAreas& areas,
                                const PrincipalCurvatures& curv, const FaceDerivative* faces,
                                CurvatureDerivatives& out, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
        std::array<float, 4> acc{0.0f, 0.0f, 0.0f, 0.0f};
        const float area = areas.vertex[v];
        if (area > 0.0f) {
            for (Index c : vc.of(v)) {
                const FaceDerivative& fc = faces[c / 3];
                const float ca = areas.corner[c];
                if (!fc.ok || ca == 0.0f) continue;
                float r1[2], r2[2];
                project_frame(curv.d1[v], curv.d2[v], normals[v], fc.t, fc.b, fc.n, r1, r2);
                const auto cv = change_basis3(fc.c, r1, r2);
                for (int k = 0; k < 4; ++k) acc[k] += ca * cv[k];
            }
            const float inv = 1.0f / area;
            for (float& a : acc) a *= inv;
        }
        for (float& a : acc)
            if (!std::isfinite(a)) a = 0.0f;
        out.c[v] = acc;
    }
}

#if ZAHIR_HAS_SIMD
/// derivative_vertices with the per-corner work (project_frame and change_basis3, the bulk of the pass) done
/// on four corners at once, in the vertex-corner table's order, into a small buffer that each vertex then sums
/// in its corner order. Every lane does what derivative_vertices does for one corner, so a vertex's result
/// does not depend on how its corners fall into blocks of four (nor on the thread split).
inline void derivative_vertices_simd(std::span<const Vec3> normals, const VertexCorners& vc, const PointAreas& areas,
                                     const PrincipalCurvatures& curv, const FaceDerivative* faces,
                                     CurvatureDerivatives& out, std::size_t begin, std::size_t end) {
    using simd::F4;
    using simd::I4;
    constexpr std::size_t chunk = 256;  // vertices at a time: their ~1500 corner terms stay in L1
    std::vector<F4> terms;
    const Vec3* d1 = curv.d1.data();
    const Vec3* d2 = curv.d2.data();
    const Vec3* nv = normals.data();
    const auto dot = [](F4 ax, F4 ay, F4 az, F4 bx, F4 by, F4 bz) { return ax * bx + ay * by + az * bz; };
    for (std::size_t v0 = begin; v0 < end; v0 += chunk) {
        const std::size_t v1 = std::min(end, v0 + chunk);
        const std::size_t o0 = vc.offsets[v0], o1 = vc.offsets[v1];
        terms.resize(o1 - o0 + 3);
        std::size_t v = v0;
        for (std::size_t i = o0; i < o1; i += 4) {
            Index vs[4], fs[4];
            float ca_[4];
            int ok_[4];
            for (std::size_t l = 0; l < 4; ++l) {
                const std::size_t idx = std::min(i + l, o1 - 1);  // past the end: repeat the last corner
                while (vc.offsets[v + 1] <= idx) ++v;
                const Index c = vc.corners[idx];
                vs[l] = static_cast<Index>(v), fs[l] = c / 3, ca_[l] = areas.corner[c];
                ok_[l] = faces[fs[l]].ok && ca_[l] != 0.0f ? -1 : 0;
            }
            F4 ux, uy, uz, wx, wy, wz, nx, ny, nz;
            simd::gather3(d1, vs, ux, uy, uz);
            simd::gather3(d2, vs, wx, wy, wz);
            simd::gather3(nv, vs, nx, ny, nz);
            const FaceDerivative* f[4] = {faces + fs[0], faces + fs[1], faces + fs[2], faces + fs[3]};
            const F4 tx{f[0]->t.x, f[1]->t.x, f[2]->t.x, f[3]->t.x}, ty{f[0]->t.y, f[1]->t.y, f[2]->t.y, f[3]->t.y},
                tz{f[0]->t.z, f[1]->t.z, f[2]->t.z, f[3]->t.z};
            const F4 bx{f[0]->b.x, f[1]->b.x, f[2]->b.x, f[3]->b.x}, by{f[0]->b.y, f[1]->b.y, f[2]->b.y, f[3]->b.y},
                bz{f[0]->b.z, f[1]->b.z, f[2]->b.z, f[3]->b.z};
            const F4 mx{f[0]->n.x, f[1]->n.x, f[2]->n.x, f[3]->n.x}, my{f[0]->n.y, f[1]->n.y, f[2]->n.y, f[3]->n.y},
                mz{f[0]->n.z, f[1]->n.z, f[2]->n.z, f[3]->n.z};
            F4 c0 = simd::load(f[0]->c.data()), c1 = simd::load(f[1]->c.data()), c2 = simd::load(f[2]->c.data()),
               c3 = simd::load(f[3]->c.data());
            simd::transpose(c0, c1, c2, c3);  // now c0 = C111 of the four faces, ...
            // project_frame(d1, d2, n, t, b, nf), lane by lane.
            const F4 cn = dot(nx, ny, nz, mx, my, mz);
            const F4 k = simd::splat(1.0f) / (1.0f + cn);
            const F4 nt = dot(nx, ny, nz, tx, ty, tz) * k, nb = dot(nx, ny, nz, bx, by, bz) * k;
            const F4 un = dot(ux, uy, uz, mx, my, mz), wn = dot(wx, wy, wz, mx, my, mz);
            const F4 ut = dot(ux, uy, uz, tx, ty, tz), ub = dot(ux, uy, uz, bx, by, bz);
            const F4 wt = dot(wx, wy, wz, tx, ty, tz), wb = dot(wx, wy, wz, bx, by, bz);
            const I4 opposite = cn <= -0.99999f;
            const F4 p = simd::select(opposite, -ut, ut - un * nt), q = simd::select(opposite, -ub, ub - un * nb);
            const F4 s_ = simd::select(opposite, wt, wt - wn * nt), t_ = simd::select(opposite, wb, wb - wn * nb);
            // change_basis3(c, (p, q), (s, t)).
            const F4 m11 = c0 * p + c1 * q, m12 = c1 * p + c2 * q, m22 = c2 * p + c3 * q;
            const F4 n11 = c0 * s_ + c1 * t_, n12 = c1 * s_ + c2 * t_, n22 = c2 * s_ + c3 * t_;
            const F4 e = m11 * s_ + m12 * t_, g = m12 * s_ + m22 * t_;
            const I4 use = I4{ok_[0], ok_[1], ok_[2], ok_[3]};
            const F4 ca = F4{ca_[0], ca_[1], ca_[2], ca_[3]};
            F4 ra = simd::select(use, ca * (p * (m11 * p + m12 * q) + q * (m12 * p + m22 * q)), F4{});
            F4 rb = simd::select(use, ca * (p * e + q * g), F4{});
            F4 rc = simd::select(use, ca * (s_ * e + t_ * g), F4{});
            F4 rd = simd::select(use, ca * (s_ * (n11 * s_ + n12 * t_) + t_ * (n12 * s_ + n22 * t_)), F4{});
            simd::transpose(ra, rb, rc, rd);  // back to one (a, b, c, d) per corner
            F4* dst = terms.data() + (i - o0);
            dst[0] = ra, dst[1] = rb, dst[2] = rc, dst[3] = rd;
        }
        for (std::size_t u = v0; u < v1; ++u) {
            F4 acc{};
            const float area = areas.vertex[u];
            if (area > 0.0f) {
                for (std::size_t i = vc.offsets[u]; i < vc.offsets[u + 1]; ++i) acc += terms[i - o0];
                acc *= 1.0f / area;
            }
            for (int k = 0; k < 4; ++k) out.c[u][static_cast<std::size_t>(k)] = std::isfinite(acc[k]) ? acc[k] : 0.0f;
        }
    }
}
#endif

}  // namespace detail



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
#if ZAHIR_HAS_SIMD
        detail::derivative_faces_simd(positions, normals, triangles, curv, faces.data(), begin, end);
#else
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
            fc.t = e[0] * (1.0f / len0);
            fc.n = nf * (1.0f / lnf);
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
#endif
    });
    out.c.resize(positions.size());
    parallel_for(positions.size(), threads, [&](std::size_t begin, std::size_t end) {
#if ZAHIR_HAS_SIMD
        detail::derivative_vertices_simd(normals, vc, areas, curv, faces.data(), out, begin, end);
#else
        detail::derivative_vertices(normals, vc, areas, curv, faces.data(), out, begin, end);
#endif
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

/// The unit view vector v = normalize(eye - p) the view terms use; the normal where p is the eye.
inline Vec3 unit_view(const Vec3& p, const Vec3& n, const Vec3& eye) {
    const Vec3 view = eye - p;
    const float lv = glm::length(view);
    return lv > 0.0f ? view / lv : n;
}

/// kr, Dw kr and n.v at vertex i for an eye point (see ViewTerms): compute_view_terms' per-vertex step, also
/// what the frame extractor (contour/frame.hpp) evaluates at the few vertices its lines touch, so both give
/// the same bits.
inline VertexViewTerms vertex_view_terms(std::size_t i, std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv,
                                         const Vec3& eye) {
    const Vec3 view = unit_view(positions[i], normals[i], eye);
    VertexViewTerms out;
    out.ndotv = glm::dot(normals[i], view);
    // In (d1, d2): w = (a, b) / sin(theta).
    const float a = glm::dot(view, curv.d1[i]), b = glm::dot(view, curv.d2[i]);
    const float s2 = a * a + b * b;
    const float k1 = curv.k1[i], k2 = curv.k2[i];
    if (!(s2 > 1e-12f)) {
        out.kr = 0.5f * (k1 + k2);
        out.dwkr = 0.0f;
        return out;
    }
    const float s = std::sqrt(s2);
    const float wa = a / s, wb = b / s;
    const auto& c = deriv.c[i];
    const float cwww = wa * wa * (wa * c[0] + 3.0f * wb * c[1]) + wb * wb * (3.0f * wa * c[2] + wb * c[3]);
    const float tau = (k2 - k1) * wa * wb;
    out.kr = k1 * wa * wa + k2 * wb * wb;
    out.dwkr = cwww - 2.0f * tau * tau * out.ndotv / s;
    return out;
}

/// kr, Dw kr and n.v for an eye point, per vertex (see ViewTerms). Cheap enough to run every frame, but a
/// frame of lines needs them at few vertices: contour/frame.hpp's FrameExtractor computes them only there.
inline void compute_view_terms(std::span<const Vec3> positions, std::span<const Vec3> normals,
                               const PrincipalCurvatures& curv, const CurvatureDerivatives& deriv, const Vec3& eye,
                               ViewTerms& out, unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.eye = eye;
    out.ndotv.resize(nv), out.kr.resize(nv), out.dwkr.resize(nv);
    parallel_for(nv, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const VertexViewTerms t = vertex_view_terms(i, positions, normals, curv, deriv, eye);
            out.ndotv[i] = t.ndotv;
            out.kr[i] = t.kr;
            out.dwkr[i] = t.dwkr;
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
    compute_areas_and_curvatures(p, n, t, out.corners, out.areas, out.curvature, options.threads);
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
