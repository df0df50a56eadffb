// libFuzzer target: load_gltf (through a file, since buffers and images may be named by URIs relative to it), the
// skinned surface made from it, posed at t = 0.5 s of its first clip. A loaded model must pose to finite
// positions: non-finite or overflowing values in the file are the loader's to refuse.
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "fuzz_target.hpp"
#include "zahir/io/gltf.hpp"

namespace {

// One folder per process, holding nothing but the input, so relative URIs find no other file.
const std::filesystem::path& input_path() {
    static const std::filesystem::path path = [] {
        const char* tmp = std::getenv("TMPDIR");
        const std::filesystem::path dir =
            std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("zahir-fuzz-gltf-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        return dir / "input.gltf";
    }();
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    {
        std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    return zahir::fuzz::guarded([&] {
        auto surface = zahir::io::load_skinned_surface(input_path());
        surface.set_time(0.5);
        for (const zahir::Vec3& p : surface.positions())
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
                std::fprintf(stderr, "fuzz: a loaded glTF posed to a non-finite position\n");
                std::abort();
            }
        if (surface.num_faces() > 0) (void)surface.bounding_sphere();
    });
}
