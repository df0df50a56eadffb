// libFuzzer target: parse_mtl on any bytes. The folder does not exist, so no texture name reaches a real file.
#include <vector>

#include "fuzz_target.hpp"
#include "zahir/io/obj.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return zahir::fuzz::guarded([&] {
        std::vector<zahir::Material> materials;
        std::vector<std::string> warnings;
        zahir::io::parse_mtl(zahir::fuzz::bytes(data, size), "fuzz.mtl", "/nonexistent/zahir-fuzz", materials,
                             warnings);
    });
}
