#pragma once
// What the animation writers (APNG, GIF) share: the file they stream into, and the part of a frame that
// changed since the previous one (both write only that).

#include <algorithm>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/io/detail/output.hpp"

namespace zahir::io::detail {

/// The file an animation is streamed into, frame by frame; `format` ("GIF", "APNG") names it in errors. The
/// frames go to a temporary beside it (OutputFile), renamed over the path by close(): a run that fails or is
/// not closed leaves no partial file, and an existing file stays as it was until the new one is complete.
class AnimationFile {
public:
    AnimationFile(std::filesystem::path path, const char* format) : path_(std::move(path)), format_(format) {}
    AnimationFile(const AnimationFile&) = delete;
    AnimationFile& operator=(const AnimationFile&) = delete;

    const std::filesystem::path& path() const { return path_; }
    /// The path as errors start with it.
    std::string name() const { return path_.string(); }

    /// Starts the file (its temporary). Writers check their arguments first, so bad ones touch no file.
    void open() { out_.emplace(path_); }
    void write(std::span<const std::uint8_t> bytes) { out_->write(bytes); }
    /// Throws unless `image` is width x height with 4 bytes a pixel, like every frame of the animation.
    void check_frame(const Image& image, int width, int height) const {
        if (image.width != width || image.height != height || image.rgba.size() != std::size_t(width) * height * 4)
            throw WriteError(name() + ": " + format_ + " frame of " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " in an animation of " + std::to_string(width) + "x" +
                             std::to_string(height));
    }
    /// Completes the file: from here on it is the path's.
    void close() { out_->commit(); }

private:
    std::filesystem::path path_;
    const char* format_;
    std::optional<OutputFile> out_;
};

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
