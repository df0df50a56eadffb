#pragma once
// Time stepping for `zahir animate`: which instants to draw, what each frame file is called, progress on stderr.
// The drawing itself is a callback, so the same loop writes meshes now and rendered images once the renderer does.

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "cli.hpp"

namespace zahir::cli {

/// `count` instants at `fps`: frame i at start + i / fps seconds.
struct FrameSchedule {
    double fps = 24.0;
    std::size_t count = 0;
    double start = 0.0;

    double time(std::size_t i) const { return start + static_cast<double>(i) / fps; }
};

inline constexpr std::size_t max_animation_frames = 100000;

/// The schedule the command line asks for. `fps` defaults to the animation's own rate. Without --duration or
/// --frames, one pass of the animation: a looping one ends one step before it repeats its first frame
/// (duration * fps frames); a clamped one includes its last key (duration * fps + 1 frames).
inline FrameSchedule make_schedule(double animation_duration, bool clamped, double animation_fps,
                                   std::optional<double> fps, std::optional<double> duration,
                                   std::optional<long long> frames) {
    if (duration && frames) throw UsageError("animate: give --duration or --frames, not both");
    FrameSchedule s;
    s.fps = fps.value_or(animation_fps);
    if (!(s.fps > 0.0) || !std::isfinite(s.fps)) throw UsageError("animate: --fps must be a positive number");
    double count = 0;
    if (frames) {
        if (*frames < 1) throw UsageError("animate: --frames must be 1 or more");
        count = static_cast<double>(*frames);
    } else if (duration) {
        if (!(*duration > 0.0) || !std::isfinite(*duration)) throw UsageError("animate: --duration must be positive");
        count = std::max(1.0, std::round(*duration * s.fps));
    } else {
        const double steps = animation_duration * s.fps;
        count = clamped ? std::floor(steps + 1e-9) + 1.0 : std::max(1.0, std::round(steps));
    }
    if (count > static_cast<double>(max_animation_frames))
        throw UsageError("animate: " + std::to_string(static_cast<long long>(count)) + " frames asked for; at most " +
                         std::to_string(max_animation_frames));
    s.count = static_cast<std::size_t>(count);
    return s;
}

/// frame_0000.EXT, with more digits when the count needs them, so names sort in frame order.
inline std::string frame_file_name(std::size_t i, std::size_t count, const std::string& extension) {
    std::size_t digits = 4;
    for (std::size_t n = 10000; n < count; n *= 10) ++digits;
    std::string number = std::to_string(i);
    if (number.size() < digits) number.insert(0, digits - number.size(), '0');
    return "frame_" + number + "." + extension;
}

/// A one-line progress bar, redrawn in place ("\r"), finished with a newline. Silent when disabled.
class ProgressBar {
public:
    ProgressBar(std::ostream& out, std::size_t total, bool enabled) : out_(out), total_(total), enabled_(enabled) {}

    void update(std::size_t done) {
        if (!enabled_ || total_ == 0) return;
        constexpr std::size_t width = 30;
        const std::size_t filled = done * width / total_;
        out_ << "\rzahir: [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
             << total_ << " frames" << std::flush;
        if (done == total_) out_ << "\n";
    }

private:
    std::ostream& out_;
    std::size_t total_;
    bool enabled_;
};

/// Calls `draw(i, t, path)` for each frame of `schedule`, in order, with path = dir/frame_NNNN.EXT; creates dir.
/// Checks every path first (cli::check_output: no input, no existing file without `force`), so a refused run
/// writes nothing. Returns the paths, in frame order.
inline std::vector<std::filesystem::path> run_frames(
    const FrameSchedule& schedule, const std::filesystem::path& dir, const std::string& extension,
    std::span<const std::filesystem::path> inputs, bool force, ProgressBar& progress,
    const std::function<void(std::size_t, double, const std::filesystem::path&)>& draw) {
    std::error_code ec;
    detail::check_output_folder(dir, true);
    std::vector<std::filesystem::path> paths;
    for (std::size_t i = 0; i < schedule.count; ++i) {
        paths.push_back(dir / frame_file_name(i, schedule.count, extension));
        check_output(paths.back(), inputs, force, true);
    }
    std::filesystem::create_directories(dir, ec);
    if (ec) throw UsageError(dir.string() + ": cannot create the folder: " + ec.message());
    for (std::size_t i = 0; i < schedule.count; ++i) {
        draw(i, schedule.time(i), paths[i]);
        progress.update(i + 1);
    }
    return paths;
}

}  // namespace zahir::cli
