// Skinning cost: LBS and DQS over the SoA hot loop, 1 and 2 threads, on a synthetic 1M-vertex skin (4 weights,
// 50 joints) and on the Fox; the memory floor (STREAM triad) is printed beside them.
//
// Bytes that must move per vertex and frame: read bind position and normal (6 floats, 24 B), 4 joints (uint16,
// 8 B) and 4 weights (float, 16 B); write position and normal (24 B): 72 B, so 72 MB per frame at 1M vertices.
// The joint table (50 x 64 B) stays in L1. SetBytesProcessed counts those 72 B, so "bytes_per_second" compares
// directly with the triad's.
//
// Each 1M row also carries its floor, measured in the same invocation: a triad on the same thread count just
// before the timed loop gives floor_ms = 72 MB at that rate, and x_floor = the row's wall time per frame / floor_ms
// (the goal: LBS x_floor <= 2, DQS <= 3). The rows named by a path (v2_plain, v2_stream, avx2_plain,
// avx2_stream) force one loop and store kind, to show what each change gives; the unnamed rows run what skin()
// picks (default_skin_path: AVX-512 where the CPU has it, else AVX2 + FMA, plain stores; DQS has no AVX-512 loop,
// so its unnamed and avx2_plain rows run the same loop).

#include <algorithm>
#include <chrono>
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
            out.joints.push_back(
                glm::translate(glm::mat4(1.0f), Vec3(u(rng), u(rng), u(rng))) *
                glm::rotate(glm::mat4(1.0f), 3.0f * u(rng), glm::normalize(Vec3(u(rng), u(rng), 1.0f))));
        return out;
    }();
    return s;
}

/// Seconds per byte of a STREAM triad (a = b + s c, 3 x 64 MiB of doubles, bytes counted as STREAM does) on
/// `threads` threads through parallel_for, the median of 5 passes after one warm-up.
double triad_seconds_per_byte(unsigned threads) {
    static std::vector<double> a(bench::triad_elements, 0.0), b(bench::triad_elements, 1.0),
        c(bench::triad_elements, 2.0);
    std::vector<double> t;
    for (int pass = 0; pass < 6; ++pass) {
        const auto start = std::chrono::steady_clock::now();
        parallel_for(
            bench::triad_elements, threads,
            [&](std::size_t lo, std::size_t hi) {
                double* __restrict pa = a.data();
                const double* __restrict pb = b.data();
                const double* __restrict pc = c.data();
                for (std::size_t i = lo; i < hi; ++i) pa[i] = pb[i] + 3.0 * pc[i];
            },
            2);
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
        if (pass > 0) t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::nth_element(t.begin(), t.begin() + 2, t.end());
    return t[2] / static_cast<double>(3 * bench::triad_elements * sizeof(double));
}

/// How a row chooses its loop: what skin() picks, or one forced path.
enum class Choice { automatic, v2_plain, v2_stream, avx2_plain, avx2_stream };

template <class M>
void skin_arrays(benchmark::State& state, const SkinningArrays& a, std::span<const glm::mat4> joints, Choice choice) {
    const unsigned threads = static_cast<unsigned>(state.range(0));
    const std::size_t nv = a.num_vertices();
    SkinPath path = default_skin_path();
    if (choice == Choice::v2_plain) path = {SkinIsa::scalar, SkinStores::plain};
    if (choice == Choice::v2_stream) path = {SkinIsa::scalar, SkinStores::streaming};
    if (choice == Choice::avx2_plain) path = {SkinIsa::avx2, SkinStores::plain};
    if (choice == Choice::avx2_stream) path = {SkinIsa::avx2, SkinStores::streaming};
    if (path.isa == SkinIsa::avx2 && !isa_available(Isa::avx2)) {
        state.SkipWithError("this CPU has no AVX2 + FMA");
        return;
    }
    std::vector<Vec3> p(nv), n(nv);
    std::vector<typename M::JointData> d;
    const double floor_s = triad_seconds_per_byte(threads) * static_cast<double>(nv * bytes_per_vertex);
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) {
        M::prepare(joints, d);  // per frame, as SkinnedSurface does
        skin_vertices<M>(a, d, p, n, threads, path);
        benchmark::DoNotOptimize(p.data());
        benchmark::ClobberMemory();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                        static_cast<double>(state.iterations());
    state.counters["vertices"] = static_cast<double>(nv);
    state.counters["floor_ms"] = 1e3 * floor_s;
    state.counters["x_floor"] = wall / floor_s;
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(nv * bytes_per_vertex));
}

template <class M, Choice C>
void synthetic_1m(benchmark::State& state) {
    skin_arrays<M>(state, synthetic().arrays, synthetic().joints, C);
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
    const auto rows = [](const std::string& method, auto automatic, auto v2_plain, auto v2_stream, auto avx2_plain,
                         auto avx2_stream) {
        for (const auto& [suffix, fn] : {std::pair<std::string, void (*)(benchmark::State&)>{"", automatic},
                                         {"/v2_plain", v2_plain},
                                         {"/v2_stream", v2_stream},
                                         {"/avx2_plain", avx2_plain},
                                         {"/avx2_stream", avx2_stream}})
            benchmark::RegisterBenchmark(("skinning/" + method + "/1M" + suffix).c_str(), fn)
                ->Arg(1)
                ->Arg(2)
                ->ArgName("threads")
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
    };
    rows("lbs", synthetic_1m<LinearBlend, Choice::automatic>, synthetic_1m<LinearBlend, Choice::v2_plain>,
         synthetic_1m<LinearBlend, Choice::v2_stream>, synthetic_1m<LinearBlend, Choice::avx2_plain>,
         synthetic_1m<LinearBlend, Choice::avx2_stream>);
    rows("dqs", synthetic_1m<DualQuaternion, Choice::automatic>, synthetic_1m<DualQuaternion, Choice::v2_plain>,
         synthetic_1m<DualQuaternion, Choice::v2_stream>, synthetic_1m<DualQuaternion, Choice::avx2_plain>,
         synthetic_1m<DualQuaternion, Choice::avx2_stream>);
    benchmark::RegisterBenchmark("skinning/lbs/fox_frame", fox_frame<LinearBlend>)
        ->Arg(1)
        ->Arg(2)
        ->ArgName("threads")
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("skinning/dqs/fox_frame", fox_frame<DualQuaternion>)
        ->Arg(1)
        ->Arg(2)
        ->ArgName("threads")
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
    return zahir::bench::run_with_floor(argc, argv);
}
