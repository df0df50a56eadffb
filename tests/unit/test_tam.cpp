// Tonal art maps (npr/tam.hpp): nesting across tones and levels, tone against target, determinism, the stroke
// schedule, the mipmap chain the shader samples, and refused options.

#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "zahir/npr/tam.hpp"

using namespace zahir;
using namespace zahir::npr;

namespace {

// A smaller map than the default (128 finest, 3 levels, fewer candidates) so the debug build runs it in
// seconds; the algorithm and every check are the same.
TamOptions small_options(std::uint64_t seed = 7) {
    TamOptions o;
    o.finest = 128;
    o.levels = 3;
    o.candidates_light = 60;
    o.candidates_dark = 20;
    o.seed = seed;
    return o;
}

const TonalArtMap& small_map() {
    static const TonalArtMap tam = generate_tam(small_options());
    return tam;
}

}  // namespace

TEST_CASE("tonal art map: every darker tone holds every pixel of ink of the lighter one") {
    const auto& tam = small_map();
    REQUIRE(tam.tones() == 8);
    for (int t = 1; t < tam.tones(); ++t)
        for (int l = 0; l < tam.levels(); ++l) {
            const auto& light = tam.darkness(t - 1, l);
            const auto& dark = tam.darkness(t, l);
            std::size_t lighter = 0;
            // Exact: strokes composite "over", D + c (1 - D) >= D, so ink is only ever added.
            for (std::size_t i = 0; i < light.size(); ++i) lighter += dark[i] < light[i];
            CHECK_MESSAGE(lighter == 0, "tone " << t << " level " << l);
        }
}

TEST_CASE("tonal art map: every stroke is in its own image and in every darker tone and finer level") {
    const auto& tam = small_map();
    REQUIRE(tam.strokes().size() > 50);
    // The images are exactly their strokes drawn (up to float rounding of the compositing order), so the stroke
    // list is what the images hold.
    for (int t = 0; t < tam.tones(); ++t)
        for (int l = 0; l < tam.levels(); ++l) {
            const auto drawn = tam.render(t, l);
            const auto& held = tam.darkness(t, l);
            float worst = 0.0f;
            for (std::size_t i = 0; i < held.size(); ++i) worst = std::max(worst, std::abs(drawn[i] - held[i]));
            CHECK_MESSAGE(worst < 1e-5f, "tone " << t << " level " << l);
        }
    // Each stroke's own coverage is present (the image at least as dark) wherever nesting says it must be.
    std::size_t missing = 0, checked = 0;
    for (const auto& s : tam.strokes())
        for (int t = s.tone; t < tam.tones(); ++t)
            for (int l = s.level; l < tam.levels(); ++l) {
                const auto& d = tam.darkness(t, l);
                npr::detail::rasterize_stroke(s, tam.size(l), tam.options().stroke_width, [&](std::size_t i, float c) {
                    ++checked;
                    missing += d[i] + 1e-6f < c;
                });
            }
    CHECK(checked > 10000);
    CHECK(missing == 0);
}

TEST_CASE("tonal art map: each image's tone is within half the longest stroke of its target") {
    const auto& tam = small_map();
    const auto& o = tam.options();
    for (int t = 0; t < tam.tones(); ++t)
        for (int l = 0; l < tam.levels(); ++l) {
            // A level stops filling when the next stroke would overshoot by more than the tone still missing, so
            // the error is at most half of one stroke's darkness; the longest (max_length tiles, stroke_width
            // pixels, plus its round caps) darkens an image of side s by about (L s + w) w / s^2.
            const float s = float(tam.size(l)), w = o.stroke_width;
            const float tolerance = 0.5f * (o.max_length * s + w) * (w + 1.0f) / (s * s);
            CHECK_MESSAGE(std::abs(tam.tone(t, l) - tam.target(t)) <= tolerance,
                          "tone " << t << " level " << l << ": " << tam.tone(t, l) << " vs " << tam.target(t)
                                  << " (tolerance " << tolerance << ")");
        }
}

TEST_CASE("tonal art map: the same seed gives the same map, another seed another one") {
    const TonalArtMap again = generate_tam(small_options(7));
    const auto& tam = small_map();
    REQUIRE(again.strokes().size() == tam.strokes().size());
    for (std::size_t i = 0; i < tam.strokes().size(); ++i) {
        CHECK(again.strokes()[i].center == tam.strokes()[i].center);
        CHECK(again.strokes()[i].angle == tam.strokes()[i].angle);
    }
    CHECK(again.darkness(5, 2) == tam.darkness(5, 2));
    // Threads only score candidates: one thread gives the same map.
    TamOptions one = small_options(7);
    one.threads = 1;
    CHECK(generate_tam(one).darkness(5, 2) == tam.darkness(5, 2));
    const TonalArtMap other = generate_tam(small_options(8));
    CHECK(other.darkness(0, 2) != tam.darkness(0, 2));
}

TEST_CASE("tonal art map: light tones hatch along u, the middle ones along v, the darkest both ways") {
    const auto& tam = small_map();
    const auto& o = tam.options();
    const float tilt = o.tilt_degrees * std::numbers::pi_v<float> / 180.0f + 1e-6f;
    int along_u = 0, along_v = 0;
    for (const auto& s : tam.strokes()) {
        const bool u = std::abs(s.angle) <= tilt, v = std::abs(s.angle - std::numbers::pi_v<float> / 2) <= tilt;
        CHECK((u || v));
        if (s.tone < o.cross_from) CHECK(u);
        else if (s.tone < o.both_from) CHECK(v);
        else along_u += u, along_v += v;
        CHECK(s.length >= o.min_length);
        CHECK(s.length <= o.max_length);
    }
    CHECK(along_u > 0);
    CHECK(along_v > 0);
}

TEST_CASE("tonal art map: the mipmap chain halves to 1x1 and keeps each tone's mean") {
    const auto& tam = small_map();
    const auto chain = tam.mip_chain({0, 2, 5, -1});
    REQUIRE(chain.size() == 8);  // 128, 64, ..., 1
    for (std::size_t k = 0; k < chain.size(); ++k) CHECK(chain[k].size() == (std::size_t(128) >> k) * (128 >> k) * 4);
    // Level 0 is the finest image itself, channel by channel (lightness, 255 paper).
    const Image finest = tam.image(2, 2);
    for (std::size_t i = 0; i < finest.rgba.size(); i += 4) REQUIRE(chain[0][i + 1] == finest.rgba[i]);
    // Below the map's own levels, 2x2 box filters of the coarsest level's float darkness (they keep its mean),
    // rounded to 8 bits once: the 1x1 level is that mean within 1/255 (half a step of rounding, and float sums).
    // White stays white.
    for (int c = 0; c < 3; ++c) {
        const int tone = std::array{0, 2, 5}[std::size_t(c)];
        const float expected = 255.0f * (1.0f - tam.tone(tone, 0));  // the coarsest map level starts the box filters
        CHECK(std::abs(float(chain.back()[std::size_t(c)]) - expected) <= 1.0f);
    }
    CHECK(chain.back()[3] == 255);
}

TEST_CASE("tonal art map: options that cannot make a map are refused with the reason") {
    TamOptions o;
    o.targets = {0.3f, 0.2f};
    CHECK_THROWS_WITH_AS(generate_tam(o), doctest::Contains("increase"), std::invalid_argument);
    o = {};
    o.finest = 100;
    CHECK_THROWS_WITH_AS(generate_tam(o), doctest::Contains("power of two"), std::invalid_argument);
    o = {};
    o.levels = 7;  // 256 >> 6 = 4 pixels
    CHECK_THROWS_WITH_AS(generate_tam(o), doctest::Contains("at least 8"), std::invalid_argument);
    o = {};
    o.targets.assign(9, 0.5f);
    CHECK_THROWS_AS(generate_tam(o), std::invalid_argument);
}
