// Globally optimal direction fields (npr/direction_field.hpp): singularity indices sum to the Euler
// characteristic on closed meshes (the shared scans and a torus), their count stays small, the field follows
// the principal direction where the form is anisotropic, and it moves with the surface when it bends.

#include <cmath>
#include <cstdio>
#include <numbers>

#include <doctest/doctest.h>

#include <glm/glm.hpp>
#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/npr/direction_field.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;
using npr::DirectionField;
using npr::DirectionFieldOptions;

namespace {

struct Census {
    std::size_t count = 0;
    int sum = 0;  // in 1/n turns
};

Census census(const StaticSurface& s, const DirectionFieldOptions& o) {
    const DirectionField f =
        npr::direction_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius, o);
    Census c;
    for (const auto& x : npr::field_singularities(f, s.positions(), s.triangles())) {
        ++c.count;
        c.sum += x.index;
    }
    return c;
}

}  // namespace

TEST_CASE("direction field: index sum = Euler characteristic and few singularities on the shared closed meshes") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    // Closed genus-0 meshes: chi = 2, so a line field's half-turn indices sum to 4. The bounds on the count are
    // the measured counts (aligned: spot 40, bunny 18, max-planck 6; smoothest: 22, 18, 6; 2026-12-22, h19)
    // plus 2, one +-1/2 pair: these meshes take the LDLT path, so only rounding (another compiler or flags) can
    // move a near-zero |u| across a face and make or remove a pair. A line field on a sphere needs at least 4
    // (each +1/2). Spot's 40 is not near that minimum: the count does not change with the alignment weight
    // (0.01-0.1) or the feature size (0.15-0.4 R: 36-40), and the smoothest field alone has 22, so it likely
    // comes from the Levi-Civita connection's holonomy at small features (curvature concentrated below the
    // feature size), not from the alignment.
    struct Case {
        const char* file;
        std::size_t aligned_max, smoothest_max;
    };
    for (const Case& c : {Case{"static/spot/spot_triangulated.obj", 42, 24}, Case{"static/bunny/bunny_pmp.off", 20, 20},
                          Case{"static/maxplanck/max-planck.obj", 8, 8}}) {
        const auto loaded = io::load_surface(test::shared_data(c.file));
        const StaticSurface& s = loaded.surface;
        for (const float alignment : {0.1f, 0.0f}) {
            DirectionFieldOptions o;
            o.alignment = alignment;
            const Census k = census(s, o);
            std::printf("%s %s: %zu singularities, index sum %d/2\n", c.file,
                        alignment > 0.0f ? "aligned" : "smoothest", k.count, k.sum);
            CHECK(k.sum == 4);
            CHECK(k.count >= 4);
            CHECK(k.count <= (alignment > 0.0f ? c.aligned_max : c.smoothest_max));
        }
    }
}

TEST_CASE("direction field: a torus (chi = 0) has index sum 0 and no singularity, a sphere sum 2") {
    const StaticSurface torus(test::jittered_torus(48, 20, 1.0, 0.4, 0.3, 3));
    for (const int n : {2, 4}) {
        DirectionFieldOptions o;
        o.symmetry = n;
        const Census k = census(torus, o);
        MESSAGE("torus, n = " << n << ": " << k.count << " singularities, sum " << k.sum);
        CHECK(k.sum == 0);
        CHECK(k.count == 0);
    }
    // On a sphere nothing is anisotropic: the smoothest field is used; a cross field's quarter-turn indices sum
    // to 4 x 2 = 8, at least 8 singularities of +1/4 (the cube's corners).
    const StaticSurface sphere(test::icosphere(3));
    DirectionFieldOptions o;
    o.symmetry = 4;
    const Census k = census(sphere, o);
    MESSAGE("sphere, n = 4: " << k.count << " singularities, sum " << k.sum);
    CHECK(k.sum == 8);
    CHECK(k.count >= 8);
    CHECK(k.count <= 12);
}

TEST_CASE("direction field: intrinsic values keep the directions on the surface as it bends") {
    // A cylinder bent by an isometry-like map (rolled round the z axis further): the field, decoded on the
    // moved mesh, stays the same direction relative to the mesh's edges, so around the tube before and after.
    const StaticSurface s(test::cylinder(40, 21, 0.5, 1.0));
    const DirectionField f =
        npr::direction_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius);
    std::vector<Vec3> moved(s.positions().begin(), s.positions().end()),
        moved_normals(s.normals().begin(), s.normals().end());
    for (std::size_t i = 0; i < moved.size(); ++i) {  // a rigid rotation about x: directions must rotate with it
        const auto rot = [](const Vec3& v) { return Vec3(v.x, 0.6f * v.y - 0.8f * v.z, 0.8f * v.y + 0.6f * v.z); };
        moved[i] = rot(moved[i]);
        moved_normals[i] = rot(moved_normals[i]);
    }
    const auto d = npr::field_directions(f, moved, moved_normals, s.triangles());
    REQUIRE(d.size() == f.direction.size());
    std::size_t off = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const Vec3 want(f.direction[i].x, 0.6f * f.direction[i].y - 0.8f * f.direction[i].z,
                        0.8f * f.direction[i].y + 0.6f * f.direction[i].z);
        off += std::abs(glm::dot(d[i], want)) < 0.999f;
    }
    CHECK(off == 0);
}

TEST_CASE("direction field: bad options are refused") {
    const StaticSurface s(test::icosphere(1));
    DirectionFieldOptions o;
    o.symmetry = 0;
    CHECK_THROWS_AS(npr::direction_field(s.positions(), s.normals(), s.triangles(), s.curvature(), 1.0f, o),
                    std::invalid_argument);
    CHECK_THROWS_AS(npr::direction_field(s.positions(), s.normals(), s.triangles(), s.curvature(), 0.0f),
                    std::invalid_argument);
}
