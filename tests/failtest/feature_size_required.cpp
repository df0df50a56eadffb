// Must not compile: a line family whose threshold is in feature-size units has no default feature size (a
// default of 1 scaled every threshold by the mesh's size, silently). With ZAHIR_FAILTEST_CONTROL the same file
// compiles, given the surface's feature size.

#include "zahir/contour/apparent_ridges.hpp"
#include "zahir/contour/functions.hpp"
#include "zahir/contour/ridges.hpp"

int main() {
#ifdef ZAHIR_FAILTEST_CONTROL
    const float fs = 0.02f;  // what surface.feature_size() gives
    const zahir::SuggestiveContour sc{fs};
#else
    const zahir::SuggestiveContour sc{};
#endif
    return sc.threshold > 0.0f ? 0 : 1;
}
