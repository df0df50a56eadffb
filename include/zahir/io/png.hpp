#pragma once
// PNG files: read_png (any PNG stb_image reads, as 8-bit RGBA) and write_png (8-bit RGBA, alpha kept).
// stb_image and stb_image_write come compiled in Debian's libstb (libstb-dev); link zahir::image.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <stb_image.h>
#include <stb_image_write.h>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/io/detail/image_header.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/io/detail/read_file.hpp"

namespace zahir::io {

/// Loads an image file (PNG, and the JPEG/TGA/BMP that stb_image also reads) as 8-bit RGBA, top row first.
/// The file passes read_file's check (a regular file: a FIFO would block stb for ever) and its header's size is
/// checked against detail::max_decoded_pixels before stb_image decodes (an 8192 x 8192 PNG bomb took 1.1 GB).
inline Image read_png(const std::filesystem::path& path) {
    const std::string bytes = detail::read_file(path, std::uintmax_t{1} << 30);
    const auto* begin = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int size = static_cast<int>(bytes.size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(begin, size, &w, &h, &channels))
        throw LoadError(path.string(), std::string("not a readable image: ") + stbi_failure_reason());
    detail::check_pixel_count(std::uint64_t(std::max(w, 0)), std::uint64_t(std::max(h, 0)), path.string());
    const std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load_from_memory(begin, size, &w, &h, &channels, 4),
                                                         stbi_image_free);
    if (!data) throw LoadError(path.string(), std::string("not a readable image: ") + stbi_failure_reason());
    Image image(w, h);
    std::copy_n(data.get(), image.rgba.size(), image.rgba.begin());
    return image;
}

/// The bytes of `image` as an 8-bit RGBA PNG (stb_image_write's encoder, into memory).
inline std::string encode_png(const Image& image, const std::string& name) {
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != std::size_t(image.width) * image.height * 4)
        throw WriteError(name + ": empty or inconsistent image");
    struct Sink {
        std::string bytes;
        bool failed = false;
    } sink;
    // stb calls back from C: nothing may be thrown through it.
    const auto append = [](void* context, void* data, int size) {
        auto& s = *static_cast<Sink*>(context);
        try {
            s.bytes.append(static_cast<const char*>(data), std::size_t(size));
        } catch (...) {
            s.failed = true;
        }
    };
    if (!stbi_write_png_to_func(append, &sink, image.width, image.height, 4, image.rgba.data(), image.width * 4) ||
        sink.failed)
        throw WriteError(name + ": PNG encoding failed (out of memory?)");
    return std::move(sink.bytes);
}

/// Writes `image` as an 8-bit RGBA PNG, atomically (detail::write_file_atomically): a failed write leaves no
/// partial file. Throws WriteError naming the file when it cannot be written.
inline void write_png(const std::filesystem::path& path, const Image& image) {
    detail::check_writable_path(path);
    detail::write_file_atomically(path, encode_png(image, path.string()));
}

}  // namespace zahir::io
