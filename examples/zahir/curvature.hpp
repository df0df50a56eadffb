#pragma once
// zahir curvature: per-vertex principal curvatures, directions and derivative tensor, to CSV or PLY.

#include <span>
#include <string_view>

namespace zahir::cli {

inline constexpr std::string_view curvature_help = R"(usage: zahir curvature [options] FILE -o OUT.csv|OUT.ply

Estimates per-vertex curvature (Rusinkiewicz 2004, Voronoi/mixed area weights) and writes, in the file's
vertex order, the columns
  vertex,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,c0,c1,c2,c3
k1 >= k2 by value; with outward normals a convex surface is positive (unit sphere: k1 = k2 = 1).
d1, d2: unit principal directions, d2 = n x d1. c0..c3: the derivative tensor (C111, C112, C122, C222)
in the (d1, d2) frame. Vertices with no face of positive area get zeros.
OUT.csv: one row per vertex. OUT.ply: the mesh with these as float vertex properties (same names).

options:
  -o, --output PATH      where to write (.csv or .ply; - writes the CSV to standard output); required
  --smooth S             diffusion-smooth curvature and derivatives with width S feature sizes
                         (RTSC's feature size, see 'zahir info')
  --smooth-edges S       the same with width S median edge lengths (RTSC's own default scale)
  --threads N            worker threads (default: all cores)
  --weld                 merge vertices at identical positions before building the mesh
  --orient MODE          auto (default): reverse closed components wound inward; keep; flip
  --up-axis AXIS         the model's up axis, turned to +Y before anything is computed (default y)
  --ascii                write ASCII PLY instead of binary
  --force                replace OUT if it exists
  --print-pipeline       print the pipeline file (zahir run) that writes the same bytes, and write nothing
  -h, --help             this text
)";

/// zahir curvature: the exit code.
int run_curvature(std::span<const std::string_view> argv);

}  // namespace zahir::cli
