#pragma once
// Step 1 of load_gltf: the file read once, its container and JSON nesting checked, then parsed by tinygltf
// (images kept undecoded, files read through Zahir's checked reader).

#include <cstdint>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/core/error.hpp"
#include "zahir/io/detail/gltf_files.hpp"
#include "zahir/io/detail/json_depth.hpp"
#include "zahir/io/detail/read_file.hpp"
#include "zahir/io/gltf/glb.hpp"
#include "zahir/io/gltf/images.hpp"

namespace zahir::io {

namespace detail {

/// A parsed glTF file: tinygltf's model, the encoded bytes of its data-URI images, and where it came from.
struct ParsedGltf {
    std::string file;
    bool glb = false;
    tinygltf::Model model;
    std::map<int, std::vector<std::uint8_t>> data_uri_images;  // image index -> encoded bytes
};

/// Reads and parses `path` into `out`. Throws LoadError naming the file.
inline void parse_gltf(const std::filesystem::path& path, ParsedGltf& out) {
    out.file = path.string();
    const std::string& file = out.file;
    const std::string data = read_file(path);
    if (data.empty()) throw LoadError(file, "empty file");
    out.glb = data.size() >= 4 && read_u32(data, 0) == glb_magic;
    const bool glb = out.glb;
    tinygltf::Model& m = out.model;
    auto& data_uri_images = out.data_uri_images;
    {
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(keep_data_uri_images, &data_uri_images);
        loader.SetFsCallbacks(gltf_fs_callbacks());
        std::string err, warn;
        const std::string base = path.parent_path().empty() ? "." : path.parent_path().string();
        bool ok = false;
        try {
            if (glb) {
                const std::size_t length = check_glb(data, file);
                check_json_depth(std::string_view(data).substr(20, read_u32(data, 12)), file);
                ok = loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(data.data()),
                                                 static_cast<unsigned int>(length), base);
            } else {
                check_json_depth(data, file);
                ok = loader.LoadASCIIFromString(&m, &err, &warn, data.data(), static_cast<unsigned int>(data.size()),
                                                base);
            }
        } catch (const LoadError&) {
            throw;
        } catch (const std::exception& e) {
            throw LoadError(file, std::string("glTF parser failed: ") + e.what());
        }
        if (!ok) {
            std::string reason = err.empty() ? warn : err;
            while (!reason.empty() && (reason.back() == '\n' || reason.back() == '\r')) reason.pop_back();
            for (char& c : reason)
                if (c == '\n' || c == '\r') c = ' ';
            throw LoadError(file, "invalid glTF: " + (reason.empty() ? std::string("parser gave no reason") : reason));
        }
    }
}

}  // namespace detail

}  // namespace zahir::io
