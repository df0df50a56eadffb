#pragma once
// The part of an animation frame that changed since the previous one (APNG and GIF write only that).

#include <algorithm>

#include "zahir/io/image.hpp"

namespace zahir::io::detail {

/// A rectangle of pixels: left, top, width, height.
struct PixelRect {
    int x = 0, y = 0, width = 0, height = 0;
};

/// The smallest rectangle holding every pixel whose first `channels` bytes (3: colour, 4: with alpha) differ
/// between two images of the same size; 1 x 1 at the origin when none does (animation formats need a frame).
inline PixelRect changed_rectangle(const Image& now, const Image& before, int channels = 4) {
    int xmin = now.width, ymin = now.height, xmax = -1, ymax = -1;
    for (int y = 0; y < now.height; ++y)
        for (int x = 0; x < now.width; ++x)
            if (!std::equal(now.pixel(x, y), now.pixel(x, y) + channels, before.pixel(x, y))) {
                xmin = std::min(xmin, x), xmax = std::max(xmax, x);
                ymin = std::min(ymin, y), ymax = std::max(ymax, y);
            }
    if (xmax < 0) return {0, 0, 1, 1};
    return {xmin, ymin, xmax - xmin + 1, ymax - ymin + 1};
}

}  // namespace zahir::io::detail
