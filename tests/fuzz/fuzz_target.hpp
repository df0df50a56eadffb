#pragma once
// What every fuzz target shares. An input either loads or is refused with zahir::LoadError (one line that names
// the file); anything else is a bug that libFuzzer reports and keeps: another exception (std::bad_alloc,
// std::filesystem::filesystem_error, std::invalid_argument from a surface the loader should not have let through),
// a crash, a sanitizer report, a run past -timeout or an allocation past -malloc_limit_mb.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "zahir/core/error.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::fuzz {

inline std::string_view bytes(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `load`; LoadError is the expected refusal, any other exception aborts (libFuzzer saves the input).
template <class Load>
int guarded(Load&& load) {
    try {
        load();
    } catch (const LoadError&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz: not a LoadError: %s\n", e.what());
        std::abort();
    }
    return 0;
}

/// What load_surface does with a file's polygons, and what every command then asks of the surface first:
/// the half-edge build, the bounding sphere (which must end on any input) and the dirty-mesh report.
inline void check_surface(const mesh::PolygonSoup& soup) {
    const StaticSurface surface(soup);
    if (surface.num_faces() == 0) return;
    const auto sphere = surface.bounding_sphere();
    (void)sphere;
    (void)describe_problems(analyze(surface));
}

}  // namespace zahir::fuzz
