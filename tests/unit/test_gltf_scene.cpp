// glTF scenes: every mesh node of the default scene, strips and fans, rigid nodes moved by their TRS
// channels, several skins (RobotExpressive, ../shared/data/multi).

#include <cmath>
#include <cstring>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/surface/skinned_surface.hpp"

using namespace zahir;

namespace {

template <class T>
void append(std::string& buffer, std::initializer_list<T> values) {
    for (T v : values) buffer.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Node 0 (mesh 0: a triangle strip of 4 vertices and a points primitive) has node 1 (mesh 1: an indexed fan
// of 5 vertices, translated by (0, 0, 5)) as its child; the one clip moves node 0 from (0, 0, 0) to (2, 0, 0)
// over a second. No skin: both meshes move rigidly with their nodes.
std::string rigid_scene_gltf() {
    std::string b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});               // 0: strip, 48 bytes
    append<float>(b, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0});     // 48: fan, 60 bytes
    append<std::uint16_t>(b, {0, 1, 2, 3, 4, 0});                         // 108: fan indices (10 + 2 padding)
    append<float>(b, {0, 1});                                             // 120: key times
    append<float>(b, {0, 0, 0, 2, 0, 0});                                 // 128: node 0 translations
    append<float>(b, {0, 0, 0});                                          // 152: the point
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0, "children": [1]}, {"mesh": 1, "translation": [0, 0, 5]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 5}, {"attributes": {"POSITION": 5}, "mode": 0}]},
            {"primitives": [{"attributes": {"POSITION": 1}, "indices": 2, "mode": 6}]}],
 "accessors": [
  {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
  {"bufferView": 1, "componentType": 5126, "count": 5, "type": "VEC3", "min": [-1, 0, 0], "max": [1, 1, 0]},
  {"bufferView": 2, "componentType": 5123, "count": 5, "type": "SCALAR"},
  {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
  {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3"},
  {"bufferView": 5, "componentType": 5126, "count": 1, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 60},
  {"buffer": 0, "byteOffset": 108, "byteLength": 10}, {"buffer": 0, "byteOffset": 120, "byteLength": 8},
  {"buffer": 0, "byteOffset": 128, "byteLength": 24}, {"buffer": 0, "byteOffset": 152, "byteLength": 12}],
 "buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
           test::base64(b) + R"("}],
 "animations": [{"name": "slide", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                 "samplers": [{"input": 3, "output": 4, "interpolation": "LINEAR"}]}]})";
}

}  // namespace

TEST_CASE("gltf scene: strips, fans and rigid nodes, each moved by its node's animated transform") {
    test::TempDir dir;
    const auto f = io::load_gltf(dir.write("scene.gltf", rigid_scene_gltf()));
    CHECK(f.info.mesh_nodes == 2);
    CHECK(f.info.primitives == 2);
    CHECK_FALSE(f.info.skinned);
    // Strip triangle i is (i, i+1, i+2), the odd ones swapped; fan triangle i is (i+1, i+2, 0) (glTF 3.7.2.1).
    const std::vector<Triangle> expected = {{0, 1, 2}, {2, 1, 3}, {5, 6, 4}, {6, 7, 4}, {7, 8, 4}};
    CHECK(f.model.mesh.triangles == expected);
    REQUIRE(!f.model.warnings.empty());
    CHECK(f.model.warnings[0] == "1 primitives skipped: points (not triangles)");
    const std::vector<Vec3> bind = f.model.mesh.positions;
    SkinnedSurface<LinearBlend> s(f.model, Welding::none);
    s.select_clip(0);
    for (const float t : {0.0f, 0.25f, 0.5f, 0.75f}) {  // t = 1 loops back to 0
        CAPTURE(t);
        s.set_time(t);
        // Node 0 at (2t, 0, 0); node 1 at node 0's position plus (0, 0, 5). Tolerance: a sum of floats of
        // size 5 at most.
        const Vec3 slide(2.0f * t, 0.0f, 0.0f);
        for (std::size_t v = 0; v < bind.size(); ++v) {
            const Vec3 want = bind[v] + slide + (v >= 4 ? Vec3(0, 0, 5) : Vec3(0.0f));
            CHECK(glm::distance(s.positions()[v], want) < 1e-5f);
        }
    }
}

TEST_CASE("gltf scene: RobotExpressive loads its 19 meshes and 4 skins and plays every clip") {
    if (!test::has_shared_data()) return;
    const auto f = io::load_gltf(test::shared_data("multi/robotexpressive/RobotExpressive.glb"));
    // ../shared/data/README.md: 19 mesh nodes, 3237 triangles in the default scene, 43 joints (per skin), 14 clips.
    CHECK(f.info.mesh_nodes == 19);
    CHECK(f.info.primitives == 19);
    CHECK(f.info.triangles == 3237);
    CHECK(f.info.skins_used == 4);
    CHECK(f.info.joints == 4 * 43 + 15);  // four skins, and one joint for each of the 15 rigid mesh nodes
    CHECK(f.model.clips.size() == 14);
    CHECK(f.info.morph_targets == 9);
    bool warned = false;
    for (const auto& w : f.model.warnings) warned |= w.find("morph targets of 3 meshes not applied") != std::string::npos;
    CHECK(warned);

    SkinnedSurface<LinearBlend> s(f.model, Welding::exact);
    s.set_time(0.0);
    const auto rest = s.bounding_sphere();
    for (std::size_t c = 0; c < s.clips().size(); ++c) {
        CAPTURE(s.clips()[c].name);
        s.select_clip(c);
        const double duration = s.clips()[c].duration();
        float moved = 0.0f, farthest = 0.0f;
        s.set_time(0.0);
        const std::vector<Vec3> first(s.positions().begin(), s.positions().end());
        for (int k = 0; k <= 16; ++k) {
            s.set_time(duration * k / 16.0);
            const auto p = s.positions();
            bool finite = true;
            for (std::size_t v = 0; v < p.size(); ++v) {
                finite &= std::isfinite(p[v].x) && std::isfinite(p[v].y) && std::isfinite(p[v].z);
                moved = std::max(moved, glm::distance(p[v], first[v]));
                farthest = std::max(farthest, glm::distance(p[v], rest.center));
            }
            CHECK(finite);
        }
        // Every clip moves something, and nothing leaves a sphere of 4 rest radii about the rest centre: the
        // clips play about in place (the farthest is Death's fall backwards, 2.9 r; every other clip stays
        // within 1.6 r), where a wrong transform (a joint matrix applied twice, a node's transform missed)
        // would throw the parts apart.
        CHECK(moved > 0.01f * rest.radius);
        CHECK(farthest < 4.0f * rest.radius);
        MESSAGE(s.clips()[c].name << ": moved " << moved / rest.radius << " r, farthest " << farthest / rest.radius << " r");
    }
}
