#pragma once
// Per-vertex curvature: corner areas, principal curvatures and directions, the derivative tensor, smoothing,
// and the view-dependent radial curvature kr and its derivative Dw kr.
//
// Method: Rusinkiewicz 2004, "Estimating curvatures and their derivatives on triangle meshes" (3DPVT): a
// second fundamental form per face, fitted by least squares to the normal differences along its edges, moved
// into each vertex's tangent frame and averaged with Voronoi / mixed corner areas (Meyer, Desbrun, Schroeder
// and Barr 2003, with the obtuse-triangle split of the fact sheet, sec. 1.1). The derivative tensor C = grad II
// is fitted the same way to differences of II. Radial curvature: DeCarlo, Finkelstein, Rusinkiewicz and
// Santella 2003, "Suggestive contours for conveying shape".
//
// Conventions: with outward normals a convex surface is positive (unit sphere: k1 = k2 = +1). k1 >= k2 by value
// (not by magnitude); d1, d2 are unit, tangent, and d2 = n x d1. The derivative coefficients (a, b, c, d) =
// (C111, C112, C122, C222) are in the (d1, d2) frame, so C(x, x, x) = a x1^3 + 3b x1^2 x2 + 3c x1 x2^2 + d x2^3;
// flipping d1 (and d2) flips all four.
//
// Shape: plain cores over flat arrays (positions, normals, triangles, a vertex-to-corner table) that run in
// parallel over faces or vertices with no shared reductions, so results are identical for any thread count;
// thin templates at the end take any zahir::Surface.
//
// Files: curvature/types.hpp (results), face_math.hpp, vertex_corners.hpp, point_areas.hpp, principal.hpp,
// derivatives.hpp, smoothing.hpp, radial.hpp (view terms), surface_curvature.hpp (the Surface templates), and
// surface/normals_max1999.hpp.

#include "zahir/surface/curvature/derivatives.hpp"
#include "zahir/surface/curvature/face_math.hpp"
#include "zahir/surface/curvature/point_areas.hpp"
#include "zahir/surface/curvature/principal.hpp"
#include "zahir/surface/curvature/radial.hpp"
#include "zahir/surface/curvature/smoothing.hpp"
#include "zahir/surface/curvature/surface_curvature.hpp"
#include "zahir/surface/curvature/types.hpp"
#include "zahir/surface/curvature/vertex_corners.hpp"
#include "zahir/surface/normals_max1999.hpp"
