#pragma once
// The one check before any file is opened for reading, by Zahir's loaders or by a library Zahir hands a path to
// (tinygltf's file callbacks, stb_image through read_png): the path names a regular file (after symbolic links)
// whose size is known and under a limit. A FIFO or a device would block or never end, a directory has no size
// (tinygltf asked for 2^63 - 1 bytes), and a symbolic-link loop or an over-long name must be a clear error, not a
// filesystem_error thrown from deep inside std::filesystem.

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "zahir/core/error.hpp"
#include "zahir/core/huge_pages.hpp"

namespace zahir::io::detail {

/// The largest file any loader reads whole into memory: 2 GiB (meshes of tens of millions of faces fit).
inline constexpr std::uintmax_t max_input_bytes = std::uintmax_t{1} << 31;

/// Why `path` cannot be read as a file of at most `limit` bytes, or nothing when it can (then `size` is set).
/// Never throws: every std::filesystem call here takes an error_code.
inline std::optional<std::string> unreadable_reason(const std::filesystem::path& path, std::uintmax_t limit,
                                                    std::uintmax_t& size) noexcept {
    namespace fs = std::filesystem;
    try {
        std::error_code ec;
        const fs::file_status status = fs::status(path, ec);
        if (ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory ||
            (!ec && !fs::exists(status)))
            return "no such file";
        if (ec == std::errc::too_many_symbolic_link_levels) return "is a symbolic link loop";
        if (ec == std::errc::filename_too_long) return "file name too long";
        if (ec) return "cannot be read (" + ec.message() + ")";
        if (fs::is_directory(status)) return "is a directory, not a file";
        if (!fs::is_regular_file(status)) return "is not a regular file (a FIFO, socket or device is not read)";
        size = fs::file_size(path, ec);
        if (ec) return "cannot determine the file's size (" + ec.message() + ")";
        if (size > limit)
            return "is " + std::to_string(size) + " bytes, more than the " + std::to_string(limit) + " read";
        return std::nullopt;
    } catch (...) {  // std::bad_alloc building a message
        return "cannot be read";
    }
}

/// The size of `path`, checked as unreadable_reason says; throws LoadError naming the file otherwise.
inline std::uintmax_t checked_file_size(const std::filesystem::path& path, std::uintmax_t limit = max_input_bytes) {
    std::uintmax_t size = 0;
    if (const auto why = unreadable_reason(path, limit, size)) throw LoadError(path.string(), *why);
    return size;
}

/// Reads a whole file, after the check above, into `out` (a std::string or a byte vector). Errors name the file:
/// missing, a directory, not a regular file, too large, unreadable, changed while read.
template <class Bytes>
void read_file_into(const std::filesystem::path& path, Bytes& out, std::uintmax_t limit = max_input_bytes) {
    const std::uintmax_t size = checked_file_size(path, limit);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw LoadError(path.string(), "cannot be opened for reading");
    out.resize(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(out.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size)
        throw LoadError(path.string(), "read failed (the file is shorter than its size, or changed while read)");
}

/// A file's bytes in a buffer that is neither zero-filled first nor copied again: what the mesh loaders parse.
/// Buffers of 2 MiB and more are aligned to 2 MiB and offered to the kernel as transparent huge pages, so that
/// reading 100 MB costs 50 page faults rather than 25,000.
class FileBytes {
public:
    FileBytes() = default;
    explicit FileBytes(std::size_t size) : size_(size) {
        if (size == 0) return;
        constexpr std::size_t huge = huge_page_bytes;
        const std::size_t rounded = (size + huge - 1) / huge * huge;
        void* p = size >= huge ? std::aligned_alloc(huge, rounded) : std::malloc(size);
        if (!p) throw std::bad_alloc();
        if (size >= huge) advise_huge_pages(p, rounded);
        data_.reset(static_cast<char*>(p));
    }
    char* data() { return data_.get(); }
    std::size_t size() const { return size_; }
    std::string_view view() const { return {data_.get(), size_}; }

private:
    struct Free {
        void operator()(char* p) const { std::free(p); }
    };
    std::unique_ptr<char, Free> data_;
    std::size_t size_ = 0;
};

/// read_file_into for FileBytes.
inline FileBytes read_file_bytes(const std::filesystem::path& path, std::uintmax_t limit = max_input_bytes) {
    const std::uintmax_t size = checked_file_size(path, limit);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw LoadError(path.string(), "cannot be opened for reading");
    FileBytes out(static_cast<std::size_t>(size));
    in.read(out.data(), static_cast<std::streamsize>(out.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size)
        throw LoadError(path.string(), "read failed (the file is shorter than its size, or changed while read)");
    return out;
}

inline std::string read_file(const std::filesystem::path& path, std::uintmax_t limit = max_input_bytes) {
    std::string data;
    read_file_into(path, data, limit);
    return data;
}

}  // namespace zahir::io::detail
