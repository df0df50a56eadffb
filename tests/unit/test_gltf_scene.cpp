// glTF scenes: every mesh node of the default scene, strips and fans, rigid nodes moved by their TRS
// channels, several skins (RobotExpressive, ../shared/data/multi), two skinned models in one scene (Fox and
// CesiumMan merged here into one GLB).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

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
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});            // 0: strip, 48 bytes
    append<float>(b, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0});  // 48: fan, 60 bytes
    append<std::uint16_t>(b, {0, 1, 2, 3, 4, 0});                      // 108: fan indices (10 + 2 padding)
    append<float>(b, {0, 1});                                          // 120: key times
    append<float>(b, {0, 0, 0, 2, 0, 0});                              // 128: node 0 translations
    append<float>(b, {0, 0, 0});                                       // 152: the point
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
 "buffers": [{"byteLength": )" +
           std::to_string(b.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + test::base64(b) + R"("}],
 "animations": [{"name": "slide", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                 "samplers": [{"input": 3, "output": 4, "interpolation": "LINEAR"}]}]})";
}

/// No image is decoded: the merged scene below leaves textures out (the test is about poses).
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

tinygltf::Model read_glb_untextured(const std::filesystem::path& path) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    tinygltf::Model m;
    std::string err, warn;
    REQUIRE_MESSAGE(loader.LoadBinaryFromFile(&m, &err, &warn, path.string()), err);
    REQUIRE(m.buffers.size() == 1);
    for (auto& mat : m.materials) {
        mat.pbrMetallicRoughness.baseColorTexture.index = -1;
        mat.pbrMetallicRoughness.metallicRoughnessTexture.index = -1;
        mat.normalTexture.index = mat.occlusionTexture.index = mat.emissiveTexture.index = -1;
    }
    m.textures.clear(), m.images.clear(), m.samplers.clear();
    return m;
}

/// One scene of both models: b's objects after a's (every index b holds shifted by a's counts), b's buffer after
/// a's in one buffer (so the GLB has one BIN chunk), b's scene roots after a's, and b's first clip's channels
/// added to a's clip `clip`, so that one clip poses both models at once.
tinygltf::Model merge_models(tinygltf::Model a, tinygltf::Model b, std::size_t clip) {
    const auto size = [](const auto& v) { return static_cast<int>(v.size()); };
    const int nodes = size(a.nodes), meshes = size(a.meshes), skins = size(a.skins), accessors = size(a.accessors);
    const int views = size(a.bufferViews), materials = size(a.materials);
    for (auto& n : b.nodes) {
        if (n.mesh >= 0) n.mesh += meshes;
        if (n.skin >= 0) n.skin += skins;
        for (int& c : n.children) c += nodes;
    }
    for (auto& mesh : b.meshes)
        for (auto& p : mesh.primitives) {
            for (auto& attribute : p.attributes) attribute.second += accessors;
            if (p.indices >= 0) p.indices += accessors;
            if (p.material >= 0) p.material += materials;
            for (auto& target : p.targets)
                for (auto& attribute : target) attribute.second += accessors;
        }
    for (auto& x : b.accessors) {
        REQUIRE(!x.sparse.isSparse);  // neither file has sparse accessors
        if (x.bufferView >= 0) x.bufferView += views;
    }
    auto& bin = a.buffers[0].data;
    bin.resize((bin.size() + 3) / 4 * 4);  // accessors stay aligned to their component size
    const std::size_t base = bin.size();
    bin.insert(bin.end(), b.buffers[0].data.begin(), b.buffers[0].data.end());
    for (auto& v : b.bufferViews) v.buffer = 0, v.byteOffset += base;
    for (auto& skin : b.skins) {
        for (int& j : skin.joints) j += nodes;
        if (skin.inverseBindMatrices >= 0) skin.inverseBindMatrices += accessors;
        if (skin.skeleton >= 0) skin.skeleton += nodes;
    }
    for (auto& animation : b.animations) {
        for (auto& c : animation.channels) c.target_node += nodes;
        for (auto& s : animation.samplers) s.input += accessors, s.output += accessors;
    }
    REQUIRE(clip < a.animations.size());
    REQUIRE(!b.animations.empty());
    auto& both = a.animations[clip];
    const int samplers = size(both.samplers);
    for (auto c : b.animations[0].channels) c.sampler += samplers, both.channels.push_back(c);
    both.samplers.insert(both.samplers.end(), b.animations[0].samplers.begin(), b.animations[0].samplers.end());
    const auto scene = [](const tinygltf::Model& m) { return static_cast<std::size_t>(std::max(m.defaultScene, 0)); };
    for (const int r : b.scenes[scene(b)].nodes) a.scenes[scene(a)].nodes.push_back(r + nodes);
    const auto join = [](auto& into, auto& from) { into.insert(into.end(), from.begin(), from.end()); };
    join(a.nodes, b.nodes), join(a.meshes, b.meshes), join(a.skins, b.skins), join(a.accessors, b.accessors);
    join(a.bufferViews, b.bufferViews), join(a.materials, b.materials);
    return a;
}

/// The posed positions of `path`'s clip `clip` at time t (clamped: the merged clip's range is the union of both).
std::vector<Vec3> posed(SkinnedModel model, std::size_t clip, double t) {
    SkinnedSurface<LinearBlend> s(std::move(model), Welding::none);
    s.select_clip(clip);
    s.set_playback(Playback::clamp);
    s.set_time(t);
    return {s.positions().begin(), s.positions().end()};
}

float bounding_radius(const SkinnedModel& model) {
    const SkinnedSurface<LinearBlend> s(model, Welding::none);
    return s.bounding_sphere().radius;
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
    CHECK(f.info.morph_targets == 9);  // applied: test_gltf_morph.cpp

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
        MESSAGE(s.clips()[c].name << ": moved " << moved / rest.radius << " r, farthest " << farthest / rest.radius
                                  << " r");
    }
}

TEST_CASE("gltf scene: Fox and CesiumMan in one scene pose both at once, each as it poses alone") {
    if (!test::has_shared_data()) return;
    const auto fox_path = test::shared_data("skinned/fox/Fox.glb");
    const auto man_path = test::shared_data("skinned/cesiumman/CesiumMan.glb");
    constexpr std::size_t walk = 1;  // Fox's clips: Survey, Walk, Run; CesiumMan's one clip joins Walk
    test::TempDir dir;
    const auto scene_path = dir.path() / "fox_and_cesiumman.glb";
    {
        const tinygltf::Model merged = merge_models(read_glb_untextured(fox_path), read_glb_untextured(man_path), walk);
        tinygltf::TinyGLTF writer;
        REQUIRE(writer.WriteGltfSceneToFile(&merged, scene_path.string(), false, true, false, true));
    }
    const io::GltfFile scene = io::load_gltf(scene_path);
    CHECK(scene.info.mesh_nodes == 2);
    CHECK(scene.info.skins_used == 2);
    const io::GltfFile fox = io::load_gltf(fox_path), man = io::load_gltf(man_path);
    CHECK(scene.info.joints == fox.info.joints + man.info.joints);
    REQUIRE(scene.model.clips.size() == fox.model.clips.size());
    CHECK(scene.model.clips[walk].name == "Walk");
    const std::size_t nf = fox.model.mesh.positions.size(), nm = man.model.mesh.positions.size();
    REQUIRE(scene.model.mesh.positions.size() == nf + nm);  // the Fox's primitives first (scene order), then his

    // Each vertex goes through the same joint matrices and the same skinning loop as in its own file, so the
    // positions are expected to agree to rounding; 1e-5 of each model's own radius leaves room for the vector
    // loop's fused multiply-adds landing on other vertices than alone (the Fox is some 100 units, he 1.5).
    const float fox_tol = 1e-5f * bounding_radius(fox.model), man_tol = 1e-5f * bounding_radius(man.model);
    const float walk_end = fox.model.clips[walk].end(), man_end = man.model.clips[0].end();
    const std::vector<Vec3> man_start = posed(man.model, 0, 0.0);
    for (const double t : {0.0, 0.3, 0.55}) {
        CAPTURE(t);
        REQUIRE(t < std::min(walk_end, man_end));
        const std::vector<Vec3> both = posed(scene.model, walk, t);
        const std::vector<Vec3> fox_alone = posed(fox.model, walk, t), man_alone = posed(man.model, 0, t);
        float fox_err = 0.0f, man_err = 0.0f, man_moved = 0.0f;
        for (std::size_t v = 0; v < nf; ++v) fox_err = std::max(fox_err, glm::distance(both[v], fox_alone[v]));
        for (std::size_t v = 0; v < nm; ++v) {
            man_err = std::max(man_err, glm::distance(both[nf + v], man_alone[v]));
            man_moved = std::max(man_moved, glm::distance(man_alone[v], man_start[v]));
        }
        CHECK(fox_err <= fox_tol);
        CHECK(man_err <= man_tol);
        if (t > 0.0) CHECK(man_moved > 100.0f * man_tol);  // he walks: the comparison is not of rest poses
    }
}
