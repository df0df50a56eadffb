#pragma once
// Rejecting a crossed face by its family's test at its three corners, before any crossing is computed: exactly
// the faces whose every interpolated point the test drops, whatever the crossing's t and however the interpolation
// a + t (b - a) is rounded.

#include <cmath>
#include <cstdint>

#include "zahir/contour/functions.hpp"

namespace zahir {

namespace detail {

/// A family's value, test and n.v at one vertex, as the chaining reads them.
struct VertexSample {
    float value = 0.0f, test = 0.0f, ndotv = 0.0f;
};

/// Whether `rule` drops every point the chaining can make on a face with corner samples s[0..2] and crossed-edge
/// bits `mask` (bit e: edge (s[e], s[e+1])). A point on edge (a, b) has test a + t (b - a) (and n.v the same way)
/// with t in [0, 1] or NaN, rounded as interpolate_test (contour/chaining.hpp) rounds it, with or without FMA.
///
/// Why this is exact. Let a, b < 0 be two corner tests, finite, and say |a| >= |b|. If b <= a, t (b - a) <= 0 and
/// the rounded result is <= a < 0. If a < b, d = fl(b - a) <= (|a| - |b|)(1 + u) and fl(t d) <= d (1 + u), u = 2^-24,
/// so a + fl(t d) <= -|b| (1 + u)^2 + |a| (2u + u^2), which is < 0 when |b| >= 2^-22 |a| (with FMA, a + t d <=
/// -|b| (1 + u) + u |a|, the same). Without that ratio the point can round to exactly 0, which `nonnegative` keeps
/// (a = -1, b = -1e-10, t = 1 gives 0): hence the ratio condition. Both bounds are at most -|b| / 2, so with
/// |b| >= 2^-100 the rounded result cannot underflow to -0 (which `nonnegative` would keep) either. A NaN t gives a NaN
/// test, which both rules drop, except that RTSC's rule keeps a point whose test and n.v are both NaN: under it every
/// crossed edge must have one value < 0 and one >= 0, both finite (then fa - fb != 0, and LinearCrossing's t = fa / (fa
/// - fb) is finite; `finite_crossing` says the crossing rule gives a finite t there, else RTSC's rule rejects nothing).
/// A finite n.v >= 0 at the three corners gives an interpolated n.v >= 0 (b < a: fl(b - a) >= -a, so
/// a + t fl(b - a) >= 0), so RTSC's rule, test / n.v >= 0, drops the point too.
inline bool corners_drop_face(const VertexSample* const s[3], std::uint8_t mask, TestRule rule, bool finite_crossing) {
    float lo = 0.0f, hi = 0.0f;  // smallest and largest |test|
    for (int c = 0; c < 3; ++c) {
        const float x = s[c]->test;
        if (!(x < 0.0f) || !std::isfinite(x)) return false;
        const float m = -x;
        if (c == 0 || m < lo) lo = m;
        if (c == 0 || m > hi) hi = m;
    }
    if (!(lo * 4194304.0f >= hi) || !(lo >= 0x1p-100f)) return false;  // 2^22; no underflow to -0 below
    if (rule == TestRule::rtsc) {
        if (!finite_crossing) return false;
        for (int c = 0; c < 3; ++c)
            if (!(s[c]->ndotv >= 0.0f) || !std::isfinite(s[c]->ndotv)) return false;
        for (int e = 0; e < 3; ++e) {
            if (!(mask >> e & 1)) continue;
            const float fa = s[e]->value, fb = s[(e + 1) % 3]->value;
            if (!std::isfinite(fa) || !std::isfinite(fb) || (fa < 0.0f) == (fb < 0.0f)) return false;
        }
    }
    return true;
}

}  // namespace detail

}  // namespace zahir
