// Up axes (surface/up_axis.hpp, issue 17 point 4): each conversion is the rotation taking its axis to +Y; a mesh
// loaded with LoadOptions::up_axis is the mesh rotated by hand (same lines); an MD2 loads Y-up by default; a
// skinned model turned poses as the original turned; an MD2 frame written and loaded again is the same mesh.

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/io/write_mesh.hpp"
#include "zahir/surface/keyframe_surface.hpp"
#include "zahir/surface/skinned_up_axis.hpp"
#include "zahir/surface/up_axis.hpp"

using namespace zahir;

namespace {

constexpr UpAxis all_up_axes[] = {UpAxis::y, UpAxis::z, UpAxis::neg_z, UpAxis::x, UpAxis::neg_x, UpAxis::neg_y};

/// The file's up direction for each axis name, written out independently of the library's table.
Vec3 up_direction(UpAxis a) {
    switch (a) {
        case UpAxis::y: return {0, 1, 0};
        case UpAxis::z: return {0, 0, 1};
        case UpAxis::neg_z: return {0, 0, -1};
        case UpAxis::x: return {1, 0, 0};
        case UpAxis::neg_x: return {-1, 0, 0};
        case UpAxis::neg_y: return {0, -1, 0};
    }
    return {};
}

/// Z-up to Y-up by hand: a quarter turn about +X, (x, y, z) -> (x, z, -y).
Vec3 z_up_by_hand(Vec3 p) { return {p.x, p.z, -p.y}; }

/// Six eyes around the model, off every axis.
std::vector<LineView> up_axis_eyes(const StaticSurface& s) {
    const auto b = s.bounding_sphere();
    std::vector<LineView> out;
    for (int k = 0; k < 6; ++k) {
        const float a = 1.1f * static_cast<float>(k) + 0.2f;
        const Vec3 dir = glm::normalize(Vec3(std::cos(a), 0.5f - 0.2f * static_cast<float>(k), std::sin(a)));
        out.push_back({b.center + 3.0f * b.radius * dir, {}});
    }
    return out;
}

}  // namespace

TEST_CASE(
    "up axis: each conversion takes its axis to +Y by a rotation that from_y_up undoes, and names that parse back") {
    for (const UpAxis a : all_up_axes) {
        CAPTURE(up_axis_name(a));
        CHECK(to_y_up(a, up_direction(a)) == Vec3(0, 1, 0));
        // The images of the unit vectors as columns: a rotation has determinant +1 (windings and volumes kept).
        glm::mat3 m;
        for (int c = 0; c < 3; ++c) m[c] = to_y_up(a, Vec3(c == 0, c == 1, c == 2));
        CHECK(glm::determinant(m) == 1.0f);
        const Vec3 p(0.25f, -3.5f, 7.0f);
        CHECK(from_y_up(a, to_y_up(a, p)) == p);
        CHECK(to_y_up(a, from_y_up(a, p)) == p);
        CHECK(parse_up_axis(up_axis_name(a)) == a);
        CHECK((describe_conversion(a) == "none") == (a == UpAxis::y));
    }
    CHECK(describe_conversion(UpAxis::z) == "(x, y, z) -> (x, z, -y)");
    CHECK(to_y_up(UpAxis::z, Vec3(1, 2, 3)) == Vec3(1, 3, -2));  // what that string says
    CHECK(parse_up_axis("+z") == UpAxis::z);
    CHECK(!parse_up_axis("w"));
    CHECK(!parse_up_axis("--z"));
    CHECK(!parse_up_axis(""));
}

TEST_CASE("up axis: a Z-up mesh loaded with up_axis z has the lines of the mesh rotated by hand") {
    if (!test::has_shared_data()) return;
    // A Z-up mesh: sydney.md2's frame 0 in the file's own axes, written as OFF (%.9g: the floats come back exact).
    io::Md2Options file_axes;
    file_axes.up_axis = UpAxis::y;
    const KeyframeSurface<> md2(io::load_md2(test::shared_data("md2/sydney/sydney.md2"), file_axes).model);
    test::TempDir dir;
    const auto path = dir.path() / "sydney_z_up.off";
    io::write_off(path, md2);

    io::LoadOptions z_up;
    z_up.up_axis = UpAxis::z;
    const StaticSurface turned = io::load_surface(path, z_up).surface;
    mesh::PolygonSoup soup = io::load_polygons(path);
    for (Vec3& p : soup.positions) p = z_up_by_hand(p);
    const StaticSurface by_hand = io::surface_from_polygons(soup, path.string()).surface;

    REQUIRE(turned.num_vertices() == by_hand.num_vertices());
    for (std::size_t v = 0; v < turned.num_vertices(); ++v) REQUIRE(turned.positions()[v] == by_hand.positions()[v]);
    // It stands: the file's +Z (up) is now +Y, so the model is taller along Y than it was.
    CHECK(turned.positions()[0] == z_up_by_hand(md2.positions()[0]));

    // Lines of the same coordinates: expected identical; the tolerance (a millionth of the radius) only allows
    // for an expression evaluated differently in two inlined contexts (test::check_same_lines).
    const float fs = by_hand.feature_size();
    const FrameExtractor<> frame({Silhouette{}, SuggestiveContour{fs}});
    const float tol = 1e-6f * by_hand.bounding_sphere().radius;
    std::size_t points = 0;
    for (const LineView& view : up_axis_eyes(by_hand)) {
        const auto a = frame.extract(turned, view), b = frame.extract(by_hand, view);
        REQUIRE(a.size() == 2);
        for (std::size_t k = 0; k < 2; ++k) test::check_same_lines(a[k], b[k], tol), points += count_points(b[k]);
    }
    CHECK(points > 1000);  // not vacuous: sydney has silhouettes and suggestive contours from every eye
}

TEST_CASE("up axis: an MD2 loads Y-up by default, its file's coordinates turned (x, y, z) -> (x, z, -y) exactly") {
    if (!test::has_shared_data()) return;
    io::Md2Options file_axes;
    file_axes.up_axis = UpAxis::y;
    const auto path = test::shared_data("md2/faerie/faerie.md2");
    const KeyframeModel raw = io::load_md2(path, file_axes).model;
    const KeyframeModel standing = io::load_md2(path).model;
    REQUIRE(raw.frames.size() == standing.frames.size());
    for (std::size_t f = 0; f < raw.frames.size(); f += 37)
        for (std::size_t v = 0; v < raw.frames[f].positions.size(); ++v) {
            REQUIRE(standing.frames[f].positions[v] == z_up_by_hand(raw.frames[f].positions[v]));
            REQUIRE(standing.frames[f].normals[v] == z_up_by_hand(raw.frames[f].normals[v]));
        }
    REQUIRE(standing.connectivity.positions == standing.frames[0].positions);
    // Standing: faerie is taller than she is wide or deep once Y-up.
    Vec3 lo(1e30f), hi(-1e30f);
    for (const Vec3& p : standing.frames[0].positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const Vec3 extent = hi - lo;
    CHECK(extent.y > extent.x);
    CHECK(extent.y > extent.z);
}

TEST_CASE("up axis: a skinned model turned to +Y poses as the original pose turned, at every time of its clip") {
    if (!test::has_shared_data()) return;
    const auto path = test::shared_data("skinned/cesiumman/CesiumMan.glb");
    for (const UpAxis up : {UpAxis::z, UpAxis::neg_x}) {
        CAPTURE(up_axis_name(up));
        SkinnedModel turned_model = io::load_gltf(path).model;
        to_y_up(up, turned_model);
        SkinnedSurface<LinearBlend> original(io::load_gltf(path).model, Welding::none);
        SkinnedSurface<LinearBlend> turned(std::move(turned_model), Welding::none);
        REQUIRE(turned.num_vertices() == original.num_vertices());
        // The rotation rides in the new root's quaternion, whose components (+-sqrt(1/2)) float rounds: its
        // matrix is off by about 1e-7, and the joint products add a few roundings more: a millionth of the radius.
        const float tol = 1e-6f * original.bounding_sphere().radius;
        for (const double t : {0.0, 0.7, 1.9}) {
            original.set_time(t), turned.set_time(t);
            float worst = 0.0f;
            for (std::size_t v = 0; v < original.num_vertices(); ++v)
                worst = std::max(worst, glm::distance(turned.positions()[v], to_y_up(up, original.positions()[v])));
            CAPTURE(t);
            CHECK(worst <= tol);
        }
        turned.set_bind_pose(), original.set_bind_pose();
        for (std::size_t v = 0; v < original.num_vertices(); ++v)
            REQUIRE(turned.positions()[v] == to_y_up(up, original.positions()[v]));
    }
}

TEST_CASE("up axis: an MD2 frame written as PLY and loaded again is the same mesh (positions, faces, sphere)") {
    if (!test::has_shared_data()) return;
    // What `zahir export` then `zahir render` of the PLY do: the model as loaded (Y-up), written, read back as
    // a plain mesh (whose default up axis is y): the same coordinates, so the same camera and picture.
    KeyframeSurface<> md2(io::load_md2(test::shared_data("md2/sydney/sydney.md2")).model);
    test::TempDir dir;
    for (const Index frame : {Index{0}, Index{120}}) {
        CAPTURE(frame);
        md2.set_frame(frame);
        const auto path = dir.path() / ("frame" + std::to_string(frame) + ".ply");
        io::write_ply(path, md2);
        const io::LoadedSurface back = io::load_surface(path);
        CHECK(back.reversed_faces == 0);
        const StaticSurface& s = back.surface;
        REQUIRE(s.num_vertices() == md2.num_vertices());
        REQUIRE(s.num_faces() == md2.num_faces());
        for (std::size_t v = 0; v < s.num_vertices(); ++v) REQUIRE(s.positions()[v] == md2.positions()[v]);
        for (std::size_t f = 0; f < s.num_faces(); ++f) REQUIRE(s.triangles()[f] == md2.triangles()[f]);
        CHECK(s.bounding_sphere().center == md2.bounding_sphere().center);
        CHECK(s.bounding_sphere().radius == md2.bounding_sphere().radius);
    }
}
