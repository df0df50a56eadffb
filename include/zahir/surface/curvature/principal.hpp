#pragma once
// Principal curvatures and directions (Rusinkiewicz 2004, sec. 3-4): per-face second fundamental forms moved
// into each vertex's frame, averaged with corner areas, diagonalised; scalar and four-wide loops.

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
#include "zahir/surface/curvature/point_areas.hpp"
#include "zahir/surface/curvature/types.hpp"
#include "zahir/surface/normals_max1999.hpp"

namespace zahir {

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
    std::vector<F4> terms;                   // per corner: (ca ku, ca kuv, ca kv, ca)
    std::vector<std::uint8_t> used;          // per corner: it took part (a fitted face of positive corner area)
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

}  // namespace zahir
