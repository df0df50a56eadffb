// Truncated, malformed and hostile files: every one gives a LoadError that names the file and the problem;
// none crashes, hangs, leaks or allocates what the file cannot justify (run under the asan preset).

#include <random>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// Loads `content` as `name` and returns the error message; fails the test when the load succeeds or
/// throws anything but a LoadError naming the file.
std::string load_error(const TempDir& dir, const std::string& name, std::string_view content) {
    const auto path = dir.write(name, content);
    try {
        io::load_surface(path);
    } catch (const LoadError& e) {
        CHECK_MESSAGE(std::string(e.what()).find(name) != std::string::npos, e.what());
        return e.what();
    }
    FAIL("loading " << name << " succeeded but should have failed");
    return {};
}

#define CHECK_LOAD_ERROR(name, content, expected)                              \
    do {                                                                       \
        const std::string message_ = load_error(dir, name, content);           \
        CHECK_MESSAGE(message_.find(expected) != std::string::npos, message_); \
    } while (0)

/// Either loads or throws LoadError: the contract for arbitrary bytes.
void load_surface_or_error(const std::filesystem::path& path) {
    try {
        const auto loaded = io::load_surface(path);
        CHECK(loaded.surface.num_faces() > 0);  // a success is never an empty mesh
    } catch (const LoadError&) {
    }
}

constexpr std::string_view good_off = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
constexpr std::string_view good_ply =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 "
    "3\n";
constexpr std::string_view good_obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1 3 4\n";
constexpr std::string_view good_stl =
    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
    "vertex 1 1 0\nendloop\nendfacet\nendsolid s\n";

std::string binary_ply_header(std::size_t vertices, std::size_t faces) {
    return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
           "\nproperty list uchar int vertex_indices\nend_header\n";
}

}  // namespace

TEST_CASE("Missing, empty, directory and unknown files") {
    TempDir dir;
    CHECK_THROWS_WITH_AS(io::load_surface(dir.path() / "nope.obj"), doctest::Contains("no such file"), LoadError);
    CHECK_THROWS_WITH_AS(io::load_surface(dir.path()), doctest::Contains("is a directory"), LoadError);
    CHECK_LOAD_ERROR("empty.off", "", "empty file");
    CHECK_LOAD_ERROR("mesh.xyz", "hello world\n", "unknown mesh format");
    // A device would never end: only regular files are read.
    CHECK_THROWS_WITH_AS(io::load_surface("/dev/zero"), doctest::Contains("not a regular file"), LoadError);
}

TEST_CASE("OFF: malformed headers, counts and indices") {
    TempDir dir;
    CHECK_LOAD_ERROR("a.off", "PFF\n1 1 0\n", "not an OFF file");
    CHECK_LOAD_ERROR("b.off", "OFF\n", "no vertex and face counts");
    CHECK_LOAD_ERROR("c.off", "OFF\n-3 1 0\n", "negative");
    CHECK_LOAD_ERROR("d.off", "OFF\n4000000000 4000000000 0\n0 0 0\n", "counts larger than the file");
    CHECK_LOAD_ERROR("e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range");
    CHECK_LOAD_ERROR("f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "out of range");
    CHECK_LOAD_ERROR("g.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", ":4: y coordinate");
    CHECK_LOAD_ERROR("h.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "not finite");
    // Long coordinates, so that the byte budget passes and the record count finds the truncation.
    CHECK_LOAD_ERROR("i.off", "OFF\n3 1 0\n0.00000 0.00000 0.0\n1.00000 0.00000 0.0\n0.00000 1.00000 0.0\n",
                     "truncated: expected 1 faces, found 0");
    CHECK_LOAD_ERROR("i2.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", "larger than the file");
    CHECK_LOAD_ERROR("j.off", "OFF\n3 1 0\n0.00000 0 0\n1.00000 0 0\n0.00000 1 0\n3 0 1\n", "lists 2");
    CHECK_LOAD_ERROR("k.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999999 0 1 2\n", "line is shorter");
    CHECK_LOAD_ERROR("l.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces");
    CHECK_LOAD_ERROR("m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 0\n", "no faces left");
    CHECK_LOAD_ERROR("n.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 zero\n3 0 1 2\n", "not a number");
    CHECK_LOAD_ERROR("o.off", "OFF BINARY\n", "binary OFF");
}

TEST_CASE("PLY: malformed headers, lying counts, truncation, bad lists") {
    TempDir dir;
    CHECK_LOAD_ERROR("a.ply", "plx\n", "not a PLY file");
    CHECK_LOAD_ERROR("b.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header");
    CHECK_LOAD_ERROR("c.ply", "ply\nformat weird 1.0\nend_header\n", "unknown PLY format");
    CHECK_LOAD_ERROR("d.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n",
                     "unknown property type");
    CHECK_LOAD_ERROR("e.ply", binary_ply_header(1000000000, 1), "larger than the file");
    std::string body = binary_ply_header(3, 1);
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    body.append(reinterpret_cast<const char*>(v), sizeof v);
    std::string lying = body;
    lying.push_back(static_cast<char>(200));  // 200 indices follow, says the list; 12 bytes do
    const std::int32_t idx[3] = {0, 1, 2};
    lying.append(reinterpret_cast<const char*>(idx), sizeof idx);
    CHECK_LOAD_ERROR("f.ply", lying, "out of range");
    std::string bad_index = body;
    bad_index.push_back(3);
    const std::int32_t big[3] = {0, 1, 7};
    bad_index.append(reinterpret_cast<const char*>(big), sizeof big);
    CHECK_LOAD_ERROR("g.ply", bad_index, "vertex index 7 out of range");
    std::string nan_ply = binary_ply_header(3, 1);
    const float nv[9] = {0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0};
    nan_ply.append(reinterpret_cast<const char*>(nv), sizeof nv);
    nan_ply.push_back(3);
    nan_ply.append(reinterpret_cast<const char*>(idx), sizeof idx);
    CHECK_LOAD_ERROR("h.ply", nan_ply, "not finite");
    CHECK_LOAD_ERROR("i.ply", std::string(good_ply.substr(0, good_ply.size() - 8)), "truncated");
    CHECK_LOAD_ERROR("j.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n",
                     "no faces");
    CHECK_LOAD_ERROR("k.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                     "3 0 1 -2\n",
                     "out of range");
}

TEST_CASE("STL: binary counts that disagree with the size, ASCII structure errors") {
    TempDir dir;
    std::string bin(84, '\0');
    const std::uint32_t n = 1000000;
    std::memcpy(bin.data() + 80, &n, 4);
    CHECK_LOAD_ERROR("a.stl", bin, "header says 1000000 triangles");
    CHECK_LOAD_ERROR("b.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "ends inside a facet");
    CHECK_LOAD_ERROR("c.stl", "solid x\nvertex 0 0 0\n", "outside a facet");
    CHECK_LOAD_ERROR("d.stl", "solid x\nendsolid x\n", "no faces");
    CHECK_LOAD_ERROR("e.stl", "sol", "too short");
    CHECK_LOAD_ERROR("f.stl",
                     "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 nan\n"
                     "endloop\nendfacet\n",
                     ":6: z coordinate");
}

TEST_CASE("OBJ: bad indices, bad numbers, no faces") {
    TempDir dir;
    CHECK_LOAD_ERROR("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "a.obj:4: vertex index 4 out of range");
    CHECK_LOAD_ERROR("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "index 0");
    CHECK_LOAD_ERROR("c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "before the first");
    CHECK_LOAD_ERROR("d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "texture index 2 out of range");
    CHECK_LOAD_ERROR("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1e99999 0\nf 1 2 3\n", "out of range");
    CHECK_LOAD_ERROR("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
    CHECK_LOAD_ERROR("g.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "face with 2 vertices");
    CHECK_LOAD_ERROR("h.obj", "v 0 0\n", "missing z coordinate");
    CHECK_LOAD_ERROR("i.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "not an integer");
}

TEST_CASE("Every truncation of a valid file loads or fails cleanly") {
    TempDir dir;
    const std::pair<std::string, std::string_view> files[] = {
        {"t.off", good_off}, {"t.ply", good_ply}, {"t.obj", good_obj}, {"t.stl", good_stl}};
    for (const auto& [name, content] : files) {
        for (std::size_t n = 0; n < content.size(); ++n) load_surface_or_error(dir.write(name, content.substr(0, n)));
    }
    // The binary PLY too, cut at every byte.
    std::string bin = binary_ply_header(3, 1);
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    bin.append(reinterpret_cast<const char*>(v), sizeof v);
    bin.push_back(3);
    const std::int32_t idx[3] = {0, 1, 2};
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    load_surface_or_error(dir.write("whole.ply", bin));
    for (std::size_t n = 0; n < bin.size(); ++n) {
        const auto path = dir.write("cut.ply", std::string_view(bin).substr(0, n));
        CHECK_THROWS_AS(io::load_surface(path), LoadError);
    }
}

TEST_CASE("Random byte corruption loads or fails cleanly (fixed seed, 2000 variants)") {
    TempDir dir;
    std::mt19937 rng(1234);
    const std::pair<std::string, std::string_view> files[] = {
        {"r.off", good_off}, {"r.ply", good_ply}, {"r.obj", good_obj}, {"r.stl", good_stl}};
    for (const auto& [name, content] : files) {
        for (int trial = 0; trial < 500; ++trial) {
            std::string s(content);
            const int flips = 1 + static_cast<int>(rng() % 4);
            for (int k = 0; k < flips; ++k) s[rng() % s.size()] = static_cast<char>(rng() % 256);
            load_surface_or_error(dir.write(name, s));
        }
    }
}
