#pragma once
// Loading a tonal art map that `zahir tam` wrote: DIR/tam-T-L.png, tone T from 0 (lightest), level L from 0
// (coarsest), grey (255 paper), level L of side finest >> (levels - 1 - L). Each tone's target becomes its
// measured darkness at the finest level; the map has no stroke list (the images are what the shader samples).

#include <filesystem>
#include <string>

#include "zahir/core/error.hpp"
#include "zahir/io/png.hpp"
#include "zahir/npr/tam.hpp"

namespace zahir::npr {

/// The map in `dir` (see above); LoadError naming the file and what is wrong otherwise.
inline TonalArtMap load_tam(const std::filesystem::path& dir) {
    const auto file = [&](int t, int l) {
        return dir / ("tam-" + std::to_string(t) + "-" + std::to_string(l) + ".png");
    };
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw LoadError(dir.string(), "not a folder (a tonal art map that zahir tam wrote)");
    int tones = 0, levels = 0;
    while (tones < 9 && std::filesystem::exists(file(tones, 0), ec)) ++tones;
    while (levels < 13 && std::filesystem::exists(file(0, levels), ec)) ++levels;
    if (tones == 0) throw LoadError(file(0, 0).string(), "missing (the lightest tone's coarsest level)");
    if (tones > 8) throw LoadError(dir.string(), "more than 8 tones");
    std::vector<std::vector<std::vector<float>>> dark(
        static_cast<std::size_t>(tones), std::vector<std::vector<float>>(static_cast<std::size_t>(levels)));
    int finest = 0;
    for (int t = 0; t < tones; ++t)
        for (int l = 0; l < levels; ++l) {
            const auto path = file(t, l);
            if (!std::filesystem::exists(path, ec))
                throw LoadError(path.string(), "missing (every tone needs every level)");
            const Image im = io::read_png(path);
            if (t == 0 && l == levels - 1) finest = im.width;
            if (im.width != im.height) throw LoadError(path.string(), "not square");
            auto& d = dark[std::size_t(t)][std::size_t(l)];
            d.resize(std::size_t(im.width) * std::size_t(im.height));
            for (std::size_t i = 0; i < d.size(); ++i) d[i] = 1.0f - float(im.rgba[4 * i]) / 255.0f;
        }
    TamOptions o;
    o.finest = finest;
    o.levels = levels;
    o.targets.clear();
    for (int t = 0; t < tones; ++t) o.targets.push_back(std::max(detail::mean(dark[std::size_t(t)].back()), 1e-4f));
    for (int t = 0; t < tones; ++t)
        for (int l = 0; l < levels; ++l) {
            const int side = finest >> (levels - 1 - l);
            if (dark[std::size_t(t)][std::size_t(l)].size() != std::size_t(side) * std::size_t(side))
                throw LoadError(file(t, l).string(), "is not " + std::to_string(side) + " pixels square (level " +
                                                         std::to_string(l) + " of a " + std::to_string(finest) +
                                                         " map)");
        }
    try {
        check_tam_options(o);
    } catch (const std::invalid_argument& e) {
        throw LoadError(dir.string(), std::string(e.what()) + " (tones are the finest levels' mean darkness)");
    }
    TonalArtMap tam(o);
    for (int t = 0; t < tones; ++t)
        for (int l = 0; l < levels; ++l) tam.darkness_mut(t, l) = std::move(dark[std::size_t(t)][std::size_t(l)]);
    return tam;
}

}  // namespace zahir::npr
