#pragma once
// zahir lapped: covers a mesh with lapped-texture patches (Praun 2000) and draws them offscreen into a PNG; the
// patches' uvs can be written as an OBJ.

#include <span>
#include <string>
#include <string_view>

#include "render.hpp"

namespace zahir::cli {

inline const std::string lapped_help = std::string(R"(usage: zahir lapped FILE -o OUT.png [--texture PNG] [options]

Covers FILE with lapped-texture patches (Praun, Finkelstein, Hoppe 2000): patches grown from uncovered faces
next to the covered region, each flattened onto the texture by least squares aligned with a tangent field, until every face lies in
some patch's opaque region; each patch then drops the faces a later patch hides; then draws the patches in
order, alpha-blended, offscreen. Prints one JSON line (patches, faces, draws per face, seconds); progress goes
to stderr when it is a terminal.
  -o, --output OUT.png the image to write
  --texture PNG        the patch image; its alpha is the splotch's shape (fully opaque somewhere). An image with
                       no alpha gets the default splotch mask. Default: a built-in splotch of grass-like strokes
                       pointing up its v axis.
  --field FIELD        the texture's up direction: principal (smoothed least-curvature direction, the default),
                       principal-max (most-curving direction), or axis:X,Y,Z (that axis projected onto the surface)
  --scale S            model units one texture width covers (default 0.4 x the bounding sphere's radius)
  --smooth N           smoothing steps of the principal field (default 20)
  --max-stretch B      the distortion bound: each patch face's stretch within [1/B, B] (default 2)
  --seed N             the random seed (default 1); the same seed gives the same patches
  (an animated input at --time: the patches are made on its pose at time 0 and carried by the motion, so
  they stick to the surface: the same faces and uvs at every time)
  --uv-out OUT.obj     also write the patches as an OBJ: each patch's faces, with that patch's corner uvs
  --force              replace existing outputs (an input is never replaced)
  --print-pipeline     print the pipeline file (zahir run) that writes the same files, and write nothing
  -h, --help           this text
)") + std::string(instant_help) + std::string(orient_help) +
                                       std::string(up_axis_help) + std::string(view_help) + std::string(image_help) +
                                       std::string(egl_help);

/// zahir lapped: the exit code.
int run_lapped(std::span<const std::string_view> argv);

}  // namespace zahir::cli
