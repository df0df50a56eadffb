#pragma once
// zahir lines: line drawings of a mesh for one view, as JSON or SVG (the command: lines.cpp).

#include <span>
#include <string>
#include <string_view>

#include "instant_input.hpp"
#include "line_options.hpp"
#include "view_options.hpp"

namespace zahir::cli {

inline const std::string lines_help = std::string(R"(usage: zahir lines [options] FILE -o OUT.json|OUT.svg

FILE is a mesh (.obj, .off, .ply, .stl), or an animated model (.md2, .gltf/.glb with a skin, a folder of
frame files) at one instant (--animation, --time). Extracts line families for one view, each polyline
chained across the mesh (open or closed), and writes
  .json  {"eye", "feature_size", "bounding_sphere", "lines": [{"type", "closed", "points": [[x, y, z], ...],
         "visible": [bool, ...]}]}, points in object space;
  .svg   the lines' strokes as zahir render --lines draws them (the same curves, widths and visibility, for
         the same options), filled ribbons grouped by family.

options:
  -o, --output PATH       where to write (.json or .svg; - for standard output, JSON unless --format svg)
  --format json|svg       the output's format (default: PATH's extension)
  (--lines defaults to silhouette,boundary)
)") + std::string(line_families_help) +
                                      std::string(instant_help) + std::string(orient_help) + std::string(up_axis_help) +
                                      R"(
  The camera is zahir render's (the same options and defaults give the same view); --size is the SVG's.
)" + std::string(view_help) + R"(
  --force                 replace OUT if it exists
  --print-pipeline        print the pipeline file (zahir run) that writes the same bytes, and write nothing
  -h, --help              this text
)";

/// What `zahir lines` writes for a surface (`ext` ".json" or ".svg"), and how many polylines and points it has.
struct LinesText {
    std::string text;
    std::size_t polylines = 0, points = 0;
};

/// The text `zahir lines` writes for `s` (zahir run writes it too). Defined in lines.cpp for the surfaces
/// visit_instant gives: StaticSurface, SkinnedSurface<LinearBlend> and LinearKeyframes.
template <class S>
LinesText lines_text(const S& s, const LineOptions& line_options, const ViewOptions& view_options,
                     const std::string& ext);

/// zahir lines: the exit code.
int run_lines(std::span<const std::string_view> argv);

}  // namespace zahir::cli
