// Must not compile: a segment family whose `lines` returns bare point lists is not a zahir::SegmentFamily, and
// ContourExtractor says what `lines` must return. With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include <vector>

#include "tiny_surface.hpp"
#include "zahir/contour/contour_extractor.hpp"

struct Edges {
    static constexpr zahir::LineFamily family = zahir::LineFamily::ridge;
#ifdef ZAHIR_FAILTEST_CONTROL
    std::vector<zahir::Polyline> lines(const TinySurface&, const zahir::ViewTerms&) const { return {}; }
#else
    std::vector<std::vector<zahir::Vec3>> lines(const TinySurface&, const zahir::ViewTerms&) const { return {}; }
#endif
};

int main() {
    const TinySurface s;
    const zahir::LineView view{zahir::Vec3(0, 0, 3), {}};
    const zahir::ContourExtractor<Edges> extractor;
    return static_cast<int>(extractor.extract(s, view, zahir::compute_view_terms(s, view)).size());
}
