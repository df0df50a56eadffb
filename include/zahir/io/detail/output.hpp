#pragma once
// Writing files safely: the bytes go to a temporary beside the target, which is renamed over it only when
// complete, so a failed write never leaves a half-written file or destroys the previous one.

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <system_error>

#include "zahir/core/error.hpp"

namespace zahir::io::detail {

inline void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(folder, ec)) throw WriteError(path.string() + ": folder " + folder.string() + " does not exist");
    if (fs::is_directory(path, ec)) throw WriteError(path.string() + ": is a directory");
    std::mt19937_64 rng(std::random_device{}());
    const fs::path temp = folder / ("." + path.filename().string() + ".tmp" + std::to_string(rng() % 1000000));
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) throw WriteError(path.string() + ": cannot write in " + folder.string());
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            out.close();
            fs::remove(temp, ec);
            throw WriteError(path.string() + ": write failed (disk full?)");
        }
    }
    fs::rename(temp, path, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw WriteError(path.string() + ": cannot replace the file: " + ec.message());
    }
}

}  // namespace zahir::io::detail
