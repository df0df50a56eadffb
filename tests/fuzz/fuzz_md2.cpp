// libFuzzer target: parse_md2 on any bytes, the keyframe model made from it, and the surface at its first frame.
#include "fuzz_target.hpp"
#include "zahir/io/md2.hpp"
#include "zahir/surface/keyframe_surface.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return zahir::fuzz::guarded([&] {
        const zahir::io::Md2File file = zahir::io::parse_md2(zahir::fuzz::bytes(data, size), "fuzz.md2");
        const zahir::KeyframeSurface<> surface(zahir::io::md2_keyframes(file));
        if (surface.num_faces() > 0) (void)surface.bounding_sphere();
    });
}
