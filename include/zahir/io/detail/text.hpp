#pragma once
// Text scanning for the loaders: whole-file reads (io/detail/read_file.hpp), lines with numbers, tokens,
// strict number parsing.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "zahir/core/error.hpp"
#include "zahir/io/detail/read_file.hpp"

namespace zahir::io::detail {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Splits a buffer into lines ("\n", "\r\n" or "\r"), counting from 1.
class LineReader {
public:
    explicit LineReader(std::string_view data) : data_(data) {}

    bool next(std::string_view& line) {
        if (pos_ >= data_.size()) return false;
        const std::size_t start = pos_;
        std::size_t end = start;
        // The first '\n' or '\r', looked for with memchr in windows (a window, not the rest of the file, so that a
        // file without '\n' stays linear): a fifth of the time of a byte loop over a 1M-face OFF.
        while (end < data_.size()) {
            const std::size_t n = std::min<std::size_t>(256, data_.size() - end);
            const char* const at = data_.data() + end;
            const void* const lf = std::memchr(at, '\n', n);
            const std::size_t upto = lf ? static_cast<std::size_t>(static_cast<const char*>(lf) - at) : n;
            if (const void* const cr = std::memchr(at, '\r', upto)) {
                end += static_cast<std::size_t>(static_cast<const char*>(cr) - at);
                break;
            }
            end += upto;
            if (lf) break;
        }
        line = data_.substr(start, end - start);
        pos_ = end;
        if (pos_ < data_.size() && data_[pos_] == '\r') {
            ++pos_;
            if (pos_ < data_.size() && data_[pos_] == '\n') ++pos_;
        } else if (pos_ < data_.size()) {
            ++pos_;  // '\n'
        }
        ++line_;
        return true;
    }

    std::size_t line_number() const { return line_; }
    std::size_t offset() const { return pos_; }
    std::size_t remaining() const { return data_.size() - pos_; }

private:
    std::string_view data_;
    std::size_t pos_ = 0;
    std::size_t line_ = 0;
};

/// Pops the next whitespace-separated token off `rest`; empty when none is left.
inline std::string_view next_token(std::string_view& rest) {
    std::size_t i = 0;
    while (i < rest.size() && is_space(rest[i])) ++i;
    std::size_t j = i;
    while (j < rest.size() && !is_space(rest[j])) ++j;
    const std::string_view token = rest.substr(i, j - i);
    rest.remove_prefix(j);
    return token;
}

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

/// Where a token came from, so that a parse error can name the file and line.
struct Where {
    const std::string& file;
    std::size_t line;
};

/// Strict float: the whole token must be a number, and it must be finite.
inline float parse_float(std::string_view token, const Where& where, std::string_view what) {
    if (token.empty()) throw LoadError(where.file, "missing " + std::string(what), where.line);
    if (token.front() == '+') token.remove_prefix(1);  // from_chars rejects a leading '+', files use it
    float value = 0.0f;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec == std::errc::result_out_of_range)
        throw LoadError(where.file, std::string(what) + " '" + std::string(token) + "' is out of range", where.line);
    if (ec != std::errc() || end != token.data() + token.size())
        throw LoadError(where.file, std::string(what) + " '" + std::string(token) + "' is not a number", where.line);
    if (!std::isfinite(value))
        throw LoadError(where.file, std::string(what) + " is not finite (" + std::string(token) + ")", where.line);
    return value;
}

/// Strict signed integer: the whole token must be an integer that fits in 64 bits.
inline long long parse_integer(std::string_view token, const Where& where, std::string_view what) {
    if (token.empty()) throw LoadError(where.file, "missing " + std::string(what), where.line);
    if (token.front() == '+') token.remove_prefix(1);
    long long value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size())
        throw LoadError(where.file, std::string(what) + " '" + std::string(token) + "' is not an integer", where.line);
    return value;
}

/// Warnings kept per file: the first `limit - 1` and one line saying how many more there were, so that a file
/// with a problem on every line prints a screenful, not a copy of itself.
inline constexpr std::size_t max_warnings = 20;
inline void cap_warnings(std::vector<std::string>& warnings, std::size_t limit = max_warnings) {
    if (warnings.size() <= limit) return;
    const std::size_t more = warnings.size() - (limit - 1);
    warnings.resize(limit - 1);
    warnings.push_back(std::to_string(more) + " more warnings not shown");
}

inline std::string lowercase(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>((c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c);
    return out;
}

}  // namespace zahir::io::detail
