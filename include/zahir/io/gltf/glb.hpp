#pragma once
// The .glb container: its header and chunks checked before tinygltf reads them.

#include <cstdint>
#include <cstring>
#include <string>

#include "zahir/core/error.hpp"

namespace zahir::io {

namespace detail {

inline constexpr std::uint32_t glb_magic = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t glb_json = 0x4E4F534A;   // "JSON"
inline constexpr std::uint32_t glb_bin = 0x004E4942;    // "BIN\0"

inline std::uint32_t read_u32(const std::string& d, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, d.data() + at, 4);
    return v;  // little-endian hosts (the .glb container is little-endian)
}

/// The .glb container (glTF 2.0 spec sec. 4.4): header, JSON chunk, optional BIN chunk, each inside the file.
/// Returns the length the header declares. tinygltf trusts some of these fields; we check them all first.
inline std::size_t check_glb(const std::string& d, const std::string& file) {
    if (d.size() < 12)
        throw LoadError(file, "truncated .glb: " + std::to_string(d.size()) + " bytes, header needs 12", {}, d.size());
    if (read_u32(d, 0) != glb_magic) throw LoadError(file, "not a .glb file (magic is not 'glTF')", {}, 0);
    if (read_u32(d, 4) != 2)
        throw LoadError(file, ".glb version " + std::to_string(read_u32(d, 4)) + " (only 2 is supported)", {}, 4);
    const std::size_t length = read_u32(d, 8);
    if (length > d.size())
        throw LoadError(file,
                        "truncated .glb: header declares " + std::to_string(length) + " bytes, file has " +
                            std::to_string(d.size()),
                        {}, d.size());
    if (length < 20) throw LoadError(file, "truncated .glb: no JSON chunk", {}, length);
    std::size_t at = 12;
    int chunk = 0;
    while (at < length) {
        if (length - at < 8) throw LoadError(file, "truncated .glb: chunk header cut at the end", {}, at);
        const std::size_t len = read_u32(d, at);
        const std::uint32_t type = read_u32(d, at + 4);
        if (chunk == 0 && type != glb_json) throw LoadError(file, ".glb: first chunk is not JSON", {}, at + 4);
        if (chunk == 1 && type != glb_bin) throw LoadError(file, ".glb: second chunk is not BIN", {}, at + 4);
        if (len > length - at - 8)
            throw LoadError(file,
                            "truncated .glb: chunk " + std::to_string(chunk) + " declares " + std::to_string(len) +
                                " bytes, " + std::to_string(length - at - 8) + " remain",
                            {}, at);
        at += 8 + len;
        ++chunk;
    }
    return length;
}

}  // namespace detail

}  // namespace zahir::io
