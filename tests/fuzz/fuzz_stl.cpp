// libFuzzer target: parse_stl on any bytes, then the surface every command builds from what it returns.
#include "fuzz_target.hpp"
#include "zahir/io/stl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return zahir::fuzz::guarded(
        [&] { zahir::fuzz::check_surface(zahir::io::parse_stl(zahir::fuzz::bytes(data, size), "fuzz.stl")); });
}
