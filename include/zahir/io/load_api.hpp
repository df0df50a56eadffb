#pragma once
// Loading a mesh file into a StaticSurface: the options, the result and the entry points. Their definitions are
// in io/load_impl.hpp, inline (header-only) or compiled once into zahir_compiled (core/compiled.hpp).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/compiled.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/surface/orientation.hpp"
#include "zahir/surface/static_surface.hpp"
#include "zahir/surface/up_axis.hpp"

namespace zahir::io {

enum class MeshFormat { obj, off, ply, stl };

struct LoadOptions {
    bool weld = false;  // merge vertices at identical positions (changes vertex numbering)
    NormalWeighting normals = NormalWeighting::max1999;
    Orient orient = Orient::automatic;  // inward closed components turned outward (a warning says so)
    UpAxis up_axis = UpAxis::y;         // the file's up axis, turned to +Y before anything else (surface/up_axis.hpp)
};

struct LoadedSurface {
    StaticSurface surface;
    std::vector<std::string> warnings;  // problems that did not stop the load, each one line
    std::size_t welded = 0;             // vertices removed by LoadOptions::weld
    OrientationReport orientation;      // of the faces as the file winds them
    std::size_t reversed_faces = 0;     // by LoadOptions::orient
};

/// By extension, then by content for files without a known extension.
ZAHIR_CORE_INLINE MeshFormat detect_format(const std::filesystem::path& path, std::string_view data);

/// Reads the file's polygons, unchanged (no triangulation, no welding).
ZAHIR_CORE_INLINE mesh::PolygonSoup load_polygons(const std::filesystem::path& path);

/// A loader's polygons as a surface, welded and oriented as `options` ask; `name` (the file) names errors.
/// Throws LoadError when no face is left; reports, never hides, what is dirty.
ZAHIR_CORE_INLINE LoadedSurface surface_from_polygons(mesh::PolygonSoup soup, const std::string& name,
                                                      const LoadOptions& options = {});

/// Loads a mesh file. Throws LoadError when it cannot succeed; reports, never hides, what is dirty.
ZAHIR_CORE_INLINE LoadedSurface load_surface(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace zahir::io
