#pragma once
// Diffusion smoothing of curvature and its derivative over the surface (the fact sheet's sec. 1.7).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature/face_math.hpp"
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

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
    parallel_for(
        nv, threads,
        [&](std::size_t begin, std::size_t end) {
            std::vector<std::uint32_t> stamp(nv, 0);
            std::vector<Index> queue;
            std::uint32_t mark = 0;
            for (std::size_t v = begin; v < end; ++v) {
                const Vec3 u = in.d1[v], w = in.d2[v];
                double ku = 0, kuv = 0, kv = 0, total = 0;
                detail::diffusion_neighbourhood(v, sigma, positions, normals, triangles, vc, areas, stamp, ++mark,
                                                queue, [&](Index n, float wt) {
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
        },
        256);
}

/// Diffusion-smoothed derivative tensor: neighbours' C moved into v's (d1, d2) and averaged (not re-fitted).
inline void smooth_curvature_derivatives(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                         std::span<const Triangle> triangles, const VertexCorners& vc,
                                         const PointAreas& areas, float sigma, const PrincipalCurvatures& curv,
                                         const CurvatureDerivatives& in, CurvatureDerivatives& out,
                                         unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.c.resize(nv);
    parallel_for(
        nv, threads,
        [&](std::size_t begin, std::size_t end) {
            std::vector<std::uint32_t> stamp(nv, 0);
            std::vector<Index> queue;
            std::uint32_t mark = 0;
            for (std::size_t v = begin; v < end; ++v) {
                std::array<double, 4> acc{0, 0, 0, 0};
                double total = 0;
                detail::diffusion_neighbourhood(
                    v, sigma, positions, normals, triangles, vc, areas, stamp, ++mark, queue, [&](Index n, float wt) {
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
        },
        256);
}

}  // namespace zahir
