// A unit sphere under Blinn-Phong with known light and material, checked against the formula at sample pixels.

#include "gl_support.hpp"
#include "scenes.hpp"

using namespace zahir;

TEST_CASE_FIXTURE(test::GlTest, "unit sphere under Blinn-Phong matches the formula pixel by pixel") {
    test::SphereScene scene;
    auto soup = test::icosphere(5, 1.0f);
    Material m;
    m.diffuse = Vec3(0.6f, 0.45f, 0.3f);
    m.specular = Vec3(0.35f);
    m.ambient = Vec3(0.02f, 0.03f, 0.04f);
    m.shininess = 24.0f;
    soup.materials = {m};
    const StaticSurface s(soup);
    {
        const render::GpuMesh<test::Egl> mesh(b, s);
        render::View view = scene.view(160, 120);
        view.light.direction = glm::normalize(Vec3(-0.5f, 0.6f, 0.62f));
        view.light.ambient = Vec3(0.1f);
        test::Shaded<render::PhongShading> p{render::ShadePass<test::Egl, render::PhongShading>(b)};
        // One sample per pixel: the value at the pixel centre, which is what the formula gives.
        const Image image = p.run(b, mesh, view, 1, gl::Vec4(0, 0, 0, 1));

        int checked = 0, worst = 0;
        for (int y = 2; y < view.height; y += 4)
            for (int x = 2; x < view.width; x += 4) {
                const Vec3 dir = test::SphereScene::ray(view, x, y);
                const auto hit = scene.hit(dir);
                const std::uint8_t* px = image.pixel(x, y);
                if (!hit) {
                    // Off the sphere (and clear of its outline by a pixel): the background.
                    if (!scene.hit(test::SphereScene::ray(view, x + 1, y)) &&
                        !scene.hit(test::SphereScene::ray(view, x - 1, y)) &&
                        !scene.hit(test::SphereScene::ray(view, x, y + 1)) &&
                        !scene.hit(test::SphereScene::ray(view, x, y - 1)))
                        CHECK(int(px[0]) + px[1] + px[2] == 0);
                    continue;
                }
                const Vec3 n = *hit - Vec3(0, 0, -scene.distance);
                const Vec3 v = -glm::normalize(*hit);
                // Near the outline the polygon and the sphere part: skip where the surface is within 70 degrees
                // of grazing.
                if (glm::dot(n, v) < 0.35f) continue;
                const Vec3 expect = glm::clamp(render::blinn_phong(n, v, view.light, m), Vec3(0), Vec3(1)) * 255.0f;
                for (int c = 0; c < 3; ++c) {
                    const int diff = std::abs(int(px[c]) - int(std::lround(expect[c])));
                    worst = std::max(worst, diff);
                    // 2/255: 0.5 from rounding to 8 bits, and the rest from the tessellation: a level-5
                    // icosphere's interpolated normals are within about 0.3 degrees of the sphere's, which
                    // moves the specular term (exponent 24) by up to about 1.5/255. (llvmpipe measures 1.)
                    CHECK_MESSAGE(diff <= 2, "pixel (" << x << ", " << y << ") channel " << c << ": " << int(px[c])
                                                       << " vs the formula's " << expect[c]);
                }
                ++checked;
            }
        CHECK(checked > 200);
        MESSAGE("checked " << checked << " pixels, worst difference " << worst << "/255");
    }
}

TEST_CASE_FIXTURE(test::GlTest, "the lit side faces the light and the highlight sits at the half vector") {
    test::SphereScene scene;
    auto soup = test::icosphere(4, 1.0f);
    Material m;
    m.diffuse = Vec3(0.3f);  // so diffuse + ambient + highlight stays below 1: no saturated plateau
    m.specular = Vec3(0.4f);
    m.shininess = 64.0f;
    soup.materials = {m};
    const StaticSurface s(soup);
    const render::GpuMesh<test::Egl> mesh(b, s);
    render::View view = scene.view(128, 128);
    view.light.direction = glm::normalize(Vec3(1, 1, 1));
    test::Shaded<render::PhongShading> p{render::ShadePass<test::Egl, render::PhongShading>(b)};
    const Image image = p.run(b, mesh, view, 1, gl::Vec4(0, 0, 0, 1));  // black: the background is never brightest
    // The highlight: the centroid of the pixels within 2/255 of the brightest, which should be where N is the
    // half vector of L and the view direction.
    int best = -1;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) best = std::max<int>(best, image.pixel(x, y)[0]);
    double sx = 0, sy = 0;
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (image.pixel(x, y)[0] >= best - 2) sx += x, sy += y, ++count;
    REQUIRE(count > 0);
    CHECK(best < 250);
    const int bx = int(std::lround(sx / count)), by = int(std::lround(sy / count));
    CHECK(bx > image.width / 2);   // toward +x (the light's side)
    CHECK(by < image.height / 2);  // toward +y (up; rows go down)
    const auto hit = scene.hit(test::SphereScene::ray(view, bx, by));
    REQUIRE(hit);
    const Vec3 n = *hit - Vec3(0, 0, -scene.distance), v = -glm::normalize(*hit);
    const Vec3 h = glm::normalize(view.light.direction + v);
    // Within 2.5 degrees: the highlight's peak is flat, and a pixel spans about 0.5 degrees of normal here.
    CHECK(glm::dot(n, h) > std::cos(glm::radians(2.5f)));
}
