// Must not compile: a visibility policy whose member is not called `apply` is not a zahir::VisibilityPolicy,
// and ContourExtractor names the member it needs. With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include <vector>

#include "tiny_surface.hpp"
#include "zahir/contour/contour_extractor.hpp"

struct AllHidden {
#ifdef ZAHIR_FAILTEST_CONTROL
    void apply(const TinySurface&, const zahir::LineView&, std::vector<zahir::Polyline>& lines) const {
#else
    void mark(const TinySurface&, const zahir::LineView&, std::vector<zahir::Polyline>& lines) const {
#endif
        for (auto& l
             : lines) for (auto& p
                           : l.points) p.visible = false;
}
}
;

int main() {
    const TinySurface s;
    const zahir::LineView view{zahir::Vec3(0, 0, 3), {}};
    const zahir::ContourExtractor<zahir::Silhouette, zahir::LinearCrossing, AllHidden> extractor;
    return static_cast<int>(extractor.extract(s, view, zahir::compute_view_terms(s, view)).size());
}
