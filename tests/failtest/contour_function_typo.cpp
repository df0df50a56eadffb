// Must not compile: a contour function whose per-vertex member is misspelt (`value` for `values`) is not a
// zahir::ContourFunction, and the extractor says which member is missing, by name. With ZAHIR_FAILTEST_CONTROL
// the same file compiles.

#include <span>

#include "zahir/contour/contour_extractor.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/surface/static_surface.hpp"

struct Typo {
    static constexpr zahir::LineFamily family = zahir::LineFamily::isophote;
    static constexpr bool cull_back_faces = false;
#ifdef ZAHIR_FAILTEST_CONTROL
    void values(const zahir::StaticSurface&, const zahir::ViewTerms& t, std::span<float> out) const {
#else
    void value(const zahir::StaticSurface&, const zahir::ViewTerms& t, std::span<float> out) const {
#endif
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = t.ndotv[i] - 0.5f;
}
}
;

int main() {
    const zahir::StaticSurface s(zahir::mesh::icosphere(1));
    const zahir::ContourExtractor<Typo> extractor;
    return static_cast<int>(extractor.extract(s, zahir::LineView{zahir::Vec3(0, 0, 3), {}}).size());
}
