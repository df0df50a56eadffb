// Loading cost: parse + triangulate + OpenMesh build + normals, per format, on real meshes.
// The floor is reading the file's bytes once (printed as the triad's bandwidth beside it).

#include <filesystem>

#include "bandwidth.hpp"
#include "zahir/io/load.hpp"

namespace {

void load_mesh(benchmark::State& state, const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    std::size_t faces = 0;
    for (auto _ : state) {
        auto loaded = zahir::io::load_surface(path);
        faces = loaded.surface.num_faces();
        benchmark::DoNotOptimize(loaded);
    }
    state.counters["faces"] = static_cast<double>(faces);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(std::filesystem::file_size(path)));
}

}  // namespace

int main(int argc, char** argv) {
    const std::filesystem::path shared = ZAHIR_SHARED_DATA_DIR;
    const std::filesystem::path bundled = ZAHIR_BUNDLED_DATA_DIR;
    const std::pair<const char*, std::filesystem::path> meshes[] = {
        {"load/obj/spot", bundled / "spot/spot_triangulated.obj"},
        {"load/off/bunny_pmp", shared / "static/bunny/bunny_pmp.off"},
        {"load/ply/bun_zipper", shared / "static/bunny/bun_zipper.ply"},
        {"load/obj/armadillo", shared / "static/armadillo/armadillo_libigl.obj"},
    };
    for (const auto& [name, path] : meshes)
        benchmark::RegisterBenchmark(name, load_mesh, path)->Unit(benchmark::kMillisecond);
    return zahir::bench::run_with_floor(argc, argv);
}
