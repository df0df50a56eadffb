#pragma once
// The curvature derivative tensor C = grad II (Rusinkiewicz 2004, sec. 5): per-face fits of the corners' II
// differences, moved into each vertex's (d1, d2) and averaged; scalar and four-wide loops.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/face_math.hpp"
#include "zahir/surface/curvature/principal.hpp"
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

namespace detail {

#if ZAHIR_HAS_SIMD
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

/// The derivative tensor's vertex pass over [begin, end), one corner at a time: each face's C moved into the
/// vertex's (d1, d2), summed with its corner area as weight, divided by the vertex area.
inline void derivative_vertices(std::span<const Vec3> normals, const VertexCorners& vc, const PointAreas& areas,
                                const PrincipalCurvatures& curv, const FaceDerivative* faces, CurvatureDerivatives& out,
                                std::size_t begin, std::size_t end) {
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

}  // namespace zahir
