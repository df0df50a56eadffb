#pragma once
// Typed errors: every failure names the file and what is wrong, with a line or byte offset where there is one.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace zahir {

/// Thrown when a file cannot be loaded. `what()` reads "FILE:LINE: REASON" or "FILE: byte OFFSET: REASON".
class LoadError : public std::runtime_error {
public:
    LoadError(std::string file, std::string reason, std::optional<std::size_t> line = {},
              std::optional<std::size_t> byte_offset = {})
        : std::runtime_error(format(file, reason, line, byte_offset)),
          file_(std::move(file)),
          reason_(std::move(reason)),
          line_(line),
          byte_offset_(byte_offset) {}

    const std::string& file() const noexcept { return file_; }
    const std::string& reason() const noexcept { return reason_; }
    std::optional<std::size_t> line() const noexcept { return line_; }
    std::optional<std::size_t> byte_offset() const noexcept { return byte_offset_; }

private:
    static std::string format(const std::string& file, const std::string& reason, std::optional<std::size_t> line,
                              std::optional<std::size_t> byte_offset) {
        std::string out = file;
        if (line) out += ":" + std::to_string(*line);
        else if (byte_offset) out += ": byte " + std::to_string(*byte_offset);
        return out + ": " + reason;
    }

    std::string file_;
    std::string reason_;
    std::optional<std::size_t> line_;
    std::optional<std::size_t> byte_offset_;
};

/// Thrown by writers when an output cannot be written (and never overwrites what it was told to keep).
class WriteError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace zahir
