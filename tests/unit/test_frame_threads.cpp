// The frame path on 1, 2 and 3 threads (issue 16: deterministic two-thread scan and chaining): the sign pass, the
// face scan, the chaining's samples and marks split over blocks, and the same lines bit for bit, in the same order,
// for any thread count.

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

/// Lines of four families over `views` on 1, 2 and 3 threads: the same bits. Returns the points compared.
std::size_t compare_threads(const StaticSurface& s, const std::vector<LineView>& views) {
    const float fs = s.feature_size();
    const std::vector<FrameFamily> families{Silhouette{}, SuggestiveContour{fs},
                                            SuggestiveContour{fs, SuggestiveContour::default_threshold, TestRule::rtsc},
                                            SuggestiveHighlight{fs}};
    FrameExtractor<> one(families), two(families), three(families);
    one.threads(1), two.threads(2), three.threads(3);
    std::size_t points = 0;
    for (const LineView& view : views) {
        const auto a = one.extract(s, view), b = two.extract(s, view), c = three.extract(s, view);
        REQUIRE(a.size() == families.size());
        for (std::size_t k = 0; k < families.size(); ++k) {
            CAPTURE(k);
            const auto ba = test::line_bits(a[k]);
            CHECK(ba == test::line_bits(b[k]));
            CHECK(ba == test::line_bits(c[k]));
            for (const Polyline& l : a[k]) points += l.points.size();
        }
        CHECK(one.skipped_faces() == two.skipped_faces());
        CHECK(one.skipped_faces() == three.skipped_faces());
        CHECK(one.corner_rejected_faces() == three.corner_rejected_faces());
    }
    return points;
}

}  // namespace

TEST_CASE("Frame path: the same lines, bit for bit and in order, on 1, 2 and 3 threads") {
    // bunny_pmp (69,666 faces; several thousand crossed faces a view, so the samples' and marks' blocks split)
    // over the 16-view orbit (4 of them in Debug and ASan); armadillo_loop2 (1.38M faces) over 4 of them in
    // optimised builds; Spot without ../shared/data.
    std::vector<std::filesystem::path> files;
    if (test::has_shared_data()) {
        files.push_back(test::shared_data("static/bunny/bunny_pmp.off"));
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
        files.push_back(test::shared_data("static/armadillo/armadillo_loop2.ply"));
#endif
    } else {
        files.push_back(test::bundled_data("spot/spot_triangulated.obj"));
    }
    for (const auto& f : files) {
        CAPTURE(f.string());
        const auto loaded = io::load_surface(f);
        std::vector<LineView> views = bench::orbit_views(loaded.surface.bounding_sphere());
        bool few_views = loaded.surface.num_faces() > 1000000;
#if !defined(__OPTIMIZE__) || defined(__SANITIZE_ADDRESS__)
        few_views = true;  // Debug and ASan: 4 of the 16 views (the test's cost there)
#endif
        if (few_views) views = {views[0], views[4], views[9], views[13]};
        const std::size_t points = compare_threads(loaded.surface, views);
        MESSAGE(f.filename().string() << ": " << points << " points, the same on 1, 2 and 3 threads");
        CHECK(points > 1000);
    }
}
