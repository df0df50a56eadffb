#pragma once
// Curve policies for strokes in screen space (polyline, Catmull-Rom, uniform cubic B-spline) and resampling
// to a pixel spacing. Plain CPU code: the GL line renderer and the SVG writer draw the same samples.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir::render {

/// One point a stroke is built from: a pixel position (x right, y down, pixel i spans [i, i + 1]), the
/// view-axis distance, and the attributes the style gives it. Control points are the projected line points;
/// samples are the resampled curve.
struct StrokePoint {
    Vec2 p{0.0f};
    float depth = 0.0f;
    float width = 1.0f;  // pixels
    float alpha = 1.0f;  // opacity
    Vec3 color{0.0f};
    bool visible = true;
    float s = 0.0f;  // arc length from the stroke's start, pixels (set on samples)
};

namespace detail {

inline StrokePoint lerp_attributes(const StrokePoint& a, const StrokePoint& b, float u) {
    StrokePoint q;
    q.depth = a.depth + (b.depth - a.depth) * u;
    q.width = a.width + (b.width - a.width) * u;
    q.alpha = a.alpha + (b.alpha - a.alpha) * u;
    q.color = a.color + (b.color - a.color) * u;
    q.visible = u < 0.5f ? a.visible : b.visible;
    return q;
}

}  // namespace detail

/// The control points as drawn: straight segments. Resampling keeps every control point (the corners).
struct PolylineCurve {
    static constexpr bool interpolates = true;
    static constexpr bool keeps_corners = true;
    /// Position on segment (p1, p2) at u in [0, 1]; p0 and p3 are the neighbours (unused).
    Vec2 operator()(Vec2, Vec2 p1, Vec2 p2, Vec2, float u) const { return p1 + (p2 - p1) * u; }
};

/// Catmull-Rom (Catmull and Rom 1974) through every control point, evaluated with the Barry-Goldman pyramid
/// (Barry and Goldman 1988) over knots t_{j+1} = t_j + |p_{j+1} - p_j|^alpha: alpha = 0 is the uniform spline,
/// 0.5 the centripetal one, which has no cusps or self-intersections within a segment (Yuksel, Schaefer and
/// Keyser 2011) and so suits the uneven spacing of contour points.
struct CatmullRomCurve {
    static constexpr bool interpolates = true;
    static constexpr bool keeps_corners = false;
    float alpha = 0.5f;

    /// One segment with its knots computed once (resample evaluates it many times).
    struct Segment {
        Vec2 p0, p1, p2, p3;
        float t1, t2, t3;  // t0 = 0
        Vec2 operator()(float u) const {
            const float t = t1 + (t2 - t1) * u;
            const auto mix = [](Vec2 a, Vec2 b, float ta, float tb, float tt) {
                return (a * (tb - tt) + b * (tt - ta)) / (tb - ta);
            };
            const Vec2 a1 = mix(p0, p1, 0.0f, t1, t), a2 = mix(p1, p2, t1, t2, t), a3 = mix(p2, p3, t2, t3, t);
            const Vec2 b1 = mix(a1, a2, 0.0f, t2, t), b2 = mix(a2, a3, t1, t3, t);
            return mix(b1, b2, t1, t2, t);
        }
    };
    Segment segment(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3) const {
        // Coincident points would give zero knot intervals: a small floor keeps the pyramid defined.
        const auto step = [&](Vec2 a, Vec2 b) { return std::max(std::pow(glm::length(b - a), alpha), 1e-4f); };
        const float t1 = step(p0, p1), t2 = t1 + step(p1, p2), t3 = t2 + step(p2, p3);
        return {p0, p1, p2, p3, t1, t2, t3};
    }
    Vec2 operator()(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, float u) const { return segment(p0, p1, p2, p3)(u); }
};

/// The uniform cubic B-spline of the control polygon (approximating, C2): segment i blends p_{i-1} .. p_{i+2}
/// with weights (1-u)^3/6, (3u^3 - 6u^2 + 4)/6, (-3u^3 + 3u^2 + 3u + 1)/6, u^3/6, which are non-negative and
/// sum to 1, so the curve stays in the convex hull of its four points and reproduces straight lines.
struct BSplineCurve {
    static constexpr bool interpolates = false;
    static constexpr bool keeps_corners = false;
    Vec2 operator()(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, float u) const {
        const float v = 1.0f - u, u2 = u * u, u3 = u2 * u;
        return (p0 * (v * v * v) + p1 * (3.0f * u3 - 6.0f * u2 + 4.0f) +
                p2 * (-3.0f * u3 + 3.0f * u2 + 3.0f * u + 1.0f) + p3 * u3) /
               6.0f;
    }
};

/// A curve picked at run time (the CLI's --spline); itself a curve policy.
struct AnyCurve {
    std::variant<PolylineCurve, CatmullRomCurve, BSplineCurve> curve;
};

template <class C>
concept CurvePolicy = std::copy_constructible<C> && requires(const C& c, Vec2 p, float u) {
    { c(p, p, p, p, u) } -> std::convertible_to<Vec2>;
    { C::keeps_corners } -> std::convertible_to<bool>;
};

static_assert(CurvePolicy<PolylineCurve> && CurvePolicy<CatmullRomCurve> && CurvePolicy<BSplineCurve>);

/// Resamples the curve of `control` (closed: the last point joins the first) to points `spacing` pixels
/// apart along its arc length (the last interval of an open curve is shorter). Attributes are interpolated
/// linearly along each control segment; a sample takes the visibility of the nearer control point. Open
/// ends get reflected neighbours (p_{-1} = 2 p_0 - p_1), so both splines start and end at the end points and
/// the B-spline's end segments stay in the hull of p_0, p_1, p_2. A curve that keeps corners (the polyline)
/// keeps every control point and splits only segments longer than `spacing`.
template <CurvePolicy C>
std::vector<StrokePoint> resample(const C& curve, std::span<const StrokePoint> control, bool closed, float spacing) {
    std::vector<StrokePoint> out;
    const std::size_t n = control.size();
    if (n == 0) return out;
    if (n == 1) {
        out.push_back(control[0]);
        return out;
    }
    spacing = std::max(spacing, 0.05f);
    const auto pos = [&](std::ptrdiff_t i) -> Vec2 {
        const auto m = std::ptrdiff_t(n);
        if (closed) return control[std::size_t(((i % m) + m) % m)].p;
        if (i < 0) return 2.0f * control[0].p - control[1].p;
        if (i >= m) return 2.0f * control[n - 1].p - control[n - 2].p;
        return control[std::size_t(i)].p;
    };
    const std::size_t segments = closed ? n : n - 1;

    // A dense evaluation (sub-pixel steps, at least 8 a segment), with its cumulative arc length.
    struct Dense {
        Vec2 p;
        std::size_t segment;
        float u;
        float s;
    };
    std::vector<Dense> dense;
    for (std::size_t i = 0; i < segments; ++i) {
        const auto k = std::ptrdiff_t(i);
        const Vec2 p0 = pos(k - 1), p1 = pos(k), p2 = pos(k + 1), p3 = pos(k + 2);
        const float chord = glm::length(p2 - p1);
        const int steps = std::clamp(int(std::ceil(chord / std::min(0.25f, spacing / 4.0f))), 8, 4096);
        const auto eval = [&] {
            if constexpr (requires { curve.segment(p0, p1, p2, p3); }) return curve.segment(p0, p1, p2, p3);
            else return [&](float u) { return curve(p0, p1, p2, p3, u); };
        }();
        for (int j = (i == 0 ? 0 : 1); j <= steps; ++j) {
            const float u = float(j) / float(steps);
            const Vec2 q = eval(u);
            const float s = dense.empty() ? 0.0f : dense.back().s + glm::length(q - dense.back().p);
            dense.push_back({q, i, u, s});
        }
    }
    const auto sample_at = [&](const Dense& d) {
        const StrokePoint& a = control[d.segment];
        const StrokePoint& b = control[(d.segment + 1) % n];
        StrokePoint q = detail::lerp_attributes(a, b, d.u);
        q.p = d.p;
        q.s = d.s;
        return q;
    };
    const float total = dense.back().s;
    if (C::keeps_corners) {
        // Every control point, and evenly spaced points within each segment longer than the spacing.
        for (std::size_t i = 0; i < segments; ++i) {
            const StrokePoint& a = control[i];
            const StrokePoint& b = control[(i + 1) % n];
            const float length = glm::length(b.p - a.p);
            const int pieces = std::max(1, int(std::ceil(length / spacing - 1e-4f)));
            for (int j = 0; j < pieces; ++j) {
                const float u = float(j) / float(pieces);
                StrokePoint q = detail::lerp_attributes(a, b, u);
                q.p = a.p + (b.p - a.p) * u;
                q.s = out.empty() ? 0.0f : out.back().s + glm::length(q.p - out.back().p);
                out.push_back(q);
            }
        }
        StrokePoint last = closed ? control[0] : control[n - 1];
        last.s = out.back().s + glm::length(last.p - out.back().p);
        out.push_back(last);
        return out;
    }
    // Samples at multiples of the spacing along the dense curve, then the end (for a closed curve, the start
    // again, so the ribbon closes).
    std::size_t j = 0;
    for (float s = 0.0f; s < total - 0.25f * spacing; s += spacing) {
        while (j + 1 < dense.size() && dense[j + 1].s < s) ++j;
        const Dense& a = dense[j];
        const Dense& b = dense[std::min(j + 1, dense.size() - 1)];
        const float f = b.s > a.s ? (s - a.s) / (b.s - a.s) : 0.0f;
        Dense d{a.p + (b.p - a.p) * f, a.segment, a.u, s};
        if (b.segment == a.segment) d.u = a.u + (b.u - a.u) * f;
        out.push_back(sample_at(d));
    }
    out.push_back(sample_at(dense.back()));
    if (out.size() >= 2 && glm::length(out.back().p - out[out.size() - 2].p) < 1e-6f) out.pop_back();
    return out;
}

inline std::vector<StrokePoint> resample(const AnyCurve& any, std::span<const StrokePoint> control, bool closed,
                                         float spacing) {
    return std::visit([&](const auto& c) { return resample(c, control, closed, spacing); }, any.curve);
}

}  // namespace zahir::render
