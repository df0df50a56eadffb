#pragma once
// The file callbacks tinygltf uses for external buffers and images: every read goes through read_file's one check
// (a regular file, size known, at most max_input_bytes), so a URI naming a FIFO, a device or a directory fails
// with one line instead of blocking forever or asking for 2^63 - 1 bytes. tinygltf is never asked to write.

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/detail/read_file.hpp"

namespace zahir::io::detail {

/// True when the name exists at all (even a dangling or looping link): the read then says what is wrong with it,
/// where tinygltf would only say "File not found".
inline bool gltf_file_exists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(std::filesystem::symlink_status(path, ec)) && !ec;
}

inline std::string gltf_expand_path(const std::string& path, void*) { return path; }

inline bool gltf_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
    try {
        read_file_into(path, *out);
        return true;
    } catch (const LoadError& e) {
        if (err) *err += e.reason();
    } catch (const std::bad_alloc&) {
        if (err) *err += "out of memory";
    }
    return false;
}

inline bool gltf_refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "Zahir does not write files through tinygltf";
    return false;
}

inline tinygltf::FsCallbacks gltf_fs_callbacks() {
    return {&gltf_file_exists, &gltf_expand_path, &gltf_read_file, &gltf_refuse_write, nullptr};
}

}  // namespace zahir::io::detail
