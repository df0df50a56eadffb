#pragma once
// Curvature line families drawn face by face: ridges and valleys (extrema of the largest-magnitude principal
// curvature along its direction; Ohtake et al. 2004, as RTSC draws them) and principal highlights (DeCarlo and
// Rusinkiewicz 2007: where the view direction projects onto the minor principal direction).

#include <cmath>
#include <concepts>
#include <span>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/segments.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir {

/// A surface that can give its principal curvatures and their derivatives (SurfaceBase's caches).
template <class S>
concept CurvedSurface = TopologicalSurface<S> && requires(const S& s) {
    { s.curvature() } -> std::convertible_to<const PrincipalCurvatures&>;
    { s.curvature_derivatives() } -> std::convertible_to<const CurvatureDerivatives&>;
};

/// The principal curvature of largest magnitude at each vertex (trimesh2's k1; Zahir orders k1 >= k2 by value),
/// its direction and the derivative of that curvature along it, C(d, d, d) (fact sheet sec. 0: after the swap
/// the new C111 is the old C222). `other` is the remaining curvature.
struct MajorCurvature {
    std::vector<float> k, other, dk;
    std::vector<Vec3> dir;
};

inline MajorCurvature major_curvature(const PrincipalCurvatures& c, const CurvatureDerivatives& d) {
    const std::size_t n = c.size();
    MajorCurvature m;
    m.k.resize(n), m.other.resize(n), m.dk.resize(n), m.dir.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        const bool swap = std::abs(c.k2[v]) > std::abs(c.k1[v]);
        m.k[v] = swap ? c.k2[v] : c.k1[v];
        m.other[v] = swap ? c.k1[v] : c.k2[v];
        m.dir[v] = swap ? c.d2[v] : c.d1[v];
        m.dk[v] = swap ? d.c[v][3] : d.c[v][0];
    }
    return m;
}

namespace detail {

/// A node on edge (a, b) at parameter t from a, with the edge's attributes interpolated.
inline LinePoint edge_point(std::span<const Vec3> p, std::span<const Vec3> n, std::span<const float> ndotv, Vec3 eye,
                            Index a, Index b, float t, Index face) {
    LinePoint q;
    q.edge = {a, b};
    q.t = t;
    q.face = face;
    q.position = p[a] + t * (p[b] - p[a]);
    const Vec3 m = n[a] + t * (n[b] - n[a]);
    const float len = glm::length(m);
    q.normal = len > 0.0f ? m / len : n[a];
    q.ndotv = ndotv.empty() ? 0.0f : ndotv[a] + t * (ndotv[b] - ndotv[a]);
    q.depth = glm::distance(eye, q.position);
    return q;
}

/// The centre node of a face whose three edges are crossed (RTSC's rule joins each crossing to it): the three
/// nodes' position, normal and n.v averaged, on face f, carrying the face's first edge; `test` is the caller's.
inline LinePoint face_centre(const LinePoint& a, const LinePoint& b, const LinePoint& c, Vec3 eye, std::size_t f,
                             const Triangle& t) {
    LinePoint centre = a;
    centre.position = (a.position + b.position + c.position) / 3.0f;
    centre.normal = glm::normalize(a.normal + b.normal + c.normal);
    centre.ndotv = (a.ndotv + b.ndotv + c.ndotv) / 3.0f;
    centre.depth = glm::distance(eye, centre.position);
    centre.face = Index(f);
    centre.edge = {t[0], t[1]};
    centre.t = 0.0f;
    return centre;
}

inline bool back_facing(std::span<const float> ndotv, const Triangle& t) {
    return !ndotv.empty() && ndotv[t[0]] <= 0.0f && ndotv[t[1]] <= 0.0f && ndotv[t[2]] <= 0.0f;
}

}  // namespace detail

/// Inputs of the shared ridge-segment rule, flat arrays. Per vertex: `k`, whose extrema are sought, along `dir`
/// (either sign), and `dk`, the derivative of k along dir (it flips with dir, so only dk * dir is used).
struct RidgeInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    std::span<const Triangle> triangles;
    std::span<const float> ndotv;  // back faces (n.v <= 0 at all corners) are culled; empty: no cull
    std::span<const float> k;
    std::span<const float> dk;
    std::span<const Vec3> dir;
    Vec3 eye{0.0f};
    float threshold = 0.0f;  // a segment is dropped when |k| <= threshold at both its ends
    bool valley = false;     // maxima of |k| where k < 0 (minima of k) instead of maxima where k > 0
    LineFamily family = LineFamily::ridge;
};

/// Ridges or valleys (RTSC's rule, fact sheet sec. 4). On a face whose three k have the ridge's sign, the
/// vector t_i = +-dk_i dir_i points towards growing |k| whatever dir's sign, so the principal-direction sign
/// flips between neighbouring vertices cancel. Edge (i, j) holds an extremum where t_i . t_j <= 0, and a
/// maximum where t_i points at j or t_j at i; the point divides the edge as |dk_i| : |dk_j|. Two such edges
/// make a segment; three join at their points' mean. Both faces of an edge agree on its point (it depends on
/// the edge alone), and an edge with dk = 0 at both ends (no extremum to place, e.g. a cylinder's exact
/// derivatives) carries none.
inline std::vector<Polyline> extract_ridges(const RidgeInput& in) {
    const auto& tri = in.triangles;
    SegmentGraph graph(in.positions.size());
    const float sign = in.valley ? -1.0f : 1.0f;
    const auto tmax = [&](Index v) { return sign * in.dk[v] * in.dir[v]; };
    for (std::size_t f = 0; f < tri.size(); ++f) {
        const Triangle& t = tri[f];
        if (detail::back_facing(in.ndotv, t)) continue;
        if (!(sign * in.k[t[0]] > 0.0f && sign * in.k[t[1]] > 0.0f && sign * in.k[t[2]] > 0.0f)) continue;
        Index node[3];
        float q[3];
        int kept = 0;
        bool above = false;
        for (int c = 0; c < 3; ++c) {
            const Index i = t[c], j = t[(c + 1) % 3];
            const Vec3 ti = tmax(i), tj = tmax(j);
            if (glm::dot(ti, tj) > 0.0f) continue;
            const Vec3 d = in.positions[j] - in.positions[i];
            if (!(glm::dot(ti, d) >= 0.0f || glm::dot(tj, d) <= 0.0f)) continue;
            const Index a = std::min(i, j), b = std::max(i, j);
            const float ea = std::abs(in.dk[a]), eb = std::abs(in.dk[b]);
            if (!(ea + eb > 0.0f)) continue;
            const float s = ea / (ea + eb);
            const float qk = std::abs((1.0f - s) * in.k[a] + s * in.k[b]);
            node[kept] = graph.edge_node(a, b, [&] {
                LinePoint p = detail::edge_point(in.positions, in.normals, in.ndotv, in.eye, a, b, s, Index(f));
                p.value = (1.0f - s) * ea - s * eb;  // dk along a consistent direction: 0 up to rounding
                p.test = qk - in.threshold;
                return p;
            });
            q[kept] = qk;
            above |= qk > in.threshold;
            ++kept;
        }
        if (kept == 2) {
            if (above) graph.add_segment(node[0], node[1]);
        } else if (kept == 3) {
            LinePoint centre =
                detail::face_centre(graph.node(node[0]), graph.node(node[1]), graph.node(node[2]), in.eye, f, t);
            const float qc = std::abs(q[0] + q[1] + q[2]) / 3.0f;
            centre.test = qc - in.threshold;
            const Index c = graph.add_node(centre);
            for (int e = 0; e < 3; ++e)
                if (q[e] > in.threshold || qc > in.threshold) graph.add_segment(node[e], c);
        }
    }
    return graph.chain(in.family);
}

/// Inputs of the principal-highlight rule, flat arrays (per vertex: the major curvature, the other one, and the
/// major direction, either sign).
struct PrincipalHighlightInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    std::span<const Triangle> triangles;
    std::span<const float> ndotv;
    std::span<const float> k;
    std::span<const float> other;
    std::span<const Vec3> dir;
    Vec3 eye{0.0f};
    float threshold = 0.0f;  // on (k^2 - other^2) cos(theta); a segment is dropped when both ends are <= it
    bool valley = false;     // faces with k <= 0 at every corner instead of k >= 0
};

/// Principal highlights (DeCarlo and Rusinkiewicz 2007; RTSC's rule, fact sheet sec. 4): the zero set of v . d1
/// on front faces whose corners' major curvatures share a sign. Each face turns its three d1 to agree with that
/// of its corner of largest |k|, and is skipped where they stay more than 45 degrees apart (no consistent
/// direction field there); only faces crossed on exactly two edges are drawn.
inline std::vector<Polyline> extract_principal_highlights(const PrincipalHighlightInput& in) {
    const auto& tri = in.triangles;
    SegmentGraph graph(in.positions.size());
    const float sign = in.valley ? -1.0f : 1.0f;
    const float min_cos = std::sqrt(0.5f);
    const auto q_at = [&](Index v) { return (in.k[v] * in.k[v] - in.other[v] * in.other[v]) * in.ndotv[v]; };
    for (std::size_t f = 0; f < tri.size(); ++f) {
        const Triangle& t = tri[f];
        if (detail::back_facing(in.ndotv, t)) continue;
        if (!(sign * in.k[t[0]] >= 0.0f && sign * in.k[t[1]] >= 0.0f && sign * in.k[t[2]] >= 0.0f)) continue;
        int ref = 0;
        for (int c = 1; c < 3; ++c)
            if (std::abs(in.k[t[c]]) > std::abs(in.k[t[ref]])) ref = c;
        const Vec3 dref = in.dir[t[ref]];
        float e[3];
        bool consistent = true;
        for (int c = 0; c < 3; ++c) {
            Vec3 d = in.dir[t[c]];
            if (glm::dot(d, dref) < 0.0f) d = -d;
            consistent &= glm::dot(d, dref) >= min_cos;
            e[c] = glm::dot(glm::normalize(in.eye - in.positions[t[c]]), d);
        }
        if (!consistent) continue;
        Index node[3];
        float q[3];
        int crossed = 0;
        for (int c = 0; c < 3; ++c) {
            const int c2 = (c + 1) % 3;
            if (e[c] * e[c2] > 0.0f) continue;
            const float ei = std::abs(e[c]), ej = std::abs(e[c2]);
            if (!(ei + ej > 0.0f)) continue;
            if (crossed == 2) {  // a third crossed edge: not drawn
                crossed = 3;
                break;
            }
            // From the lower-numbered vertex, so both faces of the edge place the point bit for bit alike.
            const bool lower = t[c] < t[c2];
            const Index a = lower ? t[c] : t[c2], b = lower ? t[c2] : t[c];
            const float ea = lower ? ei : ej, eb = lower ? ej : ei;
            const float s = ea / (ea + eb);
            const float qk = std::abs((1.0f - s) * q_at(a) + s * q_at(b));
            node[crossed] = graph.edge_node(a, b, [&] {
                LinePoint p = detail::edge_point(in.positions, in.normals, in.ndotv, in.eye, a, b, s, Index(f));
                p.value = (1.0f - s) * ea - s * eb;
                p.test = qk - in.threshold;
                return p;
            });
            q[crossed] = qk;
            ++crossed;
        }
        if (crossed == 2 && (q[0] > in.threshold || q[1] > in.threshold)) graph.add_segment(node[0], node[1]);
    }
    return graph.chain(LineFamily::principal_highlight);
}

namespace detail {
inline void require_curvature_size(std::size_t curvature, std::size_t vertices, const ViewTerms& terms) {
    if (curvature != vertices || terms.ndotv.size() != vertices)
        throw std::invalid_argument(
            "zahir: ridge-like families need the surface's curvature and the view's n.v for "
            "every vertex");
}
}  // namespace detail

/// Ridges (Valley = false) or valleys: RTSC's default threshold is 0.1 / feature size on |k|.
template <bool Valley>
struct RidgeLines {
    static constexpr LineFamily family = Valley ? LineFamily::valley : LineFamily::ridge;
    static constexpr bool needs_curvature = true;
    float feature_size;      // no default: surface.feature_size()
    float threshold = 0.1f;  // in 1 / feature size

    explicit RidgeLines(float feature_size_, float threshold_ = 0.1f)
        : feature_size(detail::checked_feature_size(feature_size_, Valley ? "Valley" : "Ridge")),
          threshold(threshold_) {}

    template <CurvedSurface S>
    std::vector<Polyline> lines(const S& s, const ViewTerms& terms) const {
        const MajorCurvature m = major_curvature(s.curvature(), s.curvature_derivatives());
        detail::require_curvature_size(m.k.size(), s.positions().size(), terms);
        RidgeInput in{s.positions(), s.normals(), s.triangles(),
                      terms.ndotv,   m.k,         m.dk,
                      m.dir,         terms.eye,   threshold / feature_size,
                      Valley,        family};
        return extract_ridges(in);
    }
};
using Ridge = RidgeLines<false>;
using Valley = RidgeLines<true>;

/// Principal highlights of both kinds (on ridge-like and valley-like faces, each switchable): RTSC's default
/// threshold is 0.04 / feature size^2 on (k1^2 - k2^2) cos(theta).
struct PrincipalHighlight {
    static constexpr LineFamily family = LineFamily::principal_highlight;
    static constexpr bool needs_curvature = true;
    float feature_size;       // no default: surface.feature_size()
    float threshold = 0.04f;  // in 1 / feature size^2
    bool ridges = true, valleys = true;

    explicit PrincipalHighlight(float feature_size_, float threshold_ = 0.04f, bool ridges_ = true,
                                bool valleys_ = true)
        : feature_size(detail::checked_feature_size(feature_size_, "PrincipalHighlight")),
          threshold(threshold_),
          ridges(ridges_),
          valleys(valleys_) {}

    template <CurvedSurface S>
    std::vector<Polyline> lines(const S& s, const ViewTerms& terms) const {
        const MajorCurvature m = major_curvature(s.curvature(), s.curvature_derivatives());
        detail::require_curvature_size(m.k.size(), s.positions().size(), terms);
        PrincipalHighlightInput in{s.positions(), s.normals(), s.triangles(),
                                   terms.ndotv,   m.k,         m.other,
                                   m.dir,         terms.eye,   threshold / (feature_size * feature_size),
                                   false};
        std::vector<Polyline> out;
        if (ridges) out = extract_principal_highlights(in);
        if (valleys) {
            in.valley = true;
            auto more = extract_principal_highlights(in);
            out.insert(out.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
        }
        return out;
    }
};

}  // namespace zahir
