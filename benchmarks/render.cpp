// One 1024x1024 frame per style of an analytic sphere of about 1M triangles, on whatever EGL gives (llvmpipe
// here, a GPU where one is lent), 4 samples. A frame is the whole pipeline up to an 8-bit image in memory:
// every pass, the MSAA resolve, and the read-back (which waits for the GPU), so the figure is what
// `zahir render` pays per picture after loading.

#include <cmath>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "zahir/gl/egl_backend.hpp"
#include "zahir/render/hatching.hpp"
#include "zahir/render/pipeline.hpp"

namespace {

using namespace zahir;
using B = gl::EglBackend;

/// A latitude-longitude sphere with exact normals and corner UVs: a Surface and TexturedSurface without OpenMesh.
struct AnalyticSphere {
    std::vector<Vec3> positions_, normals_;
    std::vector<Triangle> triangles_;
    std::vector<Vec2> uvs_;

    AnalyticSphere(int rings, int segments) {
        for (int i = 0; i <= rings; ++i)
            for (int j = 0; j <= segments; ++j) {
                const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * j / segments;
                const Vec3 p(float(std::sin(th) * std::cos(ph)), float(std::cos(th)),
                             float(std::sin(th) * std::sin(ph)));
                positions_.push_back(p);
                normals_.push_back(p);
            }
        const auto id = [&](int i, int j) { return Index(i * (segments + 1) + j); };
        const auto uv = [&](int i, int j) { return Vec2(float(j) / float(segments), 1.0f - float(i) / float(rings)); };
        for (int i = 0; i < rings; ++i)
            for (int j = 0; j < segments; ++j) {
                triangles_.push_back({id(i, j), id(i, j + 1), id(i + 1, j)});
                uvs_.insert(uvs_.end(), {uv(i, j), uv(i, j + 1), uv(i + 1, j)});
                triangles_.push_back({id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)});
                uvs_.insert(uvs_.end(), {uv(i, j + 1), uv(i + 1, j + 1), uv(i + 1, j)});
            }
    }
    std::span<const Vec3> positions() const { return positions_; }
    std::span<const Vec3> normals() const { return normals_; }
    std::span<const Triangle> triangles() const { return triangles_; }
    bool has_uvs() const { return true; }
    std::span<const Vec2> corner_uvs() const { return uvs_; }
};
static_assert(TexturedSurface<AnalyticSphere>);

struct Scene {
    B backend;
    AnalyticSphere sphere{500, 1000};  // 1,000,000 triangles
    render::GpuMesh<B> mesh{backend, sphere};
    // The same sphere with stroke coordinates from its UVs (8 tiles round, 4 pole to pole) for hatching.
    render::GpuMesh<B> hatched{backend, sphere,
                               render::hatch_attributes(npr::hatch_coordinates_from_uvs(scaled_uvs()))};
    render::View view;
    std::vector<Vec2> scaled_uvs() const {
        std::vector<Vec2> uv(sphere.uvs_);
        for (auto& x : uv) x *= Vec2(8.0f, 4.0f);
        return uv;
    }
    Scene() {
        view.width = view.height = 1024;
        view.camera = render::frame_sphere(mesh.bounding_sphere(), 1.0f, 30.0f, 20.0f);
    }
};

Scene* scene = nullptr;

template <class Make>
void frame(benchmark::State& state, Make make, bool hatched = false) {
    if (!scene) {
        state.SkipWithError("no GL context");
        return;
    }
    auto pipeline = make(scene->backend);
    const auto& mesh = hatched ? scene->hatched : scene->mesh;
    (void)pipeline.run(scene->backend, mesh, scene->view, 4);  // warm: programs, targets, textures
    for (auto _ : state) {
        auto image = pipeline.run(scene->backend, mesh, scene->view, 4);
        benchmark::DoNotOptimize(image.rgba.data());
    }
    state.counters["triangles"] = double(scene->sphere.triangles_.size());
    state.counters["Mtri/s"] = benchmark::Counter(
        double(scene->sphere.triangles_.size()) * double(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
}

template <class S>
auto shaded(S s = {}) {
    return [s](B& b) { return render::Pipeline<B, render::ShadePass<B, S>>(render::ShadePass<B, S>(b, s)); };
}

}  // namespace

int main(int argc, char** argv) {
    using namespace render;
    std::unique_ptr<Scene> owned;
    try {
        owned = std::make_unique<Scene>();
        scene = owned.get();
        const auto& c = scene->backend.capabilities();
        benchmark::AddCustomContext("gl", c.renderer + " (" + c.vendor + ", " + c.version + ", " + c.platform + ")");
    } catch (const gl::ContextError& e) {
        std::fprintf(stderr, "bench_render: no GL context (%s): benchmarks skipped\n", e.what());
    }
    const auto reg = [](const char* name, auto make, bool hatched = false) {
        benchmark::RegisterBenchmark(name, [make, hatched](benchmark::State& s) { frame(s, make, hatched); })
            ->Unit(benchmark::kMillisecond)
            ->MinTime(2.0)
            ->UseRealTime();
    };
    reg("frame1024/phong", shaded<PhongShading>());
    reg("frame1024/gooch", shaded<GoochShading>());
    reg("frame1024/toon", shaded<ToonShading>());
    reg("frame1024/textured",
        shaded<TexturedShading>({std::filesystem::path(ZAHIR_BUNDLED_DATA_DIR) / "spot/spot_texture.png"}));
    reg("frame1024/normals", shaded<NormalShading>());
    reg("frame1024/depth", shaded<DepthShading>());
    // The default tonal art map (generated once, before the timed frames).
    reg("frame1024/hatching", shaded<HatchingShading>(), true);
    reg("frame1024/edges", [](B& b) {
        return Pipeline<B, ShadePass<B, GoochShading>, GBufferPass<B>, EdgePass<B>, CompositePass<B>>(
            ShadePass<B, GoochShading>(b), GBufferPass<B>(b), EdgePass<B>(b), CompositePass<B>(b));
    });
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
}
