// The GPU frame path on the null backend (no context): storage buffers keep their bytes, the passes make their
// programs and record dispatches and barriers, misuse is recorded, and families the GPU path cannot run are
// refused with one clear line.

#include <doctest/doctest.h>

#include "zahir/gl/null_backend.hpp"
#include "zahir/gpu/frame.hpp"
#include "zahir/gpu/skinning.hpp"
#include "zahir/gpu/timer.hpp"

using namespace zahir;

TEST_CASE("gpu on the null backend: a storage buffer reads back what was written, out of range is an error") {
    gl::NullBackend b;
    const std::uint32_t words[4] = {1, 2, 3, 4};
    {
        auto buf = gpu::make_storage(b, std::span<const std::uint32_t>(words));
        CHECK(b.buffer_bytes(buf.get()) == 16);
        CHECK(gpu::read<std::uint32_t>(b, buf.get(), 2, 2) == std::vector<std::uint32_t>{3, 4});
        CHECK(b.errors().empty());
        (void)gpu::read<std::uint32_t>(b, buf.get(), 2, 3);
        REQUIRE(b.errors().size() == 1);
        CHECK(b.errors()[0] == "read_buffer: bytes outside a buffer of 16");
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("gpu on the null backend: a timer started twice is misuse") {
    gl::NullBackend b;
    {
        gpu::GpuTimer<gl::NullBackend> t(b);
        t.start();
        t.start();
        CHECK(b.errors().size() == 1);
        t.stop();
        CHECK(t.nanoseconds() == 0);
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("gpu on the null backend: a frame runs the sign pass, then a scan and a segment pass per family") {
    gl::NullBackend b;
    const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const std::vector<Vec3> n{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    const std::vector<Triangle> t{{0, 1, 2}, {0, 1, 3}};
    {
        gpu::GpuFrame<gl::NullBackend> frame(b, t, 4, {Silhouette{}, Silhouette{}});
        CHECK_THROWS_AS(frame.run(LineView{}), std::logic_error);
        frame.set_geometry(p, n);
        frame.run(LineView{});
        CHECK(b.count("dispatch") == 1 + 2 * 2);   // the sign pass; per family the scan and its group count
        CHECK(b.count("dispatch_indirect") == 2);  // per family the segments
        CHECK(b.count("create_compute_program") == 4);
        CHECK(frame.read_signs().size() == 4);
        CHECK(frame.crossed_count(0) == 0);  // nothing computed: the counter stays zero
        CHECK(b.errors().empty());
    }
    CHECK(b.live_resources() == 0);
}

TEST_CASE("gpu on the null backend: bad input to a frame or a skinner is one clear error") {
    gl::NullBackend b;
    const std::vector<Triangle> t{{0, 1, 7}};
    CHECK_THROWS_WITH_AS(gpu::GpuFrame<gl::NullBackend>(b, t, 3, {Silhouette{}}),
                         "zahir: GpuFrame: a triangle names vertex 7 of 3", std::invalid_argument);
    {
        // A curvature family: run() refuses without curvature, set_curvature refuses curvature of another size.
        gpu::GpuFrame<gl::NullBackend> sc(b, {}, 3, {SuggestiveContour{0.1f}});
        const std::vector<Vec3> three(3);
        sc.set_geometry(three, three);
        CHECK_THROWS_WITH_AS(sc.run(LineView{}),
                             "zahir: GpuFrame::run: these families need curvature: set_curvature first",
                             std::logic_error);
        CHECK_THROWS_WITH_AS(sc.set_curvature(PrincipalCurvatures{}, CurvatureDerivatives{}),
                             "zahir: GPU curvature: curvature of 0 vertices and derivatives of 0 for 3 vertices",
                             std::invalid_argument);
    }
    gpu::GpuFrame<gl::NullBackend> frame(b, {}, 3, {Silhouette{}});
    const std::vector<Vec3> two(2);
    CHECK_THROWS_AS(frame.set_geometry(two, two), std::invalid_argument);

    SkinningArrays a;
    a.px = a.py = a.pz = a.nx = a.ny = a.nz = {0.0f};
    a.influences = 1;
    a.joints = {3};
    a.weights = {1.0f};
    CHECK_THROWS_AS(gpu::GpuLinearBlend<gl::NullBackend>(b, a, 2), std::invalid_argument);  // joint 3 of 2
    gpu::GpuLinearBlend<gl::NullBackend> skin(b, a, 4);
    std::vector<LinearBlend::JointData> joints(3);
    CHECK_THROWS_WITH_AS(skin.skin(joints), "gpu linear blend: skin: 3 joints, the mesh has 4", std::invalid_argument);
    joints.resize(4);
    skin.skin(joints);
    CHECK(b.count("dispatch") == 1);
    CHECK(b.errors().empty());
}

TEST_CASE("gpu: dispatch grids stay within 65535 groups a row and cover the items") {
    CHECK(gpu::grid(0).x == 1);
    CHECK(gpu::grid(64).x == 1);
    CHECK(gpu::grid(65).x == 2);
    for (const std::size_t n : {std::size_t{65535} * 64, std::size_t{65535} * 64 + 1, std::size_t{1} << 28}) {
        const gpu::Grid g = gpu::grid(n);
        CHECK(g.x <= 65535);
        CHECK(std::size_t{g.x} * g.y * 64 >= n);
        CHECK(std::size_t{g.x} * (g.y - 1) * 64 < n);  // no whole row to spare
    }
}
