#pragma once
// zahir tam: generate a tonal art map (Praun 2001) and write its images as PNG files.

#include <span>
#include <string_view>

namespace zahir::cli {

inline constexpr std::string_view tam_help = R"(usage: zahir tam -o DIR [options]

Generates a tonal art map (Praun, Hoppe, Webb, Finkelstein 2001): hatching images of increasing tone, each with
its own mipmap levels, in which every stroke of a lighter tone is in the darker ones and every stroke of a
coarser level is in the finer ones. Writes DIR/tam-T-L.png (tone T from 0, lightest; level L from 0, coarsest)
and DIR/tam-sheet.png (all of them, tones left to right, finest level on top), and prints the files written.
  -o, --output DIR     the folder to write (created if missing)
  --tones D1,D2,...    target mean darkness of each tone, increasing, each in (0, 0.95), at most 8
                       (default 0.03,0.1,0.2,0.33,0.48,0.63,0.78,0.9)
  --size N             side of the finest level, a power of two (default 256)
  --levels N           levels with their own strokes (default 4: 256, 128, 64, 32)
  --width PX           stroke width in pixels at every level (default 1.6)
  --seed N             the random process's seed (default 1); the same seed gives the same map
  --force              replace existing files (without it, nothing is written if one exists)
  -h, --help           this text
)";

/// zahir tam: the exit code.
int run_tam(std::span<const std::string_view> argv);

}  // namespace zahir::cli
