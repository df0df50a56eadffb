#pragma once
// Smallest enclosing sphere of a point set (Welzl 1991, randomised incremental, in double precision).

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "zahir/core/types.hpp"

namespace zahir {

struct BoundingSphere {
    Vec3 center{0.0f};
    float radius = 0.0f;
};

namespace detail {

struct Ball {
    DVec3 c{0.0};
    double r2 = -1.0;  // negative: empty
};

inline Ball ball_from(const DVec3* s, int n) {
    if (n == 0) return {};
    if (n == 1) return {s[0], 0.0};
    if (n == 2) {
        const DVec3 c = 0.5 * (s[0] + s[1]);
        return {c, glm::dot(s[0] - c, s[0] - c)};
    }
    // Circumcentre of 3 or 4 points, solved in the affine frame at s[0]: c = s0 + sum_i l_i a_i with
    // 2 a_i . (c - s0) = |a_i|^2.
    const DVec3 a = s[1] - s[0], b = s[2] - s[0];
    if (n == 3) {
        const DVec3 axb = glm::cross(a, b);
        const double d = 2.0 * glm::dot(axb, axb);
        if (d <= 1e-300) return {};  // collinear: the caller falls back
        const DVec3 off = (glm::dot(a, a) * glm::cross(b, axb) + glm::dot(b, b) * glm::cross(axb, a)) / d;
        return {s[0] + off, glm::dot(off, off)};
    }
    const DVec3 e = s[3] - s[0];
    const double det = glm::dot(a, glm::cross(b, e));
    if (std::abs(det) <= 1e-300) return {};  // coplanar
    const DVec3 off =
        (glm::dot(a, a) * glm::cross(b, e) + glm::dot(b, b) * glm::cross(e, a) + glm::dot(e, e) * glm::cross(a, b)) /
        (2.0 * det);
    return {s[0] + off, glm::dot(off, off)};
}

inline bool inside(const Ball& b, const DVec3& p, double tol2) {
    return b.r2 >= 0.0 && glm::dot(p - b.c, p - b.c) <= b.r2 + tol2;
}

/// The smallest ball with the `ns` support points on its boundary and points[0, n) inside.
/// Recursion depth is bounded by the support size (at most 4), so the stack stays small.
inline Ball welzl(const std::vector<DVec3>& p, std::size_t n, DVec3* support, int ns, double tol2) {
    Ball ball = ball_from(support, ns);
    if (ns > 0 && ball.r2 < 0.0) {
        // Degenerate support (collinear or coplanar in floating point): use the widest pair, which contains
        // the others within rounding.
        double best = -1.0;
        for (int i = 0; i < ns; ++i)
            for (int j = i + 1; j < ns; ++j) {
                const DVec3 pair[2] = {support[i], support[j]};
                const Ball b = ball_from(pair, 2);
                if (b.r2 > best) best = b.r2, ball = b;
            }
    }
    if (ns == 4) return ball;
    for (std::size_t i = 0; i < n; ++i) {
        if (inside(ball, p[i], tol2)) continue;
        support[ns] = p[i];
        ball = welzl(p, i, support, ns + 1, tol2);
    }
    return ball;
}

}  // namespace detail

/// Smallest enclosing sphere of `points`, exact up to rounding. Deterministic: the random order that gives
/// Welzl's expected linear time comes from a fixed seed. The returned radius is the largest distance from the
/// returned (float) centre to any point, rounded up, so every input point is inside.
/// Terminates on any input: a point with a NaN or infinite coordinate is inside no ball (Welzl's loop would
/// recurse on it for ever), so such points are left out of the search and the radius returned is +infinity; a
/// finite set too wide for float gets an infinite radius from the rounding up.
inline BoundingSphere bounding_sphere(std::span<const Vec3> points) {
    if (points.empty()) return {};
    std::vector<DVec3> p;
    p.reserve(points.size());
    for (const Vec3& q : points)
        if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) p.emplace_back(q);
    const bool all_finite = p.size() == points.size();
    if (p.empty()) return {Vec3(0.0f), INFINITY};
    std::mt19937 rng(0x5a4952u);
    std::shuffle(p.begin(), p.end(), rng);
    DVec3 lo = p[0], hi = p[0];
    for (const auto& q : p) lo = glm::min(lo, q), hi = glm::max(hi, q);
    const double tol2 = 1e-12 * std::max(1e-300, glm::dot(hi - lo, hi - lo));
    DVec3 support[4];
    detail::Ball ball = detail::welzl(p, p.size(), support, 0, tol2);
    // Measure the radius from the centre as stored (float), so that float containment tests hold too.
    const Vec3 center(ball.c);
    const DVec3 c(center);
    double r2 = 0.0;
    for (const auto& q : p) r2 = std::max(r2, glm::dot(q - c, q - c));
    if (!all_finite) return {center, INFINITY};
    return {center, std::nextafter(static_cast<float>(std::sqrt(r2)), INFINITY)};
}

}  // namespace zahir
