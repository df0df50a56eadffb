#pragma once
// The inputs of one zero-set extraction as flat arrays, and the test rule a family asks for.

#include <concepts>
#include <span>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"

namespace zahir {

/// Inputs of one zero-set extraction, as flat arrays (the plain core below is not a template on the surface).
struct ZeroSetInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    std::span<const Triangle> triangles;
    std::span<const FaceNeighbors> neighbors;
    std::span<const float> values;  // one per vertex
    std::span<const float> tests;   // one per vertex, or empty for no test
    std::span<const float> ndotv;   // one per vertex
    Vec3 eye{0.0f};
    bool cull_back_faces = false;
    LineFamily family = LineFamily::silhouette;
    std::span<const Vec3> gradients;             // of `values`, one per vertex: only for a HermiteZeroCrossing
    TestRule test_rule = TestRule::nonnegative;  // where `tests` keeps the line (see TestRule)
};

/// The test rule of a family: its `rule` member where it has one (SuggestiveLine), else Zahir's.
template <class F>
TestRule test_rule_of(const F& f) {
    if constexpr (requires {
                      { f.rule } -> std::convertible_to<TestRule>;
                  })
        return f.rule;
    else return TestRule::nonnegative;
}

}  // namespace zahir
