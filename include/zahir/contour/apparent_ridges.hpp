#pragma once
// Apparent ridges (Judd, Durand and Adelson 2007): maxima of the view-dependent curvature of the surface as it
// projects onto the image, along its principal view-dependent direction, drawn face by face as RTSC does
// (fact sheet ../shared/algorithms/curvature-and-lines.md, sec. 4 "Apparent ridges").

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/ridges.hpp"
#include "zahir/contour/segments.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir {

/// Per vertex, for one eye: q1, the largest eigenvalue of Q^T Q (the square of Judd et al.'s maximum
/// view-dependent curvature), its direction t1 on the surface (either sign), D_t1 q1 along that t1, and n.v.
struct ApparentCurvature {
    std::vector<float> q1, dq1, ndotv;
    std::vector<Vec3> t1;
};

namespace detail {

/// |cos theta| is clamped to this below: q1 grows as 1 / cos^2 theta towards the contour, and the clamp keeps
/// it finite there (q1 <= k^2 * 1e8) without moving any line away from the contour.
inline constexpr float apparent_min_cos = 1e-4f;

}  // namespace detail

/// q1, t1 and n.v per vertex (Judd et al. 2007, sec. 3; fact sheet sec. 4). In (d1, d2) with w^ = (a, b) / sin
/// theta the unit projection of v: Q = diag(k1, k2) (I + (1 / |cos theta| - 1) w^ w^T); q1 and t1 are the larger
/// eigenvalue of Q^T Q and its eigenvector (m2 - q1, -m12), (0, 1) where that vanishes (an umbilic). Where v is
/// along the normal, w^ is undefined but the factor 1 / |cos theta| - 1 is 0: Q is the shape operator.
inline void compute_apparent_curvature(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                       const PrincipalCurvatures& curv, const Vec3& eye, ApparentCurvature& out,
                                       unsigned threads = 0) {
    const std::size_t nv = positions.size();
    out.q1.resize(nv), out.t1.resize(nv), out.ndotv.resize(nv), out.dq1.resize(nv);
    parallel_for(
        nv, threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Vec3 v = unit_view(positions[i], normals[i], eye);
                const float c = glm::dot(normals[i], v);
                out.ndotv[i] = c;
                const float a = glm::dot(v, curv.d1[i]), b = glm::dot(v, curv.d2[i]);
                const float s = std::sqrt(a * a + b * b);
                const float wa = s > 1e-6f ? a / s : 1.0f, wb = s > 1e-6f ? b / s : 0.0f;
                const float stretch = 1.0f / std::max(std::abs(c), detail::apparent_min_cos) - 1.0f;
                const float k1 = curv.k1[i], k2 = curv.k2[i];
                // Q = [[q11, q12], [q21, q22]] and M = Q^T Q = [[m1, m12], [m12, m2]].
                const float q11 = k1 * (1.0f + stretch * wa * wa), q12 = k1 * stretch * wa * wb;
                const float q21 = k2 * stretch * wa * wb, q22 = k2 * (1.0f + stretch * wb * wb);
                const float m1 = q11 * q11 + q21 * q21, m12 = q11 * q12 + q21 * q22, m2 = q12 * q12 + q22 * q22;
                const float half = 0.5f * (m2 - m1);
                const float lambda = 0.5f * (m1 + m2) + std::sqrt(m12 * m12 + half * half);
                float x = m2 - lambda, y = -m12;
                const float len = std::sqrt(x * x + y * y);
                if (len > 0.0f) x /= len, y /= len;
                else x = 0.0f, y = 1.0f;
                out.q1[i] = lambda;
                const Vec3 t = x * curv.d1[i] + y * curv.d2[i];
                const float tl = glm::length(t);
                out.t1[i] = tl > 0.0f ? t / tl : curv.d2[i];
            }
        },
        4096);
}

/// D_t1 q1 per vertex (fact sheet sec. 4): the plane through p_i normal to t2 = n x t1 cuts the ring's opposite
/// edges; at each cut p = w p_j + (1 - w) p_k (w in [0, 1)) the estimate is
/// (w q_j + (1 - w) q_k - q_i) / ((p - p_i) . t1 |cos theta|); the first two estimates are averaged (one is used
/// alone; none gives 0). Faces come in vertex_corners' order. Needs q1, t1 and n.v from compute_apparent_curvature.
inline void compute_apparent_derivative(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                        std::span<const Triangle> triangles, const VertexCorners& corners,
                                        ApparentCurvature& ac, unsigned threads = 0) {
    const std::size_t nv = positions.size();
    parallel_for(
        nv, threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Vec3 t1 = ac.t1[i];
                const Vec3 t2 = glm::cross(normals[i], t1);
                const Vec3 pi = positions[i];
                const float cos_abs = std::max(std::abs(ac.ndotv[i]), detail::apparent_min_cos);
                float sum = 0.0f;
                int count = 0;
                for (const Index corner : corners.of(i)) {
                    if (count == 2) break;
                    const Triangle& t = triangles[corner / 3];
                    const Index j = t[(corner % 3 + 1) % 3], k = t[(corner % 3 + 2) % 3];
                    const float dj = glm::dot(positions[j] - pi, t2), dk = glm::dot(positions[k] - pi, t2);
                    if (dj == dk) continue;
                    const float w = -dk / (dj - dk);  // (w p_j + (1 - w) p_k - p_i) . t2 = 0
                    if (!(w >= 0.0f && w < 1.0f)) continue;
                    const Vec3 p = w * positions[j] + (1.0f - w) * positions[k];
                    const float dist = glm::dot(p - pi, t1) * cos_abs;
                    if (dist == 0.0f) continue;
                    sum += (w * ac.q1[j] + (1.0f - w) * ac.q1[k] - ac.q1[i]) / dist;
                    ++count;
                }
                ac.dq1[i] = count > 0 ? sum / static_cast<float>(count) : 0.0f;
            }
        },
        4096);
}

/// Apparent ridges from per-vertex q1, t1 and D_t1 q1 (RTSC's face rule, fact sheet sec. 4). A face is skipped
/// when q1 <= threshold at all corners. tmax_i = D_t1 q1_i t1_i does not depend on t1's sign (both flip), so the
/// per-vertex directions need no orientation across the face: edge (i, j) holds an extremum where
/// tmax_i . tmax_j <= 0, at |D_i| : |D_j| from the lower-numbered vertex (an edge with D = 0 at both ends has
/// none). Two such edges make a segment, kept when it is a maximum (Judd et al.'s fig. 6 test: with B the corner
/// the segment P_AB P_BC cuts off and perp = ((B - A) x (C - A)) x (P_AB - P_BC), tmax_A . perp > 0,
/// tmax_B . perp < 0 and tmax_C . perp > 0) and q1 > threshold at one of its ends. Three make three segments to
/// their mean, each kept where its edge passes the ridges' maximum test (tmax_i points towards j or tmax_j
/// towards i) and q1 > threshold at one of its ends. No back-face cull (apparent ridges are seen up to the
/// contour).
inline std::vector<Polyline> extract_apparent_ridges(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                                     std::span<const Triangle> triangles, const ApparentCurvature& ac,
                                                     const Vec3& eye, float threshold) {
    SegmentGraph graph(positions.size());
    const auto tmax = [&](Index v) { return ac.dq1[v] * ac.t1[v]; };
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const Triangle& t = triangles[f];
        if (!(ac.q1[t[0]] > threshold || ac.q1[t[1]] > threshold || ac.q1[t[2]] > threshold)) continue;
        Index node[3];
        float q[3];
        int edge_of[3];
        int crossed = 0;
        for (int c = 0; c < 3; ++c) {
            const Index i = t[c], j = t[(c + 1) % 3];
            if (glm::dot(tmax(i), tmax(j)) > 0.0f) continue;
            const Index a = std::min(i, j), b = std::max(i, j);
            const float ea = std::abs(ac.dq1[a]), eb = std::abs(ac.dq1[b]);
            if (!(ea + eb > 0.0f)) continue;  // D = 0 at both ends: no point to place (0/0)
            const float s = ea / (ea + eb);
            const float qk = std::abs((1.0f - s) * ac.q1[a] + s * ac.q1[b]);
            node[crossed] = graph.edge_node(a, b, [&] {
                LinePoint p = detail::edge_point(positions, normals, ac.ndotv, eye, a, b, s, Index(f));
                p.value = (1.0f - s) * ea - s * eb;
                p.test = qk - threshold;
                return p;
            });
            q[crossed] = qk;
            edge_of[crossed] = c;
            ++crossed;
        }
        if (crossed == 2) {
            if (!(q[0] > threshold || q[1] > threshold)) continue;
            // B: the corner shared by the two crossed edges (edge c runs from corner c to c + 1).
            const int e0 = edge_of[0], e1 = edge_of[1];
            const int cb = (e0 + 1) % 3 == e1 ? e1 : e0;
            const int ca = (cb + 2) % 3, cc = (cb + 1) % 3;
            const Vec3 A = positions[t[ca]], B = positions[t[cb]], C = positions[t[cc]];
            // P_AB lies on the crossed edge that touches A, P_BC on the one that touches C.
            const bool first_is_ab = edge_of[0] == ca;
            const Vec3 pab = graph.node(node[first_is_ab ? 0 : 1]).position;
            const Vec3 pbc = graph.node(node[first_is_ab ? 1 : 0]).position;
            const Vec3 perp = glm::cross(glm::cross(B - A, C - A), pab - pbc);
            if (glm::dot(tmax(t[ca]), perp) > 0.0f && glm::dot(tmax(t[cb]), perp) < 0.0f &&
                glm::dot(tmax(t[cc]), perp) > 0.0f)
                graph.add_segment(node[0], node[1]);
        } else if (crossed == 3) {
            LinePoint centre =
                detail::face_centre(graph.node(node[0]), graph.node(node[1]), graph.node(node[2]), eye, f, t);
            const float qc = std::abs(q[0] + q[1] + q[2]) / 3.0f;
            centre.test = qc - threshold;
            const Index mid = graph.add_node(centre);
            for (int e = 0; e < 3; ++e) {
                const Index i = t[edge_of[e]], j = t[(edge_of[e] + 1) % 3];
                const Vec3 d = positions[j] - positions[i];
                const bool maximum = glm::dot(tmax(i), d) >= 0.0f || glm::dot(tmax(j), d) <= 0.0f;
                if (maximum && (q[e] > threshold || qc > threshold)) graph.add_segment(node[e], mid);
            }
        }
    }
    return graph.chain(LineFamily::apparent_ridge);
}

/// Apparent ridges as a line family (a SegmentFamily): RTSC's default threshold 0.1 / feature size^2 on q1 (the
/// square of the view-dependent curvature, hence the square of the feature size).
struct ApparentRidge {
    static constexpr LineFamily family = LineFamily::apparent_ridge;
    static constexpr bool needs_curvature = true;
    float feature_size;      // no default: surface.feature_size()
    float threshold = 0.1f;  // in 1 / feature size^2

    explicit ApparentRidge(float feature_size_, float threshold_ = 0.1f)
        : feature_size(detail::checked_feature_size(feature_size_, "ApparentRidge")), threshold(threshold_) {}

    template <CurvedSurface S>
    std::vector<Polyline> lines(const S& s, const ViewTerms& terms) const {
        const PrincipalCurvatures& curv = s.curvature();
        if (curv.size() != s.positions().size())
            throw std::invalid_argument("zahir: apparent ridges need the surface's curvature for every vertex");
        ApparentCurvature ac;
        compute_apparent_curvature(s.positions(), s.normals(), curv, terms.eye, ac);
        compute_apparent_derivative(s.positions(), s.normals(), s.triangles(), s.vertex_corners(), ac);
        return extract_apparent_ridges(s.positions(), s.normals(), s.triangles(), ac, terms.eye,
                                       threshold / (feature_size * feature_size));
    }
};

}  // namespace zahir
