#pragma once
// The models a zahir run has read from one input, while it works on that input: the commands a run calls for
// [[animate]], [[lapped]], [[curvature]] and [[export]] take their copy from here, so a model file is read and
// decoded once per process (and its surface built once per set of load options) however many jobs use it.
// Outside a run's scope nothing is kept: a command run alone loads as it always did.

#include <any>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "zahir/io/gltf.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/md2.hpp"

namespace zahir::cli {

class ModelCache {
public:
    /// Keeps what is loaded while alive (one a process at a time: a run's input); drops it all at the end.
    class Scope {
    public:
        Scope() { ++depth(); }
        ~Scope() {
            if (--depth() == 0) entries().clear();
        }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;
    };

    /// A copy of what `load()` gives for `key`, loading only when the scope has none; `read` says the load
    /// reads a model file (counted in files_read()).
    template <class Load>
    static auto get(const std::string& key, Load&& load, bool read) -> decltype(load()) {
        using T = decltype(load());
        if (depth() == 0) return counted(std::forward<Load>(load), read);
        auto it = entries().find(key);
        if (it == entries().end()) it = entries().emplace(key, std::any(counted(std::forward<Load>(load), read))).first;
        return std::any_cast<const T&>(it->second);
    }

    /// Model files read and decoded by this process (FILE, each frame file of a folder, once per scope).
    static std::size_t& files_read() {
        static std::size_t n = 0;
        return n;
    }

private:
    template <class Load>
    static auto counted(Load&& load, bool read) {
        auto out = load();
        if (read) ++files_read();
        return out;
    }
    static int& depth() {
        static int d = 0;
        return d;
    }
    static std::map<std::string, std::any>& entries() {
        static std::map<std::string, std::any> e;
        return e;
    }
};

/// FILE's polygons (io::load_polygons), read once per run scope.
inline mesh::PolygonSoup cached_polygons(const std::filesystem::path& file) {
    return ModelCache::get(
        "polygons|" + file.string(), [&] { return io::load_polygons(file); }, true);
}

/// FILE as a surface (io::load_surface), built once per run scope and set of options from its polygons.
inline io::LoadedSurface cached_surface(const std::filesystem::path& file, const io::LoadOptions& o) {
    const std::string key = "surface|" + std::to_string(o.weld) + std::to_string(int(o.normals)) +
                            std::to_string(int(o.orient)) + std::to_string(int(o.up_axis)) + "|" + file.string();
    return ModelCache::get(
        key, [&] { return io::surface_from_polygons(cached_polygons(file), file.string(), o); }, false);
}

/// An MD2 file (io::load_md2), read once per run scope and set of options.
inline io::LoadedMd2 cached_md2(const std::filesystem::path& file, const io::Md2Options& o) {
    const std::string key = "md2|" + std::to_string(o.fps) + "|" + std::to_string(int(o.up_axis)) + "|" + file.string();
    return ModelCache::get(
        key, [&] { return io::load_md2(file, o); }, true);
}

/// A glTF file (io::load_gltf), read once per run scope.
inline io::GltfFile cached_gltf(const std::filesystem::path& file) {
    return ModelCache::get(
        "gltf|" + file.string(), [&] { return io::load_gltf(file); }, true);
}

}  // namespace zahir::cli
