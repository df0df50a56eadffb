#pragma once
// Trimming a chained line by its family's test: the pieces where the test keeps it, cut at the test's zero.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"

namespace zahir {

namespace detail {

/// Whether a point of a line with this interpolated test and n.v is kept under `rule` (TestRule::nonnegative:
/// test >= 0; TestRule::rtsc: test / n.v >= 0, i.e. the two signs agree).
inline bool test_keeps(float test, float ndotv, TestRule rule) {
    return rule == TestRule::rtsc ? (test >= 0.0f) == (ndotv >= 0.0f) : test >= 0.0f;
}

/// Splits a polyline where `rule` drops it (TestRule::nonnegative: where the interpolated test goes negative),
/// cutting each run at the zero of the test (or, for TestRule::rtsc, of n.v, when that is what changed sign)
/// between its last kept and first dropped point. A closed line with a dropped stretch becomes open runs.
inline void split_by_test(Polyline&& line, std::vector<Polyline>& out, TestRule rule = TestRule::nonnegative) {
    auto& p = line.points;
    const bool rtsc = rule == TestRule::rtsc;
    const auto keeps = [rule](const LinePoint& q) { return test_keeps(q.test, q.ndotv, rule); };
    const auto kept = [&](std::size_t i) { return keeps(p[i]); };
    bool all = true, none = true;
    for (std::size_t i = 0; i < p.size(); ++i) (kept(i) ? none : all) = false;
    if (all) {
        out.push_back(std::move(line));
        return;
    }
    if (none) return;
    const bool wrap = line.closed;
    if (wrap) {
        // Start at a kept point that follows a dropped one; the run it starts then begins with the cut
        // between the last point and the first (the closing segment).
        std::size_t start = 0;
        while (!(kept(start) && !kept((start + p.size() - 1) % p.size()))) ++start;
        std::rotate(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(start), p.end());
        line.closed = false;
    }
    // From the kept point to the dropped one whichever comes first, so a line walked the other way (the chaining
    // starts where it can) gets the same cut, bit for bit.
    const auto cut = [&](const LinePoint& p0, const LinePoint& p1) {
        const LinePoint& a = keeps(p0) ? p0 : p1;
        const LinePoint& b = keeps(p0) ? p1 : p0;
        // The function that changed sign between a and b: the test, or (RTSC's rule, the test's sign the same
        // at both) n.v.
        const bool on_ndotv = rtsc && (a.test >= 0.0f) == (b.test >= 0.0f);
        const float fa = on_ndotv ? a.ndotv : a.test, fb = on_ndotv ? b.ndotv : b.test;
        const float s = fa / (fa - fb);
        LinePoint c = a;
        c.position = a.position + s * (b.position - a.position);
        c.normal = glm::normalize(a.normal + s * (b.normal - a.normal));
        c.value = a.value + s * (b.value - a.value);
        c.ndotv = on_ndotv ? 0.0f : a.ndotv + s * (b.ndotv - a.ndotv);
        c.depth = a.depth + s * (b.depth - a.depth);
        c.test = on_ndotv ? a.test + s * (b.test - a.test) : 0.0f;
        return c;
    };
    Polyline run{line.family, false, {}};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (kept(i)) {
            if (run.points.empty() && i > 0) run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.empty() && i == 0 && wrap) run.points.push_back(cut(p.back(), p[0]));
            run.points.push_back(p[i]);
        } else if (!run.points.empty()) {
            run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.size() >= 2) out.push_back(std::move(run));
            run = Polyline{line.family, false, {}};
        }
    }
    if (run.points.size() >= 2) out.push_back(std::move(run));
}

}  // namespace detail

}  // namespace zahir
