// Suggestive contours under RTSC's test rule (TestRule::rtsc: keep where test / n.v >= 0) against Zahir's
// (test >= 0), on every static mesh of ../shared/data and the bundled Spot, over the 16-view orbit.

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

using EdgeKey = std::pair<Index, Index>;

/// The crossing points of `lines` that the chaining made (on a mesh edge, not a cut: a cut sits where the test
/// or n.v is exactly 0 and has no edge of its own), by edge.
std::map<EdgeKey, LinePoint> crossings(const std::vector<Polyline>& lines) {
    std::map<EdgeKey, LinePoint> out;
    for (const auto& l : lines)
        for (const auto& p : l.points)
            if (p.test != 0.0f && p.ndotv != 0.0f) out.emplace(EdgeKey{p.edge[0], p.edge[1]}, p);
    return out;
}

struct RuleCounts {
    std::size_t front = 0, back_rtsc = 0, back_zahir = 0;
};

RuleCounts compare_rules(const StaticSurface& s) {
    const float fs = s.feature_size();
    const SuggestiveContour zahir_rule{fs}, rtsc_rule{fs, SuggestiveContour::default_threshold, TestRule::rtsc};
    const FrameExtractor<> frame({zahir_rule, rtsc_rule});
    const ContourExtractor<SuggestiveContour> generic(rtsc_rule);
    RuleCounts counts;
    for (const LineView& view : bench::orbit_views(s.bounding_sphere())) {
        const auto lines = frame.extract(s, view);
        // The frame path and the full view terms agree under RTSC's rule too.
        test::check_same_lines(lines[1], generic.extract(s, view, s.view_terms(view.eye)),
                               1e-6f * s.bounding_sphere().radius);
        const auto z = crossings(lines[0]), r = crossings(lines[1]);
        // Where the surface faces the eye the rules are the same: the same crossings kept, bit for bit.
        for (const auto& [key, p] : z)
            if (p.ndotv > 0.0f) {
                ++counts.front;
                const auto it = r.find(key);
                REQUIRE(it != r.end());
                CHECK(it->second.position == p.position);
            }
        for (const auto& [key, p] : r)
            if (p.ndotv > 0.0f) CHECK(z.count(key) == 1);
        // Behind it, each keeps what the other drops: RTSC's rule the points whose test is negative, Zahir's
        // those whose test is >= 0.
        for (const auto& [key, p] : r)
            if (p.ndotv < 0.0f) {
                ++counts.back_rtsc;
                CHECK(p.test < 0.0f);
                CHECK(z.count(key) == 0);
            }
        for (const auto& [key, p] : z)
            if (p.ndotv < 0.0f) {
                ++counts.back_zahir;
                CHECK(p.test >= 0.0f);
            }
    }
    return counts;
}

}  // namespace

TEST_CASE(
    "Suggestive contours, RTSC's test rule: the same lines where n.v > 0, RTSC's own pieces behind, on real meshes") {
    const std::vector<std::filesystem::path> files = test::static_meshes();
    std::size_t back_rtsc = 0, front = 0;
    for (const auto& f : files) {
        CAPTURE(f.string());
        const auto loaded = io::load_surface(f);
        const RuleCounts c = compare_rules(loaded.surface);
        MESSAGE(f.filename().string() << ": " << c.front << " front crossings kept by both rules, " << c.back_rtsc
                                      << " back-facing kept by RTSC's alone, " << c.back_zahir << " by Zahir's alone");
        back_rtsc += c.back_rtsc;
        front += c.front;
        // A sphere has kr = 1/r > 0 everywhere: no suggestive contours under either rule.
        if (f.filename() == "sphere_pmp.off") CHECK(c.front + c.back_rtsc + c.back_zahir == 0);
    }
    // The rules do differ on real meshes, and both keep front-facing lines, so the checks above are not vacuous.
    CHECK(front > 0);
    CHECK(back_rtsc > 0);
}

TEST_CASE("split_by_test under RTSC's rule cuts at the zero of whichever of the test and n.v changed sign") {
    // A line of four points: kept (test > 0, n.v > 0), dropped at n.v < 0 with test > 0, kept at n.v < 0 with
    // test < 0, dropped at n.v > 0 with test < 0. RTSC's rule keeps the first and third.
    Polyline line{LineFamily::suggestive, false, {}};
    const float tests[] = {1.0f, 1.0f, -1.0f, -1.0f}, ndotv[] = {0.5f, -0.5f, -0.5f, 0.5f};
    for (int i = 0; i < 4; ++i) {
        LinePoint p;
        p.position = Vec3(static_cast<float>(i), 0.0f, 0.0f);
        p.test = tests[i];
        p.ndotv = ndotv[i];
        line.points.push_back(p);
    }
    std::vector<Polyline> rtsc, zahir;
    zahir::detail::split_by_test(Polyline(line), rtsc, TestRule::rtsc);
    zahir::detail::split_by_test(Polyline(line), zahir);
    REQUIRE(rtsc.size() == 2);
    // kept point 0, then the cut where n.v = 0 halfway to point 1 (test still 1 there)
    REQUIRE(rtsc[0].points.size() == 2);
    CHECK(rtsc[0].points[1].position.x == doctest::Approx(0.5f));
    CHECK(rtsc[0].points[1].ndotv == 0.0f);
    CHECK(rtsc[0].points[1].test == doctest::Approx(1.0f));
    // the cut where the test = 0 (between 1 and 2), point 2, the cut where n.v = 0 (between 2 and 3)
    REQUIRE(rtsc[1].points.size() == 3);
    CHECK(rtsc[1].points[0].position.x == doctest::Approx(1.5f));
    CHECK(rtsc[1].points[0].test == 0.0f);
    CHECK(rtsc[1].points[2].position.x == doctest::Approx(2.5f));
    // Zahir's rule: points 0 and 1, cut at the test's zero halfway to 2.
    REQUIRE(zahir.size() == 1);
    REQUIRE(zahir[0].points.size() == 3);
    CHECK(zahir[0].points[2].position.x == doctest::Approx(1.5f));
}
