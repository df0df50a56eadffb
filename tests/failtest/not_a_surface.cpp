// Must not compile: a type without normals() is not a zahir::Surface, and the algorithms say so.
// With ZAHIR_FAILTEST_CONTROL the same file compiles, proving the failure is the concept's and nothing else.

#include "zahir/surface/feature_size.hpp"

struct PointsOnly {
    std::span<const zahir::Vec3> positions() const { return {}; }
    std::span<const zahir::Triangle> triangles() const { return {}; }
#ifdef ZAHIR_FAILTEST_CONTROL
    std::span<const zahir::Vec3> normals() const { return {}; }
#endif
};

int main() {
    const PointsOnly p;
    return static_cast<int>(zahir::median_edge_length(p));
}
