#pragma once
// GL test support: the shared EGL context, a fixture that checks GL errors and leaks after every test case,
// image comparison with stated tolerances, and golden files.

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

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
    int max = 0;             // largest channel difference, 0-255
    double mean = 0.0;       // mean absolute channel difference over every channel of every pixel
    double over = 0.0;       // fraction of pixels with a channel differing by more than the per-pixel tolerance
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

}  // namespace zahir::test
