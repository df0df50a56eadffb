// Skinning cost: LBS and DQS over the SoA hot loop, 1 and 2 threads, on a synthetic 1M-vertex skin (4 weights,
// 50 joints) and on the Fox; the memory floor (STREAM triad) is printed beside them.
//
// Bytes that must move per vertex and frame: read bind position and normal (6 floats, 24 B), 4 joints (uint16,
// 8 B) and 4 weights (float, 16 B); write position and normal (24 B): 72 B, so 72 MB per frame at 1M vertices.
// The joint table (50 x 64 B) stays in L1. SetBytesProcessed counts those 72 B, so "bytes_per_second" compares
// directly with the triad's.

#include <filesystem>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "bandwidth.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/surface/skinning.hpp"

namespace {

using namespace zahir;

constexpr std::size_t bytes_per_vertex = 6 * 4 + 4 * 2 + 4 * 4 + 6 * 4;

struct Synthetic {
    SkinningArrays arrays;
    std::vector<glm::mat4> joints;
};

const Synthetic& synthetic() {
    static const Synthetic s = [] {
        Synthetic out;
        const std::size_t n = 1'000'000, joints = 50, K = 4;
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        std::uniform_int_distribution<int> pick(0, int(joints) - 1);
        auto& a = out.arrays;
        a.influences = K;
        for (auto* v : {&a.px, &a.py, &a.pz, &a.nx, &a.ny, &a.nz}) v->resize(n);
        a.joints.resize(n * K);
        a.weights.resize(n * K);
        for (std::size_t v = 0; v < n; ++v) {
            a.px[v] = u(rng), a.py[v] = u(rng), a.pz[v] = u(rng);
            const Vec3 nn = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(0, 0, 2));
            a.nx[v] = nn.x, a.ny[v] = nn.y, a.nz[v] = nn.z;
            // Weights sorted largest first, summing to 1, as SkinnedSurface prepares them.
            float w[K] = {0.5f + 0.2f * u(rng), 0.0f, 0.0f, 0.0f};
            w[1] = (1.0f - w[0]) * 0.6f, w[2] = (1.0f - w[0]) * 0.3f, w[3] = 1.0f - w[0] - w[1] - w[2];
            for (std::size_t k = 0; k < K; ++k)
                a.joints[v * K + k] = std::uint16_t(pick(rng)), a.weights[v * K + k] = w[k];
        }
        for (std::size_t j = 0; j < joints; ++j)
            out.joints.push_back(glm::translate(glm::mat4(1.0f), Vec3(u(rng), u(rng), u(rng))) *
                                 glm::rotate(glm::mat4(1.0f), 3.0f * u(rng), glm::normalize(Vec3(u(rng), u(rng), 1.0f))));
        return out;
    }();
    return s;
}

template <class M>
void skin_arrays(benchmark::State& state, const SkinningArrays& a, std::span<const glm::mat4> joints) {
    const unsigned threads = static_cast<unsigned>(state.range(0));
    std::vector<Vec3> p(a.num_vertices()), n(a.num_vertices());
    std::vector<typename M::JointData> d;
    for (auto _ : state) {
        M::prepare(joints, d);  // per frame, as SkinnedSurface does
        skin_vertices<M>(a, d, p, n, threads);
        benchmark::DoNotOptimize(p.data());
        benchmark::ClobberMemory();
    }
    state.counters["vertices"] = static_cast<double>(a.num_vertices());
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(a.num_vertices() * bytes_per_vertex));
}

template <class M>
void synthetic_1m(benchmark::State& state) {
    skin_arrays<M>(state, synthetic().arrays, synthetic().joints);
}

/// The whole frame on the Fox: sample the clip, pose the skeleton, skin (welded mesh), invalidate caches.
template <class M>
void fox_frame(benchmark::State& state) {
    const std::filesystem::path path = std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / "skinned/fox/Fox.glb";
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    auto s = io::load_skinned_surface<M>(path);
    s.set_threads(static_cast<unsigned>(state.range(0)));
    s.select_clip("Run");
    double t = 0.0;
    for (auto _ : state) {
        s.set_time(t += 0.01);
        benchmark::DoNotOptimize(s.positions().data());
    }
    state.counters["vertices"] = static_cast<double>(s.num_vertices());
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(s.num_vertices() * bytes_per_vertex));
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::RegisterBenchmark("skinning/lbs/1M", synthetic_1m<LinearBlend>)->Arg(1)->Arg(2)->ArgName("threads")
        ->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("skinning/dqs/1M", synthetic_1m<DualQuaternion>)->Arg(1)->Arg(2)->ArgName("threads")
        ->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("skinning/lbs/fox_frame", fox_frame<LinearBlend>)->Arg(1)->Arg(2)->ArgName("threads")
        ->UseRealTime()->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("skinning/dqs/fox_frame", fox_frame<DualQuaternion>)->Arg(1)->Arg(2)->ArgName("threads")
        ->UseRealTime()->Unit(benchmark::kMicrosecond);
    return zahir::bench::run_with_floor(argc, argv);
}
