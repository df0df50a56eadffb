// The time stepping of `zahir animate` (examples/zahir/frame_steps.hpp): schedules, frame names, the frame loop.

#include <sstream>

#include <doctest/doctest.h>

#include "../../examples/zahir/frame_steps.hpp"
#include "support.hpp"

using namespace zahir;
using zahir::cli::UsageError;
using zahir::test::TempDir;

TEST_CASE("Frame schedules: one pass by default, --fps, --duration, --frames") {
    // MD2 "run": 6 keys at 10 fps. Looping, one pass is 0.6 s = 6 frames (frame 6 would repeat frame 0);
    // clamped it lasts 0.5 s and its last key is drawn too: 6 frames.
    auto s = cli::make_schedule(0.6, false, 10.0, {}, {}, {});
    CHECK(s.count == 6);
    CHECK(s.fps == 10.0);
    CHECK(s.time(5) == doctest::Approx(0.5));
    s = cli::make_schedule(0.5, true, 10.0, {}, {}, {});
    CHECK(s.count == 6);
    CHECK(s.time(5) == doctest::Approx(0.5));
    CHECK(cli::make_schedule(0.6, false, 10.0, 30.0, {}, {}).count == 18);
    CHECK(cli::make_schedule(0.6, false, 10.0, 24.0, 2.0, {}).count == 48);
    CHECK(cli::make_schedule(0.6, false, 10.0, {}, {}, 5).count == 5);
    CHECK_THROWS_WITH_AS(cli::make_schedule(0.6, false, 10.0, {}, 1.0, 5), doctest::Contains("not both"), UsageError);
    CHECK_THROWS_AS(cli::make_schedule(0.6, false, 10.0, {}, {}, 0), UsageError);
    CHECK_THROWS_AS(cli::make_schedule(0.6, false, 10.0, -1.0, {}, {}), UsageError);
    CHECK_THROWS_AS(cli::make_schedule(0.6, false, 10.0, {}, -2.0, {}), UsageError);
    CHECK_THROWS_WITH_AS(cli::make_schedule(0.6, false, 10.0, 1e6, 1e3, {}), doctest::Contains("at most"), UsageError);
}

TEST_CASE("Frame file names sort in frame order") {
    CHECK(cli::frame_file_name(3, 10, "png") == "frame_0003.png");
    CHECK(cli::frame_file_name(9999, 10000, "png") == "frame_9999.png");
    CHECK(cli::frame_file_name(5, 10001, "ply") == "frame_00005.ply");
}

TEST_CASE("run_frames: draws each frame in order, refuses before drawing anything, reports progress") {
    TempDir dir;
    const auto out = dir.path() / "frames";
    const cli::FrameSchedule schedule{4.0, 3, 0.0};
    std::ostringstream bar;
    cli::ProgressBar progress(bar, schedule.count, true);
    std::vector<double> times;
    const auto paths = cli::run_frames(schedule, out, "txt", {}, false, progress,
                                       [&](std::size_t i, double t, const std::filesystem::path& p) {
                                           CHECK(i == times.size());
                                           times.push_back(t);
                                           std::ofstream(p) << i;
                                       });
    CHECK(times == std::vector<double>{0.0, 0.25, 0.5});
    REQUIRE(paths.size() == 3);
    CHECK(paths[2] == out / "frame_0002.txt");
    CHECK(bar.str().ends_with("3/3 frames\n"));

    // A second run without --force: refused at the first existing file, and nothing is drawn.
    cli::ProgressBar quiet(bar, schedule.count, false);
    int drawn = 0;
    CHECK_THROWS_WITH_AS(cli::run_frames(schedule, out, "txt", {}, false, quiet,
                                         [&](std::size_t, double, const std::filesystem::path&) { ++drawn; }),
                         doctest::Contains("frame_0000.txt: exists"), UsageError);
    CHECK(drawn == 0);
    cli::run_frames(schedule, out, "txt", {}, true, quiet,
                    [&](std::size_t, double, const std::filesystem::path&) { ++drawn; });
    CHECK(drawn == 3);
}
