// GPU linear blend skinning (gpu/skinning.hpp) against the CPU's (surface/skinning/) on the skinned models of
// ../shared/data (Fox, CesiumMan), over their clips.

#include <algorithm>
#include <filesystem>

#include <doctest/doctest.h>

#include "gl_support.hpp"
#include "zahir/contour/sign_pass.hpp"
#include "zahir/core/bounding_sphere.hpp"
#include "zahir/gpu/frame.hpp"
#include "zahir/gpu/skinning.hpp"
#include "zahir/io/gltf.hpp"

using namespace zahir;

namespace {

std::filesystem::path shared(const std::string& name) { return std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / name; }

/// Times sampled per clip: a few in Debug and under ASan, more in optimised builds.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr int samples_per_clip = 12;
#else
constexpr int samples_per_clip = 3;
#endif

}  // namespace

// Positions within 1e-5 of the bounding radius: both sides blend K <= 4 joint matrices and transform in float,
// about a dozen roundings of 6e-8 relative each, of terms as large as the joints' translations (within a few
// bounding radii on these rigs), in a different order (the CPU's AVX-512 or AVX2 loop uses FMA, llvmpipe may
// contract differently): errors of ~1e-6 R at most; 1e-5 R is ten times that and a thousand times below a
// visible difference. Normals within 1e-4: unit vectors made from a cofactor (products of two blended entries)
// and normalised, so a few more roundings, relative to the entries' size; a wrong cofactor or sign is off by O(1).
TEST_CASE_FIXTURE(test::GlTest, "gpu skinning: LBS positions and normals match the CPU's on Fox and CesiumMan") {
    if (!std::filesystem::is_directory(ZAHIR_SHARED_DATA_DIR)) {
        MESSAGE("../shared/data absent: skipped");
        return;
    }
    for (const std::string name : {"skinned/fox/Fox.glb", "skinned/cesiumman/CesiumMan.glb"}) {
        CAPTURE(name);
        auto s = io::load_skinned_surface<LinearBlend>(shared(name));
        gpu::GpuLinearBlend<gl::EglBackend> gpu_skin(b, s.skinning_arrays(), s.skeleton().num_joints());
        std::vector<LinearBlend::JointData> joints;
        double worst_p = 0.0, worst_n = 0.0;
        for (std::size_t c = 0; c < s.clips().size(); ++c) {
            s.select_clip(c);
            const double duration = std::max(1e-3, static_cast<double>(s.clips()[c].duration()));
            for (int k = 0; k < samples_per_clip; ++k) {
                s.set_time(duration * k / samples_per_clip);
                LinearBlend::prepare(s.joint_matrices(), joints);
                gpu_skin.skin(joints);
                const auto p = gpu_skin.read_positions(), n = gpu_skin.read_normals();
                const float radius = bounding_sphere(s.positions()).radius;
                REQUIRE(p.size() == s.positions().size());
                for (std::size_t v = 0; v < p.size(); ++v) {
                    worst_p = std::max(worst_p, static_cast<double>(glm::distance(p[v], s.positions()[v]) / radius));
                    worst_n = std::max(worst_n, static_cast<double>(glm::distance(n[v], s.normals()[v])));
                }
            }
        }
        MESSAGE(name << ": largest position difference " << worst_p << " R, normal " << worst_n);
        CHECK(worst_p <= 1e-5);
        CHECK(worst_n <= 1e-4);
    }
}

TEST_CASE_FIXTURE(test::GlTest, "gpu skinning: the frame path reads the skinned buffers with no round trip") {
    if (!std::filesystem::is_directory(ZAHIR_SHARED_DATA_DIR)) return;
    auto s = io::load_skinned_surface<LinearBlend>(shared("skinned/cesiumman/CesiumMan.glb"));
    s.set_time(0.5);
    gpu::GpuLinearBlend<gl::EglBackend> gpu_skin(b, s.skinning_arrays(), s.skeleton().num_joints());
    std::vector<LinearBlend::JointData> joints;
    LinearBlend::prepare(s.joint_matrices(), joints);
    gpu_skin.skin(joints);
    gpu::GpuFrame<gl::EglBackend> frame(b, s.triangles(), s.positions().size(), {Silhouette{}});
    frame.use_geometry(gpu_skin.positions(), gpu_skin.normals());
    const BoundingSphere sphere = bounding_sphere(s.positions());
    const LineView view{sphere.center + Vec3(0.0f, 0.0f, 3.0f * sphere.radius), {}};
    frame.run(view);
    // The GPU's signs are the CPU's sign pass on the GPU's own skinned geometry, bit for bit.
    const auto p = gpu_skin.read_positions(), n = gpu_skin.read_normals();
    std::vector<std::uint8_t> cpu(p.size());
    sign_pass(SignPassInput{p, n, nullptr, nullptr, view.eye}, cpu);
    CHECK(frame.read_signs() == cpu);
    CHECK(frame.crossed_count(0) > 0);
}
