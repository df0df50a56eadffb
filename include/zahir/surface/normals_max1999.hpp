#pragma once
// Max 1999 vertex normals gathered per vertex through the vertex-to-corner table: parallel, deterministic, and
// the normals the curvature estimate is fitted to (surface/normals.hpp's compute_vertex_normals scatters the
// same weights face by face).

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
#include "zahir/surface/curvature/types.hpp"

namespace zahir {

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

}  // namespace zahir
