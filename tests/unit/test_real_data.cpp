// The real meshes: counts checked against ../shared/data/README.md (and the bundled model, always).

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/load.hpp"

using namespace zahir;

namespace {

struct Expected {
    const char* file;
    std::size_t vertices, faces;
    long boundary_edges;  // -1: only "more than zero" is documented
    std::size_t duplicate_vertices;
};

// From ../shared/data/README.md: V / F, boundary edges where it gives them, 0 for the meshes it calls closed.
constexpr Expected shared_meshes[] = {
    {"static/spot/spot_triangulated.obj", 2930, 5856, 0, 0},
    {"static/bob/bob_tri.obj", 5344, 10688, 0, 0},
    {"static/bunny/bun_zipper.ply", 35947, 69451, 223, 0},
    {"static/bunny/bunny_pmp.off", 34835, 69666, 0, 0},
    {"static/bunny/bunny_libigl.off", 3485, 6966, 0, 0},
    {"static/armadillo/armadillo_libigl.obj", 43243, 86482, 0, 0},
    {"static/fandisk/fandisk_pmp.off", 6475, 12946, 0, 0},
    {"static/teapot/teapot.obj", 3644, 6320, 1036, 403},
    {"static/sphere/sphere_pmp.off", 16070, 32136, 0, 0},
    {"static/sphere/hemisphere_pmp.off", 1861, 3600, 120, 0},
    {"static/sphere/sphere_low_pmp.off", 589, 1174, 0, 0},
    {"static/camelhead/camelhead_libigl.off", 11381, 22704, -1, 0},
};

void check_counts(const std::filesystem::path& path, const Expected& e) {
    CAPTURE(path.string());
    const auto loaded = io::load_surface(path);
    const auto& s = loaded.surface;
    const auto r = analyze(s);
    CHECK(s.num_vertices() == e.vertices);
    CHECK(s.num_faces() == e.faces);
    CHECK(s.build_report().dropped_non_manifold == 0);
    if (e.boundary_edges >= 0) CHECK(r.boundary_edges == static_cast<std::size_t>(e.boundary_edges));
    else CHECK(r.boundary_edges > 0);
    CHECK(r.duplicate_vertices == e.duplicate_vertices);
    // Every vertex is inside the bounding sphere; the feature size is a positive length below the sphere's size.
    const auto sphere = s.bounding_sphere();
    for (const Vec3& p : s.positions()) CHECK_LE(glm::distance(p, sphere.center), sphere.radius);
    CHECK(s.feature_size() > 0.0f);
    CHECK(s.feature_size() < sphere.radius);
}

}  // namespace

TEST_CASE("Bundled model: Spot loads with the documented counts, UVs and no warnings") {
    const auto path = test::bundled_data("spot/spot_triangulated.obj");
    check_counts(path, shared_meshes[0]);
    const auto loaded = io::load_surface(path);
    CHECK(loaded.surface.has_uvs());
    CHECK(analyze(loaded.surface).components == 1);
    CHECK(loaded.warnings.empty());
}

TEST_CASE("Real meshes in ../shared/data load with the documented counts") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    for (const auto& e : shared_meshes) check_counts(test::shared_data(e.file), e);
}

TEST_CASE("Bob: two-level MTL with a texture that resolves beside the .mtl") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    const auto loaded = io::load_surface(test::shared_data("static/bob/bob_tri.obj"));
    const auto& m = loaded.surface.materials();
    REQUIRE(m.size() >= 1);
    CHECK(std::filesystem::exists(m[0].diffuse_texture));
    CHECK(std::filesystem::path(m[0].diffuse_texture).filename() == "bob_diffuse.png");
    CHECK(loaded.surface.has_uvs());
}

TEST_CASE("Teapot: welding removes exactly the documented duplicates") {
    if (!test::has_shared_data()) {
        MESSAGE("skipped: ../shared/data is absent");
        return;
    }
    const auto loaded = io::load_surface(test::shared_data("static/teapot/teapot.obj"), {.weld = true});
    CHECK(loaded.welded == 403);
    CHECK(loaded.surface.num_vertices() == 3644 - 403);
    CHECK(analyze(loaded.surface).duplicate_vertices == 0);
}
