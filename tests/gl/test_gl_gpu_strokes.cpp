// Strokes drawn from the GPU frame's own buffers (gpu/segment_strokes.hpp), nothing read back in between: on a
// unit sphere seen from distance 4 the silhouette is the circle where the tangent cone from the eye touches it,
// whose image is a circle about the image centre of radius (H / 2) tan(asin(1 / 4)) / tan(fov / 2) pixels. Every
// painted pixel must lie on that ring and the ring must be painted all round.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "gl_support.hpp"
#include "zahir/gl/null_backend.hpp"
#include "zahir/gl/resources.hpp"
#include "zahir/gpu/frame.hpp"
#include "zahir/gpu/segment_strokes.hpp"
#include "zahir/io/png.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

TEST_CASE_FIXTURE(test::GlTest, "GPU strokes: a sphere's silhouette drawn from the GPU's segments is the known ring") {
    const StaticSurface sphere{mesh::icosphere(5, 1.0f)};  // 20480 faces, edges about 0.04 long
    const int size = 256;
    const float fov = glm::radians(40.0f), distance = 4.0f, width = 3.0f;
    LineView view;
    view.eye = Vec3(0.0f, 0.0f, distance);
    const gl::Mat4 vp = glm::perspective(fov, 1.0f, 0.5f, 10.0f) *
                        glm::lookAt(glm::vec3(view.eye), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));

    gpu::GpuFrame<gl::EglBackend> frame(b, sphere.triangles(), sphere.num_vertices(), {Silhouette{}});
    frame.set_geometry(sphere.positions(), sphere.normals());
    gpu::GpuSegmentStrokes<gl::EglBackend> strokes(b);
    auto color = gl::make_texture(b, {size, size});
    const gl::TextureId colors[] = {color.get()};
    auto fb = gl::make_framebuffer(b, colors, gl::TextureId{});
    b.bind_framebuffer(fb.get(), size, size);
    b.clear({gl::Vec4(1.0f), 1.0f});
    frame.run(view);
    strokes.draw(frame.segment_buffer(0), frame.points_buffer(0), vp, size, size, {gl::Vec4(0, 0, 0, 1), width});
    const auto px = b.read_rgba8(fb.get(), 0, size, size);
    if (const char* out = std::getenv("ZAHIR_TEST_PICTURES")) {  // for a person to look at
        Image image(size, size);
        image.rgba = px;
        io::write_png(std::filesystem::path(out) / "gpu_strokes_sphere.png", image);
    }

    // The draw was sized on the GPU: six vertices per crossed face.
    const std::size_t crossed = frame.crossed_count(0);
    const auto args = gpu::read<std::uint32_t>(b, strokes.args_buffer(), 4);
    CHECK(crossed > 300);  // a ring round a 20480-face sphere crosses several hundred faces
    CHECK(args[0] == 6 * crossed);
    CHECK(args[1] == 1);

    // The ring's radius in pixels. Tolerance: half the stroke width, plus the half-width extension at segment
    // ends (along the ring, so it moves a pixel off the circle by at most width^2 / (8 r), under 0.02 px), plus
    // the chords' sag inside the circle (edges of 0.04 on a circle of radius 0.97: under 2e-4 of the radius,
    // 0.02 px), plus one pixel for rasterisation (a pixel is painted when its centre is inside the quad).
    const double alpha = std::asin(1.0 / distance);
    const double ring = 0.5 * size * std::tan(alpha) / std::tan(0.5 * fov);
    const double tolerance = 0.5 * width + 1.0;
    std::size_t painted = 0, off_ring = 0;
    std::vector<int> bins(360, 0);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            if (px[4 * (std::size_t(y) * size + std::size_t(x))] > 128) continue;
            ++painted;
            const double dx = x + 0.5 - 0.5 * size, dy = y + 0.5 - 0.5 * size;
            const double r = std::hypot(dx, dy);
            if (std::abs(r - ring) > tolerance) ++off_ring;
            const int bin = int(std::floor((std::atan2(dy, dx) + M_PI) / (2.0 * M_PI) * 360.0)) % 360;
            ++bins[std::size_t(bin)];
        }
    MESSAGE("ring radius " << ring << " px, " << painted << " pixels painted, " << off_ring << " off the ring");
    CHECK(off_ring == 0);
    int empty = 0;
    for (int c : bins) empty += c == 0;
    CHECK(empty == 0);  // painted all round: no gap of a degree
    // About the ring's area: 2 pi r w pixels (within 25%: the ends' overlaps and rasterisation at 3 px).
    const double area = 2.0 * M_PI * ring * width;
    CHECK(double(painted) > 0.75 * area);
    CHECK(double(painted) < 1.25 * area);
}

TEST_CASE("GPU strokes on the null backend: the args pass, then one indirect draw of the segments") {
    gl::NullBackend nb;
    gpu::GpuSegmentStrokes<gl::NullBackend> strokes(nb);
    auto counter = gpu::make_storage(nb, 32), points = gpu::make_storage(nb, 6 * sizeof(float));
    auto color = gl::make_texture(nb, {8, 8});
    const gl::TextureId colors[] = {color.get()};
    auto fb = gl::make_framebuffer(nb, colors, gl::TextureId{});
    nb.bind_framebuffer(fb.get(), 8, 8);
    strokes.draw(counter.get(), points.get(), gl::Mat4(1.0f), 8, 8);
    std::vector<std::string> ops;
    for (const auto& c : nb.calls()) ops.push_back(c.op);
    CHECK(std::find(ops.begin(), ops.end(), "dispatch") < std::find(ops.begin(), ops.end(), "draw_indirect"));
    CHECK(std::count(ops.begin(), ops.end(), "draw_indirect") == 1);
    CHECK(nb.errors().empty());
    CHECK_THROWS_AS(strokes.draw(counter.get(), points.get(), gl::Mat4(1.0f), 0, 8), std::invalid_argument);
}
