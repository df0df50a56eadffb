// The compiled core's mesh loaders (core/compiled.hpp): io/load_impl.hpp's definitions, compiled once into
// zahir_compiled for programs that link zahir::compiled.
#ifndef ZAHIR_COMPILED_CORE_IMPL
#error "build this file only as part of zahir_compiled (it defines ZAHIR_COMPILED_CORE and ZAHIR_COMPILED_CORE_IMPL)"
#endif
#include "zahir/io/load.hpp"
