// glTF 2.0 loading and skinned surfaces on real files: SimpleSkin (bundled), Fox and CesiumMan (../shared/data).

#include <cmath>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/surface/mesh_report.hpp"

using namespace zahir;

namespace {

bool all_finite(std::span<const Vec3> v) {
    for (const Vec3& p : v)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    return true;
}

}  // namespace

TEST_CASE("gltf: SimpleSkin loads with the tutorial's structure") {
    const auto f = io::load_gltf(test::test_data("gltf/SimpleSkin.gltf"));
    CHECK(f.info.format == "gltf");
    CHECK(f.info.skinned);
    CHECK(f.info.vertices == 10);
    CHECK(f.info.triangles == 8);
    CHECK(f.info.joints == 2);
    CHECK(f.info.influences == 4);
    REQUIRE(f.info.animations.size() == 1);
    CHECK(f.info.animations[0].channels == 1);
    CHECK(f.info.animations[0].duration == doctest::Approx(5.5));
    CHECK(f.model.warnings.empty());
}

TEST_CASE("gltf: SimpleSkin's vertices where the skinning formula puts them") {
    // Joint 0 is node 1 at (0,1,0), joint 1 its child node 2, rotated about z by the clip; both inverse bind
    // matrices translate by (-0.5, -1, 0). At t = 1 s (key 2) the rotation is 90 deg: jointMatrix_1 =
    // T(0,1,0) R90 T(-0.5,-1,0), jointMatrix_0 = T(-0.5,0,0). By hand:
    //   v0 (0,0,0), weights (1, 0)       -> (-0.5, 0, 0)
    //   v4 (0,1,0), weights (0.5, 0.5)   -> LBS 0.5 (-0.5,1,0) + 0.5 (0,0.5,0) = (-0.25, 0.75, 0)
    //   v8 (0,2,0), weights (0, 1)       -> R90 (-0.5, 1, 0) + (0,1,0) = (-1, 0.5, 0)
    // Tolerance 1e-5: the file's keys are rounded (0.707) and normalised on sampling, leaving float rounding.
    auto s = io::load_skinned_surface<LinearBlend>(test::test_data("gltf/SimpleSkin.gltf"), Welding::none);
    s.set_time(1.0);
    const auto p = s.positions();
    CHECK(glm::length(p[0] - Vec3(-0.5f, 0, 0)) < 1e-5f);
    CHECK(glm::length(p[4] - Vec3(-0.25f, 0.75f, 0)) < 1e-5f);
    CHECK(glm::length(p[8] - Vec3(-1, 0.5f, 0)) < 1e-5f);
    // DQS agrees where one joint has all the weight, and keeps v4 at distance 0.5 from joint 1's pivot:
    // the blend of identity and 90 deg is a 45 deg rotation about (0, 1, 0) after T(-0.5, 0, 0)... so
    // p = (0,1) + R45 (-0.5, 0) = (-0.35355, 0.64645).
    auto d = io::load_skinned_surface<DualQuaternion>(test::test_data("gltf/SimpleSkin.gltf"), Welding::none);
    d.set_time(1.0);
    CHECK(glm::length(d.positions()[0] - Vec3(-0.5f, 0, 0)) < 1e-5f);
    CHECK(glm::length(d.positions()[8] - Vec3(-1, 0.5f, 0)) < 1e-5f);
    CHECK(glm::length(d.positions()[4] - Vec3(-0.35355339f, 0.64644661f, 0)) < 1e-5f);
    // At t = 0.25 s, halfway between keys 0 and 1: key 1 is (0, 0, 0.383, 0.924), a rotation by
    // theta = 2 atan2(0.383, 0.924) (45.03 deg, the file's rounding), and slerp halfway gives theta / 2, so
    // v8 = (0,1,0) + R(theta/2) (-0.5, 1, 0).
    s.set_time(0.25);
    const double h = std::atan2(0.383, 0.924);
    const Vec3 v8(float(-0.5 * std::cos(h) - std::sin(h)), float(1.0 - 0.5 * std::sin(h) + std::cos(h)), 0.0f);
    CHECK(glm::length(s.positions()[8] - v8) < 1e-5f);
}

TEST_CASE("gltf: the bind pose reproduces the bind-pose mesh exactly, identity joints nearly") {
    auto s = io::load_skinned_surface(test::test_data("gltf/SimpleSkin.gltf"), Welding::none);
    const auto f = io::load_gltf(test::test_data("gltf/SimpleSkin.gltf"));
    s.set_time(2.0);
    s.set_bind_pose();
    for (std::size_t v = 0; v < 10; ++v) CHECK(s.positions()[v] == f.model.mesh.positions[v]);
    // Identity joint matrices: every vertex back at its bind position, to float rounding of sum w_k * 1.
    std::vector<glm::mat4> identity(2, glm::mat4(1.0f));
    const auto version = s.geometry_version();
    s.set_joint_matrices(identity);
    CHECK(s.geometry_version() > version);  // caches (curvature...) are invalidated
    for (std::size_t v = 0; v < 10; ++v) CHECK(glm::length(s.positions()[v] - f.model.mesh.positions[v]) < 1e-6f);
}

TEST_CASE("gltf: welding keeps the glTF vertex map and connects a non-indexed mesh") {
    if (!test::has_shared_data()) return;
    const auto path = test::shared_data("skinned/fox/Fox.glb");
    auto raw = io::load_skinned_surface(path, Welding::none);
    auto welded = io::load_skinned_surface(path, Welding::exact);
    CHECK(raw.num_vertices() == 1728);
    CHECK(raw.num_faces() == 576);
    CHECK(welded.num_vertices() < 1728);
    REQUIRE(welded.vertex_of_file().size() == 1728);
    // Each file vertex sits where its welded vertex is, in the bind pose and at any time.
    welded.set_time(0.7);
    raw.set_time(0.7);
    for (std::size_t v = 0; v < 1728; ++v) {
        CHECK(welded.positions()[welded.vertex_of_file()[v]] == raw.positions()[v]);
        if (welded.positions()[welded.vertex_of_file()[v]] != raw.positions()[v]) break;
    }
    const MeshReport rw = analyze(welded), rr = analyze(raw);
    CHECK(rr.components == 576);  // non-indexed: every triangle alone
    CHECK(rw.components < 10);
    CHECK(welded.has_uvs());
}

TEST_CASE("gltf: Fox and CesiumMan have the README's counts and play all clips without NaN") {
    if (!test::has_shared_data()) return;
    {
        const auto f = io::load_gltf(test::shared_data("skinned/fox/Fox.glb"));
        CHECK(f.info.format == "glb");
        CHECK(f.info.vertices == 1728);
        CHECK(f.info.triangles == 576);
        CHECK(f.info.joints == 24);
        CHECK(f.info.influences == 4);
        REQUIRE(f.info.animations.size() == 3);
        CHECK(f.info.animations[0].name == "Survey");
        CHECK(f.info.animations[1].name == "Walk");
        CHECK(f.info.animations[2].name == "Run");
        CHECK(f.info.images == 1);
    }
    {
        const auto f = io::load_gltf(test::shared_data("skinned/cesiumman/CesiumMan.glb"));
        CHECK(f.info.vertices == 3273);
        CHECK(f.info.triangles == 4672);
        CHECK(f.info.joints == 19);
        CHECK(f.info.animations.size() == 1);
        CHECK(f.info.has_normals);
    }
    for (const char* name : {"skinned/fox/Fox.glb", "skinned/cesiumman/CesiumMan.glb"}) {
        CAPTURE(name);
        auto l = io::load_skinned_surface<LinearBlend>(test::shared_data(name));
        auto d = io::load_skinned_surface<DualQuaternion>(test::shared_data(name));
        for (std::size_t c = 0; c < l.clips().size(); ++c) {
            l.select_clip(c), d.select_clip(c);
            for (double t = 0.0; t <= l.clips()[c].duration() + 0.01; t += 0.1) {
                l.set_time(t), d.set_time(t);
                REQUIRE(all_finite(l.positions()));
                REQUIRE(all_finite(l.normals()));
                REQUIRE(all_finite(d.positions()));
                REQUIRE(all_finite(d.normals()));
            }
        }
        if (!l.clips()[0].name.empty()) CHECK(l.select_clip(l.clips()[0].name));
        CHECK(!l.select_clip("no such clip"));
    }
}
