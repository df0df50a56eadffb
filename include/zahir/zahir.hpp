#pragma once
// Zahir: one header that includes the whole library.

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/core/error.hpp"
#include "zahir/core/material.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"
#include "zahir/io/load.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/surface/feature_size.hpp"
#include "zahir/surface/mesh_report.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/static_surface.hpp"
#include "zahir/surface/curvature.hpp"
#include "zahir/io/write_mesh.hpp"
