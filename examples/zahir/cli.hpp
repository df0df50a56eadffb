#pragma once
// Shared pieces of the zahir tool: exit codes, usage errors, and a small option parser.

#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zahir/core/types.hpp"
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

    /// "-x" and "--name" are options; "-0.5" and "-3,1,2" are values.
    static bool looks_like_option(std::string_view a) {
        if (a.size() < 2 || a[0] != '-') return false;
        const char c = a[1];
        return !((c >= '0' && c <= '9') || c == '.');
    }

    /// A boolean flag; true when present.
    bool flag(std::string_view name) {
        bool found = false;
        for (auto& o : options_)
            if (o.name == name) {
                if (o.value) throw UsageError(command_ + ": " + o.name + " takes no value");
                o.used = true;
                found = true;
            }
        return found;
    }

    /// An option with a value; the last one given wins.
    std::optional<std::string> value(std::string_view name) {
        std::optional<std::string> out;
        for (auto& o : options_)
            if (o.name == name) {
                o.used = true;
                if (o.value) out = o.value;
                else if (o.next) out = o.next, consumed_.push_back(*o.next_index);
                else throw UsageError(command_ + ": " + o.name + " needs a value");
            }
        return out;
    }

    template <class T>
    std::optional<T> number(std::string_view name) {
        const auto text = value(name);
        if (!text) return std::nullopt;
        T v{};
        const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
        if (ec != std::errc() || end != text->data() + text->size())
            throw UsageError(command_ + ": " + std::string(name) + " expects a number, got '" + *text + "'");
        return v;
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
        std::optional<std::string> value;       // --name=value
        std::optional<std::string> next;        // the argument after --name, when it is not an option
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

}  // namespace detail

/// Refuses an output path that would destroy something the user gave: one of the inputs (always), or an
/// existing file unless `force` (the --force flag) says to replace it.
inline void check_output(const std::filesystem::path& out, std::span<const std::filesystem::path> inputs, bool force) {
    std::error_code ec;
    for (const auto& in : inputs)
        if (std::filesystem::equivalent(out, in, ec))
            throw UsageError(out.string() + ": is an input of this command; choose another output");
    if (std::filesystem::exists(out, ec) && !force)
        throw UsageError(out.string() + ": exists; pass --force to replace it");
}

}  // namespace zahir::cli
