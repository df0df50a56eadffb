#pragma once
// Loading mesh files (OBJ, OFF, PLY, STL) into a StaticSurface: io/load_api.hpp declares, io/load_impl.hpp
// defines. In the compiled build (zahir::compiled, core/compiled.hpp) programs see the declarations only.

#include "zahir/io/load_api.hpp"
#if !defined(ZAHIR_CORE_DECLARATIONS_ONLY)
#include "zahir/io/load_impl.hpp"
#endif
