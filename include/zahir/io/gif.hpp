#pragma once
// Animated GIF (GIF89a, CompuServe 1990): frames streamed to a file, each with its own median-cut palette
// (Heckbert 1982), LZW-compressed with growing code sizes and clear codes, looping by the NETSCAPE2.0 extension.
//
// Each frame gets a local colour table of at most 256 colours made from that frame's pixels: a frame with 256
// colours or fewer (255 with transparency) is stored exactly; one with more is reduced by median cut and every
// pixel takes the nearest palette colour (no dithering, which would crawl from frame to frame).
// Transparency follows the first frame: when it has a pixel with alpha < 128, every frame is written whole over a
// cleared canvas (disposal "restore to background") with alpha < 128 transparent and the rest opaque. Otherwise
// frames after the first hold only the rectangle that changed (disposal "do not dispose") and alpha is ignored.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/io/detail/animation_file.hpp"

namespace zahir::io {

namespace detail {

/// A frame's colours and the palette index of each: `colours` are 0xRRGGBB, `index[i]` the palette entry of
/// `colours[i]` (sorted, distinct), so a pixel's entry is a binary search away.
struct GifPalette {
    std::vector<std::array<std::uint8_t, 3>> entries;  // at most 256
    std::vector<std::uint32_t> colours;
    std::vector<std::uint8_t> index;

    std::uint8_t lookup(std::uint32_t rgb) const {
        const auto it = std::lower_bound(colours.begin(), colours.end(), rgb);
        return index[std::size_t(it - colours.begin())];
    }
};

/// At most `max_entries` colours for the given 0xRRGGBB pixels: the distinct colours themselves when there are
/// few enough, else median cut (Heckbert 1982): the box whose longest side, squared, times its pixel count is
/// largest is split at the pixel-weighted median of that side, until there are `max_entries` boxes; each entry
/// is its box's pixel-weighted mean, and each colour maps to its nearest entry.
inline GifPalette gif_palette(std::vector<std::uint32_t> pixels, std::size_t max_entries) {
    GifPalette p;
    std::sort(pixels.begin(), pixels.end());
    std::vector<std::uint32_t> counts;
    for (std::size_t i = 0; i < pixels.size();) {
        std::size_t j = i;
        while (j < pixels.size() && pixels[j] == pixels[i]) ++j;
        p.colours.push_back(pixels[i]);
        counts.push_back(std::uint32_t(j - i));
        i = j;
    }
    const auto channel = [](std::uint32_t rgb, int c) { return int(rgb >> (16 - 8 * c) & 0xFFu); };
    if (p.colours.size() <= max_entries) {
        for (std::size_t i = 0; i < p.colours.size(); ++i) {
            const std::uint32_t c = p.colours[i];
            p.entries.push_back(
                {std::uint8_t(channel(c, 0)), std::uint8_t(channel(c, 1)), std::uint8_t(channel(c, 2))});
            p.index.push_back(std::uint8_t(i));
        }
        return p;
    }
    // Boxes are ranges of `order` (indices into colours), split in place.
    std::vector<std::uint32_t> order(p.colours.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
    struct Box {
        std::size_t begin, end;
        int axis;
        double priority;
    };
    const auto make_box = [&](std::size_t begin, std::size_t end) {
        int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
        double population = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
            for (int c = 0; c < 3; ++c) {
                lo[c] = std::min(lo[c], channel(p.colours[order[i]], c));
                hi[c] = std::max(hi[c], channel(p.colours[order[i]], c));
            }
            population += counts[order[i]];
        }
        int axis = 0;
        for (int c = 1; c < 3; ++c)
            if (hi[c] - lo[c] > hi[axis] - lo[axis]) axis = c;
        const double side = hi[axis] - lo[axis];
        return Box{begin, end, axis, end - begin > 1 ? side * side * population : -1.0};
    };
    std::vector<Box> boxes{make_box(0, order.size())};
    while (boxes.size() < max_entries) {
        const auto it = std::max_element(boxes.begin(), boxes.end(),
                                         [](const Box& a, const Box& b) { return a.priority < b.priority; });
        if (it->priority < 0.0) break;  // every box holds one colour
        const Box box = *it;
        std::sort(order.begin() + std::ptrdiff_t(box.begin), order.begin() + std::ptrdiff_t(box.end),
                  [&](std::uint32_t a, std::uint32_t b) {
                      return channel(p.colours[a], box.axis) < channel(p.colours[b], box.axis);
                  });
        double total = 0.0;
        for (std::size_t i = box.begin; i < box.end; ++i) total += counts[order[i]];
        // The weighted median, kept strictly inside the box so that both halves hold a colour.
        std::size_t split = box.begin + 1;
        for (double acc = counts[order[box.begin]]; split < box.end - 1 && acc < 0.5 * total; ++split)
            acc += counts[order[split]];
        *it = make_box(box.begin, split);
        boxes.push_back(make_box(split, box.end));
    }
    for (const Box& box : boxes) {
        double sum[3] = {0, 0, 0}, n = 0;
        for (std::size_t i = box.begin; i < box.end; ++i) {
            for (int c = 0; c < 3; ++c) sum[c] += double(counts[order[i]]) * channel(p.colours[order[i]], c);
            n += counts[order[i]];
        }
        p.entries.push_back({std::uint8_t(std::lround(sum[0] / n)), std::uint8_t(std::lround(sum[1] / n)),
                             std::uint8_t(std::lround(sum[2] / n))});
    }
    p.index.resize(p.colours.size());
    for (std::size_t i = 0; i < p.colours.size(); ++i) {
        int best = 0, best_d = std::numeric_limits<int>::max();
        for (std::size_t e = 0; e < p.entries.size(); ++e) {
            int d = 0;
            for (int c = 0; c < 3; ++c) {
                const int x = channel(p.colours[i], c) - p.entries[e][std::size_t(c)];
                d += x * x;
            }
            if (d < best_d) best_d = d, best = int(e);
        }
        p.index[i] = std::uint8_t(best);
    }
    return p;
}

/// Variable-length LZW as GIF uses it (GIF89a appendix F): codes of min_code_size + 1 bits growing to 12,
/// a clear code first and whenever the 4096-entry table is full, an end code last; packed least significant
/// bit first into data sub-blocks of at most 255 bytes, ending with an empty one.
inline std::vector<std::uint8_t> gif_lzw(std::span<const std::uint8_t> indices, int min_code_size) {
    const int clear = 1 << min_code_size, end_code = clear + 1;
    std::vector<std::uint8_t> bytes;
    std::uint32_t bit_buffer = 0;
    int bit_count = 0;
    int size = min_code_size + 1, next = clear + 2;
    const auto emit = [&](int code) {
        bit_buffer |= std::uint32_t(code) << bit_count;
        bit_count += size;
        while (bit_count >= 8) {
            bytes.push_back(std::uint8_t(bit_buffer & 0xFFu));
            bit_buffer >>= 8;
            bit_count -= 8;
        }
    };
    // child[code * alphabet + symbol]: the code of string(code) + symbol, or 0 (no code is 0 past the roots).
    const std::size_t alphabet = std::size_t(1) << min_code_size;
    std::vector<std::uint16_t> child(4096 * alphabet, 0);
    emit(clear);
    if (!indices.empty()) {
        int prefix = indices[0];
        for (std::size_t i = 1; i < indices.size(); ++i) {
            const std::uint8_t symbol = indices[i];
            std::uint16_t& slot = child[std::size_t(prefix) * alphabet + symbol];
            if (slot != 0) {
                prefix = slot;
                continue;
            }
            emit(prefix);
            if (next < 4096) {
                slot = std::uint16_t(next++);
                // The decoder adds each entry one code later than we do, so it widens its codes when its table
                // reaches 2^size, which is when ours has passed it.
                if (next > (1 << size) && size < 12) ++size;
            } else {
                emit(clear);
                std::fill(child.begin(), child.end(), std::uint16_t{0});
                size = min_code_size + 1;
                next = clear + 2;
            }
            prefix = symbol;
        }
        emit(prefix);
    }
    emit(end_code);
    if (bit_count > 0) bytes.push_back(std::uint8_t(bit_buffer & 0xFFu));
    std::vector<std::uint8_t> out;
    out.reserve(bytes.size() + bytes.size() / 255 + 2);
    for (std::size_t i = 0; i < bytes.size(); i += 255) {
        const std::size_t n = std::min<std::size_t>(255, bytes.size() - i);
        out.push_back(std::uint8_t(n));
        out.insert(out.end(), bytes.begin() + std::ptrdiff_t(i), bytes.begin() + std::ptrdiff_t(i + n));
    }
    out.push_back(0);
    return out;
}

inline void put_le16(std::vector<std::uint8_t>& out, int v) {
    out.push_back(std::uint8_t(v & 0xFF));
    out.push_back(std::uint8_t(v >> 8 & 0xFF));
}

}  // namespace detail

/// Writes an animated GIF of width x height at `fps`, looping `loops` times after the first showing (0: forever).
/// add() each frame in order, then finish(). A GIF delay counts hundredths of a second, so frame k lasts
/// round(100 (k + 1) / fps) - round(100 k / fps) of them: the mean rate is `fps` (browsers slow delays under 2
/// to 10, so rates above 50 fps do not play at their speed). A writer that is not finished removes its file.
class GifWriter {
public:
    GifWriter(std::filesystem::path path, int width, int height, double fps, std::uint16_t loops = 0)
        : file_(std::move(path), "GIF"), width_(width), height_(height), fps_(fps) {
        if (width <= 0 || height <= 0 || width > 65535 || height > 65535)
            throw WriteError(file_.name() + ": GIF size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is not within 1 to 65535");
        if (!(fps > 0.0) || !std::isfinite(fps)) throw WriteError(file_.name() + ": GIF frame rate is not positive");
        file_.open();
        std::vector<std::uint8_t> d{'G', 'I', 'F', '8', '9', 'a'};
        detail::put_le16(d, width), detail::put_le16(d, height);
        d.insert(d.end(), {0x00, 0, 0});  // no global colour table (every frame has its own), background 0, aspect 0
        // NETSCAPE2.0 application extension: sub-block 1 is the loop count.
        d.insert(d.end(), {0x21, 0xFF, 11, 'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0', 3, 1});
        detail::put_le16(d, loops);
        d.push_back(0);
        write(d);
    }
    GifWriter(const GifWriter&) = delete;
    GifWriter& operator=(const GifWriter&) = delete;

    /// Appends the next frame (width x height, like every frame).
    void add(const Image& image) {
        file_.check_frame(image, width_, height_);
        if (added_ == 0) {
            for (std::size_t i = 3; i < image.rgba.size(); i += 4) transparent_ = transparent_ || image.rgba[i] < 128;
        }
        int x0 = 0, y0 = 0, w = width_, h = height_;
        if (added_ > 0 && !transparent_) {
            const detail::PixelRect r = detail::changed_rectangle(image, previous_, 3);
            x0 = r.x, y0 = r.y, w = r.width, h = r.height;
        }
        const auto clear_pixel = [&](int x, int y) { return transparent_ && image.pixel(x, y)[3] < 128; };
        const auto rgb = [&](int x, int y) {
            const std::uint8_t* q = image.pixel(x, y);
            return std::uint32_t(q[0]) << 16 | std::uint32_t(q[1]) << 8 | q[2];
        };
        std::vector<std::uint32_t> pixels;
        pixels.reserve(std::size_t(w) * std::size_t(h));
        for (int y = y0; y < y0 + h; ++y)
            for (int x = x0; x < x0 + w; ++x)
                if (!clear_pixel(x, y)) pixels.push_back(rgb(x, y));
        const detail::GifPalette palette = detail::gif_palette(std::move(pixels), transparent_ ? 255 : 256);
        // The table holds 2^(n + 1) entries, n = 0..7; the transparent index is the one after the colours.
        const std::size_t used = palette.entries.size() + (transparent_ ? 1 : 0);
        int bits = 1;
        while ((std::size_t(1) << bits) < used) ++bits;
        const std::uint8_t transparent_index = std::uint8_t(palette.entries.size());
        std::vector<std::uint8_t> indices;
        indices.reserve(std::size_t(w) * std::size_t(h));
        for (int y = y0; y < y0 + h; ++y)
            for (int x = x0; x < x0 + w; ++x)
                indices.push_back(clear_pixel(x, y) ? transparent_index : palette.lookup(rgb(x, y)));

        std::vector<std::uint8_t> d;
        // Graphic control extension: disposal 2 (restore to background) or 1 (do not dispose), delay, transparency.
        const long long now = std::llround(100.0 * double(added_ + 1) / fps_),
                        before = std::llround(100.0 * double(added_) / fps_);
        const int delay = int(std::clamp(now - before, 0LL, 65535LL));
        d.insert(d.end(), {0x21, 0xF9, 4, std::uint8_t((transparent_ ? 2 : 1) << 2 | (transparent_ ? 1 : 0))});
        detail::put_le16(d, delay);
        d.insert(d.end(), {transparent_ ? transparent_index : std::uint8_t{0}, 0});
        // Image descriptor with a local colour table of 2^bits entries.
        d.push_back(0x2C);
        detail::put_le16(d, x0), detail::put_le16(d, y0), detail::put_le16(d, w), detail::put_le16(d, h);
        d.push_back(std::uint8_t(0x80 | (bits - 1)));
        for (std::size_t e = 0; e < (std::size_t(1) << bits); ++e) {
            const auto c = e < palette.entries.size() ? palette.entries[e] : std::array<std::uint8_t, 3>{0, 0, 0};
            d.insert(d.end(), c.begin(), c.end());
        }
        const int min_code_size = std::max(2, bits);
        d.push_back(std::uint8_t(min_code_size));
        const auto lzw = detail::gif_lzw(indices, min_code_size);
        d.insert(d.end(), lzw.begin(), lzw.end());
        write(d);
        previous_ = image;
        ++added_;
    }

    /// Ends the file (the trailer). Throws when no frame was added.
    void finish() {
        if (added_ == 0) throw WriteError(file_.name() + ": a GIF needs at least one frame");
        const std::uint8_t trailer[] = {0x3B};
        write(trailer);
        file_.close();
    }

    const std::filesystem::path& path() const { return file_.path(); }
    std::size_t frames() const { return added_; }
    /// Whether the frames are written with transparency (the first frame had a pixel with alpha < 128).
    bool transparent() const { return transparent_; }

private:
    void write(std::span<const std::uint8_t> bytes) { file_.write(bytes); }
    detail::AnimationFile file_;
    int width_, height_;
    double fps_;
    std::size_t added_ = 0;
    bool transparent_ = false;
    Image previous_;
};

}  // namespace zahir::io
