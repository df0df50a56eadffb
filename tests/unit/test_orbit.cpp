// The benchmarks' orbit of views (bench/orbit.hpp): where its eyes are, against the definition.

#include <cmath>

#include <doctest/doctest.h>

#include "zahir/bench/orbit.hpp"

using namespace zahir;

TEST_CASE("orbit_views: 16 eyes at 3 radii, 15 degrees up, every 22.5 degrees from +Z toward +X") {
    const BoundingSphere sphere{Vec3(1.0f, -2.0f, 0.5f), 2.0f};
    const auto views = bench::orbit_views(sphere);
    REQUIRE(views.size() == 16);
    const float pi = 3.14159265358979f, el = 15.0f * pi / 180.0f;
    for (std::size_t k = 0; k < views.size(); ++k) {
        const Vec3 d = views[k].eye - sphere.center;
        // float rounding of a 6-unit vector: 1e-5 is a few ulps
        CHECK(std::abs(glm::length(d) - 6.0f) < 1e-5f);
        CHECK(std::abs(d.y - 6.0f * std::sin(el)) < 1e-5f);
        const float az = std::atan2(d.x, d.z);
        const float want = 22.5f * pi / 180.0f * static_cast<float>(k);
        CHECK(std::abs(std::remainder(az - want, 2.0f * pi)) < 1e-5f);
        CHECK(!views[k].light);
    }
    CHECK(views[4].eye.x > sphere.center.x);  // azimuth 90: toward +X
}
