#pragma once
// The small math of the curvature estimate (Rusinkiewicz 2004): per-face fits, frame changes, corner areas,
// diagonalisation; in zahir::detail, in the open for the tests.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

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
    return c[0] * x[0] * y[0] * z[0] + c[1] * (x[0] * y[0] * z[1] + x[0] * y[1] * z[0] + x[1] * y[0] * z[0]) +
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
#endif

}  // namespace detail

/// Per-face buffers the cores need between their face and vertex passes. Passing the same scratch to
/// repeated calls (every frame of an animation) saves allocating and faulting in fresh pages each time.
struct CurvatureScratch {
    std::vector<detail::FaceTensor> faces;
    std::vector<detail::FaceDerivative> face_derivatives;
};

}  // namespace zahir
