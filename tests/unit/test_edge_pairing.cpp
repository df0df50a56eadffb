// The chaining's pairing of crossed edges (contour/chaining.hpp, chain_pair_edges) above 65,536 vertex slots: the
// earlier sort key (slot pair << 32) lost the top bits of the lower slot there, so two different edges out of one
// vertex met under one key and were both left unpaired (a line cut in two at each such vertex).

#include <cstdint>
#include <vector>

#include <doctest/doctest.h>

#include "zahir/contour/zero_set.hpp"

using namespace zahir;

TEST_CASE("Chaining: a strip of 131,070 crossed faces on 131,072 vertices gives one line through every crossed edge") {
    // Top row t_i at y = 1 (value +1), bottom row b_i at y = 0 (value -1), faces (t_i, b_i, t_i+1) and
    // (t_i+1, b_i, b_i+1): every face is crossed and the zero set is one open line along the strip, a point on each
    // of the 2 x 65,536 - 1 crossed edges. The top row is numbered t_2j = j, t_2j+1 = 32768 + j, so the two top
    // neighbours of b_2j (the higher slot of both edges) differ by exactly 2^15 in the lower slot: the bit the old
    // key lost.
    constexpr Index n = 65536;
    const auto top = [](Index i) { return i % 2 == 0 ? i / 2 : 32768 + i / 2; };
    const auto bottom = [](Index i) { return n + i; };
    std::vector<Vec3> positions(2 * n), normals(2 * n, Vec3{0.0f, 0.0f, 1.0f});
    std::vector<float> values(2 * n), ndotv(2 * n, 1.0f);
    for (Index i = 0; i < n; ++i) {
        positions[top(i)] = Vec3{static_cast<float>(i), 1.0f, 0.0f};
        positions[bottom(i)] = Vec3{static_cast<float>(i), 0.0f, 0.0f};
        values[top(i)] = 1.0f;
        values[bottom(i)] = -1.0f;
    }
    std::vector<Triangle> triangles;
    for (Index i = 0; i + 1 < n; ++i) {
        triangles.push_back({top(i), bottom(i), top(i + 1)});
        triangles.push_back({top(i + 1), bottom(i), bottom(i + 1)});
    }
    ZeroSetInput in;
    in.positions = positions;
    in.normals = normals;
    in.triangles = triangles;
    in.values = values;
    in.ndotv = ndotv;
    ZeroSetScratch scratch;
    const std::vector<Polyline> lines = extract_zero_set(in, LinearCrossing{}, scratch);
    REQUIRE(lines.size() == 1);
    CHECK_FALSE(lines[0].closed);
    CHECK(lines[0].points.size() == 2 * n - 1);
}
