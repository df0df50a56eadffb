// Welzl's smallest enclosing sphere against configurations whose answer is known exactly.

#include <random>

#include <doctest/doctest.h>

#include "zahir/core/bounding_sphere.hpp"

using namespace zahir;

namespace {

// Tolerance: inputs are floats near 1, so results carry about 1e-7 relative rounding; 1e-5 leaves room for
// the float centre and the one-ulp padding of the radius.
constexpr double sphere_tol = 1e-5;

void check_contains_all(const std::vector<Vec3>& p, const BoundingSphere& s) {
    for (const auto& q : p) CHECK_LE(glm::distance(q, s.center), s.radius);
}

}  // namespace

TEST_CASE("Bounding sphere: empty, one point, two points") {
    CHECK(bounding_sphere(std::vector<Vec3>{}).radius == 0.0f);
    const std::vector<Vec3> one = {{1, 2, 3}};
    CHECK(bounding_sphere(one).center == Vec3(1, 2, 3));
    const std::vector<Vec3> two = {{-1, 0, 0}, {3, 0, 0}};
    const auto s = bounding_sphere(two);
    CHECK(s.center.x == doctest::Approx(1.0).epsilon(sphere_tol));
    CHECK(s.radius == doctest::Approx(2.0).epsilon(sphere_tol));
}

TEST_CASE("Bounding sphere: cube corners (radius sqrt 3) with interior points") {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 1000; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    const auto s = bounding_sphere(p);
    CHECK(s.radius == doctest::Approx(std::sqrt(3.0)).epsilon(sphere_tol));
    CHECK(glm::length(s.center) < sphere_tol);
    check_contains_all(p, s);
}

TEST_CASE("Bounding sphere: an obtuse triangle's sphere is on its longest edge, not its circumcircle") {
    const std::vector<Vec3> p = {{-1, 0, 0}, {1, 0, 0}, {0, 0.1f, 0}};
    const auto s = bounding_sphere(p);
    CHECK(s.radius == doctest::Approx(1.0).epsilon(sphere_tol));
    CHECK(glm::length(s.center) < sphere_tol);
}

TEST_CASE("Bounding sphere: an acute triangle's sphere is its circumcircle") {
    // Equilateral triangle of side sqrt(3): circumradius 1 about the origin.
    const std::vector<Vec3> p = {{1, 0, 0}, {-0.5f, std::sqrt(3.0f) / 2, 0}, {-0.5f, -std::sqrt(3.0f) / 2, 0}};
    const auto s = bounding_sphere(p);
    CHECK(s.radius == doctest::Approx(1.0).epsilon(sphere_tol));
    CHECK(glm::length(s.center) < sphere_tol);
}

TEST_CASE("Bounding sphere: regular tetrahedron's circumsphere, points on a sphere, collinear points") {
    const std::vector<Vec3> tet = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    CHECK(bounding_sphere(tet).radius == doctest::Approx(std::sqrt(3.0)).epsilon(sphere_tol));

    std::mt19937 rng(11);
    std::normal_distribution<float> g;
    std::vector<Vec3> sphere;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 d(g(rng), g(rng), g(rng));
        sphere.push_back(Vec3(2, -1, 5) + 3.0f * glm::normalize(d));
    }
    const auto s = bounding_sphere(sphere);
    CHECK(s.radius == doctest::Approx(3.0).epsilon(sphere_tol));
    CHECK(glm::distance(s.center, Vec3(2, -1, 5)) < 1e-3);  // 20000 samples leave caps of that size uncovered
    check_contains_all(sphere, s);

    std::vector<Vec3> line;
    for (int i = 0; i <= 100; ++i) line.emplace_back(0.01f * static_cast<float>(i), 0, 0);
    const auto l = bounding_sphere(line);
    CHECK(l.radius == doctest::Approx(0.5).epsilon(sphere_tol));
    check_contains_all(line, l);
}

TEST_CASE("Bounding sphere is deterministic and independent of input order up to rounding") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-5, 5);
    std::vector<Vec3> p(5000);
    for (auto& q : p) q = Vec3(u(rng), u(rng), 0.3f * u(rng));
    const auto a = bounding_sphere(p);
    const auto b = bounding_sphere(p);
    CHECK(a.center == b.center);
    CHECK(a.radius == b.radius);
    std::reverse(p.begin(), p.end());
    const auto c = bounding_sphere(p);
    CHECK(c.radius == doctest::Approx(a.radius).epsilon(sphere_tol));
}
