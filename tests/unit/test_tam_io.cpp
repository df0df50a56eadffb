// Loading a tonal art map that `zahir tam` wrote (npr/tam_io.hpp): the images come back with their tones, and
// a folder that is not such a map is refused with one line naming the file.

#include <doctest/doctest.h>
#include <glm/glm.hpp>

#include "support.hpp"
#include "zahir/io/png.hpp"
#include "zahir/npr/tam_io.hpp"

using namespace zahir;

namespace {

// What zahir tam writes: DIR/tam-T-L.png for every tone and level.
void write_map(const npr::TonalArtMap& tam, const std::filesystem::path& dir) {
    for (int t = 0; t < tam.tones(); ++t)
        for (int l = 0; l < tam.levels(); ++l)
            io::write_png(dir / ("tam-" + std::to_string(t) + "-" + std::to_string(l) + ".png"), tam.image(t, l));
}

const npr::TonalArtMap& tiny_map() {
    static const npr::TonalArtMap tam = npr::generate_tam(
        {.targets = {0.05f, 0.3f, 0.7f}, .finest = 32, .levels = 2, .candidates_light = 10, .candidates_dark = 5});
    return tam;
}

}  // namespace

TEST_CASE("load_tam: a written map comes back, tones within 8-bit rounding") {
    const test::TempDir dir;
    write_map(tiny_map(), dir.path());
    const npr::TonalArtMap back = npr::load_tam(dir.path());
    REQUIRE(back.tones() == 3);
    REQUIRE(back.levels() == 2);
    CHECK(back.options().finest == 32);
    for (int t = 0; t < 3; ++t) {
        // 8-bit grey: each pixel within half a step, so the mean within 0.5 / 255.
        CHECK(std::abs(back.tone(t, 1) - tiny_map().tone(t, 1)) <= 0.5f / 255.0f + 1e-6f);
        CHECK(back.target(t) == doctest::Approx(back.tone(t, 1)));
    }
}

TEST_CASE("load_tam: refuses a missing folder, a missing level and a level of the wrong size") {
    CHECK_THROWS_AS(npr::load_tam("/nonexistent-zahir-tam"), LoadError);
    const test::TempDir dir;
    CHECK_THROWS_WITH_AS(npr::load_tam(dir.path()), doctest::Contains("tam-0-0.png"), LoadError);
    write_map(tiny_map(), dir.path());
    std::filesystem::remove(dir.path() / "tam-2-1.png");
    CHECK_THROWS_WITH_AS(npr::load_tam(dir.path()), doctest::Contains("tam-2-1.png"), LoadError);
    io::write_png(dir.path() / "tam-2-1.png", tiny_map().image(2, 0));  // 16 pixels where 32 belong
    CHECK_THROWS_WITH_AS(npr::load_tam(dir.path()), doctest::Contains("32 pixels square"), LoadError);
    io::write_png(dir.path() / "tam-2-1.png", Image(32, 16));
    CHECK_THROWS_WITH_AS(npr::load_tam(dir.path()), doctest::Contains("not square"), LoadError);
}
