// Malformed glTF and .glb, made by the test: each gives a LoadError naming the file and what is wrong; none
// crashes (run under the asan preset).

#include <sys/stat.h>

#include <cstring>
#include <random>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/gltf.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

template <class T>
void put(std::string& b, std::initializer_list<T> xs) {
    for (T x : xs) b.append(reinterpret_cast<const char*>(&x), sizeof x);
}

/// A one-triangle skinned mesh with two joints and a one-channel clip. `index2` is the third index,
/// `joint1` the second joint slot of vertex 2, `w` the weights of vertex 0.
struct TinySkin {
    std::uint16_t index2 = 2;
    std::uint16_t joint1 = 1;
    float w0 = 1.0f, w1 = 0.0f;

    std::string buffer() const {
        std::string b;
        put<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});                         // 0: positions, 36 bytes
        put<std::uint16_t>(b, {0, 1, index2, 0});                           // 36: indices, 6 bytes + 2 padding
        put<std::uint16_t>(b, {0, 1, 0, 0, 0, 1, 0, 0, 0, joint1, 0, 0});   // 44: joints, 24 bytes
        put<float>(b, {w0, w1, 0, 0, 0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0});  // 68: weights, 48 bytes
        put<float>(b, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});    // 116: IBM 0
        put<float>(b, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});    // 180: IBM 1
        put<float>(b, {0, 1});                                              // 244: times
        put<float>(b, {0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f});        // 252: rotations, ends at 284
        return b;
    }

    /// The JSON, with the buffer as a data URI (`bin` false) or the .glb's BIN chunk.
    std::string json(bool bin = false) const {
        const std::string b = buffer();
        const std::string uri =
            bin ? "" : R"("uri":"data:application/octet-stream;base64,)" + test::base64(b) + R"(",)";
        return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],)"
               R"("nodes":[{"mesh":0,"skin":0,"children":[1]},{"name":"j0","children":[2]},{"name":"j1","translation":[0,1,0]}],)"
               R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"JOINTS_0":2,"WEIGHTS_0":3},"indices":1}]}],)"
               R"("skins":[{"joints":[1,2],"inverseBindMatrices":4}],)"
               R"("animations":[{"name":"turn","channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}],)"
               R"("samplers":[{"input":5,"output":6,"interpolation":"LINEAR"}]}],)"
               R"("buffers":[{)" +
               uri +
               R"("byteLength":284}],)"
               R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":8},)"
               R"({"buffer":0,"byteOffset":44,"byteLength":24},{"buffer":0,"byteOffset":68,"byteLength":48},)"
               R"({"buffer":0,"byteOffset":116,"byteLength":128},{"buffer":0,"byteOffset":244,"byteLength":8},)"
               R"({"buffer":0,"byteOffset":252,"byteLength":32}],)"
               R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
               R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"},)"
               R"({"bufferView":2,"componentType":5123,"count":3,"type":"VEC4"},)"
               R"({"bufferView":3,"componentType":5126,"count":3,"type":"VEC4"},)"
               R"({"bufferView":4,"componentType":5126,"count":2,"type":"MAT4"},)"
               R"({"bufferView":5,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},)"
               R"({"bufferView":6,"componentType":5126,"count":2,"type":"VEC4"}]})";
    }

    std::string glb() const {
        std::string j = json(true), b = buffer();
        while (j.size() % 4) j += ' ';
        while (b.size() % 4) b += '\0';
        std::string out;
        put<std::uint32_t>(out, {0x46546C67u, 2u, std::uint32_t(12 + 8 + j.size() + 8 + b.size())});
        put<std::uint32_t>(out, {std::uint32_t(j.size()), 0x4E4F534Au});
        out += j;
        put<std::uint32_t>(out, {std::uint32_t(b.size()), 0x004E4942u});
        out += b;
        return out;
    }
};

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, "test bug: '" << from << "' not in the JSON");
    return s.replace(at, from.size(), to);
}

std::string gltf_error(const TempDir& dir, const std::string& name, const std::string& content) {
    const auto path = dir.write(name, content);
    try {
        io::load_skinned_surface(path);
    } catch (const LoadError& e) {
        CHECK_MESSAGE(std::string(e.what()).find(name) != std::string::npos, e.what());
        return e.what();
    }
    FAIL("loading " << name << " succeeded but should have failed");
    return {};
}

#define CHECK_GLTF_ERROR(name, content, expected)                              \
    do {                                                                       \
        const std::string message_ = gltf_error(dir, name, content);           \
        CHECK_MESSAGE(message_.find(expected) != std::string::npos, message_); \
    } while (0)

void load_skinned_or_error(const std::filesystem::path& path) {
    try {
        auto s = io::load_skinned_surface(path);
        s.set_time(0.5);
        CHECK(s.num_faces() > 0);
    } catch (const LoadError&) {
    }
}

}  // namespace

TEST_CASE("gltf hostile: the generated file itself is valid, as .gltf and .glb") {
    TempDir dir;
    const TinySkin t;
    for (const auto& path : {dir.write("ok.gltf", t.json()), dir.write("ok.glb", t.glb())}) {
        auto s = io::load_skinned_surface(path, Welding::none);
        CHECK(s.num_vertices() == 3);
        CHECK(s.num_faces() == 1);
        s.set_time(1.0);  // vertex 2 (weights 1/2, 1/2) moves; vertex 0 (all joint 0) does not
        CHECK(s.positions()[0] == Vec3(0, 0, 0));
        CHECK(glm::length(s.positions()[2] - Vec3(0, 1, 0)) > 0.1f);
    }
}

TEST_CASE("gltf hostile: structural errors are clear LoadErrors") {
    TempDir dir;
    const TinySkin t;
    const std::string j = t.json();
    CHECK_GLTF_ERROR("missing_accessor.gltf", replace(j, R"("POSITION":0)", R"("POSITION":42)"),
                     "accessor 42 does not exist");
    CHECK_GLTF_ERROR("missing_ibm.gltf", replace(j, R"("inverseBindMatrices":4)", R"("inverseBindMatrices":9)"),
                     "accessor 9 does not exist");
    CHECK_GLTF_ERROR("joint_not_in_tree.gltf", replace(j, R"("joints":[1,2])", R"("joints":[1,7])"),
                     "node 7, which is not in the node tree");
    CHECK_GLTF_ERROR("channel_node.gltf", replace(j, R"("node":2,"path")", R"("node":30,"path")"),
                     "target node 30 is not in the node tree");
    CHECK_GLTF_ERROR("two_parents.gltf", replace(j, R"("name":"j0","children":[2])", R"("name":"j0","children":[2,1])"),
                     "");
    CHECK_GLTF_ERROR("beyond_view.gltf",
                     replace(j, R"("bufferView":3,"componentType":5126,"count":3)",
                             R"("bufferView":3,"componentType":5126,"count":4)"),
                     "need 64 bytes, its bufferView has 48");
    CHECK_GLTF_ERROR("view_beyond_buffer.gltf",
                     replace(j, R"("byteOffset":252,"byteLength":32)", R"("byteOffset":252,"byteLength":320)"), "");
    CHECK_GLTF_ERROR("wrong_type.gltf", replace(j, R"("count":3,"type":"VEC3")", R"("count":3,"type":"VEC2")"),
                     "expected 3");
    CHECK_GLTF_ERROR("sampler_counts.gltf", replace(j, R"("count":2,"type":"VEC4"})", R"("count":1,"type":"VEC4"})"),
                     "1 values for 2 keys");
    CHECK_GLTF_ERROR("bad_interp.gltf", replace(j, R"("interpolation":"LINEAR")", R"("interpolation":"SMOOTH")"),
                     "SMOOTH");
    CHECK_GLTF_ERROR("bad_json.gltf", j.substr(0, j.size() / 2), "invalid glTF");
    CHECK_GLTF_ERROR("not_json.gltf", "hello", "invalid glTF");
    CHECK_GLTF_ERROR("no_mesh.gltf", R"({"asset":{"version":"2.0"}})", "no mesh");
}

TEST_CASE("gltf hostile: index and joint out of range, unnormalised weights warn") {
    TempDir dir;
    TinySkin t;
    t.index2 = 3;
    CHECK_GLTF_ERROR("index.gltf", t.json(), "index 3 at position 2 is out of range (3 vertices)");
    t = {};
    t.joint1 = 5;
    CHECK_GLTF_ERROR("joint.gltf", t.json(), "names joint 5, the skin has 2");
    t = {};
    t.w0 = 0.5f, t.w1 = 0.2f;
    const auto f = io::load_gltf(dir.write("weights.gltf", t.json()));
    REQUIRE(f.model.warnings.size() == 1);
    CHECK(f.model.warnings[0].find("1 vertices had weights not summing to 1") != std::string::npos);
    CHECK(f.model.mesh.weights[0] == doctest::Approx(0.5 / 0.7));
    CHECK(f.model.mesh.weights[1] == doctest::Approx(0.2 / 0.7));
}

TEST_CASE("gltf hostile: a .glb truncated at every byte offset, and with flipped bytes") {
    TempDir dir;
    const std::string glb = TinySkin{}.glb();
    for (std::size_t n = 0; n < glb.size(); ++n) {
        const auto message = gltf_error(dir, "cut.glb", glb.substr(0, n));
        if (n >= 4) CHECK_MESSAGE(message.find("truncated") != std::string::npos, message);
    }
    // A JSON chunk cut short inside a container whose lengths agree: the parser's error, not a crash.
    std::string j = TinySkin{}.json(true).substr(0, 100);
    std::string cut;
    put<std::uint32_t>(cut, {0x46546C67u, 2u, std::uint32_t(20 + j.size())});
    put<std::uint32_t>(cut, {std::uint32_t(j.size()), 0x4E4F534Au});
    CHECK_GLTF_ERROR("cut_json.glb", cut + j, "invalid glTF");
    std::mt19937 rng(8);
    for (int i = 0; i < 300; ++i) {
        std::string bad = glb;
        for (int k = 0; k < 3; ++k) bad[rng() % bad.size()] = char(rng());
        load_skinned_or_error(dir.write("flip.glb", bad));
    }
}

TEST_CASE("gltf hostile: Fox.glb truncated at many offsets") {
    if (!test::has_shared_data()) return;
    TempDir dir;
    const std::string fox = test::read_bytes(test::shared_data("skinned/fox/Fox.glb"));
    for (std::size_t n = 0; n < fox.size(); n += 997) {
        const auto message = gltf_error(dir, "fox_cut.glb", fox.substr(0, n));
        CHECK(!message.empty());
    }
}

// --- Issue 21, points 1, 2, 3 and 7: nesting, file callbacks, finiteness ------------------------------------

namespace {

/// A .glb holding only a JSON chunk (its buffers are data URIs).
std::string json_only_glb(std::string j) {
    while (j.size() % 4) j += ' ';
    std::string out;
    put<std::uint32_t>(out, {0x46546C67u, 2u, std::uint32_t(20 + j.size())});
    put<std::uint32_t>(out, {std::uint32_t(j.size()), 0x4E4F534Au});
    return out + j;
}

/// `json` (TinySkin's, or an edit of it) with the floats at the given byte offsets of its buffer replaced.
std::string skin_with_floats(std::initializer_list<std::pair<std::size_t, float>> floats,
                             const std::string& json = TinySkin{}.json()) {
    const TinySkin t;
    std::string b = t.buffer();
    for (const auto& [at, value] : floats) std::memcpy(b.data() + at, &value, 4);
    return replace(json, test::base64(t.buffer()), test::base64(b));
}
std::string skin_with_float(std::size_t at, float value) { return skin_with_floats({{at, value}}); }

/// TinySkin's JSON with its buffer at the URI `uri` instead of inline.
std::string skin_with_buffer_uri(const std::string& uri) {
    const TinySkin t;
    return replace(t.json(), "data:application/octet-stream;base64," + test::base64(t.buffer()), uri);
}

}  // namespace

TEST_CASE("gltf hostile: 20,000 nested arrays in extras are refused before tinygltf parses them") {
    TempDir dir;
    const std::string deep = std::string(20000, '[') + std::string(20000, ']');
    const std::string j = replace(TinySkin{}.json(), R"("asset":{"version":"2.0"})",
                                  R"("asset":{"version":"2.0","extras":)" + deep + "}");
    CHECK_GLTF_ERROR("deep.gltf", j, "more than 512 levels deep");
    CHECK_GLTF_ERROR("deep.glb", json_only_glb(j), "more than 512 levels deep");
    // Brackets in a string do not count; shallow extras load.
    const std::string in_string = replace(TinySkin{}.json(), R"("asset":{"version":"2.0"})",
                                          R"("asset":{"version":"2.0","extras":{"s":")" + deep + R"("}})");
    CHECK(io::load_gltf(dir.write("string.gltf", in_string)).info.triangles == 1);
    CHECK(io::load_gltf(dir.write("string.glb", json_only_glb(in_string))).info.triangles == 1);
}

TEST_CASE("gltf hostile: buffer URIs go through the file check (FIFO, directory, loop), external files load") {
    TempDir dir;
    dir.write("ok.bin", TinySkin{}.buffer());
    CHECK(io::load_gltf(dir.write("external.gltf", skin_with_buffer_uri("ok.bin"))).info.triangles == 1);
    REQUIRE(::mkfifo((dir.path() / "fifo.bin").c_str(), 0600) == 0);
    CHECK_GLTF_ERROR("fifo.gltf", skin_with_buffer_uri("fifo.bin"), "fifo.bin : is not a regular file");
    // "." is the folder: tinygltf's own reader asked for 2^63 - 1 bytes (std::bad_alloc).
    const auto dot = gltf_error(dir, "dot.gltf", skin_with_buffer_uri("."));
    CHECK_MESSAGE(dot.find("is a directory") != std::string::npos, dot);
    CHECK_MESSAGE(dot.find('\n') == std::string::npos, dot);
    std::filesystem::create_symlink("loop.bin", dir.path() / "loop.bin");
    CHECK_GLTF_ERROR("loop.gltf", skin_with_buffer_uri("loop.bin"), "symbolic link loop");
    // An image URI naming a FIFO: not read (tinygltf's warning), the mesh loads.
    REQUIRE(::mkfifo((dir.path() / "fifo.png").c_str(), 0600) == 0);
    const std::string with_image =
        replace(TinySkin{}.json(), R"("buffers":)", R"("images":[{"uri":"fifo.png"}],"buffers":)");
    CHECK(io::load_gltf(dir.write("image.gltf", with_image)).info.images == 1);
}

TEST_CASE("gltf hostile: NaN and infinities in accessors and out-of-range node transforms are LoadErrors") {
    TempDir dir;
    const float nan = std::nanf("");
    CHECK_GLTF_ERROR("nan_position.gltf", skin_with_float(4, nan),
                     "POSITION (accessor 0): element 0 component 1 is not finite (NaN)");
    CHECK_GLTF_ERROR("inf_weight.gltf", skin_with_float(68 + 16 + 4, INFINITY),
                     "WEIGHTS_0 (accessor 3): element 1 component 1 is not finite (inf)");
    CHECK_GLTF_ERROR("inf_ibm.gltf", skin_with_float(116 + 64 + 4 * 13, -INFINITY),
                     "inverseBindMatrices (accessor 4): element 1 component 13 is not finite (-inf)");
    CHECK_GLTF_ERROR("inf_time.gltf", skin_with_float(248, INFINITY), "sampler 0 input (accessor 5)");
    CHECK_GLTF_ERROR("nan_key.gltf", skin_with_float(252 + 20, nan),
                     "sampler 0 output (accessor 6): element 1 component 1 is not finite (NaN)");
    const std::string j = TinySkin{}.json();
    CHECK_GLTF_ERROR("huge_translation.gltf", replace(j, R"("translation":[0,1,0])", R"("translation":[0,1e39,0])"),
                     "node 2 translation[1] is beyond float range");
    CHECK_GLTF_ERROR("huge_scale.gltf", replace(j, R"("translation":[0,1,0])", R"("scale":[1,1,-1e300])"),
                     "node 2 scale[2] is beyond float range");
}

TEST_CASE("gltf hostile: finite values that would overflow once posed are refused at load") {
    TempDir dir;
    const std::string j = TinySkin{}.json();
    // A joint scale of 3e38 on vertices 1 unit from the origin is finite; twice it is not.
    CHECK_GLTF_ERROR("huge_joint_scale.gltf", replace(j, R"("translation":[0,1,0])", R"("scale":[3e38,1,1])"),
                     "joint 'j1' can carry a vertex");
    CHECK_GLTF_ERROR("huge_position.gltf", skin_with_float(12, 3.4e38f), "beyond float range");
    CHECK_GLTF_ERROR("huge_ibm.gltf", skin_with_floats({{116, 3e38f}, {116 + 16, 3e38f}}), "inverse bind matrix");
    // A key value of 3.4e38 on a rotation is normalised (in double) and harmless; on a translation channel it
    // carries the vertices beyond float range.
    CHECK(io::load_gltf(dir.write("rotation.gltf", skin_with_float(252 + 16, 3.4e38f))).info.triangles == 1);
    const std::string translation = replace(replace(j, R"("path":"rotation")", R"("path":"translation")"),
                                            R"("count":2,"type":"VEC4"})", R"("count":2,"type":"VEC3"})");
    CHECK(io::load_gltf(dir.write("translation.gltf", translation)).info.triangles == 1);
    CHECK_GLTF_ERROR("huge_key.gltf", skin_with_floats({{252, 3.4e38f}}, translation), "can carry a vertex");
}
