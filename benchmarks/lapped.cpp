// Lapped textures (Praun 2000): the whole patch loop (growth, least squares, coverage, hidden faces dropped) and
// the tangent field before it, on tori (R = 1, r = 0.4) of 10k and 100k faces, with the axis field, the built-in
// 256^2 splotch and a texture scale of 0.3, and on real shared meshes (bunny 7k and 70k, armadillo 86k and
// 1.38M faces) as `zahir lapped` runs them (smoothed principal field, scale 0.4 x the bounding radius). The
// patch count and draws per face are counters. Threads: the library default (every core).

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bandwidth.hpp"
#include "zahir/io/load.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/npr/lapped.hpp"
#include "zahir/surface/static_surface.hpp"

namespace {

using namespace zahir;

struct Case {
    std::unique_ptr<StaticSurface> surface;
    float scale = 0.5f;
};

// The patch loop timed on `s` with `field` and the built-in splotch; patches and draws per face as counters.
void time_patches(benchmark::State& state, const StaticSurface& s, const npr::TangentField& field) {
    const npr::Splotch splotch(npr::example_texture(256), "example");
    npr::LappedTextures out;
    for (auto _ : state) {
        out = npr::lapped_textures(s, field, splotch, {});
        benchmark::DoNotOptimize(out.patches.data());
    }
    state.counters["faces"] = double(s.num_faces());
    state.counters["patches"] = double(out.patches.size());
    state.counters["draws_per_face"] = double(out.patch_faces()) / double(s.num_faces());
}

void bench_lapped(benchmark::State& state, const Case* c) {
    const auto& s = *c->surface;
    time_patches(state, s, npr::axis_field(s.positions(), s.triangles(), Vec3(0, 1, 0), c->scale));
}

void bench_principal_field(benchmark::State& state, const Case* c) {
    const auto& s = *c->surface;
    (void)s.curvature();  // cached: the field's own cost is timed
    for (auto _ : state) {
        npr::PrincipalFieldOptions o;
        o.scale = c->scale;
        auto f = npr::principal_direction_field(s, o);
        benchmark::DoNotOptimize(f.up.data());
    }
    state.counters["faces"] = double(s.num_faces());
}

// A shared mesh as the tool runs it: the field is built once (outside the timing), then the patch loop timed.
void bench_lapped_file(benchmark::State& state, const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    const auto loaded = io::load_surface(path);
    const auto& s = loaded.surface;
    npr::PrincipalFieldOptions p;
    p.scale = 0.4f * s.bounding_sphere().radius;
    time_patches(state, s, npr::principal_direction_field(s, p));
}

}  // namespace

int main(int argc, char** argv) {
    static std::vector<std::pair<std::string, Case>> cases;
    cases.emplace_back("torus_10k", Case{std::make_unique<StaticSurface>(mesh::torus(100, 50)), 0.3f});
    cases.emplace_back("torus_100k", Case{std::make_unique<StaticSurface>(mesh::torus(316, 158)), 0.3f});
    for (auto& [name, c] : cases) {
        benchmark::RegisterBenchmark(("lapped/" + name + "/patches").c_str(), bench_lapped, &c)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("lapped/" + name + "/principal_field").c_str(), bench_principal_field, &c)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    }
    const std::filesystem::path shared = ZAHIR_SHARED_DATA_DIR;
    for (const auto& [name, file] : {std::pair{"bunny_libigl", "static/bunny/bunny_libigl.off"},
                                     std::pair{"bunny_pmp", "static/bunny/bunny_pmp.off"},
                                     std::pair{"armadillo_libigl", "static/armadillo/armadillo_libigl.obj"},
                                     std::pair{"armadillo_loop2", "static/armadillo/armadillo_loop2.ply"}})
        benchmark::RegisterBenchmark((std::string("lapped/") + name + "/patches").c_str(), bench_lapped_file,
                                     shared / file)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    return zahir::bench::run_with_floor(argc, argv);
}
