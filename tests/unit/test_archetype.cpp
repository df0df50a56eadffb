// Archetypes: the smallest types that model Zahir's concepts. Instantiating the generic algorithms with them
// proves the algorithms use nothing beyond what the concepts state (CGAL's Kernel_archetype idea).

#include <doctest/doctest.h>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/surface/feature_size.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/surface_base.hpp"

namespace {

using namespace zahir;

// Exactly the Surface concept: three accessors, nothing else (no copy, no default construction).
class SurfaceArchetype {
public:
    SurfaceArchetype(std::span<const Vec3> p, std::span<const Vec3> n, std::span<const Triangle> t)
        : p_(p), n_(n), t_(t) {}
    SurfaceArchetype(const SurfaceArchetype&) = delete;
    std::span<const Vec3> positions() const { return p_; }
    std::span<const Vec3> normals() const { return n_; }
    std::span<const Triangle> triangles() const { return t_; }

private:
    std::span<const Vec3> p_, n_;
    std::span<const Triangle> t_;
};
static_assert(Surface<SurfaceArchetype>);
static_assert(!TopologicalSurface<SurfaceArchetype>);

class TopologicalArchetype : public SurfaceArchetype {
public:
    TopologicalArchetype(std::span<const Vec3> p, std::span<const Vec3> n, std::span<const Triangle> t,
                         std::span<const FaceNeighbors> nb)
        : SurfaceArchetype(p, n, t), nb_(nb) {}
    std::span<const FaceNeighbors> face_neighbors() const { return nb_; }

private:
    std::span<const FaceNeighbors> nb_;
};
static_assert(TopologicalSurface<TopologicalArchetype>);

// SurfaceBase's caches need only the Surface primitives.
class CachedArchetype : public SurfaceBase<CachedArchetype> {
public:
    std::span<const Vec3> positions() const { return p_; }
    std::span<const Vec3> normals() const { return n_; }
    std::span<const Triangle> triangles() const { return t_; }
    std::vector<Vec3> p_, n_;
    std::vector<Triangle> t_;
};
static_assert(Surface<CachedArchetype>);

const std::vector<Vec3> quad_points = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}};
const std::vector<Vec3> quad_normals(4, Vec3(0, 0, 1));
const std::vector<Triangle> quad_tris = {{0, 1, 2}, {2, 1, 3}};
const std::vector<FaceNeighbors> quad_nbs = {{{invalid_index, 1, invalid_index}}, {{0, invalid_index, invalid_index}}};

}  // namespace

TEST_CASE("Generic algorithms instantiate with the Surface archetype") {
    const SurfaceArchetype s(quad_points, quad_normals, quad_tris);
    CHECK(num_vertices(s) == 4);
    CHECK(num_faces(s) == 2);
    CHECK(median_edge_length(s) == doctest::Approx(2.0));
    CHECK(bounding_sphere(s.positions()).radius == doctest::Approx(std::sqrt(2.0)).epsilon(1e-6));
}

TEST_CASE("analyze instantiates with the TopologicalSurface archetype") {
    const TopologicalArchetype s(quad_points, quad_normals, quad_tris, quad_nbs);
    const auto r = analyze(s);
    CHECK(r.boundary_edges == 4);
    CHECK(r.components == 1);
    CHECK(r.bbox_max == Vec3(2, 2, 0));
}

TEST_CASE("SurfaceBase caches work over any Derived that provides the primitives") {
    CachedArchetype s;
    s.p_ = quad_points;
    s.n_ = quad_normals;
    s.t_ = quad_tris;
    CHECK(s.num_vertices() == 4);
    // Flat, so curvature is 0 and the feature size is its cap, 0.05 * bounding radius.
    CHECK(s.feature_size() == doctest::Approx(0.05 * std::sqrt(2.0)).epsilon(1e-5));
    CHECK(s.curvature().k1.size() == 4);
    CHECK(s.bounding_sphere().center.x == doctest::Approx(1.0));
}
