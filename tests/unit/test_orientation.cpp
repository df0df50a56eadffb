// Orientation: inward and outward closed components told apart by their signed volume, --orient's flips, and
// ray-cast visibility that gives a mesh and its reversed copy the same visible set.

#include <cmath>
#include <numbers>
#include <unordered_map>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/contour/edge_lines.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/orientation.hpp"

using namespace zahir;

namespace {

mesh::PolygonSoup reversed_soup(mesh::PolygonSoup soup) {
    for (std::size_t k = 0; k < soup.num_polygons(); ++k) reverse_polygon(soup, k);
    return soup;
}

io::LoadedSurface as_surface(const mesh::PolygonSoup& soup, Orient orient) {
    io::LoadOptions o;
    o.orient = orient;
    return io::surface_from_polygons(soup, "test", o);
}

/// Every point of `a` has a point of `b` within `tol` with the same visibility (points are looked up in a grid
/// of cells `tol` wide, the 27 cells around each point).
std::size_t unmatched_points(const std::vector<Polyline>& a, const std::vector<Polyline>& b, float tol) {
    struct Key {
        long x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct Hash {
        std::size_t operator()(const Key& k) const noexcept {
            return std::hash<long>()(k.x * 73856093L ^ k.y * 19349663L ^ k.z * 83492791L);
        }
    };
    const auto key = [&](Vec3 p) {
        return Key{static_cast<long>(std::floor(p.x / tol)), static_cast<long>(std::floor(p.y / tol)),
                   static_cast<long>(std::floor(p.z / tol))};
    };
    std::unordered_multimap<Key, const LinePoint*, Hash> grid;
    for (const auto& l : b)
        for (const auto& p : l.points) grid.emplace(key(p.position), &p);
    std::size_t missing = 0;
    for (const auto& l : a)
        for (const auto& p : l.points) {
            const Key k = key(p.position);
            bool found = false;
            for (long dx = -1; dx <= 1 && !found; ++dx)
                for (long dy = -1; dy <= 1 && !found; ++dy)
                    for (long dz = -1; dz <= 1 && !found; ++dz) {
                        const auto [lo, hi] = grid.equal_range(Key{k.x + dx, k.y + dy, k.z + dz});
                        for (auto it = lo; it != hi && !found; ++it)
                            found = glm::distance(it->second->position, p.position) <= tol &&
                                    it->second->visible == p.visible;
                    }
            missing += !found;
        }
    return missing;
}

std::size_t count_points(const std::vector<Polyline>& lines, bool visible) {
    std::size_t n = 0;
    for (const auto& l : lines)
        for (const auto& p : l.points) n += p.visible == visible;
    return n;
}

// The closed meshes of ../shared/data/static (README: "closed"), and the open ones.
constexpr const char* closed_meshes[] = {
    "static/spot/spot_triangulated.obj",
    "static/bob/bob_tri.obj",
    "static/bunny/bunny_pmp.off",
    "static/bunny/bunny_libigl.off",
    "static/armadillo/armadillo_libigl.obj",
    "static/fandisk/fandisk_pmp.off",
    "static/sphere/sphere_pmp.off",
    "static/sphere/sphere_low_pmp.off",
    "static/maxplanck/max-planck.obj",
};
constexpr const char* open_meshes[] = {
    "static/bunny/bun_zipper.ply",
    "static/teapot/teapot.obj",
    "static/sphere/hemisphere_pmp.off",
    "static/camelhead/camelhead_libigl.off",
};

/// Silhouettes and boundaries of `a` and `b` from three eyes, under ray-cast visibility and none: the same
/// points with the same visibility both ways.
/// Returns the number of hidden points, so that the caller can check that some were (the comparison can fail).
std::size_t check_same_visible_lines(const StaticSurface& a, const StaticSurface& b) {
    std::size_t hidden = 0;
    const auto sphere = a.bounding_sphere();
    // 1e-6 of the radius: the crossings are bit-identical (n.v is negated exactly, see reverse()); the points
    // bisection inserts at visibility changes interpolate the other way along the segment (rounding ~1e-7 r).
    const float tol = 1e-6f * sphere.radius;
    const RayCastVisibility va(a), vb(b);
    for (const Vec3 dir : {Vec3(0.3f, 0.2f, 1.0f), Vec3(-1.0f, 0.4f, -0.3f), Vec3(0.1f, -1.0f, 0.6f)}) {
        const LineView view{sphere.center + 3.0f * sphere.radius * glm::normalize(dir), {}};
        CAPTURE(view.eye.x);
        auto la = ContourExtractor<Silhouette>().extract(a, view), lb = ContourExtractor<Silhouette>().extract(b, view);
        for (auto& l : boundary_lines(a, compute_view_terms(a, view))) la.push_back(std::move(l));
        for (auto& l : boundary_lines(b, compute_view_terms(b, view))) lb.push_back(std::move(l));
        REQUIRE(!la.empty());
        CHECK(unmatched_points(la, lb, tol) == 0);  // visibility none: every point visible
        CHECK(unmatched_points(lb, la, tol) == 0);
        va.apply(a, view, la);
        vb.apply(b, view, lb);
        hidden += count_points(la, false);
        CHECK(count_points(la, true) > 0);
        CHECK(unmatched_points(la, lb, tol) == 0);
        CHECK(unmatched_points(lb, la, tol) == 0);
    }
    return hidden;
}

}  // namespace

TEST_CASE("Orientation: a unit sphere reversed is inward, its signed volume -4/3 pi") {
    if (!test::has_shared_data()) return;
    const auto soup = io::load_polygons(test::shared_data("static/sphere/sphere_pmp.off"));
    const auto kept = as_surface(reversed_soup(soup), Orient::keep);
    const OrientationReport r = orientation(kept.surface);
    CHECK(r.summary() == "inward");
    REQUIRE(r.components.size() == 1);
    CHECK(r.components[0].closed);
    CHECK(r.inward == 1);
    CHECK(r.outward == 0);
    // README: radius 1 +- 6.5e-4, so the volume is within 3 * 6.5e-4 relative of 4/3 pi; the flat facets
    // (edge ~0.03, sagitta ~1e-4) take at most 1e-4 more: 2.5e-3 relative covers both.
    const double v = 4.0 / 3.0 * std::numbers::pi;
    CHECK(r.components[0].volume == doctest::Approx(-v).epsilon(2.5e-3));
    CHECK(kept.reversed_faces == 0);
    // The file as it is: outward, the same volume with the other sign, exactly (reverse() keeps the first corner).
    const auto original = as_surface(soup, Orient::keep);
    CHECK(original.orientation.summary() == "outward");
    CHECK(original.orientation.components[0].volume == -r.components[0].volume);
}

TEST_CASE("Orientation: --orient auto turns an inward mesh outward, keep and flip do what they say") {
    // An icosphere (closed) beside a Gaussian bump (open), the sphere reversed: "inward" is the closed one.
    mesh::PolygonSoup soup = reversed_soup(test::icosphere(2));
    const mesh::PolygonSoup bump = test::gaussian_bump(6, 0.3f, 0.4f);
    const auto base = static_cast<Index>(soup.positions.size());
    for (const Vec3& p : bump.positions) soup.positions.push_back(p + Vec3(3, 0, 0));
    for (std::size_t k = 0; k < bump.num_polygons(); ++k) {
        std::vector<Index> poly;
        for (Index c = bump.offsets[k]; c < bump.offsets[k + 1]; ++c) poly.push_back(bump.corner_vertex[c] + base);
        soup.add_polygon(poly);
    }
    const std::size_t sphere_faces = test::icosphere(2).num_polygons();
    const auto kept = as_surface(soup, Orient::keep);
    CHECK(kept.orientation.summary() == "inward");
    CHECK(kept.orientation.open == 1);
    CHECK(kept.reversed_faces == 0);

    const auto fixed = as_surface(soup, Orient::automatic);
    CHECK(fixed.reversed_faces == sphere_faces);  // the open bump keeps its winding
    CHECK(orientation(fixed.surface).summary() == "outward");
    REQUIRE(!fixed.warnings.empty());
    CHECK(fixed.warnings[0] == "orientation: " + std::to_string(sphere_faces) +
                                   " faces of 1 of 2 components reversed (inward closed components turned outward; "
                                   "--orient keep leaves them)");
    const auto flipped = as_surface(soup, Orient::flip);
    CHECK(flipped.reversed_faces == kept.surface.num_faces());
    CHECK(orientation(flipped.surface).summary() == "outward");
    // Two closed components wound opposite ways: "mixed".
    mesh::PolygonSoup two = test::icosphere(1);
    const mesh::PolygonSoup other = reversed_soup(test::icosphere(1));
    const auto at = static_cast<Index>(two.positions.size());
    for (const Vec3& p : other.positions) two.positions.push_back(p + Vec3(3, 0, 0));
    for (std::size_t k = 0; k < other.num_polygons(); ++k) {
        const Index t[3] = {other.corner_vertex[other.offsets[k]] + at, other.corner_vertex[other.offsets[k] + 1] + at,
                            other.corner_vertex[other.offsets[k] + 2] + at};
        two.add_polygon(t);
    }
    CHECK(as_surface(two, Orient::keep).orientation.summary() == "mixed");
    CHECK(orientation(as_surface(two, Orient::automatic).surface).summary() == "outward");
}

TEST_CASE("Orientation: every closed shared mesh reversed loads back as the original, bit for bit") {
    if (!test::has_shared_data()) return;
    for (const char* file : closed_meshes) {
        const std::string name = file;
        CAPTURE(name);
        const auto soup = io::load_polygons(test::shared_data(file));
        const auto original = as_surface(soup, Orient::automatic);
        CHECK(original.orientation.summary() == "outward");
        CHECK(original.reversed_faces == 0);
        const auto restored = as_surface(reversed_soup(soup), Orient::automatic);
        CHECK(restored.orientation.summary() == "inward");
        CHECK(restored.reversed_faces == original.surface.num_faces());
        // The same triangles, positions and normals: every line family and visibility mode (depth included)
        // sees the same input, so gives the same output.
        const auto ta = original.surface.triangles(), tb = restored.surface.triangles();
        CHECK(std::equal(ta.begin(), ta.end(), tb.begin(), tb.end()));
        const auto na = original.surface.normals(), nb = restored.surface.normals();
        CHECK(std::equal(na.begin(), na.end(), nb.begin(), nb.end()));
    }
}

TEST_CASE("Ray-cast visibility: a shared mesh and its reversed copy (kept inward) see the same lines") {
    if (!test::has_shared_data()) return;
    for (const auto& list : {std::span<const char* const>(closed_meshes), std::span<const char* const>(open_meshes)})
        for (const char* file : list) {
            const std::string name = file;
            CAPTURE(name);
            const auto soup = io::load_polygons(test::shared_data(file));
            const auto a = as_surface(soup, Orient::keep), b = as_surface(reversed_soup(soup), Orient::keep);
            // Every mesh but the convex spheres hides part of its lines from one of the eyes at least.
            const std::size_t hidden = check_same_visible_lines(a.surface, b.surface);
            if (name.find("sphere") == std::string::npos) CHECK(hidden > 0);
        }
}
