#pragma once
// GL test support: the shared EGL context, a fixture that checks GL errors and leaks after every test case,
// image comparison with stated tolerances, and golden files.

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <doctest/doctest.h>

#include "zahir/gl/egl_backend.hpp"
#include "zahir/io/png.hpp"

namespace zahir::test {

/// One context for the whole run (made by main before any test; throws ContextError when there is none).
inline gl::EglBackend& gl_backend() {
    static std::unique_ptr<gl::EglBackend> backend = std::make_unique<gl::EglBackend>();
    return *backend;
}

/// Every GL test case is a TEST_CASE_FIXTURE(GlTest, ...): at its end no GL error flag is raised and every
/// object it made is gone.
struct GlTest {
    gl::EglBackend& b = gl_backend();
    std::size_t live_before = b.live_resources();
    ~GlTest() {
        CHECK_NOTHROW(b.check_error("end of test case"));
        CHECK(b.live_resources() == live_before);
    }
};

inline std::filesystem::path golden_dir() { return std::filesystem::path(ZAHIR_TEST_DATA_DIR) / "golden"; }

struct ImageDifference {
    int max = 0;        // largest channel difference, 0-255
    double mean = 0.0;  // mean absolute channel difference over every channel of every pixel
    double over = 0.0;  // fraction of pixels with a channel differing by more than the per-pixel tolerance
};

inline ImageDifference compare(const Image& a, const Image& b, int per_pixel) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    ImageDifference d;
    std::size_t over = 0;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) {
            const int diff = std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c]));
            worst = std::max(worst, diff);
            sum += diff;
        }
        d.max = std::max(d.max, worst);
        if (worst > per_pixel) ++over;
    }
    d.mean = sum / double(a.rgba.size());
    d.over = double(over) / double(a.rgba.size() / 4);
    return d;
}

/// ZAHIR_UPDATE_GOLDEN=1: the golden tests write this run's images as the new goldens instead of comparing.
inline bool update_golden() {
    const char* e = std::getenv("ZAHIR_UPDATE_GOLDEN");
    return e && std::string_view(e) == "1";
}

/// How far an image may be from its golden: a channel may differ by more than `per_pixel` (0-255) on at most
/// `outliers` of the pixels, and the mean channel difference is at most `mean`. Each test states why its
/// numbers are what they are.
struct GoldenTolerance {
    int per_pixel = 6;
    double outliers = 0.01;
    double mean = 0.75;
};

/// Compares `image` with golden_dir()/name within `tol` (or writes it there under ZAHIR_UPDATE_GOLDEN=1); on a
/// failure this run's image is written to the temporary directory as zahir-failed-NAME and its path printed.
inline void check_golden(const Image& image, const std::string& name, const GoldenTolerance& tol) {
    const auto path = golden_dir() / name;
    if (update_golden()) {
        io::write_png(path, image);
        MESSAGE("wrote " << path.string());
        return;
    }
    REQUIRE_MESSAGE(std::filesystem::exists(path), path.string() << " missing: run with ZAHIR_UPDATE_GOLDEN=1");
    const auto d = compare(image, io::read_png(path), tol.per_pixel);
    CHECK_MESSAGE(d.over <= tol.outliers, name << ": " << d.over * 100 << "% of pixels off by more than "
                                               << tol.per_pixel << " (max " << d.max << ")");
    CHECK_MESSAGE(d.mean <= tol.mean, name << ": mean difference " << d.mean);
    if (d.over > tol.outliers || d.mean > tol.mean) {
        const auto failed = std::filesystem::temp_directory_path() / ("zahir-failed-" + name);
        io::write_png(failed, image);
        MESSAGE("this run's image: " << failed.string());
    }
}

}  // namespace zahir::test
