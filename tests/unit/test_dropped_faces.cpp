// The chaining leaves out the crossed faces a family's test drops whole (issue 16: work in proportion to the lines
// that survive), first those whose test fails at their three corners (before any crossing), then those whose two
// crossings it drops. The lines must be those of the full chaining: the same segments, bit for bit, on every static
// mesh of ../shared/data and the bundled Spot, over the 16-view orbit, under both test rules.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

/// Every field of a point that a drawing reads, as bits. The face is left out: a point on an edge is computed in
/// whichever of the edge's two faces the walk reaches first, which depends on where the walk starts.
using PointKey = std::array<std::uint32_t, 13>;
using SegmentKey = std::array<PointKey, 2>;

PointKey key_of(const LinePoint& p) {
    const auto b = [](float x) { return std::bit_cast<std::uint32_t>(x); };
    return {p.edge[0],     p.edge[1],     b(p.t),     b(p.position.x), b(p.position.y), b(p.position.z), b(p.normal.x),
            b(p.normal.y), b(p.normal.z), b(p.value), b(p.test),       b(p.ndotv),      b(p.depth)};
}

/// The segments of `lines` (consecutive points, and last to first on a closed line), each with its ends in a
/// fixed order, sorted: the same for two sets of lines that differ only in where each line starts and which way
/// it runs.
std::vector<SegmentKey> segments(const std::vector<Polyline>& lines) {
    std::vector<SegmentKey> out;
    for (const Polyline& l : lines) {
        const std::size_t n = l.points.size();
        for (std::size_t i = 0; i + 1 < n + (l.closed ? 1 : 0); ++i) {
            PointKey a = key_of(l.points[i]), b = key_of(l.points[(i + 1) % n]);
            if (b < a) std::swap(a, b);
            out.push_back({a, b});
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

struct Counts {
    std::size_t crossed = 0, skipped = 0, rejected = 0, segments = 0;
};

Counts compare(const StaticSurface& s) {
    const float fs = s.feature_size();
    const std::vector<FrameFamily> families{Silhouette{}, SuggestiveContour{fs},
                                            SuggestiveContour{fs, SuggestiveContour::default_threshold, TestRule::rtsc},
                                            SuggestiveHighlight{fs}};
    FrameExtractor<> fast(families), full(families);
    full.skip_dropped_faces(false);
    fast.threads(1), full.threads(1);
    Counts c;
    for (const LineView& view : bench::orbit_views(s.bounding_sphere())) {
        const auto a = fast.extract(s, view), b = full.extract(s, view);
        REQUIRE(a.size() == families.size());
        for (std::size_t k = 0; k < families.size(); ++k) {
            CAPTURE(k);
            const auto sa = segments(a[k]), sb = segments(b[k]);
            CHECK(sa.size() == sb.size());
            CHECK(sa == sb);
            c.segments += sa.size();
            CHECK(full.skipped_faces()[k] == 0);
            CHECK(full.corner_rejected_faces()[k] == 0);
        }
        CHECK(fast.skipped_faces()[0] == 0);  // silhouettes have no test
        for (std::size_t k = 1; k < families.size(); ++k) {
            c.crossed += fast.crossed_faces()[k];
            c.skipped += fast.skipped_faces()[k];
            c.rejected += fast.corner_rejected_faces()[k];
            CHECK(fast.corner_rejected_faces()[k] <= fast.skipped_faces()[k]);
        }
    }
    return c;
}

}  // namespace

TEST_CASE(
    "The chaining's skip of faces the test drops gives the full chaining's segments, bit for bit, on real meshes") {
    const std::vector<std::filesystem::path> files = test::static_meshes();
    std::size_t crossed = 0, skipped = 0, rejected = 0;
    for (const auto& f : files) {
        CAPTURE(f.string());
        const auto loaded = io::load_surface(f);
        const Counts c = compare(loaded.surface);
        MESSAGE(f.filename().string() << ": " << c.skipped << " of " << c.crossed
                                      << " crossed faces of the tested families skipped over 16 views (" << c.rejected
                                      << " at their corners); " << c.segments << " segments, the same");
        crossed += c.crossed;
        skipped += c.skipped;
        rejected += c.rejected;
    }
    // The skip does happen (the comparison is not between two identical runs of the same code path), and both
    // ways: at the corners, before any crossing, and from the interpolated crossings.
    CHECK(skipped > 0);
    CHECK(skipped < crossed);
    CHECK(rejected > 0);
    CHECK(rejected < skipped);
}
