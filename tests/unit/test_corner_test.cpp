// corners_drop_face (contour/corner_test.hpp): a face is rejected at its corners only when the test drops every
// point the chaining can interpolate on it, as interpolate_test rounds it (issue 16: the test decided per vertex,
// the lines bit for bit the same).

#include <cmath>
#include <cstdint>
#include <random>

#include <doctest/doctest.h>

#include "zahir/contour/chaining.hpp"
#include "zahir/contour/split_by_test.hpp"

using namespace zahir;
using detail::VertexSample;

namespace {

bool drops(const VertexSample& a, const VertexSample& b, const VertexSample& c, TestRule rule, std::uint8_t mask = 3) {
    const VertexSample* const s[3] = {&a, &b, &c};
    return detail::corners_drop_face(s, mask, rule, true);
}

}  // namespace

TEST_CASE("Corner test: three failing corners whose tests differ by more than 2^22 do not reject the face") {
    // -1 to -1e-10 at t = 1: fl(b - a) = 1, so a + t (b - a) = 0, which Zahir's rule keeps.
    const VertexSample a{1.0f, -1.0f, 0.5f}, b{-1.0f, -1e-10f, 0.5f}, c{-1.0f, -1.0f, 0.5f};
    CHECK(detail::interpolate_test(a, b, 1.0f).test == 0.0f);
    CHECK(detail::test_keeps(detail::interpolate_test(a, b, 1.0f).test, 0.5f, TestRule::nonnegative));
    CHECK_FALSE(drops(a, b, c, TestRule::nonnegative));
    // Within the ratio, the same face is rejected; a corner with test 0, +0 or NaN never is.
    const VertexSample b2{-1.0f, -1e-6f, 0.5f};
    CHECK(drops(a, b2, c, TestRule::nonnegative));
    // Tests so small that an FMA's rounded result could underflow to -0: not rejected.
    CHECK_FALSE(drops(VertexSample{1.0f, -1e-35f, 0.5f}, VertexSample{-1.0f, -1e-35f, 0.5f},
                      VertexSample{-1.0f, -1e-35f, 0.5f}, TestRule::nonnegative));
    for (const float bad : {0.0f, -0.0f, 1.0f, NAN, -INFINITY}) {
        CAPTURE(bad);
        CHECK_FALSE(drops(a, VertexSample{-1.0f, bad, 0.5f}, c, TestRule::nonnegative));
    }
    // RTSC's rule also needs n.v >= 0 at every corner and a sign change of the value on each crossed edge.
    // Values 1, -1, -1: edges (a, b) and (c, a) are crossed (mask 5), (b, c) is not.
    CHECK(drops(a, b2, c, TestRule::rtsc, 5));
    CHECK_FALSE(drops(a, VertexSample{-1.0f, -1e-6f, -0.1f}, c, TestRule::rtsc, 5));
    CHECK_FALSE(drops(a, b2, c, TestRule::rtsc, 3));
    const VertexSample* const s[3] = {&a, &b2, &c};
    CHECK(detail::corners_drop_face(s, 5, TestRule::nonnegative, false));
    CHECK_FALSE(detail::corners_drop_face(s, 5, TestRule::rtsc, false));  // a crossing rule that may give NaN
}

TEST_CASE("Corner test: a rejected face's interpolated points are all dropped, on random corners and parameters") {
    std::mt19937 rng(16);
    std::uniform_real_distribution<float> expo(-30.0f, 30.0f), unit(0.0f, 1.0f);
    const auto magnitude = [&] { return std::exp2(expo(rng)); };
    std::size_t rejected = 0, points = 0;
    for (int i = 0; i < 20000; ++i) {
        // Tests spread over 60 binary orders, one corner sometimes within 2^-20 of another's scale.
        VertexSample v[3];
        const float base = magnitude();
        for (auto& x : v) {
            const float m = i % 3 == 0 ? base * std::exp2(-22.0f * unit(rng)) : magnitude();
            x = VertexSample{unit(rng) - 0.5f, -m, i % 5 == 0 ? 0.0f : unit(rng) * magnitude()};
        }
        std::uint8_t mask = 0;
        for (int e = 0; e < 3; ++e)
            mask |= static_cast<std::uint8_t>(((v[e].value < 0.0f) != (v[(e + 1) % 3].value < 0.0f)) << e);
        if (mask == 0) continue;
        for (const TestRule rule : {TestRule::nonnegative, TestRule::rtsc}) {
            if (!drops(v[0], v[1], v[2], rule, mask)) continue;
            ++rejected;
            for (int e = 0; e < 3; ++e) {
                if (!(mask >> e & 1)) continue;
                const VertexSample &a = v[e], &b = v[(e + 1) % 3];
                for (const float t : {0.0f, 1.0f, std::nextafter(1.0f, 0.0f), unit(rng), 1.0f - 1e-7f * unit(rng)}) {
                    for (const auto& [p, q] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
                        const detail::TestSample ts = detail::interpolate_test(*p, *q, t);
                        ++points;
                        CAPTURE(p->test);
                        CAPTURE(q->test);
                        CAPTURE(t);
                        REQUIRE_FALSE(detail::test_keeps(ts.test, ts.ndotv, rule));
                    }
                }
            }
        }
    }
    MESSAGE(rejected << " rejected faces, " << points << " interpolated points, all dropped");
    CHECK(rejected > 1000);
}
