#pragma once
// Shared pieces of the zahir tool: exit codes, usage errors, and a small option parser.

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <unistd.h>

#include "zahir/core/error.hpp"
#include "zahir/core/material.hpp"
#include "zahir/core/types.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/surface/orientation.hpp"

namespace zahir::cli {

inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;    // an internal error: a bug to report
inline constexpr int exit_bad_input = 2;  // bad file or bad command line

/// A command line that cannot be run; main() prints "zahir: MESSAGE" and exits with exit_bad_input.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Parses "--name value", "--name=value", boolean "--flag" and positionals. Every option a command accepts
/// must be asked for; `finish()` rejects the rest, so a typo is an error and not silently ignored.
class Args {
public:
    Args(std::string_view command, std::span<const std::string_view> args) : command_(command) {
        for (std::size_t i = 0; i < args.size(); ++i) {
            const std::string_view a = args[i];
            if (a == "--") {
                for (++i; i < args.size(); ++i) positional_.emplace_back(i, std::string(args[i]));
                break;
            }
            if (looks_like_option(a)) {
                Item item;
                const auto eq = a.find('=');
                item.name = std::string(a.substr(0, eq));
                if (eq != std::string_view::npos) item.value = std::string(a.substr(eq + 1));
                else if (i + 1 < args.size() && !looks_like_option(args[i + 1]))
                    item.next = std::string(args[i + 1]), item.next_index = i + 1;
                options_.push_back(std::move(item));
                // The next argument is a positional unless this option turns out to take a value.
                if (options_.back().next) {
                    positional_.emplace_back(i + 1, *options_.back().next);
                    ++i;
                }
            } else {
                positional_.emplace_back(i, std::string(a));
            }
        }
    }

    bool help() { return flag("-h") || flag("--help"); }

    /// When set, every option name a parser asks for is added to it (zahir run --check-keys: which options a
    /// command accepts, so that each can be shown to have a pipeline key).
    static std::vector<std::string>*& asked_log() {
        static std::vector<std::string>* log = nullptr;
        return log;
    }

    /// "-x" and "--name" are options; "-0.5" and "-3,1,2" are values.
    static bool looks_like_option(std::string_view a) {
        if (a.size() < 2 || a[0] != '-') return false;
        const char c = a[1];
        return !((c >= '0' && c <= '9') || c == '.');
    }

    /// A boolean flag; true when present. Given twice, it is an error (a slip the user should see).
    bool flag(std::string_view name) {
        if (asked_log()) asked_log()->emplace_back(name);
        bool found = false;
        for (auto& o : options_)
            if (o.name == name) {
                if (o.value) throw UsageError(command_ + ": " + o.name + " takes no value");
                if (found) throw UsageError(command_ + ": " + o.name + " is given twice");
                o.used = true;
                found = true;
            }
        return found;
    }

    /// An option with a value. Given twice, it is an error: no value silently wins over another.
    std::optional<std::string> value(std::string_view name) {
        if (asked_log()) asked_log()->emplace_back(name);
        std::optional<std::string> out;
        for (auto& o : options_)
            if (o.name == name) {
                if (out) throw UsageError(command_ + ": " + o.name + " is given twice");
                o.used = true;
                if (o.value) out = o.value;
                else if (o.next) out = o.next, consumed_.push_back(*o.next_index);
                else throw UsageError(command_ + ": " + o.name + " needs a value");
            }
        return out;
    }

    /// One option under either of two names ("-o" and "--output"); both given is an error.
    std::optional<std::string> value(std::string_view name, std::string_view alias) {
        auto a = value(name), b = value(alias);
        if (a && b)
            throw UsageError(command_ + ": give " + std::string(name) + " or " + std::string(alias) + ", not both");
        return a ? a : b;
    }

    /// The output path (-o or --output).
    std::optional<std::string> output() { return value("-o", "--output"); }

    /// A number; a floating-point one must be finite ("nan", "inf" and overflow are refused).
    template <class T>
    std::optional<T> number(std::string_view name) {
        const auto text = value(name);
        if (!text) return std::nullopt;
        T v{};
        const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
        if (ec != std::errc() || end != text->data() + text->size())
            throw UsageError(command_ + ": " + std::string(name) + " expects a number, got '" + *text + "'");
        if constexpr (std::is_floating_point_v<T>)
            if (!std::isfinite(v))
                throw UsageError(command_ + ": " + std::string(name) + " expects a finite number, got '" + *text + "'");
        return v;
    }

    /// The options asked for, in command-line order, each with its value (none for a flag): what
    /// --print-pipeline writes.
    std::vector<std::pair<std::string, std::optional<std::string>>> given() const {
        std::vector<std::pair<std::string, std::optional<std::string>>> out;
        for (const auto& o : options_)
            if (o.used)
                out.emplace_back(o.name, o.value                                ? o.value
                                         : o.next && is_consumed(*o.next_index) ? o.next
                                                                                : std::nullopt);
        return out;
    }

    /// The command these arguments are for (messages start with it).
    const std::string& command() const { return command_; }

    /// The positionals in command-line order (an option's value, once asked for, is not one), after checking
    /// that no option went unasked.
    std::vector<std::string> finish() {
        for (const auto& o : options_)
            if (!o.used) throw UsageError(command_ + ": unknown option '" + o.name + "'");
        std::vector<std::string> out;
        for (const auto& [index, text] : positional_)
            if (!is_consumed(index)) out.push_back(text);
        return out;
    }

private:
    struct Item {
        std::string name;
        std::optional<std::string> value;  // --name=value
        std::optional<std::string> next;   // the argument after --name, when it is not an option
        std::optional<std::size_t> next_index;
        bool used = false;
    };
    bool is_consumed(std::size_t i) const {
        for (auto c : consumed_)
            if (c == i) return true;
        return false;
    }

    std::string command_;
    std::vector<Item> options_;
    std::vector<std::pair<std::size_t, std::string>> positional_;  // (argument index, text)
    std::vector<std::size_t> consumed_;
};

inline constexpr std::string_view orient_help =
    R"(  --orient MODE           auto (default): reverse closed components wound inward (a warning says how many
                          faces), open surfaces as they are; keep: the file's winding; flip: reverse every face
)";

/// --orient auto|keep|flip (default auto).
inline Orient parse_orient(Args& args) {
    const auto v = args.value("--orient");
    if (!v || *v == "auto") return Orient::automatic;
    if (*v == "keep") return Orient::keep;
    if (*v == "flip") return Orient::flip;
    throw UsageError(args.command() + ": --orient must be auto, keep or flip, got '" + *v + "'");
}

namespace detail {

/// `count` finite numbers separated by `separator` ("1,2,3", "800x600"); `option` names the flag in errors.
inline std::vector<float> parse_numbers(const std::string& option, const std::string& text, std::size_t count,
                                        char separator) {
    std::vector<float> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find(separator, start);
        if (end == std::string::npos) end = text.size();
        float v = 0;
        const auto [p, ec] = std::from_chars(text.data() + start, text.data() + end, v);
        if (ec != std::errc() || p != text.data() + end || start == end || !std::isfinite(v))
            throw UsageError(option + " expects " + std::to_string(count) + " numbers separated by '" +
                             std::string(1, separator) + "', got '" + text + "'");
        out.push_back(v);
        start = end + 1;
    }
    if (out.size() != count)
        throw UsageError(option + " expects " + std::to_string(count) + " numbers separated by '" +
                         std::string(1, separator) + "', got '" + text + "'");
    return out;
}

inline Vec3 parse_vec3(const std::string& option, const std::string& text) {
    const auto v = parse_numbers(option, text, 3, ',');
    return {v[0], v[1], v[2]};
}

/// `text` with control bytes and bytes that are not UTF-8 written as \xNN, at most about `cap` bytes of it.
inline std::string escape_printable(std::string_view text, std::size_t cap) {
    std::string out;
    const auto escape = [&](unsigned char c) {
        static constexpr char hex[] = "0123456789ABCDEF";
        out += "\\x";
        out += hex[c >> 4];
        out += hex[c & 15];
    };
    std::size_t i = 0;
    while (i < text.size() && out.size() < cap) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += char(c), ++i;
            continue;
        }
        // A well-formed UTF-8 sequence (RFC 3629: lead C2-F4, continuations 80-BF, no overlong E0/F0 forms,
        // no surrogates, nothing past U+10FFFF) is kept.
        const std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
        bool ok = n > 0 && i + n <= text.size();
        for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
        if (ok && n >= 3) {
            const auto c1 = static_cast<unsigned char>(text[i + 1]);
            ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 > 0x9F) && !(c == 0xF0 && c1 < 0x90) &&
                 !(c == 0xF4 && c1 > 0x8F);
        }
        if (ok) out.append(text.substr(i, n)), i += n;
        else escape(c), ++i;
    }
    return out;
}

}  // namespace detail

/// `text` safe to print on one line of a terminal: control bytes and bytes that are not UTF-8 become \xNN, and
/// a text of more than `cap` bytes keeps its beginning and its end (where a message says what is wrong, after a
/// path or a quoted token that may be long) with "... (cut) ..." between them.
inline std::string printable(std::string_view text, std::size_t cap = 1000) {
    if (text.size() <= cap) {
        std::string out = detail::escape_printable(text, 4 * cap);
        if (out.size() <= cap) return out;
    }
    const std::size_t head = cap * 6 / 10, tail_bytes = cap * 3 / 10;
    std::size_t from = text.size() - std::min(text.size(), tail_bytes);
    // Start the tail at the beginning of a UTF-8 sequence, not inside one.
    while (from < text.size() && (static_cast<unsigned char>(text[from]) & 0xC0) == 0x80) ++from;
    std::string tail = detail::escape_printable(text.substr(from), 4 * tail_bytes);
    if (tail.size() > tail_bytes) tail.erase(0, tail.size() - tail_bytes);
    while (!tail.empty() && (static_cast<unsigned char>(tail[0]) & 0xC0) == 0x80) tail.erase(0, 1);
    return detail::escape_printable(text, head) + "... (cut) ..." + tail;
}

inline void print_warning(std::string_view text) { std::cerr << "zahir: " << printable(text) << "\n"; }

/// `-o -`: standard output.
inline bool is_stdout(const std::filesystem::path& out) { return out == "-"; }

/// Writes `bytes` to standard output (after what std::cout holds), checking the write: a full disk or a closed
/// pipe is a WriteError naming standard output, not a silent success.
inline void write_stdout(std::string_view bytes) {
    std::cout.flush();
    if (!std::cout) throw WriteError("standard output: write failed");
    io::detail::write_all(STDOUT_FILENO, bytes, "standard output");
}

/// Throws for `-o -` where the output is binary or has no text form: `what` names it ("PNG", "a mesh").
inline void refuse_stdout(const std::string& command, const std::filesystem::path& out, const std::string& what) {
    if (is_stdout(out))
        throw UsageError(command + ": -o - (standard output) is for JSON, SVG and CSV; " + what +
                         " goes to a file: give its path");
}

namespace detail {

/// Refuses a folder outputs are written in: it must exist and be writable (`create`: or be creatable, its nearest
/// existing ancestor a writable folder). Messages start with `file`, the output in that folder, when given.
inline void check_output_folder(const std::filesystem::path& folder, bool create, const std::string& file = "") {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path f = folder.empty() ? fs::path(".") : folder;
    const std::string lead = file.empty() ? f.string() + ": " : file + ": folder " + f.string() + " ";
    if (fs::exists(f, ec) && !fs::is_directory(f, ec)) throw UsageError(lead + "exists and is not a folder");
    if (!fs::exists(f, ec)) {
        if (!create) throw UsageError(lead + "does not exist (outputs go in an existing folder)");
        fs::path up = fs::absolute(f, ec);
        while (up.has_parent_path() && up != up.parent_path() && !fs::exists(up, ec)) up = up.parent_path();
        if (!fs::is_directory(up, ec)) throw UsageError(lead + "cannot be made: " + up.string() + " is not a folder");
        f = up;
    }
    if (::access(f.c_str(), W_OK | X_OK) != 0) throw UsageError(lead + "is not writable");
}

/// The checks on the file itself: not a folder or device, not an input, not an existing file without `force`.
inline void check_output_file(const std::filesystem::path& out, std::span<const std::filesystem::path> inputs,
                              bool force) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto st = fs::status(out, ec);
    if (fs::is_directory(st)) throw UsageError(out.string() + ": is a folder; give a file name");
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw UsageError(out.string() + ": exists and is not a regular file; Zahir writes files only");
    for (const auto& in : inputs)
        if (fs::equivalent(out, in, ec))
            throw UsageError(out.string() + ": is an input of this command (" + in.string() +
                             "); choose another output");
    if (fs::exists(st) && !force) throw UsageError(out.string() + ": exists; pass --force to replace it");
}

}  // namespace detail

/// Refuses, before any work, an output path that cannot be written or would destroy something the user gave:
/// its folder missing or not writable, a folder or device at the path, one of the inputs (always, --force or
/// not), or an existing file unless `force` (the --force flag) says to replace it. `folder_created`: the folder
/// is made by the command (only its nearest existing ancestor must be writable). `-o -` passes.
inline void check_output(const std::filesystem::path& out, std::span<const std::filesystem::path> inputs, bool force,
                         bool folder_created = false) {
    if (is_stdout(out)) return;
    detail::check_output_folder(out.parent_path(), folder_created, out.string());
    detail::check_output_file(out, inputs, force);
}

/// Refuses every output that is an input: for inputs known only once the file is loaded (an MTL, its textures,
/// an MD2 skin, a glTF buffer), checked before the work starts.
inline void check_not_inputs(std::span<const std::filesystem::path> outputs,
                             std::span<const std::filesystem::path> inputs) {
    std::error_code ec;
    for (const auto& out : outputs)
        for (const auto& in : inputs)
            if (!is_stdout(out) && std::filesystem::equivalent(out, in, ec))
                throw UsageError(out.string() + ": is an input of this command (" + in.string() +
                                 "); choose another output");
}

/// Refuses, before any work, a mesh output the writers do not know (io::write_mesh picks by extension).
inline void check_mesh_output(const std::string& command, const std::filesystem::path& out) {
    refuse_stdout(command, out, "a mesh");
    std::string ext = out.extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".ply" && ext != ".obj" && ext != ".off")
        throw UsageError(command + ": " + out.string() + ": unknown mesh format '" + ext +
                         "' (write .ply, .obj or .off)");
}

/// FILE and, when it is a folder of frames, every frame file in it: what the command reads.
inline std::vector<std::filesystem::path> input_files(const std::filesystem::path& file) {
    std::vector<std::filesystem::path> out{file};
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        for (const auto& entry : std::filesystem::directory_iterator(file, ec))
            if (entry.is_regular_file(ec)) out.push_back(entry.path());
    return out;
}

/// The files a loaded model was read from beyond FILE itself: each material's .mtl and its texture image (an
/// MD2 skin, a glTF image file), for check_not_inputs.
inline std::vector<std::filesystem::path> material_files(std::span<const Material> materials) {
    std::vector<std::filesystem::path> out;
    for (const auto& m : materials) {
        if (!m.library.empty()) out.emplace_back(m.library);
        if (!m.diffuse_texture.empty()) out.emplace_back(m.diffuse_texture);
    }
    return out;
}

/// The coordinates the tool works with: every |coordinate| at most max_coordinate, and the model at least
/// min_extent across (its bounding box's longest side). Zahir computes in float; on a sphere of 589 vertices,
/// curvature is lost (zeros) at radius 1e11 and below 1e-9, silhouettes vanish at 1e20 and the eye is null near
/// 1e38. The limits leave a factor of 10 (large) and 10,000 (small: denser meshes have shorter edges) to those.
inline constexpr float max_coordinate = 1e9f;
inline constexpr float min_extent = 1e-5f;

/// Refuses a model beyond those limits (or with a coordinate that is not finite), naming `file`: never a blank
/// picture or empty lines that exit 0.
inline void check_coordinates(const std::string& file, std::span<const Vec3> positions) {
    const auto text = [](float x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", double(x));
        return std::string(buf);
    };
    Vec3 lo(0.0f), hi(0.0f);
    for (std::size_t i = 0; i < positions.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const float x = positions[i][k];
            if (!(std::fabs(x) <= max_coordinate))
                throw LoadError(file, "coordinate " + text(x) + " is beyond +-" + text(max_coordinate) +
                                          ", the largest Zahir works with (float arithmetic); scale the model down");
            lo[k] = i == 0 ? x : std::min(lo[k], x);
            hi[k] = i == 0 ? x : std::max(hi[k], x);
        }
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    if (!positions.empty() && extent < min_extent)
        throw LoadError(file, "the model spans " + text(extent) + ", less than " + text(min_extent) +
                                  ", the smallest Zahir works with (float arithmetic); scale the model up");
}

}  // namespace zahir::cli
