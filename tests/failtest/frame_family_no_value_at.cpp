// Must not compile: a family for the frame path whose per-vertex member is misspelt (`value` for `value_at`) is not
// a zahir::FrameFunction, and FrameExtractor says which member is missing, by name. With ZAHIR_FAILTEST_CONTROL the
// same file compiles.

#include "tiny_surface.hpp"
#include "zahir/contour/frame_extractor.hpp"

struct AngleContour {
    static constexpr zahir::LineFamily family{"angle_contour", 0x2060c0};
    static constexpr bool cull_back_faces = false;
    static constexpr zahir::SignSource sign_source = zahir::SignSource::value;
#ifdef ZAHIR_FAILTEST_CONTROL
    float value_at(const zahir::VertexViewTerms& t) const { return t.ndotv - 0.3f; }
#else
    float value(const zahir::VertexViewTerms& t) const { return t.ndotv - 0.3f; }
#endif
};

int main() {
    const TinySurface s;
    const zahir::FrameExtractor<zahir::LinearCrossing, AngleContour> extractor({AngleContour{}});
    return static_cast<int>(extractor.extract(s, zahir::LineView{zahir::Vec3(0, 0, 3), {}}).size());
}
