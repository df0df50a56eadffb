// glTF 2.0 samplers (spec Appendix C) against values computed by hand from its formulas (fact sheet sec. 6).

#include <doctest/doctest.h>

#include "zahir/surface/animation_clip.hpp"

using namespace zahir;

namespace {

float sample1(const Sampler& s, double t) {
    float v[4];
    sample(s, t, false, v);
    return v[0];
}

Sampler scalar(SamplerInterpolation i, std::vector<float> times, std::vector<float> values) {
    Sampler s;
    s.interpolation = i, s.times = std::move(times), s.values = std::move(values), s.width = 1;
    return s;
}

}  // namespace

// Float results of a few operations on values near 1: 1e-6 is ~10 ulps.
TEST_CASE("sampler: step holds the earlier key, linear interpolates, both clamp outside the keys") {
    const auto step = scalar(SamplerInterpolation::step, {1, 2, 4}, {10, 20, 40});
    CHECK(sample1(step, 1.5) == 10.0f);
    CHECK(sample1(step, 2.0) == 20.0f);
    CHECK(sample1(step, 3.99) == 20.0f);
    CHECK(sample1(step, 0.0) == 10.0f);
    CHECK(sample1(step, 9.0) == 40.0f);
    const auto lin = scalar(SamplerInterpolation::linear, {1, 2, 4}, {10, 20, 40});
    CHECK(sample1(lin, 1.25) == doctest::Approx(12.5).epsilon(1e-6));
    CHECK(sample1(lin, 3.0) == doctest::Approx(30.0).epsilon(1e-6));
    CHECK(sample1(lin, 2.0) == 20.0f);  // a key time gives the key exactly
    CHECK(sample1(lin, -1.0) == 10.0f);
    CHECK(sample1(lin, 5.0) == 40.0f);
}

TEST_CASE("sampler: slerp halfway from identity to 90 deg about z, with either sign of the second key") {
    for (const float sign : {1.0f, -1.0f}) {
        Sampler s;
        s.interpolation = SamplerInterpolation::linear, s.width = 4, s.times = {0, 1};
        s.values = {0, 0, 0, 1, 0, 0, sign * 0.70710678f, sign * 0.70710678f};
        float q[4];
        sample(s, 0.5, true, q);
        CHECK(q[0] == doctest::Approx(0.0));
        CHECK(q[1] == doctest::Approx(0.0));
        CHECK(std::abs(q[2] - 0.382683f) < 1e-6f);
        CHECK(std::abs(q[3] - 0.923880f) < 1e-6f);
    }
}

TEST_CASE("sampler: cubic spline, Hermite with tangents scaled by the key interval") {
    // Keys (0, b = 1) and (2, a = 1) at t = 0 and t = 1: 1.0 halfway (fact sheet).
    // Layout per key: a, v, b.
    const auto c1 = scalar(SamplerInterpolation::cubic_spline, {0, 1}, {0, 0, 1, 1, 2, 0});
    CHECK(sample1(c1, 0.5) == doctest::Approx(1.0).epsilon(1e-6));
    // Zero tangents with values 0 -> 1: 3u^2 - 2u^3 = 0.15625 at u = 1/4.
    const auto c2 = scalar(SamplerInterpolation::cubic_spline, {0, 1}, {0, 0, 0, 0, 1, 0});
    CHECK(sample1(c2, 0.25) == doctest::Approx(0.15625).epsilon(1e-6));
    // A key interval of 2 s: u = 1/2 at t = 1, and the tangents (per second) are multiplied by t_d = 2:
    // v = 0.5 * 0 + 2 * 0.125 * b0 + 0.5 * 2 + 2 * (-0.125) * a1 = 0.25 + 1 - 0.25 * 3 = 0.5 with b0 = 1, a1 = 3.
    const auto c3 = scalar(SamplerInterpolation::cubic_spline, {0, 2}, {9, 0, 1, 3, 2, 9});
    CHECK(sample1(c3, 1.0) == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(sample1(c3, 2.0) == 2.0f);
    CHECK(sample1(c3, 0.0) == 0.0f);
}

TEST_CASE("sampler: cubic-spline rotations come back unit length") {
    Sampler s;
    s.interpolation = SamplerInterpolation::cubic_spline, s.width = 4, s.times = {0, 1};
    // Per key: in-tangent, value, out-tangent; zero tangents, identity to 90 deg about z.
    s.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.70710678f, 0.70710678f, 0, 0, 0, 0};
    float q[4];
    sample(s, 0.5, true, q);
    CHECK(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == doctest::Approx(1.0).epsilon(1e-6));
    // Componentwise the spline gives (0, 0, 0.35355, 0.85355) at u = 1/2 (norm 0.9239): normalised, 22.5 deg.
    CHECK(q[2] == doctest::Approx(0.382683).epsilon(1e-5));
}

TEST_CASE("clip: looping wraps the time into the key range, clamping holds the last key") {
    Clip c;
    c.samplers.push_back(scalar(SamplerInterpolation::linear, {0, 2}, {0, 2}));
    CHECK(c.duration() == 2.0f);
    CHECK(c.local_time(5.0, Playback::loop) == doctest::Approx(1.0));
    CHECK(c.local_time(-0.5, Playback::loop) == doctest::Approx(1.5));
    CHECK(c.local_time(5.0, Playback::clamp) == 5.0);
    // A translation channel on node 0 at looped time 5 s: x = 1.
    Sampler t;
    t.interpolation = SamplerInterpolation::linear, t.width = 3, t.times = {0, 2}, t.values = {0, 0, 0, 2, 0, 0};
    c.samplers = {t};
    c.channels = {{0, ChannelPath::translation, 0}};
    std::vector<Trs> pose(1);
    c.apply(5.0, pose, Playback::loop);
    CHECK(pose[0].translation.x == doctest::Approx(1.0));
    c.apply(5.0, pose, Playback::clamp);
    CHECK(pose[0].translation.x == 2.0f);
}
