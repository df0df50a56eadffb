#pragma once
// glTF images: data-URI bytes kept while tinygltf parses, embedded images decoded once their view is checked.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/core/image.hpp"
#include "zahir/io/detail/stb_decode.hpp"
#include "zahir/io/gltf/reader.hpp"

namespace zahir::io {

namespace detail {

/// The image callback tinygltf calls while parsing. It decodes nothing: an external file keeps its path, and
/// the bytes of a data-URI image (tinygltf's own decoded copy, safe to read) are kept for decode_embedded_image.
/// A buffer-view image is read later, after its view is checked against its buffer (tinygltf hands this callback
/// a pointer into the buffer without checking the view's range).
inline bool keep_data_uri_images(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                                 const unsigned char* bytes, int size, void* user) {
    auto& kept = *static_cast<std::map<int, std::vector<std::uint8_t>>*>(user);
    if (image->bufferView < 0 && image->uri.empty() && bytes && size > 0) kept[index].assign(bytes, bytes + size);
    return true;
}

/// The pixels of image `index` when they are in the file (a buffer view or a data URI), decoded by stb_image;
/// nullptr, with a warning, when they cannot be decoded.
inline std::shared_ptr<const Image> decode_embedded_image(const tinygltf::Model& m, std::size_t index,
                                                          const std::map<int, std::vector<std::uint8_t>>& data_uris,
                                                          const std::string& file, std::vector<std::string>& warnings) {
    const auto& im = m.images[index];
    const std::string what = "image " + std::to_string(index) + (im.name.empty() ? "" : " '" + im.name + "'");
    std::span<const std::uint8_t> bytes;
    if (im.bufferView >= 0) {
        const auto v = static_cast<std::size_t>(im.bufferView);
        if (v >= m.bufferViews.size()) {
            warnings.push_back(what + ": buffer view " + std::to_string(v) + " does not exist (no texture)");
            return nullptr;
        }
        const auto& view = m.bufferViews[v];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m.buffers.size() ||
            view.byteOffset > m.buffers[static_cast<std::size_t>(view.buffer)].data.size() ||
            view.byteLength > m.buffers[static_cast<std::size_t>(view.buffer)].data.size() - view.byteOffset) {
            warnings.push_back(what + ": buffer view " + std::to_string(v) + " lies outside its buffer (no texture)");
            return nullptr;
        }
        bytes =
            std::span(m.buffers[static_cast<std::size_t>(view.buffer)].data).subspan(view.byteOffset, view.byteLength);
    } else if (const auto it = data_uris.find(static_cast<int>(index)); it != data_uris.end()) {
        bytes = it->second;
    } else {
        warnings.push_back(what + ": no image data in the file (no texture)");
        return nullptr;
    }
    try {
        return std::make_shared<const Image>(decode_stb_image(bytes, file + " " + what));
    } catch (const LoadError& e) {
        warnings.push_back(what + " (" + (im.mimeType.empty() ? std::string("no MIME type") : im.mimeType) +
                           "): " + e.reason() + " (no texture)");
        return nullptr;
    }
}

}  // namespace detail

}  // namespace zahir::io
