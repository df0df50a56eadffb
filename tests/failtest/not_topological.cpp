// Must not compile: analyze() walks face neighbours, so it needs a zahir::TopologicalSurface.
// With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include "zahir/surface/mesh_report.hpp"

struct NoNeighbours {
    std::span<const zahir::Vec3> positions() const { return {}; }
    std::span<const zahir::Vec3> normals() const { return {}; }
    std::span<const zahir::Triangle> triangles() const { return {}; }
#ifdef ZAHIR_FAILTEST_CONTROL
    std::span<const zahir::FaceNeighbors> face_neighbors() const { return {}; }
#endif
};

int main() {
    const NoNeighbours s;
    return static_cast<int>(zahir::analyze(s).faces);
}
