// Keyframe surfaces: interpolation policies against known answers, time modes, normals, cache invalidation,
// and keyframes from a sequence of files.

#include <cmath>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include "support.hpp"
#include "zahir/io/keyframe_sequence.hpp"
#include "zahir/surface/keyframe_surface.hpp"
#include "zahir/surface/uv_seams.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// One scalar per key, carried in x of a one-vertex segment.
float spline(const CatmullRomInterpolation& p, const float* before, float from, float to, const float* after, float s) {
    const Vec3 b(before ? *before : 0.0f), f(from), t(to), a(after ? *after : 0.0f);
    KeySegment k{before ? &b : nullptr, &f, &t, after ? &a : nullptr, 1};
    Vec3 out;
    p.interpolate(k, s, std::span<Vec3>(&out, 1));
    return out.x;
}

/// An icosphere whose keyframe k has radius radii[k] (same connectivity, same directions).
KeyframeModel sphere_keys(std::initializer_list<float> radii, double fps = 10.0) {
    KeyframeModel m;
    m.connectivity = test::icosphere(2);
    m.fps = fps;
    int k = 0;
    for (float r : radii) {
        Keyframe key{"pulse" + std::to_string(++k), {}, {}};
        for (const Vec3& p : m.connectivity.positions) key.positions.push_back(r * p);
        m.frames.push_back(std::move(key));
    }
    m.animations = animations_from_frame_names(m.frames, fps);
    return m;
}

}  // namespace

TEST_CASE("Catmull-Rom: the fact sheet's known answers, through the keys, and both end conditions") {
    const CatmullRomInterpolation cr;
    const float p[4] = {0, 1, 4, 9};
    // Uniform Catmull-Rom reproduces quadratics: keys k^2 give (1.5)^2 halfway between keys 1 and 2.
    CHECK(spline(cr, &p[0], p[1], p[2], &p[3], 0.5f) == doctest::Approx(2.25).epsilon(1e-6));
    const float q[4] = {0, 1, 2, 3};
    CHECK(spline(cr, &q[0], q[1], q[2], &q[3], 0.25f) == doctest::Approx(1.25).epsilon(1e-6));
    // s = 0 and s = 1 give the keys exactly (weights 1, 0, 0, 0): tolerance zero.
    CHECK(spline(cr, &p[0], p[1], p[2], &p[3], 0.0f) == 1.0f);
    CHECK(spline(cr, &p[0], p[1], p[2], &p[3], 1.0f) == 4.0f);

    // End tangents by central differences of the cubic at s = 0 (h = 1e-2: the difference is exact for the
    // quadratic part, its cubic error is h^2 |P'''| / 6 < 1e-3 here, and float rounding adds about 1e-5 / h).
    const float h = 1e-2f;
    const auto slope = [&](const CatmullRomInterpolation& c, const float* before) {
        return (spline(c, before, 1.0f, 4.0f, &p[3], h) - spline(c, before, 1.0f, 4.0f, &p[3], -h)) / (2 * h);
    };
    // Duplicate: P(-1) = P0, tangent (P1 - P0) / 2 = 1.5. Reflect: P(-1) = 2 P0 - P1, tangent P1 - P0 = 3.
    CHECK(slope(cr, nullptr) == doctest::Approx(1.5).epsilon(2e-3));
    const CatmullRomInterpolation reflect{EndCondition::reflect};
    CHECK(slope(reflect, nullptr) == doctest::Approx(3.0).epsilon(2e-3));
    // With the neighbour present the tangent is (P2 - P0) / 2 = 2: the end condition is only used at the end.
    CHECK(slope(cr, &p[0]) == doctest::Approx(2.0).epsilon(2e-3));
}

TEST_CASE("Linear: a keyframe time gives the key exactly, the midpoint gives the average") {
    KeyframeSurface<> s(sphere_keys({1.0f, 2.0f, 4.0f}));
    const auto& k = s.keyframes();
    s.set_time(0.1);  // key 1 at 10 fps: 0.1 * 10 snaps to 1, and s = 0 copies the key: tolerance zero
    for (std::size_t v = 0; v < s.num_vertices(); ++v) REQUIRE(s.positions()[v] == k[1].positions[v]);
    s.set_time(0.05);
    // 0.5 a + 0.5 b rounds the exact average once, as (a + b) * 0.5 does: equal bit for bit.
    for (std::size_t v = 0; v < s.num_vertices(); ++v)
        REQUIRE(s.positions()[v] == 0.5f * k[0].positions[v] + 0.5f * k[1].positions[v]);
    CHECK(s.bounding_sphere().radius == doctest::Approx(1.5).epsilon(1e-5));  // float positions: 1e-5
}

TEST_CASE("Catmull-Rom on a surface: through the keys and C1 across them, where linear is not") {
    // Radii 1, 2, 4, 3, 1 at 10 fps, looped: unequal steps, so linear has a corner at each key.
    const auto model = sphere_keys({1.0f, 2.0f, 4.0f, 3.0f, 1.0f});
    KeyframeSurface<CatmullRomInterpolation> cr(model);
    KeyframeSurface<LinearInterpolation> lin(model);
    const Index probe = 0;  // a vertex at distance r from the centre, moving radially
    const auto radius = [&](auto& s, double t) {
        s.set_time(t);
        return static_cast<double>(glm::length(s.positions()[probe]));
    };
    for (int key = 0; key < 5; ++key) {
        const double tk = key / 10.0;
        CHECK(radius(cr, tk) == doctest::Approx(glm::length(model.frames[key].positions[probe])).epsilon(1e-6));
        // One-sided slopes (per second) left and right of the key, h = 1e-3 s. For a C1 curve they differ by
        // about h (|r''_left| + |r''_right|) / 2, at most 1e-3 * (700 + 500) / 2 = 0.6 here (key 2); for linear
        // by the slope jump 10 |(r[k+1] - r[k]) - (r[k] - r[k-1])|, at least 10 here.
        const double h = 1e-3;
        const auto jump = [&](auto& s) {
            const double right = (radius(s, tk + h) - radius(s, tk)) / h;
            const double left = (radius(s, tk) - radius(s, tk - h)) / h;
            return std::abs(right - left);
        };
        CAPTURE(key);
        CHECK(jump(cr) < 1.0);
        CHECK(jump(lin) > 9.0);
    }
}

TEST_CASE("Looping and clamped time") {
    KeyframeSurface<> s(sphere_keys({1.0f, 2.0f, 3.0f, 4.0f}));
    const auto r = [&](double t) {
        s.set_time(t);
        return glm::length(s.positions()[0]);
    };
    CHECK(s.time_mode() == TimeMode::loop);
    CHECK(s.duration() == doctest::Approx(0.4));
    CHECK(r(0.4) == doctest::Approx(1.0).epsilon(1e-6));    // one period later: key 0
    CHECK(r(0.35) == doctest::Approx(2.5).epsilon(1e-6));   // halfway from the last key back to the first
    CHECK(r(-0.05) == doctest::Approx(2.5).epsilon(1e-6));  // negative times wrap too
    CHECK(r(1.25) == doctest::Approx(1.5).epsilon(1e-5));   // 12.5 frames = 3 periods + 0.5
    s.set_time_mode(TimeMode::clamp);
    CHECK(s.duration() == doctest::Approx(0.3));
    CHECK(r(0.35) == doctest::Approx(4.0).epsilon(1e-6));  // held at the last key
    CHECK(r(-1.0) == doctest::Approx(1.0).epsilon(1e-6));  // held at the first
    CHECK(r(0.25) == doctest::Approx(3.5).epsilon(1e-6));

    // A named animation plays its own frames: "pulse" has 4 frames here; frame 2 exactly.
    s.select_animation("pulse");
    s.set_frame(2);
    CHECK(glm::length(s.positions()[0]) == doctest::Approx(3.0).epsilon(1e-6));
    CHECK_THROWS_AS(s.set_frame(4), std::out_of_range);
    CHECK_THROWS_WITH_AS(s.select_animation("walk"), doctest::Contains("there are: pulse"), std::out_of_range);
    CHECK_THROWS_AS(s.set_time(std::nan("")), std::invalid_argument);
}

TEST_CASE("Normals: unit length between keys under both policies, the nearer key where the blend vanishes") {
    const auto model = sphere_keys({1.0f, 1.7f, 0.6f});
    KeyframeSurface<CatmullRomInterpolation, InterpolatedNormals> a(model);
    KeyframeSurface<LinearInterpolation, RecomputedNormals> b(model);
    for (double t : {0.013, 0.05, 0.17, 0.29}) {
        a.set_time(t);
        b.set_time(t);
        for (std::size_t v = 0; v < a.num_vertices(); ++v) {
            // float normalisation: |n| within 1e-6 of 1
            REQUIRE(glm::length(a.normals()[v]) == doctest::Approx(1.0).epsilon(1e-6));
            REQUIRE(glm::length(b.normals()[v]) == doctest::Approx(1.0).epsilon(1e-6));
            // On a sphere both point outward: radial direction within 3 degrees (level-2 icosphere facets)
            REQUIRE(glm::dot(b.normals()[v], glm::normalize(b.positions()[v])) > 0.998f);
        }
    }

    // Two keys with opposite normals: the linear blend is zero halfway, so the policy takes a key's normal.
    KeyframeModel flip = sphere_keys({1.0f, 1.0f});
    flip.frames[0].normals.assign(flip.frames[0].positions.size(), Vec3(0, 0, 1));
    flip.frames[1].normals.assign(flip.frames[0].positions.size(), Vec3(0, 0, -1));
    KeyframeSurface<> f(flip);
    f.set_time(0.05);
    CHECK(f.normals()[0] == Vec3(0, 0, -1));  // s = 0.5: the later key (s < 0.5 takes the earlier)
    f.set_time(0.02);
    CHECK(f.normals()[0] == Vec3(0, 0, 1));  // s = 0.2: blend (0, 0, 0.6), renormalised
}

TEST_CASE("A new time invalidates cached quantities, the same time does not") {
    KeyframeSurface<> s(sphere_keys({1.0f, 3.0f}));
    CHECK(s.bounding_sphere().radius == doctest::Approx(1.0).epsilon(1e-5));
    const auto v0 = s.geometry_version();
    s.set_time(0.1);
    CHECK(s.geometry_version() == v0 + 1);
    CHECK(s.bounding_sphere().radius == doctest::Approx(3.0).epsilon(1e-5));
    const float fs = s.feature_size();
    s.set_time(0.1);
    CHECK(s.geometry_version() == v0 + 1);
    s.set_time(0.15);  // looped: halfway back to radius 1
    CHECK(s.geometry_version() == v0 + 2);
    CHECK(s.feature_size() == doctest::Approx(fs * 2.0f / 3.0f).epsilon(1e-5));
}

TEST_CASE(
    "set_time makes curvature stale: the next request recomputes it, in the same memory, as a fresh surface would") {
    // Keys: unit sphere, the sphere scaled by 3, an ellipsoid (x stretched by 2), 10 fps, looping.
    KeyframeModel m = sphere_keys({1.0f, 3.0f, 1.0f});
    for (Vec3& p : m.frames[2].positions) p.x *= 2.0f;
    KeyframeSurface<> s(m);
    const std::vector<float> k1_unit = s.curvature().k1;
    const auto counts0 = s.cache_counts();
    const float* k1_memory = s.curvature().k1.data();
    const auto* c_memory = s.curvature_derivatives().c.data();

    // Key 1 is key 0 scaled by 3, so every curvature is a third of key 0's: a known answer independent of the
    // estimator's discretisation error. Tolerance 1e-5 relative: float rounding of the scaled positions.
    s.set_time(0.1);
    CHECK(s.cache_counts().curvature == counts0.curvature);  // filled on request, not by set_time
    REQUIRE(s.curvature().k1.size() == k1_unit.size());
    CHECK(s.cache_counts().curvature == counts0.curvature + 1);
    for (std::size_t v = 0; v < k1_unit.size(); ++v)
        REQUIRE(s.curvature().k1[v] == doctest::Approx(k1_unit[v] / 3.0f).epsilon(1e-5));
    CHECK(s.curvature().k1.data() == k1_memory);  // refilled in place: no new allocation per frame

    // Between key 1 and the ellipsoid, after two earlier fills: bitwise the values of a surface that never
    // computed curvature before (so nothing stale survives in the reused memory).
    s.set_time(0.15);
    const auto counts1 = s.cache_counts();
    KeyframeSurface<> fresh(m);
    fresh.set_time(0.15);
    CHECK(s.curvature().k1 == fresh.curvature().k1);
    CHECK(s.curvature().k2 == fresh.curvature().k2);
    CHECK(s.curvature().d1 == fresh.curvature().d1);
    CHECK(s.point_areas().vertex == fresh.point_areas().vertex);
    CHECK(s.curvature_derivatives().c == fresh.curvature_derivatives().c);
    CHECK(s.curvature_derivatives().c.data() == c_memory);
    CHECK(s.cache_counts().curvature == counts1.curvature + 1);
    CHECK(s.cache_counts().derivatives == counts1.derivatives + 1);
    CHECK(s.curvature().k1 != k1_unit);

    // The same time again changes nothing and recomputes nothing; set_frame always re-evaluates.
    const auto counts2 = s.cache_counts();
    s.set_time(0.15);
    (void)s.curvature_derivatives();
    CHECK(s.cache_counts().curvature == counts2.curvature);
    CHECK(s.cache_counts().derivatives == counts2.derivatives);
    s.set_frame(0);
    CHECK(s.curvature().k1 == k1_unit);
    CHECK(s.cache_counts().curvature == counts2.curvature + 1);

    // release_curvature frees the kept memory too; the next request still gives the same values.
    s.release_curvature();
    CHECK(s.curvature().k1 == k1_unit);
}

TEST_CASE("Frame names group into animations") {
    std::vector<Keyframe> f;
    for (const char* n : {"stand01", "stand02", "run1", "run2", "run3", "pain101", "pain201", "x", "7"})
        f.push_back({n, {}, {}});
    const auto a = animations_from_frame_names(f, 10.0);
    REQUIRE(a.size() == 4);
    CHECK(a[0].name == "stand");
    CHECK(a[0].frame_count == 2);
    CHECK(a[1].name == "run");
    CHECK(a[1].first_frame == 2);
    CHECK(a[2].name == "pain");  // pain1 and pain2 share a base name once digits are stripped
    CHECK(a[2].frame_count == 2);
    CHECK(a[3].name == "x");
    CHECK(a[3].frame_count == 2);  // "7" has no base name and joins the run before it
}

TEST_CASE("Keyframes from a sequence of OFF files") {
    TempDir dir;
    const auto tetra = [](float z) {
        return "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 " + std::to_string(z) + "\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
    };
    std::vector<std::filesystem::path> files = {dir.write("frame_0000.off", tetra(1)),
                                                dir.write("frame_0001.off", tetra(2)),
                                                dir.write("frame_0002.off", tetra(3))};
    dir.write("other.off", tetra(9));
    CHECK(io::keyframe_files(dir.path(), "frame_") == files);
    KeyframeSurface<> s(io::load_keyframe_sequence(files, 2.0));
    CHECK(s.keyframes().size() == 3);
    CHECK(s.keyframes()[2].name == "frame_0002");
    s.set_time(0.75);  // frame 1.5 at 2 fps: z = 2.5
    CHECK(s.positions()[3].z == doctest::Approx(2.5).epsilon(1e-6));

    const auto bad =
        dir.write("frame_0003.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 3 2\n3 0 3 2\n");
    files.push_back(bad);
    CHECK_THROWS_WITH_AS(io::load_keyframe_sequence(files), doctest::Contains("frame_0003.off: connectivity differs"),
                         LoadError);
    CHECK_THROWS_WITH_AS(io::load_keyframe_sequence(files), doctest::Contains("at polygon 2"), LoadError);
    files.back() = dir.write("frame_0004.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    CHECK_THROWS_WITH_AS(io::load_keyframe_sequence(files), doctest::Contains("has 3 vertices"), LoadError);
}

TEST_CASE("UV seam split: one vertex per distinct (vertex, uv), mapping back to the surface") {
    KeyframeModel m = sphere_keys({1.0f});
    auto& soup = m.connectivity;
    // UV = (index of the vertex, 0), except at the first face around vertex 0, which gives it (-1, 0).
    int seen0 = 0;
    for (std::size_t k = 0; k < soup.num_polygons(); ++k)
        for (Index c = soup.offsets[k]; c < soup.offsets[k + 1]; ++c) {
            const Index v = soup.corner_vertex[c];
            soup.uvs.emplace_back(v == 0 && seen0++ == 0 ? -1.0f : float(v), 0.0f);
            soup.corner_uv.push_back(static_cast<Index>(soup.uvs.size() - 1));
        }
    KeyframeSurface<> s(m);
    const UvSeamSplit split = split_uv_seams(s);
    CHECK(split.vertex.size() == s.num_vertices() + 1);  // vertex 0 is split in two, every other vertex kept
    for (std::size_t f = 0; f < s.num_faces(); ++f)
        for (int c = 0; c < 3; ++c) {
            REQUIRE(split.vertex[split.triangles[f][c]] == s.triangles()[f][c]);
            REQUIRE(split.uv[split.triangles[f][c]] == s.corner_uvs()[3 * f + c]);
        }
}
