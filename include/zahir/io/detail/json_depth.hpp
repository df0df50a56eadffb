#pragma once
// A bound on JSON nesting, checked before a recursive parser sees the text: tinygltf turns JSON into its own
// values recursively, so 20,000 nested arrays in `extras` overflowed the stack. One pass over the bytes, with
// strings (and the escapes in them) skipped, so brackets inside strings do not count.

#include <cstddef>
#include <string>
#include <string_view>

#include "zahir/core/error.hpp"

namespace zahir::io::detail {

/// Arrays and objects nested deeper than this are refused. Real glTF files nest fewer than 10 levels; 512 keeps
/// a recursive parser's stack to a small fraction of the default 8 MiB.
inline constexpr std::size_t max_json_depth = 512;

/// Throws LoadError(file, ...) when `json` nests arrays and objects more than `limit` deep. Malformed JSON is
/// left for the parser to report.
inline void check_json_depth(std::string_view json, const std::string& file, std::size_t limit = max_json_depth) {
    std::size_t depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (in_string) {
            if (c == '\\') ++i;  // the escaped character, whatever it is
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > limit)
                throw LoadError(file, "JSON nests arrays and objects more than " + std::to_string(limit) +
                                          " levels deep (at byte " + std::to_string(i) + ")");
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

}  // namespace zahir::io::detail
