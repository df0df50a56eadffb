#pragma once
// Image: 8-bit RGBA pixels, rows top to bottom, as PNG files and texture uploads use them.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace zahir {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4, first row at the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * h * 4, 0) {}

    std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * width + x) * 4; }
    const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (std::size_t(y) * width + x) * 4; }
};

/// The same pixels with rows in the other order (GL reads and uploads bottom-up).
inline std::vector<std::uint8_t> flip_rows(std::span<const std::uint8_t> rows, int width, int height) {
    std::vector<std::uint8_t> out(rows.size());
    const std::size_t stride = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y)
        std::copy_n(rows.data() + std::size_t(y) * stride, stride, out.data() + std::size_t(height - 1 - y) * stride);
    return out;
}

}  // namespace zahir
