// Must not compile: a crossing rule with a named member instead of the call operator is not a
// zahir::ZeroCrossing, and ContourExtractor says what is missing, by name. With ZAHIR_FAILTEST_CONTROL the same
// file compiles.

#include "tiny_surface.hpp"
#include "zahir/contour/contour_extractor.hpp"

struct Midpoint {
#ifdef ZAHIR_FAILTEST_CONTROL
    float operator()(float, float) const { return 0.5f; }
#else
    float at(float, float) const { return 0.5f; }
#endif
};

int main() {
    const TinySurface s;
    const zahir::LineView view{zahir::Vec3(0, 0, 3), {}};
    const zahir::ContourExtractor<zahir::Silhouette, Midpoint> extractor;
    return static_cast<int>(extractor.extract(s, view, zahir::compute_view_terms(s, view)).size());
}
