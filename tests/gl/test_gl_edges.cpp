// The image-space edge filter finds a sphere's silhouette where geometry puts it, and nothing inside it.

#include <numbers>

#include "gl_support.hpp"
#include "scenes.hpp"

using namespace zahir;

TEST_CASE_FIXTURE(test::GlTest, "edge filter: the sphere's outline is the circle geometry predicts") {
    test::SphereScene scene;
    scene.distance = 6.0f;
    const render::GpuMesh<test::Egl> mesh(b, scene.surface);
    const render::View view = scene.view(256, 256);
    render::Pipeline<test::Egl, render::GBufferPass<test::Egl>, render::EdgePass<test::Egl>> p{
        render::GBufferPass<test::Egl>(b), render::EdgePass<test::Egl>(b)};
    const Image image = p.run(b, mesh, view, 1, gl::Vec4(0));

    // The outline of a sphere of radius 1 at distance d subtends asin(1/d); in pixels from the image centre,
    // tan(asin(1/d)) / tan(fov/2) * height/2. The level-5 polygon lies inside the sphere by at most 2e-4,
    // far below a pixel.
    const double alpha = std::asin(1.0 / scene.distance);
    const double radius = std::tan(alpha) / std::tan(glm::radians(15.0)) * view.height / 2.0;
    const double cx = view.width / 2.0, cy = view.height / 2.0;
    int edge_pixels = 0, misplaced = 0, inside = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (image.pixel(x, y)[3] < 128) continue;
            ++edge_pixels;
            const double r = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
            // The filter marks the pixels on both sides of the outline (width 1): each within 1.5 pixels of it.
            if (std::abs(r - radius) > 1.5) ++misplaced;
            if (r < radius - 3.0) ++inside;
        }
    CHECK(misplaced == 0);
    CHECK(inside == 0);  // a smooth sphere has no crease and no inner contour
    // The outline is closed: walking out from the centre at every half degree meets an edge pixel near it.
    int found = 0;
    for (int k = 0; k < 720; ++k) {
        const double a = k * std::numbers::pi / 360.0;
        bool hit = false;
        for (double r = radius - 1.5; r <= radius + 1.5 && !hit; r += 0.25) {
            const int x = int(cx + r * std::cos(a)), y = int(cy + r * std::sin(a));
            hit = x >= 0 && y >= 0 && x < image.width && y < image.height && image.pixel(x, y)[3] >= 128;
        }
        found += hit;
    }
    CHECK(found == 720);
    // About two pixels wide around a circle of that radius: 2 * 2 pi r, give or take a third.
    CHECK(edge_pixels > int(2.0 * 2.0 * std::numbers::pi * radius * 0.66));
    CHECK(edge_pixels < int(2.0 * 2.0 * std::numbers::pi * radius * 1.33));
    MESSAGE("outline radius " << radius << " px, " << edge_pixels << " edge pixels");
}

TEST_CASE_FIXTURE(test::GlTest, "edge filter: a cube's creases are edges, its flat faces are not") {
    mesh::PolygonSoup soup;
    for (int i = 0; i < 8; ++i) soup.positions.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    // Faces split so each has its own vertices: flat normals, a true crease at every cube edge.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    mesh::PolygonSoup split;
    for (const auto& q : quads) {
        const Index base = Index(split.positions.size());
        for (int c = 0; c < 4; ++c) split.positions.push_back(soup.positions[q[c]]);
        const Index t[4] = {base, base + 1, base + 2, base + 3};
        split.add_polygon(t);
    }
    const StaticSurface cube(split);
    const render::GpuMesh<test::Egl> mesh(b, cube);
    render::View view;
    view.width = view.height = 200;
    view.camera = render::frame_sphere(cube.bounding_sphere(), 1.0f, 35.0f, 25.0f);
    render::Pipeline<test::Egl, render::GBufferPass<test::Egl>, render::EdgePass<test::Egl>> p{
        render::GBufferPass<test::Egl>(b), render::EdgePass<test::Egl>(b)};
    const Image image = p.run(b, mesh, view, 1, gl::Vec4(0));
    // Project the cube's corners: the centre of each visible face is no edge; the midpoint of the edge shared
    // by the two faces toward the camera (+x and +z: the crease x = z = 1) is.
    const glm::mat4 m = view.camera.projection(view.aspect()) * view.camera.view();
    const auto to_pixel = [&](Vec3 p3) {
        const glm::vec4 c = m * glm::vec4(p3, 1.0f);
        return glm::ivec2(int((c.x / c.w * 0.5f + 0.5f) * float(view.width)),
                          int((0.5f - c.y / c.w * 0.5f) * float(view.height)));
    };
    for (const Vec3 face : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}) {
        const auto px = to_pixel(face);
        CHECK_MESSAGE(image.pixel(px.x, px.y)[3] == 0, "face centre " << face.x << "," << face.y << "," << face.z);
    }
    const auto crease = to_pixel(Vec3(1, 0, 1));
    int best = 0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) best = std::max<int>(best, image.pixel(crease.x + dx, crease.y + dy)[3]);
    CHECK(best >= 200);
}
