#pragma once
// Writing files safely: the bytes go to a temporary beside the target, which is renamed over it only when
// complete, so a failed write (a full disk, a file-size limit, an I/O error at close) never leaves a half-written
// file or destroys the previous one. Every write, the fsync and the close are checked, and a failure throws
// WriteError naming the target (not the temporary) and the system's reason. POSIX calls (open, write, fsync,
// rename): std::ofstream does not report a failing close with its reason.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "zahir/core/error.hpp"

namespace zahir::io::detail {

/// Writes all of `bytes` to `fd`, retrying short writes and EINTR; throws WriteError "NAME: write failed: REASON".
inline void write_all(int fd, std::string_view bytes, const std::string& name) {
    while (!bytes.empty()) {
        const ::ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw WriteError(name + ": write failed: " + std::strerror(n < 0 ? errno : EIO));
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
}

/// Throws WriteError unless `path` can be a file Zahir writes: its folder exists and is a folder, and the path
/// is not a folder, a device or anything else that is not a regular file (a rename would replace it).
inline void check_writable_path(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const auto fst = fs::status(folder, ec);
    if (!fs::exists(fst))
        throw WriteError(path.string() + ": cannot write: folder " + folder.string() + " does not exist");
    if (!fs::is_directory(fst))
        throw WriteError(path.string() + ": cannot write: " + folder.string() + " is not a folder");
    const auto st = fs::status(path, ec);
    if (fs::is_directory(st)) throw WriteError(path.string() + ": cannot write: it is a directory");
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw WriteError(path.string() + ": cannot write: it exists and is not a regular file (a device, a pipe...)");
}

/// A file being written: bytes go to a temporary in the target's folder; commit() makes it the target.
/// Destroyed uncommitted (an exception on the way), it removes the temporary and leaves the target as it was.
class OutputFile {
public:
    explicit OutputFile(std::filesystem::path path) : path_(std::move(path)) {
        check_writable_path(path_);
        const std::filesystem::path folder = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
        // A hidden name with a random suffix; the target's name is cut so the temporary's stays under NAME_MAX.
        std::mt19937_64 rng(std::random_device{}());
        const std::string stem = path_.filename().string().substr(0, 100);
        for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt) {
            temp_ = folder / ("." + stem + ".tmp-" + std::to_string(rng() % 100000000));
            fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd_ < 0 && errno != EEXIST) break;
        }
        if (fd_ < 0)
            throw WriteError(path_.string() + ": cannot write in " + folder.string() + ": " + std::strerror(errno));
        // A replaced file keeps its permissions.
        struct ::stat st {};
        if (::stat(path_.c_str(), &st) == 0) (void)::fchmod(fd_, st.st_mode & 07777);
    }
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile() {
        if (fd_ >= 0) ::close(fd_);
        if (!committed_) ::unlink(temp_.c_str());
    }

    const std::filesystem::path& path() const { return path_; }

    void write(std::string_view bytes) { write_all(fd_, bytes, path_.string()); }
    void write(std::span<const std::uint8_t> bytes) {
        write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    }

    /// Flushes the bytes to the disk, closes, and renames the temporary over the target.
    void commit() {
        const std::string name = path_.string();
        // fsync before rename: a crash then leaves the old file or the new one, never an empty one. A file system
        // that cannot sync (EINVAL) is not an error.
        if (::fsync(fd_) != 0 && errno != EINVAL) throw WriteError(name + ": write failed: " + std::strerror(errno));
        const int fd = fd_;
        fd_ = -1;
        if (::close(fd) != 0) throw WriteError(name + ": write failed at close: " + std::strerror(errno));
        if (::rename(temp_.c_str(), path_.c_str()) != 0)
            throw WriteError(name + ": cannot replace the file: " + std::strerror(errno));
        committed_ = true;
    }

private:
    std::filesystem::path path_, temp_;
    int fd_ = -1;
    bool committed_ = false;
};

inline void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
    OutputFile out(path);
    out.write(bytes);
    out.commit();
}

}  // namespace zahir::io::detail
