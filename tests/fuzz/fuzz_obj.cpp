// libFuzzer target: parse_obj on any bytes (no folder, so no mtllib is read from disk), then the surface.
#include "fuzz_target.hpp"
#include "zahir/io/obj.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return zahir::fuzz::guarded(
        [&] { zahir::fuzz::check_surface(zahir::io::parse_obj(zahir::fuzz::bytes(data, size), "fuzz.obj")); });
}
