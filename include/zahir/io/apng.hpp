#pragma once
// Animated PNG (APNG 1.0, Mozilla; PNG 1.2 chunks and CRC, W3C PNG sec. 5): frames streamed to a file as they are
// rendered. Rows are filtered here (PNG sec. 9, the per-row minimum-sum heuristic) and compressed with
// stb_image_write's zlib (Debian libstb; link zahir::image). Frames after the first hold only the rectangle that
// changed from the frame before (dispose none, blend source), so a still background costs nothing per frame.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <stb_image_write.h>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/io/detail/animation_file.hpp"

// Compiled into libstb (stb_image_write's implementation) but declared by stb_image_write.h only inside that
// implementation; this is its signature there. The result is malloc'd (STBIW_FREE is free).
extern "C" unsigned char* stbi_zlib_compress(unsigned char* data, int data_len, int* out_len, int quality);

namespace zahir::io {

namespace detail {

/// CRC-32 of PNG (ISO 3309, polynomial 0xEDB88320 reflected), table-driven; `crc` continues an earlier one.
inline std::uint32_t png_crc(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t n = 0; n < 256; ++n) {
            std::uint32_t c = n;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[n] = c;
        }
        return t;
    }();
    crc = ~crc;
    for (const std::uint8_t b : bytes) crc = table[(crc ^ b) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

inline void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    out.insert(out.end(), {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)});
}
inline void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.insert(out.end(), {std::uint8_t(v >> 8), std::uint8_t(v)});
}

/// One chunk: length, type, data, CRC over type and data.
inline std::vector<std::uint8_t> png_chunk(std::string_view type, std::span<const std::uint8_t> data) {
    std::vector<std::uint8_t> out;
    out.reserve(data.size() + 12);
    put_u32(out, static_cast<std::uint32_t>(data.size()));
    out.insert(out.end(), type.begin(), type.end());
    out.insert(out.end(), data.begin(), data.end());
    put_u32(out, png_crc(std::span(out).subspan(4)));
    return out;
}

inline int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/// The rectangle [x0, x0 + w) x [y0, y0 + h) of `image` as PNG scanlines (RGBA8), each led by its filter type:
/// for each row the filter (none, sub, up, average, Paeth) whose output has the smallest sum of absolute values
/// taken as signed bytes (the heuristic PNG sec. 12.8 suggests).
inline std::vector<std::uint8_t> filtered_rows(const Image& image, int x0, int y0, int w, int h) {
    const std::size_t stride = std::size_t(w) * 4;
    std::vector<std::uint8_t> out;
    out.reserve((stride + 1) * std::size_t(h));
    std::vector<std::uint8_t> zero(stride, 0), best(stride), trial(stride);
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* row = image.pixel(x0, y0 + y);
        const std::uint8_t* up = y > 0 ? image.pixel(x0, y0 + y - 1) : zero.data();
        std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
        std::uint8_t best_type = 0;
        for (std::uint8_t type = 0; type < 5; ++type) {
            std::uint64_t cost = 0;
            for (std::size_t i = 0; i < stride; ++i) {
                const int a = i >= 4 ? row[i - 4] : 0, b = up[i], c = i >= 4 ? up[i - 4] : 0;
                const int predicted = type == 0   ? 0
                                      : type == 1 ? a
                                      : type == 2 ? b
                                      : type == 3 ? (a + b) / 2
                                                  : paeth(a, b, c);
                trial[i] = std::uint8_t(row[i] - predicted);
                cost += std::uint64_t(std::abs(int(std::int8_t(trial[i]))));
            }
            if (cost < best_cost) best_cost = cost, best_type = type, best.swap(trial);
        }
        out.push_back(best_type);
        out.insert(out.end(), best.begin(), best.end());
    }
    return out;
}

inline std::vector<std::uint8_t> zlib_compress(std::vector<std::uint8_t>& raw, const std::string& file) {
    if (raw.size() > std::size_t(std::numeric_limits<int>::max())) throw WriteError(file + ": APNG frame too large");
    int length = 0;
    unsigned char* z = stbi_zlib_compress(raw.data(), int(raw.size()), &length, 8);
    if (!z) throw WriteError(file + ": zlib compression failed");
    std::vector<std::uint8_t> out(z, z + length);
    std::free(z);
    return out;
}

}  // namespace detail

/// Writes an APNG of `frames` frames of width x height at `fps`, looping `plays` times (0: forever). add() each
/// frame in order, then finish(). The file is written as frames arrive; one that is not finished is removed.
class ApngWriter {
public:
    ApngWriter(std::filesystem::path path, int width, int height, std::size_t frames, double fps,
               std::uint32_t plays = 0)
        : file_(std::move(path), "APNG"), width_(width), height_(height), frames_(frames) {
        if (width <= 0 || height <= 0) throw WriteError(file_.name() + ": APNG size is not positive");
        if (frames == 0 || frames > std::numeric_limits<std::uint32_t>::max())
            throw WriteError(file_.name() + ": an APNG needs 1 to 2^32 - 1 frames");
        if (!(fps > 0.0) || !std::isfinite(fps)) throw WriteError(file_.name() + ": APNG frame rate is not positive");
        // The frame delay as a fraction of a second: 1/fps exactly for whole rates, else milliseconds.
        if (fps == std::floor(fps) && fps <= 65535.0) delay_num_ = 1, delay_den_ = std::uint16_t(fps);
        else delay_num_ = std::uint16_t(std::clamp(std::lround(1000.0 / fps), 1L, 65535L)), delay_den_ = 1000;
        file_.open();
        static constexpr std::uint8_t signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
        write(signature);
        std::vector<std::uint8_t> d;
        detail::put_u32(d, std::uint32_t(width)), detail::put_u32(d, std::uint32_t(height));
        d.insert(d.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, adaptive filters, no interlace
        write(detail::png_chunk("IHDR", d));
        d.clear();
        detail::put_u32(d, std::uint32_t(frames)), detail::put_u32(d, plays);
        write(detail::png_chunk("acTL", d));
    }
    ApngWriter(const ApngWriter&) = delete;
    ApngWriter& operator=(const ApngWriter&) = delete;

    /// Appends the next frame (width x height, like every frame).
    void add(const Image& image) {
        file_.check_frame(image, width_, height_);
        if (added_ == frames_) throw WriteError(file_.name() + ": more APNG frames than announced");
        int x0 = 0, y0 = 0, w = width_, h = height_;
        if (added_ > 0) {
            const detail::PixelRect r = detail::changed_rectangle(image, previous_, 4);
            x0 = r.x, y0 = r.y, w = r.width, h = r.height;
        }
        std::vector<std::uint8_t> d;
        detail::put_u32(d, sequence_++);
        detail::put_u32(d, std::uint32_t(w)), detail::put_u32(d, std::uint32_t(h));
        detail::put_u32(d, std::uint32_t(x0)), detail::put_u32(d, std::uint32_t(y0));
        detail::put_u16(d, delay_num_), detail::put_u16(d, delay_den_);
        d.insert(d.end(), {0, 0});  // dispose none, blend source
        write(detail::png_chunk("fcTL", d));
        auto raw = detail::filtered_rows(image, x0, y0, w, h);
        const auto z = detail::zlib_compress(raw, file_.name());
        if (added_ == 0) {
            write(detail::png_chunk("IDAT", z));  // the default image is the first frame
        } else {
            d.clear();
            detail::put_u32(d, sequence_++);
            d.insert(d.end(), z.begin(), z.end());
            write(detail::png_chunk("fdAT", d));
        }
        previous_ = image;
        ++added_;
    }

    /// Ends the file (IEND). Throws when fewer frames were added than announced.
    void finish() {
        if (added_ != frames_)
            throw WriteError(file_.name() + ": " + std::to_string(added_) + " APNG frames of " +
                             std::to_string(frames_));
        write(detail::png_chunk("IEND", {}));
        file_.close();
    }

    const std::filesystem::path& path() const { return file_.path(); }

private:
    void write(std::span<const std::uint8_t> bytes) { file_.write(bytes); }
    detail::AnimationFile file_;
    int width_, height_;
    std::size_t frames_, added_ = 0;
    std::uint32_t sequence_ = 0;
    std::uint16_t delay_num_ = 1, delay_den_ = 10;
    Image previous_;
};

}  // namespace zahir::io
