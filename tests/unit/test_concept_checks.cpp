// The contour concepts' archetypes (the smallest types that model ContourFunction, FilteredContourFunction,
// SegmentFamily, ZeroCrossing and VisibilityPolicy) run through ContourExtractor on a mesh with a known
// silhouette, and core/member_named.hpp tells a hook that is absent from one that is present under any form.
// The failing side of each named check is a failtest (tests/failtest/).

#include <doctest/doctest.h>

#include <cmath>
#include <span>
#include <vector>

#include "zahir/contour/contour_extractor.hpp"
#include "zahir/core/member_named.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/surface/static_surface.hpp"

ZAHIR_DEFINE_MEMBER_NAMED(hook)

namespace {

using namespace zahir;

struct NoHook {};
struct FunctionHook {
    void hook(int) const {}
};
struct TemplateHook {
    template <class T>
    void hook(T&) const {}
};
struct OverloadedHook {
    void hook(int);
    void hook(float);
};
struct DataHook {
    int hook = 0;
};
struct StaticHook {
    static constexpr bool hook = true;
};
struct TypeHook {
    using hook = int;
};
struct OtherName {
    void hooks() const {}
};
struct InheritedHook : FunctionHook {};

static_assert(!detail::member_named_hook<NoHook>);
static_assert(detail::member_named_hook<FunctionHook>);
static_assert(detail::member_named_hook<TemplateHook>);
static_assert(detail::member_named_hook<OverloadedHook>);
static_assert(detail::member_named_hook<DataHook>);
static_assert(detail::member_named_hook<StaticHook>);
static_assert(detail::member_named_hook<TypeHook>);
static_assert(!detail::member_named_hook<OtherName>);
static_assert(detail::member_named_hook<InheritedHook>);
static_assert(!detail::member_named_hook<int>);

// Exactly ContourFunction: a family tag, the culling flag and per-vertex values (here n.v, the silhouette).
struct FunctionArchetype {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;
    template <class S>
    void values(const S&, const ViewTerms& t, std::span<float> out) const {
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = t.ndotv[i];
    }
};
static_assert(ContourFunction<FunctionArchetype, StaticSurface>);

// FilteredContourFunction adds a per-vertex test: keep the silhouette where y >= 0.
struct FilteredArchetype : FunctionArchetype {
    void tests(const StaticSurface& s, const ViewTerms&, std::span<float> out) const {
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = s.positions()[i].y;
    }
};
static_assert(FilteredContourFunction<FilteredArchetype, StaticSurface>);

// Exactly SegmentFamily: a tag and `lines`.
struct SegmentArchetype {
    static constexpr LineFamily family = LineFamily::ridge;
    std::vector<Polyline> lines(const StaticSurface&, const ViewTerms&) const {
        Polyline l{LineFamily::ridge, false, {LinePoint{}, LinePoint{}}};
        l.points[1].position = Vec3(1, 0, 0);
        return {l};
    }
};
static_assert(SegmentFamily<SegmentArchetype, StaticSurface>);

// Exactly ZeroCrossing: the two end values in, t out (linear).
struct CrossingArchetype {
    float operator()(float fa, float fb) const { return fa / (fa - fb); }
};
static_assert(ZeroCrossing<CrossingArchetype> && !HermiteZeroCrossing<CrossingArchetype>);

// Exactly VisibilityPolicy: `apply`; this one hides every point.
struct VisibilityArchetype {
    template <class S>
    void apply(const S&, const LineView&, std::vector<Polyline>& lines) const {
        for (auto& l : lines)
            for (auto& p : l.points) p.visible = false;
    }
};
static_assert(VisibilityPolicy<VisibilityArchetype, StaticSurface>);

// A unit sphere seen from distance d: n.v = 0 on the circle z = 1/d of radius sqrt(1 - 1/d^2).
constexpr float eye_distance = 3.0f;
// The icosphere's vertices are on the sphere but its faces cut inside it, by at most 1 - cos(edge angle / 2); at
// 4 levels (edges about 0.06 rad) that is under 5e-4, and the linear crossing adds the same order again.
constexpr float silhouette_tolerance = 2e-3f;

void check_on_silhouette(const std::vector<Polyline>& lines, bool visible, bool upper_half_only) {
    const float z = 1.0f / eye_distance, r = std::sqrt(1.0f - z * z);
    std::size_t points = 0;
    for (const auto& l : lines)
        for (const auto& p : l.points) {
            ++points;
            CHECK(std::abs(p.position.z - z) < silhouette_tolerance);
            CHECK(std::abs(std::hypot(p.position.x, p.position.y) - r) < silhouette_tolerance);
            CHECK(p.visible == visible);
            if (upper_half_only) CHECK(p.position.y >= -silhouette_tolerance);
        }
    CHECK(points > 50);
}

}  // namespace

TEST_CASE("The contour archetypes run through ContourExtractor and find the sphere's known silhouette") {
    const StaticSurface sphere(mesh::icosphere(4));
    const LineView view{Vec3(0, 0, eye_distance), {}};
    const ViewTerms terms = compute_view_terms(sphere, view);

    const ContourExtractor<FunctionArchetype, CrossingArchetype, VisibilityArchetype> all;
    check_on_silhouette(all.extract(sphere, view, terms), false, false);

    const ContourExtractor<FilteredArchetype, CrossingArchetype> upper;
    const auto kept = upper.extract(sphere, view, terms);
    check_on_silhouette(kept, true, true);
    // The test clips the circle at y = 0, so about half of it stays; 0.4-0.6 allows for the tessellation.
    float whole = 0.0f, half = 0.0f;
    for (const auto& l : all.extract(sphere, view, terms))
        for (std::size_t i = 1; i < l.points.size(); ++i)
            whole += glm::distance(l.points[i - 1].position, l.points[i].position);
    for (const auto& l : kept)
        for (std::size_t i = 1; i < l.points.size(); ++i)
            half += glm::distance(l.points[i - 1].position, l.points[i].position);
    CHECK(half / whole > 0.4f);
    CHECK(half / whole < 0.6f);

    const ContourExtractor<SegmentArchetype> segments;
    const auto s = segments.extract(sphere, view, terms);
    REQUIRE(s.size() == 1);
    CHECK(s[0].family == LineFamily::ridge);
    CHECK(s[0].points[1].position.x == 1.0f);
}
