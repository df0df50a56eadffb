// libFuzzer target: the skin and texture decoders. The first byte picks one (PCX, BMP, or stb's PNG/JPEG/TGA),
// the rest is the file.
#include "fuzz_target.hpp"
#include "zahir/io/skin_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::string_view file = zahir::fuzz::bytes(data + 1, size - 1);
    return zahir::fuzz::guarded([&] {
        switch (data[0] % 3) {
            case 0: (void)zahir::io::detail::decode_pcx(file, "fuzz.pcx"); break;
            case 1: (void)zahir::io::detail::decode_bmp(file, "fuzz.bmp"); break;
            default: (void)zahir::io::detail::decode_stb_image(std::span(data + 1, size - 1), "fuzz.png"); break;
        }
    });
}
