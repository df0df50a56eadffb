#pragma once
// Tonal art maps (Praun, Hoppe, Webb and Finkelstein 2001, "Real-time hatching", sec. 3-4): hatching images of
// increasing tone, each with its own mipmap levels, generated stroke by stroke so that every stroke of a
// lighter tone is in every darker one and every stroke of a coarser level is in every finer one (nesting).
//
// Choices where the paper is silent or the fact sheet marks a detail unverified (all tested in test_tam.cpp):
// - Tone is mean darkness, 0 white to 1 black, of linear pixel values. Strokes are black ink whose coverage of
//   a pixel (a capsule of `stroke_width` pixels, box-filtered) composites "over": D <- D + c (1 - D).
// - A stroke keeps its width in pixels at every level (the paper's point: strokes keep their size on screen
//   whichever level the hardware picks) and its length as a fraction of the tile, 0.3-1.0 (sec. 4).
// - Goodness of a candidate (sec. 4): the paper sums, over the unfilled images of the column and the levels of
//   an image pyramid kept for each, the darkness the stroke would add, divided by its length. We composite
//   the stroke into each pyramid level as a line of proportionally smaller width, measure the added darkness
//   there as a change of *mean* tone (so each pyramid level weighs the same, not by its pixel count) and stop
//   the pyramid at 8x8. A stroke that lands on strokes, or near them at a coarser scale, adds less: the
//   winner evens out tone at every scale.
// - A level is filled until one more stroke would take its tone further from the target than it is (so it
//   ends within half a stroke's darkness of it), then the next finer level starts from the strokes so far.
// - Candidates: 1000 for the lightest tone down to 100 for the darkest, linearly (sec. 4). Directions: along u
//   for the first `cross_from` tones, along v for the next ones, either for the tones from `both_from` on
//   (the paper's example schedule for cross-hatching), each with a small random tilt.
// - The random process is our own splitmix64 (std:: distributions differ between standard libraries), so a
//   seed gives the same map on every platform.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/core/image.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"

namespace zahir::npr {

struct TamOptions {
    /// Target mean darkness of each tone, lightest first (the paper's figures show 6 tones). The lightest is
    /// close to paper white and the darkest, cross-hatched, close to black, so a picture's lit side can be nearly
    /// white and its shadow nearly black; the steps between them grow with darkness (strokes overlap more).
    std::vector<float> targets{0.03f, 0.1f, 0.2f, 0.33f, 0.48f, 0.63f, 0.78f, 0.9f};
    int finest = 256;                            // side of the finest level, a power of two (the paper: 256)
    int levels = 4;                              // levels with their own strokes: finest, finest / 2, ...
    float stroke_width = 1.6f;                   // pixels, at every level
    float min_length = 0.3f, max_length = 1.0f;  // stroke length as a fraction of the tile (sec. 4)
    float tilt_degrees = 3.0f;                   // largest random deviation from the stroke's axis
    int candidates_light = 1000, candidates_dark = 100;
    int cross_from = 3;  // first tone (0-based) whose new strokes run along v
    int both_from = 5;   // first tone whose new strokes run along u or v at random
    std::uint64_t seed = 1;
    unsigned threads = 0;  // candidate scoring; 0: default_threads() (the map is the same for any count)
};

/// One hatching stroke on the unit torus: a segment through `center`, `length` long (tile widths) at `angle`
/// (radians from the u axis). It is in every image of tone >= `tone` and level >= `level` (0 = coarsest).
struct TamStroke {
    Vec2 center{0.0f};
    float length = 0.0f;
    float angle = 0.0f;
    int tone = 0;
    int level = 0;
};

namespace detail {

/// splitmix64 (Steele, Lea and Flood 2014): tiny, well mixed, the same everywhere.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1), 24 bits (exact in float).
    float uniform() { return float(next() >> 40) / 16777216.0f; }

private:
    std::uint64_t state_;
};

/// Calls visit(index, coverage) for every pixel of a size x size torus that the stroke covers, with a
/// box-filtered coverage for a line `width` pixels wide (a tent of unit width and height `width` when the line
/// is thinner than a pixel, so the covered area stays width x length either way).
template <class Visit>
void rasterize_stroke(const TamStroke& s, int size, float width, Visit&& visit) {
    const float r = float(size);
    const Vec2 dir(std::cos(s.angle), std::sin(s.angle));
    const Vec2 c = s.center * r;
    const Vec2 a = c - dir * (0.5f * s.length * r), b = c + dir * (0.5f * s.length * r);
    const float reach = width >= 1.0f ? 0.5f * width + 0.5f : 1.0f;
    const int x0 = int(std::floor(std::min(a.x, b.x) - reach)), x1 = int(std::ceil(std::max(a.x, b.x) + reach));
    const int y0 = int(std::floor(std::min(a.y, b.y) - reach)), y1 = int(std::ceil(std::max(a.y, b.y) + reach));
    const Vec2 ab = b - a;
    const float len2 = std::max(ab.x * ab.x + ab.y * ab.y, 1e-12f);
    // A stroke as long as the tile would cover its own end twice through the wrap; each pixel counts once.
    const int span_x = std::min(x1 - x0 + 1, size), span_y = std::min(y1 - y0 + 1, size);
    // Per row, only the pixels whose centres can lie within `reach` of the segment: the row's chord through the
    // oriented box (the segment grown by `reach` on every side) that holds the capsule, padded by a pixel.
    // A slanted stroke's bounding box is mostly empty; skipping it leaves the visited pixels with coverage,
    // their order and so the result unchanged.
    const auto wrap = [size](int i) {
        if (i < 0) i += size;
        else if (i >= size) i -= size;
        return i >= 0 && i < size ? i : ((i % size) + size) % size;
    };
    const float beyond = reach * reach * 1.0001f;  // safely above reach^2 whatever the rounding
    const Vec2 side(-dir.y, dir.x);
    const Vec2 box[4] = {a - dir * reach - side * reach, b + dir * reach - side * reach, b + dir * reach + side * reach,
                         a - dir * reach + side * reach};
    for (int y = y0; y < y0 + span_y; ++y) {
        const float yc = float(y) + 0.5f;
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int k = 0; k < 4; ++k) {
            const Vec2 p = box[k], q = box[(k + 1) % 4];
            if ((p.y - yc) * (q.y - yc) > 0.0f) continue;  // this side does not cross the row
            const float x = p.y == q.y ? p.x : p.x + (q.x - p.x) * (yc - p.y) / (q.y - p.y);
            lo = std::min({lo, x, p.y == q.y ? q.x : x});
            hi = std::max({hi, x, p.y == q.y ? q.x : x});
        }
        if (!(lo <= hi)) continue;
        const int xa = std::max(x0, int(std::floor(lo - 0.5f)) - 1);
        const int xb = std::min(x0 + span_x - 1, int(std::ceil(hi - 0.5f)) + 1);
        const std::size_t row = std::size_t(wrap(y)) * std::size_t(size);
        const float aqy = yc - a.y;
        for (int x = xa; x <= xb; ++x) {
            // Scalar floats, the same operations in the same order as the Vec2 form (this loop is most of
            // generate_tam's time, and debug builds do not inline glm's operators).
            const float aqx = (float(x) + 0.5f) - a.x;
            const float t = std::clamp((aqx * ab.x + aqy * ab.y) / len2, 0.0f, 1.0f);
            const float dx = aqx - ab.x * t, dy = aqy - ab.y * t;
            const float d2 = dx * dx + dy * dy;
            if (d2 > beyond) continue;  // dist > reach: no coverage (skips the square root)
            const float dist = std::sqrt(d2);
            const float cov = width >= 1.0f ? std::clamp(0.5f * width + 0.5f - dist, 0.0f, 1.0f)
                                            : width * std::max(0.0f, 1.0f - dist);
            if (cov <= 0.0f) continue;
            visit(row + std::size_t(wrap(x)), cov);
        }
    }
}

/// A 2x2 box filter of a square darkness image.
inline std::vector<float> half(const std::vector<float>& d, int size) {
    const int h = size / 2;
    std::vector<float> out(std::size_t(h) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < h; ++x) {
            const auto at = [&](int xx, int yy) { return d[std::size_t(yy) * size + xx]; };
            out[std::size_t(y) * h + x] =
                0.25f * (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1));
        }
    return out;
}

inline float mean(const std::vector<float>& d) {
    double s = 0.0;
    for (float v : d) s += v;
    return d.empty() ? 0.0f : float(s / double(d.size()));
}

}  // namespace detail

/// A generated tonal art map: its strokes and, per tone and level, the darkness image they make.
class TonalArtMap {
public:
    TonalArtMap() = default;
    TonalArtMap(const TamOptions& o) : options_(o) {
        images_.assign(std::size_t(tones() * levels()), {});
        for (int t = 0; t < tones(); ++t)
            for (int l = 0; l < levels(); ++l) images_[index(t, l)].assign(std::size_t(size(l)) * size(l), 0.0f);
    }

    const TamOptions& options() const { return options_; }
    int tones() const { return int(options_.targets.size()); }
    int levels() const { return options_.levels; }
    /// Side of `level` in pixels (0 is the coarsest).
    int size(int level) const { return options_.finest >> (options_.levels - 1 - level); }
    float target(int tone) const { return options_.targets[std::size_t(tone)]; }
    const std::vector<TamStroke>& strokes() const { return strokes_; }

    /// Darkness per pixel (0 white, 1 black), rows from v = 0, size(level) squared.
    const std::vector<float>& darkness(int tone, int level) const { return images_[index(tone, level)]; }
    /// Mean darkness of one image.
    float tone(int tone, int level) const { return detail::mean(darkness(tone, level)); }

    /// The image of one tone and level as grey RGBA (255 white), alpha 255, first row v = 0.
    Image image(int tone, int level) const {
        const int s = size(level);
        Image out(s, s);
        const auto& d = darkness(tone, level);
        for (std::size_t i = 0; i < d.size(); ++i) {
            const auto g = std::uint8_t(std::lround(255.0f * (1.0f - std::clamp(d[i], 0.0f, 1.0f))));
            std::fill_n(out.rgba.data() + 4 * i, 3, g);
            out.rgba[4 * i + 3] = 255;
        }
        return out;
    }

    /// Every image on one sheet, as the paper's figure 2 lays them out: tones left to right, levels top
    /// (finest) to bottom, `gap` grey pixels between them.
    Image sheet(int gap = 8) const {
        const int f = options_.finest;
        int height = gap;
        for (int l = 0; l < levels(); ++l) height += size(l) + gap;
        Image out(tones() * (f + gap) + gap, height);
        for (std::size_t i = 0; i < out.rgba.size(); ++i) out.rgba[i] = i % 4 == 3 ? 255 : 160;
        for (int t = 0; t < tones(); ++t) {
            int y = gap;
            for (int l = levels() - 1; l >= 0; --l) {
                const Image im = image(t, l);
                for (int r = 0; r < im.height; ++r)
                    std::copy_n(im.pixel(0, r), 4 * im.width, out.pixel(gap + t * (f + gap), y + r));
                y += im.height + gap;
            }
        }
        return out;
    }

    /// Draws every stroke that belongs to (tone, level) into a white image: what `darkness` holds, rebuilt from
    /// the stroke list (tests use it to tie the images to the strokes).
    std::vector<float> render(int tone, int level) const {
        std::vector<float> d(std::size_t(size(level)) * size(level), 0.0f);
        for (const auto& s : strokes_)
            if (s.tone <= tone && s.level <= level) composite(s, level, d);
        return d;
    }

    /// Mipmap levels for a texture whose channels hold up to four tones (`channel_tones[c]`, -1 for white),
    /// finest first, as RGBA8 bytes: the map's own levels, then 2x2 box-filtered ones down to 1x1 (below the
    /// coarsest level strokes would be thinner than a pixel, so those levels only carry the tone).
    std::vector<std::vector<std::uint8_t>> mip_chain(const std::array<int, 4>& channel_tones) const {
        std::vector<std::vector<std::uint8_t>> out;
        std::array<std::vector<float>, 4> channel;
        int s = options_.finest;
        for (int l = levels() - 1; s >= 1; --l, s /= 2) {
            for (int c = 0; c < 4; ++c) {
                if (channel_tones[std::size_t(c)] < 0) channel[std::size_t(c)].assign(std::size_t(s) * s, 0.0f);
                else if (l >= 0) channel[std::size_t(c)] = darkness(channel_tones[std::size_t(c)], l);
                else channel[std::size_t(c)] = detail::half(channel[std::size_t(c)], s * 2);
            }
            std::vector<std::uint8_t> bytes(std::size_t(s) * s * 4);
            for (std::size_t i = 0; i < std::size_t(s) * s; ++i)
                for (std::size_t c = 0; c < 4; ++c)
                    bytes[4 * i + c] =
                        std::uint8_t(std::lround(255.0f * (1.0f - std::clamp(channel[c][i], 0.0f, 1.0f))));
            out.push_back(std::move(bytes));
        }
        return out;
    }

    // Generation (TamGenerator below) fills these.
    std::vector<float>& darkness_mut(int tone, int level) { return images_[index(tone, level)]; }
    void composite(const TamStroke& s, int level, std::vector<float>& d) const {
        detail::rasterize_stroke(s, size(level), options_.stroke_width,
                                 [&](std::size_t i, float c) { d[i] += c * (1.0f - d[i]); });
    }
    void add_stroke(const TamStroke& s) { strokes_.push_back(s); }

private:
    std::size_t index(int tone, int level) const { return std::size_t(tone * levels() + level); }

    TamOptions options_;
    std::vector<TamStroke> strokes_;
    std::vector<std::vector<float>> images_;  // tone-major
};

/// Checks `o` and throws std::invalid_argument saying what is wrong.
inline void check_tam_options(const TamOptions& o) {
    const auto fail = [](const std::string& m) { throw std::invalid_argument("tonal art map: " + m); };
    if (o.targets.empty() || o.targets.size() > 8) fail("1 to 8 tones");
    for (std::size_t i = 0; i < o.targets.size(); ++i) {
        if (!(o.targets[i] > 0.0f && o.targets[i] < 0.95f)) fail("tone targets must lie in (0, 0.95)");
        if (i > 0 && !(o.targets[i] > o.targets[i - 1])) fail("tone targets must increase");
    }
    if (o.finest < 8 || o.finest > 4096 || (o.finest & (o.finest - 1)) != 0)
        fail("finest must be a power of two, 8 to 4096");
    if (o.levels < 1 || (o.finest >> (o.levels - 1)) < 8) fail("levels must leave the coarsest at least 8 pixels");
    if (!(o.stroke_width >= 0.5f && o.stroke_width <= 8.0f)) fail("stroke width must be 0.5 to 8 pixels");
    if (!(o.min_length > 0.0f && o.min_length <= o.max_length && o.max_length <= 1.0f))
        fail("0 < min length <= max length <= 1");
    if (o.candidates_light < 1 || o.candidates_dark < 1) fail("at least one candidate per stroke");
}

/// Generates a tonal art map (Praun 2001, sec. 4): tones light to dark, each starting from the one before;
/// within a tone, levels coarse to fine, each stroke chosen as the best of many random candidates and drawn
/// into its level and every finer one of the tone.
inline TonalArtMap generate_tam(const TamOptions& o = {}) {
    check_tam_options(o);
    TonalArtMap tam(o);
    detail::SplitMix64 rng(o.seed);
    const int tones = tam.tones(), levels = tam.levels();
    constexpr int pyramid_floor = 8;

    for (int t = 0; t < tones; ++t) {
        if (t > 0)
            for (int l = 0; l < levels; ++l) tam.darkness_mut(t, l) = tam.darkness(t - 1, l);
        const float mix = tones > 1 ? float(t) / float(tones - 1) : 0.0f;
        const int candidates = std::max(
            1, int(std::lround(float(o.candidates_light) + mix * float(o.candidates_dark - o.candidates_light))));
        for (int l = 0; l < levels; ++l) {
            // The pyramids of this tone's unfilled images (levels l and finer), rebuilt after each stroke.
            std::vector<std::vector<std::vector<float>>> pyramids(std::size_t(levels - l));
            const auto rebuild = [&](int level) {
                auto& p = pyramids[std::size_t(level - l)];
                p.clear();
                p.push_back(tam.darkness(t, level));
                for (int s = tam.size(level); s / 2 >= pyramid_floor; s /= 2) p.push_back(detail::half(p.back(), s));
            };
            for (int level = l; level < levels; ++level) rebuild(level);

            const auto goodness = [&](const TamStroke& s) {
                double added = 0.0;
                for (int level = l; level < levels; ++level) {
                    const auto& p = pyramids[std::size_t(level - l)];
                    int size = tam.size(level);
                    float width = o.stroke_width;
                    for (const auto& img : p) {
                        double sum = 0.0;
                        detail::rasterize_stroke(s, size, width,
                                                 [&](std::size_t i, float c) { sum += c * (1.0f - img[i]); });
                        added += sum / (double(size) * size);
                        size /= 2;
                        width /= 2.0f;
                    }
                }
                return added / double(s.length);
            };

            while (tam.tone(t, l) < tam.target(t)) {
                // Candidates are drawn in order from the one generator and scored in parallel; the first best
                // wins, so the map does not depend on the thread count.
                std::vector<TamStroke> pool(static_cast<std::size_t>(candidates));
                for (auto& s : pool) {
                    s.center = Vec2(rng.uniform(), rng.uniform());
                    s.length = o.min_length + (o.max_length - o.min_length) * rng.uniform();
                    const bool along_v = t >= o.both_from ? rng.uniform() < 0.5f : t >= o.cross_from;
                    const float tilt =
                        (2.0f * rng.uniform() - 1.0f) * o.tilt_degrees * std::numbers::pi_v<float> / 180.0f;
                    s.angle = (along_v ? 0.5f * std::numbers::pi_v<float> : 0.0f) + tilt;
                    s.tone = t;
                    s.level = l;
                }
                std::vector<double> score(pool.size());
                parallel_for(
                    pool.size(), o.threads,
                    [&](std::size_t b, std::size_t e) {
                        for (std::size_t k = b; k < e; ++k) score[k] = goodness(pool[k]);
                    },
                    16);
                const TamStroke best = pool[std::size_t(std::max_element(score.begin(), score.end()) - score.begin())];
                // Stop when the stroke would overshoot by more than the tone still missing.
                std::vector<float> trial = tam.darkness(t, l);
                tam.composite(best, l, trial);
                const float before = tam.tone(t, l), after = detail::mean(trial);
                if (after - tam.target(t) > tam.target(t) - before) break;
                tam.add_stroke(best);
                for (int level = l; level < levels; ++level) {
                    tam.composite(best, level, tam.darkness_mut(t, level));
                    rebuild(level);
                }
            }
        }
    }
    return tam;
}

}  // namespace zahir::npr
