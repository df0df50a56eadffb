// Animated GIF writer: LZW against a hand-worked stream and an independent decoder written here, palettes, and
// whole files decoded (extensions, delays, disposal, transparency) back to the frames given.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/io/gif.hpp"

using namespace zahir;
using zahir::test::TempDir;

namespace {

/// GIF LZW decoding as GIF89a appendix F describes it, written from the decoder's side: the table grows by one
/// entry per code after the first, codes widen when the table reaches 2^size, a clear code resets. Fails the
/// test on a code the table cannot have.
std::vector<std::uint8_t> lzw_decode(const std::vector<std::uint8_t>& data, int min_code_size) {
    const int clear = 1 << min_code_size, end_code = clear + 1;
    std::vector<std::vector<std::uint8_t>> table;
    const auto reset = [&] {
        table.assign(std::size_t(clear + 2), {});
        for (int i = 0; i < clear; ++i) table[std::size_t(i)] = {std::uint8_t(i)};
    };
    reset();
    int size = min_code_size + 1, old = -1;
    std::size_t bit = 0;
    std::vector<std::uint8_t> out;
    for (;;) {
        if (bit + std::size_t(size) > 8 * data.size()) {
            FAIL("LZW data ends without an end code");
            break;
        }
        int code = 0;
        for (int k = 0; k < size; ++k, ++bit) code |= ((data[bit / 8] >> (bit % 8)) & 1) << k;
        if (code == clear) {
            reset();
            size = min_code_size + 1;
            old = -1;
            continue;
        }
        if (code == end_code) break;
        std::vector<std::uint8_t> entry;
        if (old < 0) {
            REQUIRE(code < clear);
            entry = table[std::size_t(code)];
        } else {
            if (code < int(table.size())) entry = table[std::size_t(code)];
            else if (code == int(table.size()))
                entry = table[std::size_t(old)], entry.push_back(table[std::size_t(old)][0]);
            else FAIL("LZW code " << code << " beyond the table of " << table.size());
            if (table.size() < 4096) {
                std::vector<std::uint8_t> added = table[std::size_t(old)];
                added.push_back(entry[0]);
                table.push_back(std::move(added));
                if (table.size() == (std::size_t(1) << size) && size < 12) ++size;
            }
        }
        out.insert(out.end(), entry.begin(), entry.end());
        old = code;
    }
    return out;
}

/// Joins data sub-blocks starting at `at` (a length byte, that many bytes, ..., a zero), moving `at` past them.
std::vector<std::uint8_t> sub_blocks(const std::vector<std::uint8_t>& b, std::size_t& at) {
    std::vector<std::uint8_t> out;
    for (;;) {
        REQUIRE(at < b.size());
        const std::size_t n = b[at++];
        if (n == 0) return out;
        REQUIRE(at + n <= b.size());
        out.insert(out.end(), b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + n));
        at += n;
    }
}

struct GifFrameInfo {
    int x, y, w, h, delay, disposal;
    bool transparent;
    int table_entries;
};

struct DecodedGif {
    int width = 0, height = 0, loops = -1;
    std::vector<Image> frames;  // the canvas after each frame, transparent where nothing was drawn
    std::vector<GifFrameInfo> info;
};

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A GIF89a reader for what a writer may emit: global or local tables, graphic control and application
/// extensions, disposal 0-2 composed on an RGBA canvas that starts transparent.
DecodedGif decode_gif(const std::vector<std::uint8_t>& b) {
    DecodedGif g;
    REQUIRE(b.size() >= 13);
    REQUIRE(std::string(b.begin(), b.begin() + 6) == "GIF89a");
    const auto le16 = [&](std::size_t at) { return int(b[at]) | int(b[at + 1]) << 8; };
    g.width = le16(6), g.height = le16(8);
    std::size_t at = 13;
    std::vector<std::array<std::uint8_t, 3>> global;
    if (b[10] & 0x80) {
        const std::size_t n = std::size_t(1) << ((b[10] & 7) + 1);
        for (std::size_t i = 0; i < n; ++i, at += 3) global.push_back({b[at], b[at + 1], b[at + 2]});
    }
    Image canvas(g.width, g.height);
    int delay = 0, disposal = 0, transparent_index = -1;
    for (;;) {
        REQUIRE(at < b.size());
        const std::uint8_t kind = b[at++];
        if (kind == 0x3B) break;
        if (kind == 0x21) {
            const std::uint8_t label = b[at++];
            if (label == 0xF9) {
                REQUIRE(b[at] == 4);
                disposal = b[at + 1] >> 2 & 7;
                delay = le16(at + 2);
                transparent_index = (b[at + 1] & 1) ? b[at + 4] : -1;
                at += 5;
                REQUIRE(b[at++] == 0);
            } else if (label == 0xFF) {
                REQUIRE(b[at] == 11);
                const std::string id(b.begin() + std::ptrdiff_t(at + 1), b.begin() + std::ptrdiff_t(at + 12));
                at += 12;
                const auto data = sub_blocks(b, at);
                if (id == "NETSCAPE2.0") {
                    REQUIRE(data.size() == 3);
                    CHECK(data[0] == 1);
                    g.loops = int(data[1]) | int(data[2]) << 8;
                }
            } else {
                (void)sub_blocks(b, at);
            }
            continue;
        }
        REQUIRE(kind == 0x2C);
        GifFrameInfo f{le16(at), le16(at + 2), le16(at + 4), le16(at + 6), delay, disposal, transparent_index >= 0, 0};
        const std::uint8_t packed = b[at + 8];
        at += 9;
        REQUIRE(f.x + f.w <= g.width);
        REQUIRE(f.y + f.h <= g.height);
        CHECK((packed & 0x40) == 0);  // not interlaced
        std::vector<std::array<std::uint8_t, 3>> table = global;
        if (packed & 0x80) {
            table.clear();
            const std::size_t n = std::size_t(1) << ((packed & 7) + 1);
            for (std::size_t i = 0; i < n; ++i, at += 3) table.push_back({b[at], b[at + 1], b[at + 2]});
        }
        f.table_entries = int(table.size());
        const int min_code_size = b[at++];
        const auto indices = lzw_decode(sub_blocks(b, at), min_code_size);
        REQUIRE(indices.size() == std::size_t(f.w) * std::size_t(f.h));
        for (int y = 0; y < f.h; ++y)
            for (int x = 0; x < f.w; ++x) {
                const int i = indices[std::size_t(y) * std::size_t(f.w) + std::size_t(x)];
                if (i == transparent_index) continue;
                REQUIRE(i < int(table.size()));
                std::uint8_t* p = canvas.pixel(f.x + x, f.y + y);
                p[0] = table[std::size_t(i)][0], p[1] = table[std::size_t(i)][1], p[2] = table[std::size_t(i)][2],
                p[3] = 255;
            }
        g.frames.push_back(canvas);
        g.info.push_back(f);
        if (disposal == 2)
            for (int y = f.y; y < f.y + f.h; ++y)
                for (int x = f.x; x < f.x + f.w; ++x) std::fill_n(canvas.pixel(x, y), 4, std::uint8_t{0});
        delay = 0, disposal = 0, transparent_index = -1;
    }
    CHECK(at == b.size());
    return g;
}

/// A frame of at most 6 x 6 x 6 = 216 colours: a moving square over a colour grid.
Image grid_frame(int w, int h, int k) {
    Image im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = im.pixel(x, y);
            p[0] = std::uint8_t(51 * (x % 6)), p[1] = std::uint8_t(51 * (y % 6)),
            p[2] = std::uint8_t(51 * ((x + y) / 7 % 6));
            p[3] = 255;
            if (x >= 3 + 4 * k && x < 10 + 4 * k && y >= 5 && y < 12) p[0] = 255, p[1] = 255, p[2] = 255;
        }
    return im;
}

}  // namespace

TEST_CASE("GIF LZW: a hand-worked stream, and round trips through an independent decoder") {
    // Four zeros, minimum code size 2 (clear 4, end 5, first free code 6, 3-bit codes): clear, 0, 6 (= "00",
    // added after the first 0), 0, end -> 100 000 110 000 101 packed from the low bit = 0x5184.
    CHECK(io::detail::gif_lzw(std::vector<std::uint8_t>{0, 0, 0, 0}, 2) == std::vector<std::uint8_t>{2, 0x84, 0x51, 0});
    // An empty image is a clear and an end code.
    CHECK(lzw_decode(std::vector<std::uint8_t>{0x2C, 0}, 2).empty());
    const auto empty = io::detail::gif_lzw(std::vector<std::uint8_t>{}, 2);
    CHECK(lzw_decode(std::vector<std::uint8_t>(empty.begin() + 1, empty.end() - 1), 2).empty());

    std::mt19937 rng(7);
    for (int min_code_size = 2; min_code_size <= 8; ++min_code_size) {
        const int alphabet = 1 << min_code_size;
        // Random symbols (the table fills: clear codes mid-stream), long runs (codes grow to 12 bits on long
        // strings), and a mix, over lengths around the table's size.
        for (const std::size_t n :
             {std::size_t{1}, std::size_t{2}, std::size_t{777}, std::size_t{4096}, std::size_t{60000}}) {
            std::vector<std::uint8_t> random(n), runs(n), mixed(n);
            for (std::size_t i = 0; i < n; ++i) {
                random[i] = std::uint8_t(rng() % unsigned(alphabet));
                runs[i] = std::uint8_t((i / 1000) % unsigned(alphabet));
                mixed[i] = std::uint8_t(i % 3 == 0 ? rng() % unsigned(alphabet) : (i / 50) % unsigned(alphabet));
            }
            for (const auto* in : {&random, &runs, &mixed}) {
                const auto blocks = io::detail::gif_lzw(*in, min_code_size);
                std::size_t at = 0;
                const auto data = sub_blocks(blocks, at);
                CHECK(at == blocks.size());
                REQUIRE(lzw_decode(data, min_code_size) == *in);
            }
        }
    }
}

TEST_CASE("GIF palette: exact for 256 colours or fewer, median cut within a stated error for more") {
    std::vector<std::uint32_t> few;
    for (std::uint32_t c = 0; c < 256; ++c)
        few.push_back(c * 0x010203u % 0xFFFFFFu), few.push_back(c * 0x010203u % 0xFFFFFFu);
    const auto exact = io::detail::gif_palette(few, 256);
    CHECK(exact.entries.size() == 256);
    for (const std::uint32_t c : few) {
        const auto& e = exact.entries[exact.lookup(c)];
        REQUIRE((std::uint32_t(e[0]) << 16 | std::uint32_t(e[1]) << 8 | e[2]) == c);
    }
    // 4096 colours evenly over a 64 x 64 grid of red and green (steps of 4), blue fixed: 256 boxes of 16 colours
    // each, 4 x 4 grid steps at best, so a colour is at most 1.5 steps (6 levels) from its box's mean on each
    // axis; median cut's boxes are near that. Tolerance: 8 levels on any channel, mean 3.5 over all colours.
    std::vector<std::uint32_t> many;
    for (std::uint32_t r = 0; r < 64; ++r)
        for (std::uint32_t g = 0; g < 64; ++g) many.push_back((4 * r) << 16 | (4 * g) << 8 | 128);
    const auto cut = io::detail::gif_palette(many, 256);
    CHECK(cut.entries.size() == 256);
    int worst = 0;
    double sum = 0.0;
    for (const std::uint32_t c : many) {
        const auto& e = cut.entries[cut.lookup(c)];
        const int d[3] = {std::abs(int(c >> 16) - e[0]), std::abs(int(c >> 8 & 0xFF) - e[1]),
                          std::abs(int(c & 0xFF) - e[2])};
        worst = std::max({worst, d[0], d[1], d[2]});
        sum += (d[0] + d[1] + d[2]) / 3.0;
    }
    MESSAGE("median cut, 4096 colours to 256: worst channel error " << worst << ", mean " << sum / double(many.size()));
    CHECK(worst <= 8);
    CHECK(sum / double(many.size()) <= 3.5);
    // Weighted: one colour covering most pixels keeps an entry of its own, exactly.
    std::vector<std::uint32_t> heavy(100000, 0x123456u);
    heavy.insert(heavy.end(), many.begin(), many.end());
    const auto w = io::detail::gif_palette(heavy, 16);
    const auto& e = w.entries[w.lookup(0x123456u)];
    CHECK((std::uint32_t(e[0]) << 16 | std::uint32_t(e[1]) << 8 | e[2]) == 0x123456u);
}

TEST_CASE("GIF: opaque frames decode back exactly, later frames only the changed rectangle, delays from the rate") {
    TempDir dir;
    const auto path = dir.path() / "anim.gif";
    const int w = 37, h = 23;
    {
        io::GifWriter gif(path, w, h, 30.0);
        for (int k = 0; k < 4; ++k) gif.add(grid_frame(w, h, k));
        gif.add(grid_frame(w, h, 3));  // unchanged: a 1 x 1 frame
        gif.finish();
        CHECK_FALSE(gif.transparent());
    }
    const DecodedGif g = decode_gif(read_bytes(path));
    CHECK(g.width == w);
    CHECK(g.height == h);
    CHECK(g.loops == 0);  // forever
    REQUIRE(g.frames.size() == 5);
    for (int k = 0; k < 5; ++k) {
        CAPTURE(k);
        CHECK(g.frames[std::size_t(k)].rgba == grid_frame(w, h, std::min(k, 3)).rgba);
        CHECK(g.info[std::size_t(k)].disposal == 1);
        CHECK_FALSE(g.info[std::size_t(k)].transparent);
        CHECK(g.info[std::size_t(k)].table_entries <= 256);
    }
    // 30 fps in hundredths: round(100 (k+1) / 30) - round(100 k / 30) = 3, 4, 3, 3, 4 (mean 1/30 s).
    CHECK(g.info[0].delay == 3);
    CHECK(g.info[1].delay == 4);
    CHECK(g.info[2].delay == 3);
    CHECK(g.info[3].delay == 3);
    CHECK(g.info[4].delay == 4);
    CHECK(g.info[0].w == w);
    CHECK(g.info[0].h == h);
    // The white square moves 4 pixels right: columns 3 + 4k .. 13 + 4k, rows 5 .. 11 changed.
    CHECK(g.info[1].x == 3);
    CHECK(g.info[1].w == 11);
    CHECK(g.info[1].y == 5);
    CHECK(g.info[1].h == 7);
    CHECK(g.info[4].w == 1);
    CHECK(g.info[4].h == 1);
}

TEST_CASE("GIF: a first frame with transparent pixels makes every frame whole, transparent where alpha < 128") {
    TempDir dir;
    const auto path = dir.path() / "alpha.gif";
    const int w = 20, h = 12;
    const auto frame = [&](int k) {
        Image im = grid_frame(w, h, 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if ((x + 3 * k) % 7 == 0) im.pixel(x, y)[3] = 0;  // transparent stripes that move
                else if (x == 5) im.pixel(x, y)[3] = 200;         // opaque enough: drawn opaque
        return im;
    };
    {
        io::GifWriter gif(path, w, h, 12.5, 3);
        for (int k = 0; k < 3; ++k) gif.add(frame(k));
        gif.finish();
        CHECK(gif.transparent());
    }
    const DecodedGif g = decode_gif(read_bytes(path));
    CHECK(g.loops == 3);
    REQUIRE(g.frames.size() == 3);
    for (int k = 0; k < 3; ++k) {
        CAPTURE(k);
        const auto& info = g.info[std::size_t(k)];
        CHECK(info.disposal == 2);
        CHECK(info.transparent);
        CHECK((info.w == w && info.h == h && info.x == 0 && info.y == 0));
        CHECK(info.delay == 8);  // 12.5 fps: 100 / 12.5 = 8 hundredths exactly
        const Image want = frame(k);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* a = g.frames[std::size_t(k)].pixel(x, y);
                const std::uint8_t* b = want.pixel(x, y);
                if (b[3] < 128) REQUIRE(a[3] == 0);
                else REQUIRE((a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == 255));
            }
    }
}

TEST_CASE("GIF: more than 256 colours in a frame stay within the palette's stated error") {
    TempDir dir;
    const auto path = dir.path() / "smooth.gif";
    Image im(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            std::uint8_t* p = im.pixel(x, y);
            p[0] = std::uint8_t(4 * x), p[1] = std::uint8_t(4 * y), p[2] = 128, p[3] = 255;
        }
    {
        io::GifWriter gif(path, 64, 64, 10.0);
        gif.add(im);
        gif.finish();
    }
    const DecodedGif g = decode_gif(read_bytes(path));
    REQUIRE(g.frames.size() == 1);
    CHECK(g.info[0].delay == 10);
    int worst = 0;
    for (std::size_t i = 0; i < im.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(im.rgba[i]) - g.frames[0].rgba[i]));
    CHECK(worst <= 8);  // the palette test's bound, on the same 4096 colours
}

TEST_CASE("GIF: bad sizes, rates and frames are errors naming the file, and an unfinished file is removed") {
    TempDir dir;
    const auto path = dir.path() / "x.gif";
    CHECK_THROWS_WITH_AS(io::GifWriter(path, 0, 5, 10.0), doctest::Contains("x.gif: GIF size 0x5"), WriteError);
    CHECK_THROWS_WITH_AS(io::GifWriter(path, 70000, 5, 10.0), doctest::Contains("not within 1 to 65535"), WriteError);
    CHECK_THROWS_WITH_AS(io::GifWriter(path, 5, 5, 0.0), doctest::Contains("frame rate"), WriteError);
    CHECK_THROWS_WITH_AS(io::GifWriter(dir.path() / "no" / "x.gif", 5, 5, 10.0), doctest::Contains("cannot write"),
                         WriteError);
    {
        io::GifWriter gif(path, 5, 5, 10.0);
        CHECK_THROWS_WITH_AS(gif.add(Image(4, 5)), doctest::Contains("GIF frame of 4x5 in an animation of 5x5"),
                             WriteError);
        CHECK_THROWS_WITH_AS(gif.finish(), doctest::Contains("at least one frame"), WriteError);
        gif.add(Image(5, 5));
        CHECK_FALSE(std::filesystem::exists(path));  // the frames go to a temporary until finish()
        CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);
    }
    CHECK(std::filesystem::is_empty(dir.path()));  // the temporary is gone too
    CHECK_FALSE(std::filesystem::exists(path));    // not finished: removed
}

TEST_CASE("changed_rectangle bounds exactly the pixels that differ, by colour or with alpha") {
    using io::detail::changed_rectangle;
    Image a(7, 5), b(7, 5);
    CHECK(changed_rectangle(a, b).width == 1);  // nothing differs: a 1 x 1 frame at the origin
    CHECK(changed_rectangle(a, b).x == 0);
    b.pixel(2, 1)[0] = 9;
    b.pixel(5, 3)[2] = 9;
    const io::detail::PixelRect r = changed_rectangle(b, a);
    CHECK(r.x == 2);
    CHECK(r.y == 1);
    CHECK(r.width == 4);
    CHECK(r.height == 3);
    // An alpha-only change counts with 4 channels and not with 3.
    Image c(7, 5);
    c.pixel(6, 4)[3] = 200;
    CHECK(changed_rectangle(c, a, 4).x == 6);
    CHECK(changed_rectangle(c, a, 4).y == 4);
    CHECK(changed_rectangle(c, a, 3).width == 1);
    CHECK(changed_rectangle(c, a, 3).x == 0);
}
