#pragma once
// The contour extractors, in one include: the plain zero-set core (contour/zero_set.hpp), the frame path for
// several families of one view (contour/frame_extractor.hpp) and ContourExtractor (contour/contour_extractor.hpp).
// Each piece has its own header: face scan, chaining, radix sort, test trimming, gradients.

#include "zahir/contour/contour_extractor.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/contour/zero_set.hpp"
