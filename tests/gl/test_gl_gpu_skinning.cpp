// GPU linear blend skinning (gpu/skinning.hpp) against the CPU's (surface/skinning/) on the skinned models of
// ../shared/data (Fox, CesiumMan), over their clips.

#include <algorithm>
#include <filesystem>

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>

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

/// The largest differences between the GPU's and the CPU's skinning with method M over every clip of `name`:
/// positions in bounding radii, normals as unit vectors.
template <class M>
std::pair<double, double> compare_skinning(gl::EglBackend& b, const std::string& name) {
    auto s = io::load_skinned_surface<M>(shared(name));
    gpu::GpuSkinning<gl::EglBackend, M> gpu_skin(b, s.skinning_arrays(), s.skeleton().num_joints());
    std::vector<typename M::JointData> joints;
    double worst_p = 0.0, worst_n = 0.0;
    for (std::size_t c = 0; c < s.clips().size(); ++c) {
        s.select_clip(c);
        const double duration = std::max(1e-3, static_cast<double>(s.clips()[c].duration()));
        for (int k = 0; k < samples_per_clip; ++k) {
            s.set_time(duration * k / samples_per_clip);
            M::prepare(s.joint_matrices(), joints);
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
    // A pose with non-uniform scale on every joint: DQS's linear pre-pass (no joint rigid), LBS's cofactor.
    std::vector<glm::mat4> scaled(s.joint_matrices().begin(), s.joint_matrices().end());
    for (auto& m : scaled) m = m * glm::scale(glm::mat4(1.0f), Vec3(1.2f, 0.8f, 1.1f));
    s.set_joint_matrices(scaled);
    M::prepare(scaled, joints);
    gpu_skin.skin(joints);
    const auto p = gpu_skin.read_positions(), n = gpu_skin.read_normals();
    const float radius = bounding_sphere(s.positions()).radius;
    for (std::size_t v = 0; v < p.size(); ++v) {
        worst_p = std::max(worst_p, static_cast<double>(glm::distance(p[v], s.positions()[v]) / radius));
        worst_n = std::max(worst_n, static_cast<double>(glm::distance(n[v], s.normals()[v])));
    }
    return {worst_p, worst_n};
}

}  // namespace

// Positions within 1e-5 of the bounding radius: both sides blend K <= 4 joints and transform in float, about a
// dozen roundings of 6e-8 relative each, of terms as large as the joints' translations (within a few bounding
// radii on these rigs), in a different order (the CPU's AVX-512 or AVX2 loops use FMA, llvmpipe may contract
// differently; DQS adds a division by |b0|^2): errors of ~1e-6 R at most; 1e-5 R is ten times that and far below
// a visible difference. Normals within 1e-4: unit vectors from a cofactor or rotation (products of two blended
// entries), normalised: a few more roundings; a wrong cofactor, hemisphere or sign is off by O(1).
TEST_CASE_FIXTURE(test::GlTest,
                  "gpu skinning: LBS and DQS positions and normals match the CPU's on Fox and CesiumMan") {
    if (!std::filesystem::is_directory(ZAHIR_SHARED_DATA_DIR)) {
        MESSAGE("../shared/data absent: skipped");
        return;
    }
    for (const std::string name : {"skinned/fox/Fox.glb", "skinned/cesiumman/CesiumMan.glb"}) {
        CAPTURE(name);
        const auto [lbs_p, lbs_n] = compare_skinning<LinearBlend>(b, name);
        const auto [dqs_p, dqs_n] = compare_skinning<DualQuaternion>(b, name);
        MESSAGE(name << ": largest position difference LBS " << lbs_p << " R, DQS " << dqs_p << " R; normal LBS "
                     << lbs_n << ", DQS " << dqs_n);
        CHECK(lbs_p <= 1e-5);
        CHECK(dqs_p <= 1e-5);
        CHECK(lbs_n <= 1e-4);
        CHECK(dqs_n <= 1e-4);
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
