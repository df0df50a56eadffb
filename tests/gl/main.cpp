// The GL tests' runner: makes the one context the tests share, or skips every test (exit 77, which CTest reports
// as skipped) with the reason when none can be made. ZAHIR_REQUIRE_GL=1 (set in CI) turns the skip into a failure.

#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdlib>
#include <iostream>
#include <string_view>

#include "gl_support.hpp"

int main(int argc, char** argv) {
    bool listing = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        listing = listing || a.starts_with("--list") || a.starts_with("-l") || a.starts_with("--count") || a == "-h" ||
                  a == "--help" || a == "-v" || a == "--version";
    }
    if (!listing) {
        try {
            const auto& caps = zahir::test::gl_backend().capabilities();
            std::cout << "zahir gl tests on " << caps.renderer << " (" << caps.vendor << ", " << caps.version
                      << ", EGL " << caps.platform << ", " << caps.max_samples << " samples)\n";
        } catch (const zahir::gl::ContextError& e) {
            if (const char* require = std::getenv("ZAHIR_REQUIRE_GL"); require && std::string_view(require) == "1") {
                std::cerr << "FAIL: ZAHIR_REQUIRE_GL=1 but no GL context: " << e.what() << "\n";
                return 1;
            }
            std::cout << "SKIP: no GL context: " << e.what() << "\n";
            return 77;
        }
    }
    doctest::Context context(argc, argv);
    return context.run();
}
