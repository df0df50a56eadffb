#pragma once
// Skinning methods: linear blend skinning and dual-quaternion skinning (Kavan et al. 2007), as policies
// over flat structure-of-arrays float inputs, with a parallel driver templated on the method.
// Files: skinning/arrays.hpp (inputs, concept, loop choice), blocks.hpp, linear_blend.hpp, dual_quaternion.hpp,
// skin.hpp (the driver).

#include "zahir/surface/skinning/arrays.hpp"
#include "zahir/surface/skinning/dual_quaternion.hpp"
#include "zahir/surface/skinning/linear_blend.hpp"
#include "zahir/surface/skinning/skin.hpp"
