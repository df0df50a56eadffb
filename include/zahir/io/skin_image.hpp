#pragma once
// Skin images beside a model, to RGBA8: our decoders for PCX (8-bit, the Quake II format) and uncompressed BMP;
// PNG, JPEG and TGA through stb_image (io/detail/stb_decode.hpp).

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/io/detail/stb_decode.hpp"
#include "zahir/io/detail/text.hpp"

namespace zahir::io {

/// RGBA, 8 bits a channel, rows top to bottom (row 0 is the image's top row, where MD2's t = 0 is).
using SkinImage = Image;

namespace detail {

inline std::uint32_t le_u32(std::string_view d, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(d[at + i]);
    return v;
}
inline std::uint16_t le_u16(std::string_view d, std::size_t at) {
    return static_cast<std::uint16_t>(static_cast<unsigned char>(d[at]) | (static_cast<unsigned char>(d[at + 1]) << 8));
}
inline std::uint8_t byte_at(std::string_view d, std::size_t at) { return static_cast<std::uint8_t>(d[at]); }

// Images larger than this are refused before allocating (a hostile header could ask for gigabytes).
inline constexpr std::uint64_t max_skin_pixels = max_decoded_pixels;

/// BMP: BITMAPINFOHEADER or later, BI_RGB (or BI_BITFIELDS at 32 bits), 8-bit palettised, 24 or 32 bits,
/// bottom-up or top-down (Microsoft, "BITMAPINFOHEADER structure").
inline SkinImage decode_bmp(std::string_view d, const std::string& name) {
    if (d.size() < 54 || d.substr(0, 2) != "BM") throw LoadError(name, "not a BMP file (no 'BM' header)", {}, 0);
    const std::uint32_t pixels_at = le_u32(d, 10), info_size = le_u32(d, 14);
    if (info_size < 40)
        throw LoadError(name, "BMP info header of " + std::to_string(info_size) + " bytes is not supported", {}, 14);
    const auto w = static_cast<std::int32_t>(le_u32(d, 18)), h = static_cast<std::int32_t>(le_u32(d, 22));
    const std::uint16_t bits = le_u16(d, 28);
    const std::uint32_t compression = le_u32(d, 30);
    if (w <= 0 || h == 0 || h == INT32_MIN) throw LoadError(name, "BMP size is not positive", {}, 18);
    const bool bottom_up = h > 0;
    const std::uint64_t height =
        bottom_up ? static_cast<std::uint64_t>(h) : static_cast<std::uint64_t>(-std::int64_t{h});
    if (std::uint64_t(w) * height > max_skin_pixels) throw LoadError(name, "BMP is too large", {}, 18);
    if (bits != 8 && bits != 24 && bits != 32)
        throw LoadError(name, "BMP with " + std::to_string(bits) + " bits per pixel is not supported", {}, 28);
    if (compression != 0 && !(compression == 3 && bits == 32))
        throw LoadError(name, "compressed BMP (method " + std::to_string(compression) + ") is not supported", {}, 30);
    const std::uint64_t stride = (std::uint64_t(w) * bits / 8 + 3) / 4 * 4;
    if (std::uint64_t(pixels_at) + stride * height > d.size())
        throw LoadError(name,
                        "truncated: BMP pixels need " + std::to_string(stride * height) + " bytes from byte " +
                            std::to_string(pixels_at),
                        {}, d.size());
    std::uint32_t palette_size = 0;
    const std::size_t palette_at = 14 + std::size_t{info_size};
    if (bits == 8) {
        palette_size = le_u32(d, 46);
        if (palette_size == 0 || palette_size > 256) palette_size = 256;
        if (palette_at + 4 * std::size_t{palette_size} > pixels_at)
            throw LoadError(name, "BMP palette overlaps the pixels", {}, palette_at);
    }
    SkinImage img(w, static_cast<int>(height));
    for (std::uint64_t y = 0; y < height; ++y) {
        const std::size_t row = pixels_at + (bottom_up ? height - 1 - y : y) * stride;
        for (std::int32_t x = 0; x < w; ++x) {
            std::uint8_t* out = &img.rgba[(y * std::size_t(w) + x) * 4];
            if (bits == 8) {
                const std::uint8_t i = byte_at(d, row + x);
                if (i >= palette_size)
                    throw LoadError(
                        name,
                        "BMP pixel uses palette entry " + std::to_string(i) + " of " + std::to_string(palette_size), {},
                        row + x);
                const std::size_t p = palette_at + 4 * std::size_t{i};  // blue, green, red, reserved
                out[0] = byte_at(d, p + 2), out[1] = byte_at(d, p + 1), out[2] = byte_at(d, p), out[3] = 255;
            } else {
                const std::size_t p = row + std::size_t(x) * (bits / 8);
                out[0] = byte_at(d, p + 2), out[1] = byte_at(d, p + 1), out[2] = byte_at(d, p);
                out[3] = bits == 32 ? byte_at(d, p + 3) : 255;
            }
        }
    }
    return img;
}

/// PCX (ZSoft, "PCX Technical Reference"): version 5, run-length encoded, 8 bits a pixel with one plane and the
/// 256-colour palette after a 0x0C byte at the end (Quake II skins), or three planes of 8-bit RGB.
inline SkinImage decode_pcx(std::string_view d, const std::string& name) {
    if (d.size() < 128 || byte_at(d, 0) != 0x0A)
        throw LoadError(name, "not a PCX file (no 0x0A manufacturer byte)", {}, 0);
    if (byte_at(d, 2) != 1) throw LoadError(name, "PCX without run-length encoding is not supported", {}, 2);
    const int bits = byte_at(d, 3), planes = byte_at(d, 65);
    const int w = le_u16(d, 8) - le_u16(d, 4) + 1, h = le_u16(d, 10) - le_u16(d, 6) + 1;
    const std::size_t bytes_per_line = le_u16(d, 66);
    if (bits != 8 || (planes != 1 && planes != 3))
        throw LoadError(
            name,
            "PCX with " + std::to_string(planes) + " planes of " + std::to_string(bits) + " bits is not supported", {},
            3);
    if (w <= 0 || h <= 0) throw LoadError(name, "PCX size is not positive", {}, 4);
    if (std::uint64_t(w) * std::uint64_t(h) > max_skin_pixels) throw LoadError(name, "PCX is too large", {}, 8);
    if (bytes_per_line < std::size_t(w)) throw LoadError(name, "PCX line is shorter than the image", {}, 66);
    std::size_t end = d.size();
    if (planes == 1) {
        if (d.size() < 128 + 769 || byte_at(d, d.size() - 769) != 0x0C)
            throw LoadError(name, "PCX has no 256-colour palette at its end", {}, d.size() >= 769 ? d.size() - 769 : 0);
        end = d.size() - 769;
    }
    const std::size_t line = bytes_per_line * planes;
    // A run-length byte pair gives at most 63 bytes: the pixel data cannot hold more than 63 bytes per file byte,
    // so a header asking for more (65535 bytes a line, 3 planes, 65536 rows: 12.9 GB) is refused before allocating.
    if (std::uint64_t(line) * std::uint64_t(h) > 63 * std::uint64_t(end - 128))
        throw LoadError(name,
                        "PCX header declares " + std::to_string(line) + " bytes a line for " + std::to_string(h) +
                            " rows, more than the file's " + std::to_string(end) + " bytes can hold",
                        {}, 66);
    std::vector<std::uint8_t> raw(line * std::size_t(h));
    std::size_t at = 128;
    for (std::size_t o = 0; o < raw.size();) {
        if (at >= end) throw LoadError(name, "truncated: PCX pixels end early", {}, at);
        std::uint8_t b = byte_at(d, at++);
        std::size_t run = 1;
        if ((b & 0xC0) == 0xC0) {
            run = b & 0x3F;
            if (at >= end) throw LoadError(name, "truncated: PCX run has no value", {}, at);
            b = byte_at(d, at++);
        }
        for (; run > 0 && o < raw.size(); --run) raw[o++] = b;  // runs may cross lines; extra is dropped
    }
    SkinImage img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* out = &img.rgba[(std::size_t(y) * w + x) * 4];
            const std::size_t r = std::size_t(y) * line + x;
            if (planes == 1) {
                const std::size_t p = d.size() - 768 + 3 * std::size_t{raw[r]};
                out[0] = byte_at(d, p), out[1] = byte_at(d, p + 1), out[2] = byte_at(d, p + 2);
            } else {
                out[0] = raw[r], out[1] = raw[r + bytes_per_line], out[2] = raw[r + 2 * bytes_per_line];
            }
            out[3] = 255;
        }
    return img;
}

}  // namespace detail

/// True for the image formats a skin may be stored in and that Zahir decodes (.pcx, .bmp, .png, .jpg, .jpeg, .tga).
inline bool can_decode_skin(const std::filesystem::path& path) {
    const std::string ext = detail::lowercase(path.extension().string());
    return ext == ".pcx" || ext == ".bmp" || ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga";
}

/// Loads a skin image (PCX, BMP, PNG, JPEG or TGA, by extension). Throws LoadError naming the file, and for PCX
/// and BMP the byte offset where the data is wrong.
inline SkinImage load_skin_image(const std::filesystem::path& path) {
    const std::string data = detail::read_file(path);
    const std::string ext = detail::lowercase(path.extension().string());
    if (ext == ".pcx") return detail::decode_pcx(data, path.string());
    if (ext == ".bmp") return detail::decode_bmp(data, path.string());
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga")
        return detail::decode_stb_image(std::span(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()),
                                        path.string());
    throw LoadError(path.string(),
                    "skin format '" + ext + "' is not decoded by Zahir (it reads .pcx, .bmp, .png, .jpg, .jpeg, .tga)");
}

}  // namespace zahir::io
