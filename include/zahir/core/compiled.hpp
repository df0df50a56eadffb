#pragma once
// The optional compiled core (libigl's static-library mode). Header-only by default: every function is inline
// and compiled in each program that calls it. A program that links zahir::compiled instead gets
// ZAHIR_COMPILED_CORE: the non-template cores listed in include/zahir/compiled/ (today the mesh loaders, a third
// of a small program's compile time at -O2) are compiled once into the zahir_compiled library, and their headers
// declare them only. The same source files serve both builds.
//
// ZAHIR_CORE_INLINE marks those functions: `inline` header-only, nothing in compiled mode (one definition, in the
// library). ZAHIR_CORE_DECLARATIONS_ONLY is set where a header must leave out the definitions (a program of the
// compiled build, not the library's own sources, which define ZAHIR_COMPILED_CORE_IMPL).

#if defined(ZAHIR_COMPILED_CORE)
#define ZAHIR_CORE_INLINE
#if !defined(ZAHIR_COMPILED_CORE_IMPL)
#define ZAHIR_CORE_DECLARATIONS_ONLY 1
#endif
#else
#define ZAHIR_CORE_INLINE inline
#endif
