#pragma once
// Image sizes read from the header, before any decoder allocates: stb_image sizes its buffer from the header and
// decodes first, so an 18-byte TGA claiming 16384 x 16384 cost 2 GB and 10 s before the size was seen. The
// formats are the ones stb_image reads, tried in its order (JPEG, PNG, BMP, GIF, PSD, PNM, then TGA, which has no
// signature); Radiance HDR and Softimage PIC, which no skin or texture uses, are refused.

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>

#include "zahir/core/error.hpp"

namespace zahir::io::detail {

/// Images with more pixels than this are refused before decoding: 2^26 (8192 x 8192), 256 MiB as RGBA.
inline constexpr std::uint64_t max_decoded_pixels = std::uint64_t{1} << 26;

struct ImageSize {
    std::uint64_t width = 0, height = 0;
    std::uint64_t most_pixels = UINT64_MAX;  // what the file's bytes can hold, where the format bounds it
};

namespace image_header {

inline std::uint64_t be(std::span<const std::uint8_t> d, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | d[at + std::size_t(i)];
    return v;
}
inline std::uint64_t le(std::span<const std::uint8_t> d, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | d[at + std::size_t(i)];
    return v;
}

/// JPEG: the first start-of-frame segment (ITU T.81 sec. B.2.2: precision, height, width).
inline std::optional<ImageSize> jpeg(std::span<const std::uint8_t> d) {
    std::size_t at = 2;
    while (at + 4 <= d.size()) {
        if (d[at] != 0xFF) return std::nullopt;
        const std::uint8_t marker = d[at + 1];
        if (marker == 0xFF) {
            ++at;
            continue;
        }  // fill byte
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
            at += 2;
            continue;
        }  // no length
        const std::size_t length = static_cast<std::size_t>(be(d, at + 2, 2));
        const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (sof) {
            if (at + 9 > d.size()) return std::nullopt;
            return ImageSize{be(d, at + 7, 2), be(d, at + 5, 2)};
        }
        if (length < 2) return std::nullopt;
        at += 2 + length;
    }
    return std::nullopt;
}

/// PNM (P5, P6): width, height and maximum as text after the magic, '#' comments allowed.
inline std::optional<ImageSize> pnm(std::span<const std::uint8_t> d) {
    std::size_t at = 2;
    std::uint64_t v[2] = {0, 0};
    for (auto& x : v) {
        while (at < d.size() && (d[at] == ' ' || (d[at] >= '\t' && d[at] <= '\r') || d[at] == '#')) {
            if (d[at] == '#')
                while (at < d.size() && d[at] != '\n') ++at;
            else ++at;
        }
        if (at >= d.size() || d[at] < '0' || d[at] > '9') return std::nullopt;
        for (; at < d.size() && d[at] >= '0' && d[at] <= '9' && x < (std::uint64_t{1} << 31); ++at)
            x = 10 * x + (d[at] - '0');
    }
    return ImageSize{v[0], v[1]};
}

}  // namespace image_header

/// The size an image file's header declares, or nothing when the bytes are none of the formats above.
inline std::optional<ImageSize> image_header_size(std::span<const std::uint8_t> d) {
    using namespace image_header;
    const auto starts = [&](std::initializer_list<std::uint8_t> magic) {
        if (d.size() < magic.size()) return false;
        std::size_t i = 0;
        for (const std::uint8_t m : magic)
            if (d[i++] != m) return false;
        return true;
    };
    if (starts({0xFF, 0xD8})) return jpeg(d);
    if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'}))
        return d.size() >= 24 ? std::optional(ImageSize{be(d, 16, 4), be(d, 20, 4)}) : std::nullopt;
    if (starts({'B', 'M'})) {
        if (d.size() < 26) return std::nullopt;
        if (le(d, 14, 4) == 12) return ImageSize{le(d, 18, 2), le(d, 20, 2)};
        const auto h = static_cast<std::int32_t>(static_cast<std::uint32_t>(le(d, 22, 4)));
        return ImageSize{le(d, 18, 4), h < 0 ? std::uint64_t(-std::int64_t{h}) : std::uint64_t(h)};
    }
    if (starts({'G', 'I', 'F', '8'}))
        return d.size() >= 10 ? std::optional(ImageSize{le(d, 6, 2), le(d, 8, 2)}) : std::nullopt;
    if (starts({'8', 'B', 'P', 'S'}))
        return d.size() >= 22 ? std::optional(ImageSize{be(d, 18, 4), be(d, 14, 4)}) : std::nullopt;
    if (starts({'P', '5'}) || starts({'P', '6'})) return pnm(d);
    // TGA (Truevision TGA 2.0, the 18-byte header): colour-map type 0 or 1, image type 1-3 or 9-11.
    if (d.size() >= 18 && d[1] <= 1 && ((d[2] >= 1 && d[2] <= 3) || (d[2] >= 9 && d[2] <= 11))) {
        // Run-length packets hold at most 128 pixels in two or more bytes; raw pixels take at least one byte.
        const std::uint64_t per_byte = d[2] >= 9 ? 64 : 1;
        return ImageSize{le(d, 12, 2), le(d, 14, 2), per_byte * (d.size() - 18)};
    }
    return std::nullopt;
}

/// Throws LoadError(name, ...) for a size of zero or more than max_decoded_pixels.
inline void check_pixel_count(std::uint64_t width, std::uint64_t height, const std::string& name) {
    if (width == 0 || height == 0) throw LoadError(name, "image header declares a size of zero");
    if (width > max_decoded_pixels || height > max_decoded_pixels || width * height > max_decoded_pixels)
        throw LoadError(name, "image of " + std::to_string(width) + " x " + std::to_string(height) +
                                  " pixels is larger than the " + std::to_string(max_decoded_pixels) +
                                  " pixels Zahir decodes");
}

/// Checks the header's size against max_decoded_pixels before anything is decoded. Throws LoadError(name, ...)
/// for an unknown format, a size of zero, or too many pixels.
inline void check_image_header(std::span<const std::uint8_t> bytes, const std::string& name) {
    const std::optional<ImageSize> s = image_header_size(bytes);
    if (!s) throw LoadError(name, "not a decodable image (no PNG, JPEG, BMP, GIF, PSD, PNM or TGA header)");
    check_pixel_count(s->width, s->height, name);
    if (s->width * s->height > s->most_pixels)
        throw LoadError(name, "image header declares " + std::to_string(s->width) + " x " + std::to_string(s->height) +
                                  " pixels, more than its " + std::to_string(bytes.size()) + " bytes can hold");
}

}  // namespace zahir::io::detail
