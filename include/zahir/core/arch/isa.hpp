#pragma once
// The one instruction-set choice of Zahir's wide loops. Each hot loop (the sign pass, the face scan, skinning)
// has a baseline loop compiled for the build's target and, on x86-64, loops compiled for AVX2 + FMA and for
// AVX-512 alone (function target attributes: the rest of the program stays at the baseline target). A caller
// asks for an Isa; the loop that runs is the widest of that one and below that the CPU has (runnable_isa), so
// asking for more than the machine has is never an error. The vector types and helpers are in core/simd.hpp;
// each loop's wide kernels live beside the others of their instruction set under core/arch/avx2 and avx512.

#include <cstdint>

#include "zahir/core/simd.hpp"

namespace zahir {

/// An instruction set a wide loop is compiled for.
enum class Isa : std::uint8_t {
    scalar,  // the build's baseline target (SSE vectors at x86-64-v2; the one-element loop without vector extensions)
    avx2,    // AVX2 + FMA, 8 floats a vector
    avx512,  // AVX-512 F/DQ/VL/BW + FMA, 16 floats a vector
};

/// The name of `isa` as the benchmarks and the tool print it.
inline constexpr const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::avx512: return "avx512";
        case Isa::avx2: return "avx2";
        case Isa::scalar: break;
    }
    return "scalar";
}

/// Whether loops for `isa` are compiled in and this CPU runs them (asked once per process).
inline bool isa_available(Isa isa) {
    switch (isa) {
        case Isa::avx512:
#if ZAHIR_HAS_AVX512_PATH
            return simd::cpu_has_avx512();
#else
            return false;
#endif
        case Isa::avx2:
#if ZAHIR_HAS_AVX2_PATH
            return simd::cpu_has_avx2_fma();
#else
            return false;
#endif
        case Isa::scalar: break;
    }
    return true;
}

/// The widest of `isa` and below that can run here: what a loop asked for `isa` runs.
inline Isa runnable_isa(Isa isa) {
    if (isa == Isa::avx512 && !isa_available(Isa::avx512)) isa = Isa::avx2;
    if (isa == Isa::avx2 && !isa_available(Isa::avx2)) isa = Isa::scalar;
    return isa;
}

}  // namespace zahir
