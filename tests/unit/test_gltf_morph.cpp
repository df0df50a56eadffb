// glTF morph targets: POSITION and NORMAL deltas blended by default weights and by weights channels (LINEAR, STEP,
// CUBICSPLINE), before a rigid node's transform and before skinning; files written here, checked against answers
// worked by hand; RobotExpressive's all-zero weights leave it bit for bit unmorphed; hostile files are LoadErrors.
//
// Tolerance: 1e-6 on coordinates of at most a few units where the arithmetic is exact in binary (the weights and
// deltas are dyadic, so only the float sums of the morph could round, by an ulp or two); 1e-5 where a rotation's
// matrix from a rounded quaternion (0.70710677) enters, whose entries are off by about 1e-7.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/gpu/skinning.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/surface/skinned_surface.hpp"
#include "zahir/surface/skinned_up_axis.hpp"

using namespace zahir;

namespace {

/// A glTF file under construction: accessors over one data-URI buffer, and the JSON around them.
struct MorphFile {
    std::string bin;
    std::vector<std::string> views, accessors;

    /// An accessor of `type` ("SCALAR", "VEC3", "VEC4") over `values` (float, or unsigned short for 5123).
    template <class T = float>
    int add(std::vector<T> values, const std::string& type, int components, int component_type = 5126) {
        while (bin.size() % 4) bin.push_back('\0');
        const std::size_t offset = bin.size();
        for (T v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof v);
        views.push_back(R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) + R"(, "byteLength": )" +
                        std::to_string(values.size() * sizeof(T)) + "}");
        std::string bounds;
        if (type == "VEC3" && component_type == 5126) {  // POSITION needs min and max
            float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
            for (std::size_t i = 0; i < values.size(); ++i)
                lo[i % 3] = std::min(lo[i % 3], float(values[i])), hi[i % 3] = std::max(hi[i % 3], float(values[i]));
            const auto list = [](const float* x) {
                return "[" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + "]";
            };
            bounds = R"(, "min": )" + list(lo) + R"(, "max": )" + list(hi);
        }
        accessors.push_back(R"({"bufferView": )" + std::to_string(views.size() - 1) + R"(, "componentType": )" +
                            std::to_string(component_type) + R"(, "count": )" +
                            std::to_string(values.size() / static_cast<std::size_t>(components)) + R"(, "type": ")" +
                            type + "\"" + bounds + "}");
        return static_cast<int>(accessors.size() - 1);
    }

    /// A buffer view over `values` alone (for sparse indices and values); returns its index.
    template <class T>
    int view(std::vector<T> values) {
        while (bin.size() % 4) bin.push_back('\0');
        const std::size_t offset = bin.size();
        for (T v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof v);
        views.push_back(R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) + R"(, "byteLength": )" +
                        std::to_string(values.size() * sizeof(T)) + "}");
        return static_cast<int>(views.size() - 1);
    }
    /// A VEC3 float accessor of `count` zeros but for the sparse elements `indices` (unsigned short) and `values`.
    int sparse(std::size_t count, std::vector<std::uint16_t> indices, std::vector<float> values) {
        const int iv = view(indices), vv = view(values);
        accessors.push_back(R"({"componentType": 5126, "count": )" + std::to_string(count) + R"(, "type": "VEC3",
            "sparse": {"count": )" +
                            std::to_string(indices.size()) + R"(, "indices": {"bufferView": )" + std::to_string(iv) +
                            R"(, "componentType": 5123}, "values": {"bufferView": )" + std::to_string(vv) + "}}}");
        return static_cast<int>(accessors.size() - 1);
    }

    /// The whole file: `body` holds scenes, nodes, meshes and the rest, each followed by a comma.
    std::string json(const std::string& body) const {
        const auto join = [](const std::vector<std::string>& v) {
            std::string s;
            for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
            return s;
        };
        return R"({"asset": {"version": "2.0"}, )" + body + R"( "accessors": [)" + join(accessors) +
               R"(], "bufferViews": [)" + join(views) + R"(], "buffers": [{"byteLength": )" +
               std::to_string(bin.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + test::base64(bin) +
               R"("}]})";
    }
};

/// The triangle (0,0,0), (1,0,0), (0,1,0), normals +z, with two targets: 0 moves every vertex by (0,0,1) and tilts
/// its normal by (0,1,0); 1 moves the vertices by (1,0,0), (0,2,0), (0,0,3). Accessors 0 to 4.
struct Triangle2 {
    MorphFile f;
    int position, normal, target0, normal0, target1;
    explicit Triangle2(bool normals = true) {
        position = f.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
        normal = f.add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
        target0 = f.add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
        normal0 = f.add<float>({0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
        target1 = f.add<float>({1, 0, 0, 0, 2, 0, 0, 0, 3}, "VEC3", 3);
        normals_ = normals;
    }
    /// The mesh, with `extra` inside it (e.g. its default weights).
    std::string mesh(const std::string& extra = "") const {
        const std::string n = normals_ ? R"(, "NORMAL": )" + std::to_string(normal) : "";
        const std::string n0 = normals_ ? R"(, "NORMAL": )" + std::to_string(normal0) : "";
        return R"("meshes": [{)" + extra + R"("primitives": [{"attributes": {"POSITION": )" + std::to_string(position) +
               n + R"(}, "targets": [{"POSITION": )" + std::to_string(target0) + n0 + R"(}, {"POSITION": )" +
               std::to_string(target1) + "}]}]}], ";
    }
    bool normals_ = true;
};

/// The triangle's positions for weights (w0, w1), by hand: p + w0 (0,0,1) + w1 d1.
std::vector<Vec3> morphed(float w0, float w1) {
    return {Vec3(w1, 0, w0), Vec3(1, 2 * w1, w0), Vec3(0, 1, w0 + 3 * w1)};
}

void check_near(std::span<const Vec3> got, const std::vector<Vec3>& want, float tolerance) {
    REQUIRE(got.size() == want.size());
    for (std::size_t v = 0; v < want.size(); ++v) {
        CAPTURE(v);
        CAPTURE(got[v].x);
        CAPTURE(got[v].y);
        CAPTURE(got[v].z);
        CHECK(glm::distance(got[v], want[v]) <= tolerance);
    }
}

/// One node (mesh 0, `node` extra such as weights or a transform) whose weights one sampler animates.
std::string animated(Triangle2& t, const std::string& interpolation, std::vector<float> times,
                     std::vector<float> weights, const std::string& node = "") {
    const int in = t.f.add<float>(times, "SCALAR", 1), out = t.f.add<float>(weights, "SCALAR", 1);
    return t.f.json(
        R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{)" + node + R"("mesh": 0}], )" + t.mesh() +
        R"("animations": [{"name": "w", "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],
                       "samplers": [{"input": )" +
        std::to_string(in) + R"(, "output": )" + std::to_string(out) + R"(, "interpolation": ")" + interpolation +
        R"("}]}], )");
}

SkinnedSurface<LinearBlend> unwelded(const std::filesystem::path& p) {
    return SkinnedSurface<LinearBlend>(io::load_gltf(p).model, Welding::none);
}

}  // namespace

TEST_CASE("gltf morph: weights channels, LINEAR, STEP and CUBICSPLINE as glTF 2.0 defines them") {
    SUBCASE("LINEAR weights, applied before a rigid node's transform, normals renormalised") {
        Triangle2 t;
        // Keys (0, 0) at 0 s, (1, 0.5) at 1 s, (0, 1) at 2 s; the node scales by 2 and moves by (10, 0, 0).
        const std::string g = animated(t, "LINEAR", {0, 1, 2}, {0, 0, 1, 0.5f, 0, 1},
                                       R"("scale": [2, 2, 2], "translation": [10, 0, 0], )");
        test::TempDir dir;
        const io::GltfFile file = io::load_gltf(dir.write("linear.gltf", g));
        CHECK(file.info.morph_targets == 2);
        CHECK(file.info.morph_meshes == 1);
        CHECK(file.info.animates_weights);
        REQUIRE(file.info.animations.size() == 1);
        CHECK(file.info.animations[0].weight_channels == 1);
        CHECK(file.info.animations[0].ignored_channels == 0);
        for (const auto& w : file.model.warnings) CHECK_MESSAGE(w.find("morph") == std::string::npos, w);
        SkinnedSurface<LinearBlend> s(file.model, Welding::none);
        const auto placed = [](std::vector<Vec3> p) {  // the node's transform after the morph: 2 p + (10, 0, 0)
            for (Vec3& x : p) x = 2.0f * x + Vec3(10, 0, 0);
            return p;
        };
        s.set_time(0.5);  // halfway to key 1: weights (0.5, 0.25)
        check_near(s.positions(), placed(morphed(0.5f, 0.25f)), 1e-6f);
        REQUIRE(s.num_morph_sets() == 1);
        CHECK(s.morph_weights(0)[0] == 0.5f);
        CHECK(s.morph_weights(0)[1] == 0.25f);
        // Normals: (0, 0, 1) + 0.5 (0, 1, 0), normalised (target 1 moves no normal).
        for (const Vec3& n : s.normals()) CHECK(glm::distance(n, glm::normalize(Vec3(0, 0.5f, 1))) <= 1e-6f);
        s.set_time(1.5);  // (0.5, 0.75)
        check_near(s.positions(), placed(morphed(0.5f, 0.75f)), 1e-6f);
        s.set_playback(Playback::clamp);  // looping would take 2 s back to 0 s
        s.set_time(2.0);                  // the last key itself: (0, 1)
        check_near(s.positions(), placed(morphed(0.0f, 1.0f)), 1e-6f);
    }

    SUBCASE("STEP weights hold each key, zero weights give the unmorphed mesh bit for bit") {
        Triangle2 t;
        test::TempDir dir;
        auto s = unwelded(dir.write("step.gltf", animated(t, "STEP", {0, 1, 2}, {0, 0, 1, 0.5f, 0, 1})));
        s.set_time(0.0);
        const std::vector<Vec3> rest_p(s.positions().begin(), s.positions().end());
        const std::vector<Vec3> rest_n(s.normals().begin(), s.normals().end());
        check_near(rest_p, morphed(0, 0), 0.0f);
        s.set_time(1.5);  // key 1 holds until 2 s
        check_near(s.positions(), morphed(1.0f, 0.5f), 1e-6f);
        s.set_time(0.999);  // key 0 (0, 0): exactly the rest mesh again, normals too
        for (std::size_t v = 0; v < 3; ++v) {
            CHECK(s.positions()[v] == rest_p[v]);
            CHECK(s.normals()[v] == rest_n[v]);
        }
    }

    SUBCASE("CUBICSPLINE weights from in-tangents, values and out-tangents") {
        // Two keys at 0 s and 2 s, each (in-tangents, values, out-tangents), one per target. At 1 s (u = 1/2, t_d = 2)
        // the Hermite weights are h00 = h01 = 1/2, t_d h10 = 1/4, t_d h11 = -1/4: w = 1/2 v0 + 1/4 b0 + 1/2 v1 - 1/4 a1
        // = (0 + 1/4 + 1/2 - 0, 0 + 0 + 1/2 - 1/4) = (3/4, 1/4). The 9s are tangents outside the keys: never read.
        Triangle2 t;
        test::TempDir dir;
        auto s =
            unwelded(dir.write("cubic.gltf", animated(t, "CUBICSPLINE", {0, 2}, {9, 9, 0, 0, 1, 0, 0, 1, 1, 1, 9, 9})));
        s.set_time(1.0);
        check_near(s.positions(), morphed(0.75f, 0.25f), 1e-6f);
        s.set_playback(Playback::clamp);
        s.set_time(2.0);  // the value of key 1, not a tangent
        check_near(s.positions(), morphed(1.0f, 1.0f), 1e-6f);
        s.set_time(0.0);
        check_near(s.positions(), morphed(0.0f, 0.0f), 0.0f);
    }
}

TEST_CASE("gltf morph: default and node weights, set_morph_weights, sparse targets") {
    SUBCASE("default weights without animation, the node's over the mesh's, set_morph_weights") {
        test::TempDir dir;
        {
            Triangle2 t;
            auto s = unwelded(dir.write("mesh_weights.gltf",
                                        t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" +
                                                 t.mesh(R"("weights": [0.5, 0.25], )"))));
            s.set_time(0.0);
            check_near(s.positions(), morphed(0.5f, 0.25f), 1e-6f);
            const float w[2] = {0.0f, -1.0f};  // any real weight: negative ones too
            s.set_morph_weights(0, w);
            check_near(s.positions(), morphed(0.0f, -1.0f), 1e-6f);
            const float nan[2] = {0.0f, std::nanf("")};
            CHECK_THROWS_AS(s.set_morph_weights(0, nan), std::invalid_argument);
            CHECK_THROWS_AS(s.set_morph_weights(0, std::span<const float>(w, 1)), std::invalid_argument);
            s.set_time(0.0);  // back to the defaults
            check_near(s.positions(), morphed(0.5f, 0.25f), 1e-6f);
        }
        {
            Triangle2 t;
            // Target 1 also gives TEXCOORD_0 deltas, which are not applied: a warning says so.
            std::string mesh = t.mesh(R"("weights": [0.5, 0.25], )");
            const std::string d1 = R"("POSITION": )" + std::to_string(t.target1);
            mesh.replace(mesh.find(d1), d1.size(), d1 + R"(, "TEXCOORD_0": )" + std::to_string(t.target0));
            const io::GltfFile file = io::load_gltf(dir.write(
                "node_weights.gltf",
                t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "weights": [1, 0]}], )" +
                         mesh)));
            REQUIRE(file.model.warnings.size() == 1);
            CHECK(file.model.warnings[0] ==
                  "node 0 mesh 0: 1 morph target TEXCOORD_0 deltas left out (only POSITION and "
                  "NORMAL deltas are applied)");
            SkinnedSurface<LinearBlend> s(file.model, Welding::none);
            s.set_time(0.0);
            check_near(s.positions(), morphed(1.0f, 0.0f), 1e-6f);
        }
    }

    SUBCASE("a sparse target over zeros moves only its listed vertices") {
        Triangle2 t;
        const int sparse = t.f.sparse(3, {2}, {0, 0, 4});  // target 1 moves vertex 2 by (0, 0, 4) only
        std::string mesh = t.mesh(R"("weights": [0, 0.5], )");
        const std::string d1 = R"("POSITION": )" + std::to_string(t.target1);
        mesh.replace(mesh.find(d1), d1.size(), R"("POSITION": )" + std::to_string(sparse));
        test::TempDir dir;
        auto s = unwelded(dir.write(
            "sparse.gltf", t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" + mesh)));
        s.set_time(0.0);
        check_near(s.positions(), {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 2)}, 1e-6f);
        // A sparse index beyond the accessor is a LoadError.
        Triangle2 u;
        const int bad = u.f.sparse(3, {3}, {0, 0, 4});
        mesh = u.mesh();
        mesh.replace(mesh.find(d1), d1.size(), R"("POSITION": )" + std::to_string(bad));
        const auto path = dir.write(
            "sparse_bad.gltf", u.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" + mesh));
        CHECK_THROWS_WITH_AS((void)io::load_gltf(path),
                             doctest::Contains("sparse index 3 at position 0 is out of range"), LoadError);
    }
}

TEST_CASE("gltf morph: recomputed normals, deltas turned Y-up, welding by deltas") {
    SUBCASE("a model turned Y-up turns its deltas too") {
        Triangle2 t;
        test::TempDir dir;
        io::GltfFile file = io::load_gltf(
            dir.write("turned.gltf", t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" +
                                              t.mesh(R"("weights": [0.5, 0.25], )"))));
        to_y_up(UpAxis::z, file.model);
        SkinnedSurface<LinearBlend> s(file.model, Welding::none);
        s.set_time(0.0);
        std::vector<Vec3> want = morphed(0.5f, 0.25f);
        for (Vec3& p : want) p = to_y_up(UpAxis::z, p);  // a signed swap of coordinates: exact
        check_near(s.positions(), want, 1e-6f);
        for (const Vec3& n : s.normals())
            CHECK(glm::distance(n, to_y_up(UpAxis::z, glm::normalize(Vec3(0, 0.5f, 1)))) <= 1e-6f);
    }

    SUBCASE("without file normals, normals are recomputed from the morphed mesh") {
        Triangle2 t(false);
        test::TempDir dir;
        auto s = unwelded(dir.write("no_normals.gltf",
                                    t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" +
                                             t.mesh(R"("weights": [0.5, 0.25], )"))));
        s.set_time(0.0);
        const std::vector<Vec3> p = morphed(0.5f, 0.25f);
        // One triangle: every vertex normal is its face's, (0.375, -0.5625, 0.875) normalised (worked from p by hand).
        const Vec3 face = glm::normalize(Vec3(0.375f, -0.5625f, 0.875f));
        CHECK(glm::distance(glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0])), face) <= 1e-6f);
        for (const Vec3& n : s.normals()) CHECK(glm::distance(n, face) <= 1e-6f);
    }

    SUBCASE("welding keeps vertices with different deltas apart and merges the rest") {
        // Two triangles sharing an edge, unindexed (6 file vertices at 4 positions). Node 0's target moves only the
        // corner (1,1,0) that no other triangle has: the shared corners keep equal (zero) deltas and weld, 4 vertices.
        MorphFile f;
        const int p = f.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
        const int d = f.add<float>({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}, "VEC3", 3);
        // The same quad with the delta on a shared corner in one triangle only: that corner splits (5 vertices).
        const int d2 = f.add<float>({0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC3", 3);
        const std::string g =
            f.json(R"("scene": 0, "scenes": [{"nodes": [0, 1]}], "nodes": [{"mesh": 0}, {"mesh": 1}],
            "meshes": [{"weights": [1], "primitives": [{"attributes": {"POSITION": )" +
                   std::to_string(p) + R"(}, "targets": [{"POSITION": )" + std::to_string(d) + R"(}]}]},
                       {"weights": [1], "primitives": [{"attributes": {"POSITION": )" +
                   std::to_string(p) + R"(}, "targets": [{"POSITION": )" + std::to_string(d2) + R"(}]}]}], )");
        test::TempDir dir;
        const io::GltfFile file = io::load_gltf(dir.write("weld.gltf", g));
        SkinnedSurface<LinearBlend> s(file.model, Welding::exact);
        CHECK(s.num_vertices() == 4 + 5);  // two nodes: rigid joints differ, so they never weld with each other
        s.set_time(0.0);
        CHECK(s.positions()[s.vertex_of_file()[4]] == Vec3(1, 1, 1));
        CHECK(s.positions()[s.vertex_of_file()[6 + 1]] == Vec3(2, 0, 0));
        CHECK(s.positions()[s.vertex_of_file()[6 + 3]] == Vec3(1, 0, 0));
    }
}

TEST_CASE("gltf morph: morph and skin together, the morph before the joint's rotation") {
    // The triangle skinned to one joint (node 1) turned 90 degrees about z at rest, no inverse bind matrices:
    // (x, y, z) -> (-y, x, z) of the morphed position. Morphing after skinning would give vertex 1
    // (0, 1, 0) + 1/4 (0, 2, 0) + (0, 0, 1/2) = (0, 1.5, 0.5) instead of (-0.5, 1, 0.5).
    Triangle2 t;
    const int joints = t.f.add<std::uint16_t>({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC4", 4, 5123);
    const int weights = t.f.add<float>({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    std::string mesh = t.mesh(R"("weights": [0.5, 0.25], )");
    const std::string attrs = R"("NORMAL": )" + std::to_string(t.normal);
    mesh.replace(mesh.find(attrs), attrs.size(),
                 attrs + R"(, "JOINTS_0": )" + std::to_string(joints) + R"(, "WEIGHTS_0": )" + std::to_string(weights));
    const std::string g = t.f.json(R"("scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0, "skin": 0}, {"rotation": [0, 0, 0.70710678, 0.70710678]}], "skins": [{"joints": [1]}], )" +
                                   mesh);
    test::TempDir dir;
    auto s = unwelded(dir.write("skinned.gltf", g));
    s.set_time(0.0);
    std::vector<Vec3> want = morphed(0.5f, 0.25f);
    for (Vec3& p : want) p = Vec3(-p.y, p.x, p.z);
    check_near(s.positions(), want, 1e-5f);
    // The GPU skinner uploads the bind pose once: it refuses a mesh whose bind pose morphs.
    CHECK(s.skinning_arrays().morph_targets == 2);
    gl::NullBackend b;
    CHECK_THROWS_WITH_AS(gpu::GpuLinearBlend<gl::NullBackend>(b, s.skinning_arrays(), s.skeleton().num_joints()),
                         doctest::Contains("2 morph targets, which the GPU skinner does not apply"),
                         std::invalid_argument);
}

TEST_CASE("gltf morph: RobotExpressive's zero weights leave every clip's shapes exactly unmorphed") {
    if (!test::has_shared_data()) return;
    const io::GltfFile f = io::load_gltf(test::shared_data("multi/robotexpressive/RobotExpressive.glb"));
    CHECK(f.info.morph_targets == 9);
    CHECK(f.info.morph_meshes == 3);
    CHECK(f.info.animates_weights);
    for (const auto& w : f.model.warnings) CHECK_MESSAGE(w.find("morph") == std::string::npos, w);
    SkinnedModel plain_model = f.model;
    plain_model.mesh.morphs.clear();
    for (Clip& c : plain_model.clips) c.weight_channels.clear();
    SkinnedSurface<LinearBlend> s(f.model, Welding::exact), plain(plain_model, Welding::exact);
    REQUIRE(s.num_vertices() == plain.num_vertices());  // deltas that are all 0 weld as before
    for (std::size_t c = 0; c < s.clips().size(); ++c) {
        CAPTURE(s.clips()[c].name);
        s.select_clip(c), plain.select_clip(c);
        CHECK(s.clips()[c].weight_channels.size() == 3);
        for (int k = 0; k <= 2; ++k) {
            const double time = double(s.clips()[c].duration()) * k / 2.0;
            s.set_time(time), plain.set_time(time);
            bool same = true;
            for (std::size_t v = 0; v < s.num_vertices(); ++v)
                same &= s.positions()[v] == plain.positions()[v] && s.normals()[v] == plain.normals()[v];
            CHECK(same);
        }
    }
}

TEST_CASE("gltf morph: hostile files are one LoadError naming the file") {
    test::TempDir dir;
    const auto refused = [&](const std::string& name, const std::string& gltf, const std::string& reason) {
        CAPTURE(name);
        const auto path = dir.write(name, gltf);
        try {
            (void)io::load_gltf(path);
            FAIL("loaded");
        } catch (const LoadError& e) {
            const std::string what = e.what();
            CHECK_MESSAGE(what.find(path.string()) != std::string::npos, what);
            CHECK_MESSAGE(what.find(reason) != std::string::npos, what);
            CHECK(what.find('\n') == std::string::npos);
        }
    };
    {  // a target with 2 deltas for 3 vertices
        Triangle2 t;
        const int shortd = t.f.add<float>({0, 0, 1, 0, 0, 1}, "VEC3", 3);
        std::string mesh = t.mesh();
        const std::string d1 = R"("POSITION": )" + std::to_string(t.target1);
        mesh.replace(mesh.find(d1), d1.size(), R"("POSITION": )" + std::to_string(shortd));
        refused("short_target.gltf",
                t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" + mesh),
                "morph target 1 POSITION: 2 elements for 3 vertices");
    }
    {  // a weights channel with 5 values for 3 keys of 2 targets
        Triangle2 t;
        refused("short_weights.gltf", animated(t, "LINEAR", {0, 1, 2}, {0, 0, 1, 0.5f, 0}),
                "5 weights for 3 keys of the 2 morph targets of node 0 (6 expected)");
    }
    {  // a cubic spline with one value per key and target
        Triangle2 t;
        refused("short_cubic.gltf", animated(t, "CUBICSPLINE", {0, 2}, {0, 0, 1, 1}),
                "4 weights for 2 keys of the 2 morph targets of node 0 (12 expected: the cubic spline needs 3");
    }
    {  // default weights of the wrong length
        Triangle2 t;
        refused("mesh_weights.gltf",
                t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" +
                         t.mesh(R"("weights": [0.5], )")),
                "mesh 0: 1 weights for 2 morph targets");
        refused("node_weights.gltf",
                t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "weights": [1, 2, 3]}], )" +
                         t.mesh()),
                "node 0: 3 weights for 2 morph targets");
    }
    {  // deltas that carry a vertex beyond float range
        Triangle2 t;
        refused("huge.gltf",
                t.f.json(R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )" +
                         t.mesh(R"("weights": [3e38, 3e38], )")),
                "beyond float range");
    }
}
