#pragma once
// Keyframe interpolation policies (linear, uniform Catmull-Rom) and the concept they model.
//
// A policy blends whole keyframes: it is handed flat arrays (one Vec3 per vertex) for the two keys around t and,
// for a spline, their neighbours, and writes one array. The loops run over plain pointers so they vectorise.

#include <concepts>
#include <cstddef>
#include <span>

#include "zahir/core/types.hpp"

namespace zahir {

/// The keys around a time: `from` (key k) and `to` (key k+1), and the neighbours `before` (k-1) and `after` (k+2),
/// null where the sequence ends (a clamped animation's first and last segment). Each points to `size` values.
struct KeySegment {
    const Vec3* before = nullptr;
    const Vec3* from = nullptr;
    const Vec3* to = nullptr;
    const Vec3* after = nullptr;
    std::size_t size = 0;
};

/// What a spline does where a clamped sequence has no neighbour key (../shared/algorithms, sec. 5).
enum class EndCondition {
    duplicate,  // P(-1) = P(0): end tangent (P1 - P0) / 2
    reflect,    // P(-1) = 2 P(0) - P(1): end tangent P1 - P0
};

/// An interpolation policy: `interpolate(keys, s, out)` with s in [0, 1] the fraction from `from` to `to`;
/// s = 0 must give `from` and s = 1 `to`, exactly.
template <class P>
concept Interpolation = std::default_initializable<P> &&
    requires(const P& p, const KeySegment& k, float s, std::span<Vec3> out) {
    p.interpolate(k, s, out);
};

/// Straight blend of the two keys; what Quake II does (back * old + front * new, gl_mesh.c).
struct LinearInterpolation {
    void interpolate(const KeySegment& k, float s, std::span<Vec3> out) const {
        const float r = 1.0f - s;
        for (std::size_t v = 0; v < k.size; ++v) out[v] = r * k.from[v] + s * k.to[v];
    }
};

/// Uniform Catmull-Rom: the cubic Hermite segment with tangents (P[k+1] - P[k-1]) / 2 (Catmull and Rom 1974).
/// Passes through the keys and is C1 across them; it may overshoot between them.
struct CatmullRomInterpolation {
    EndCondition end = EndCondition::duplicate;

    void interpolate(const KeySegment& k, float s, std::span<Vec3> out) const {
        // p(s) = 1/2 [2 P1 + (P2 - P0) s + (2 P0 - 5 P1 + 4 P2 - P3) s^2 + (-P0 + 3 P1 - 3 P2 + P3) s^3]
        // written as weights on the four points, so that s = 0 and s = 1 give P1 and P2 exactly.
        const float s2 = s * s, s3 = s2 * s;
        const float w0 = 0.5f * (-s + 2.0f * s2 - s3);
        const float w1 = 0.5f * (2.0f - 5.0f * s2 + 3.0f * s3);
        const float w2 = 0.5f * (s + 4.0f * s2 - 3.0f * s3);
        const float w3 = 0.5f * (-s2 + s3);
        const bool reflect = end == EndCondition::reflect;
        for (std::size_t v = 0; v < k.size; ++v) {
            const Vec3 p1 = k.from[v], p2 = k.to[v];
            const Vec3 p0 = k.before ? k.before[v] : (reflect ? 2.0f * p1 - p2 : p1);
            const Vec3 p3 = k.after ? k.after[v] : (reflect ? 2.0f * p2 - p1 : p2);
            out[v] = w0 * p0 + w1 * p1 + w2 * p2 + w3 * p3;
        }
    }
};

static_assert(Interpolation<LinearInterpolation>);
static_assert(Interpolation<CatmullRomInterpolation>);

}  // namespace zahir
