// Every writer is atomic: a write that fails part-way (a full disk) throws WriteError naming the file, and leaves
// the previous file as it was and no temporary beside it. The failure is real: the process's file-size limit
// (RLIMIT_FSIZE, SIGXFSZ ignored) makes write() return EFBIG past the first kilobyte, as a full disk returns ENOSPC.

#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "support.hpp"
#include "zahir/io/apng.hpp"
#include "zahir/io/gif.hpp"
#include "zahir/io/lines_json.hpp"
#include "zahir/io/png.hpp"
#include "zahir/io/write_mesh.hpp"
#include "zahir/render/svg.hpp"

using namespace zahir;

namespace {

/// Writes past `bytes` fail (EFBIG) while this lives; the limit and SIGXFSZ's handler are restored after.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        REQUIRE(::getrlimit(RLIMIT_FSIZE, &old_) == 0);
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        const rlimit r{bytes, old_.rlim_max};
        REQUIRE(::setrlimit(RLIMIT_FSIZE, &r) == 0);
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
    }
    FileSizeLimit(const FileSizeLimit&) = delete;
    FileSizeLimit& operator=(const FileSizeLimit&) = delete;

private:
    rlimit old_{};
    void (*old_handler_)(int) = SIG_DFL;
};

/// An image that compresses badly (pseudo-random pixels): its PNG, APNG or GIF is far beyond 1 KB.
Image atomic_writer_noise(int w, int h) {
    Image image(w, h);
    std::uint32_t x = 12345;
    for (auto& b : image.rgba) {
        x = x * 1664525u + 1013904223u;
        b = std::uint8_t(x >> 24);
    }
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

std::vector<std::string> atomic_writer_folder(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
}

}  // namespace

TEST_CASE("Every writer, failing part-way (file-size limit), throws naming the file and keeps the old one") {
    test::TempDir dir;
    const StaticSurface mesh(test::icosphere(3));
    const Image image = atomic_writer_noise(64, 64);
    std::vector<Polyline> lines(1);
    lines[0].family = LineFamily::silhouette;
    for (int i = 0; i < 200; ++i) {
        LinePoint p;
        p.position = Vec3(float(i), 0.5f, 0.25f);
        lines[0].points.push_back(p);
    }
    const std::vector<std::pair<std::string, std::function<void(const std::filesystem::path&)>>> writers = {
        {"x.png", [&](const auto& p) { io::write_png(p, image); }},
        {"x.ply", [&](const auto& p) { io::write_mesh(p, mesh); }},
        {"x.obj", [&](const auto& p) { io::write_mesh(p, mesh); }},
        {"x.off", [&](const auto& p) { io::write_mesh(p, mesh); }},
        {"x.json", [&](const auto& p) { io::write_lines_json(p, lines, Vec3(0.0f, 0.0f, 5.0f), 1.0f, {}); }},
        {"x.svg", [&](const auto& p) { io::write_lines_svg(p, lines, glm::mat4(1.0f), 64, 64); }},
        {"a.png",
         [&](const auto& p) {
             io::ApngWriter apng(p, 64, 64, 2, 10.0);
             apng.add(image), apng.add(atomic_writer_noise(64, 64)), apng.finish();
         }},
        {"a.gif",
         [&](const auto& p) {
             io::GifWriter gif(p, 64, 64, 10.0);
             gif.add(image), gif.finish();
         }},
    };
    for (const auto& [name, write] : writers) {
        CAPTURE(name);
        const auto path = dir.path() / name;
        test::TempDir scratch;  // the writer's folder holds only the old file
        const auto target = scratch.path() / name;
        scratch.write(name, "old contents\n");
        {
            const FileSizeLimit limit(1024);
            const std::string expected = target.string() + ": write failed: File too large";
            CHECK_THROWS_WITH_AS(write(target), doctest::Contains(expected.c_str()), WriteError);
        }
        CHECK(test::read_bytes(target) == "old contents\n");
        CHECK(atomic_writer_folder(scratch.path()) == std::vector<std::string>{name});
        // Without the limit the same writer succeeds, and replaces the file.
        write(path);
        CHECK(std::filesystem::file_size(path) > 1024);
    }
}

TEST_CASE("Writers refuse a path that is a device, a pipe or a folder, and leave it as it is") {
    test::TempDir dir;
    const auto fifo = dir.path() / "pipe.png";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    CHECK_THROWS_WITH_AS(io::write_png(fifo, atomic_writer_noise(4, 4)), doctest::Contains("not a regular file"),
                         WriteError);
    CHECK_THROWS_WITH_AS(io::detail::write_file_atomically(fifo, "x"), doctest::Contains("not a regular file"),
                         WriteError);
    CHECK(std::filesystem::is_fifo(fifo));
    CHECK_THROWS_WITH_AS(io::write_png(dir.path(), atomic_writer_noise(4, 4)), doctest::Contains("is a directory"),
                         WriteError);
    CHECK(atomic_writer_folder(dir.path()) == std::vector<std::string>{"pipe.png"});
}

TEST_CASE("A replaced file keeps its permissions") {
    test::TempDir dir;
    const auto path = dir.write("x.off", "old\n");
    std::filesystem::permissions(path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                           std::filesystem::perms::group_read);
    io::write_mesh(path, StaticSurface(test::icosphere(0)));
    CHECK(std::filesystem::status(path).permissions() ==
          (std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
           std::filesystem::perms::group_read));
    CHECK(test::read_bytes(path).starts_with("OFF\n"));
}
