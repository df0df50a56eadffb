#pragma once
// The real meshes Zahir's benchmarks run on (../shared/data: scans from 20k to 1.38M faces), for users who
// benchmark their own algorithm on the same inputs as the library's rows (examples/benchmark_family): where the
// data is, each mesh loaded once, and nullptr where it is absent so a benchmark can skip instead of failing.

#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::bench {

/// One mesh of the shared data: a short name, its path under the data folder, and its face count (as loaded).
struct SharedMesh {
    std::string_view name;
    std::string_view path;
    std::size_t faces;
};

/// The meshes issue 16 compared with RTSC on: two scans of the Stanford bunny and armadillo, a head, and the
/// 1.38M-face armadillo (binary PLY), smallest first.
inline constexpr std::array<SharedMesh, 4> shared_meshes{{
    {"max-planck", "static/maxplanck/max-planck.obj", 19'996},
    {"bunny_pmp", "static/bunny/bunny_pmp.off", 69'666},
    {"armadillo_libigl", "static/armadillo/armadillo_libigl.obj", 86'482},
    {"armadillo_loop2", "static/armadillo/armadillo_loop2.ply", 1'383'712},
}};

/// The shared data folder: $ZAHIR_SHARED_DATA if set, else the first of shared/data in the working folder or one of
/// its four parents (a build folder sits inside the checkout, the checkout beside shared/); empty if none.
inline std::filesystem::path shared_data_dir() {
    if (const char* env = std::getenv("ZAHIR_SHARED_DATA"); env && *env) return env;
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::current_path(ec);
    for (int up = 0; up < 5 && !ec; ++up, dir = dir.parent_path()) {
        const auto candidate = dir / "shared" / "data";
        std::error_code absent;  // a missing candidate is the common case, not an error
        if (std::filesystem::is_directory(candidate, absent)) return candidate;
        if (dir == dir.parent_path()) break;
    }
    return {};
}

/// The named shared mesh (SharedMesh::name, or any path), loaded once per process; nullptr when it is absent.
/// A file that is there but does not load throws the loader's error: a benchmark must not skip a broken input.
inline const StaticSurface* shared_surface(std::string_view name_or_path) {
    static std::map<std::string, std::unique_ptr<StaticSurface>, std::less<>> cache;
    if (const auto it = cache.find(name_or_path); it != cache.end()) return it->second.get();
    std::filesystem::path path{std::string(name_or_path)};
    for (const SharedMesh& m : shared_meshes)
        if (m.name == name_or_path) {
            const auto dir = shared_data_dir();
            path = dir.empty() ? std::filesystem::path{} : dir / m.path;
        }
    std::unique_ptr<StaticSurface> s;
    if (!path.empty() && std::filesystem::exists(path))
        s = std::make_unique<StaticSurface>(std::move(io::load_surface(path).surface));
    return cache.emplace(std::string(name_or_path), std::move(s)).first->second.get();
}

}  // namespace zahir::bench
