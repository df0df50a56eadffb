#pragma once
// The keys of a pipeline file (zahir run) and the command-line options they stand for, one row a key. A pipeline
// passes its keys as those options to the parsers of render, lines, animate, lapped, curvature and export, so a
// key means exactly what its option means; adding an option to a command is adding its row here (zahir run
// --check-keys, the test cli.pipeline_every_option_keyed, lists an option that has none).

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zahir::cli::pipeline {

/// Where a key is written: [input], [camera], or an output table ([[render]], [[lines]], [[animate]], [[lapped]],
/// [[curvature]], [[export]]).
enum class Section { input, camera, output };

/// What a key's value is, and how it becomes the option's text. Every kind but flag also takes a string, given
/// to the option as it is (as on the command line).
enum class Kind {
    flag,        // true | false: the option given or not
    integer,     // 3
    number,      // 0.5 or 3
    text,        // "gooch"
    path,        // "model.obj", relative to the pipeline file's folder
    list,        // ["silhouette", "crease"] -> silhouette,crease
    numbers,     // [0.25, 0.5] -> 0.25,0.5
    size,        // [800, 600] -> 800x600
    vec3,        // [0, 1, 0] -> 0,1,0
    color4,      // [255, 255, 255, 0] -> 255,255,255,0
    line_color,  // [0, 0, 0], or { silhouette = [0, 0, 0], crease = [255, 0, 0] } -> silhouette:0,0,0/crease:255,0,0
    line_width,  // 2, or { silhouette = 3, crease = 1 } -> silhouette:3/crease:1
};

/// The commands an option belongs to, one bit each (a camera key reaches the outputs whose command takes it).
inline constexpr unsigned for_render = 1, for_lines = 2, for_animate = 4, for_lapped = 8, for_curvature = 16,
                          for_export = 32;
inline constexpr unsigned for_all = 63;
inline constexpr unsigned for_views = for_render | for_lines | for_animate | for_lapped;  // the camera options
inline constexpr unsigned for_pictures = for_render | for_animate | for_lapped;           // the image options
inline constexpr unsigned for_strokes = for_render | for_lines | for_animate;             // the line options
inline constexpr unsigned for_styles = for_render | for_animate;                          // the styles' parameters

/// The output tables, and the command each stands for.
inline constexpr std::string_view command_names[] = {"render", "lines", "animate", "lapped", "curvature", "export"};
inline unsigned command_mask(std::string_view command) {
    for (unsigned i = 0; i < std::size(command_names); ++i)
        if (command_names[i] == command) return 1u << i;
    return 0;
}

struct Key {
    std::string_view name;    // in the file
    std::string_view option;  // on the command line
    Section section;
    Kind kind;
    unsigned commands;
};

// clang-format off
inline constexpr Key keys[] = {
    // [input]: how the model is read (orient_input.hpp)
    {"orient",          "--orient",          Section::input,  Kind::text,       for_all},
    {"up_axis",         "--up-axis",         Section::input,  Kind::text,       for_all},
    // [camera]: the view options (view_options.hpp) and the picture's (render.hpp)
    {"size",            "--size",            Section::camera, Kind::size,       for_views},
    {"azimuth",         "--azimuth",         Section::camera, Kind::number,     for_views},
    {"elevation",       "--elevation",       Section::camera, Kind::number,     for_views},
    {"eye",             "--eye",             Section::camera, Kind::vec3,       for_views},
    {"target",          "--target",          Section::camera, Kind::vec3,       for_views},
    {"up",              "--up",              Section::camera, Kind::vec3,       for_views},
    {"fov",             "--fov",             Section::camera, Kind::number,     for_views},
    {"projection",      "--projection",      Section::camera, Kind::text,       for_views},
    {"ortho_height",    "--ortho-height",    Section::camera, Kind::number,     for_views},
    {"samples",         "--samples",         Section::camera, Kind::integer,    for_pictures},
    {"background",      "--background",      Section::camera, Kind::color4,     for_pictures},
    // [[render]], [[animate]], [[lapped]]: the style's parameters (render.hpp); lapped: the patch image
    {"texture",         "--texture",         Section::output, Kind::path,       for_pictures},
    {"bands",           "--bands",           Section::output, Kind::integer,    for_styles},
    {"stroke_scale",    "--stroke-scale",    Section::output, Kind::number,     for_styles},
    {"tam",             "--tam",             Section::output, Kind::path,       for_styles},
    // [[animate]]: one style ([[render]] takes a list of them, one picture each), and the schedule (animate.hpp)
    {"style",           "--style",           Section::output, Kind::text,       for_animate},
    {"mesh",            "--mesh",            Section::output, Kind::text,       for_animate},
    {"fps",             "--fps",             Section::output, Kind::number,     for_animate},
    {"duration",        "--duration",        Section::output, Kind::number,     for_animate},
    {"frames",          "--frames",          Section::output, Kind::integer,    for_animate},
    {"interpolation",   "--interpolation",   Section::output, Kind::text,       for_animate | for_export},
    {"skinning",        "--skinning",        Section::output, Kind::text,       for_animate},
    {"clamp",           "--clamp",           Section::output, Kind::flag,       for_animate | for_export},
    {"source_fps",      "--source-fps",      Section::output, Kind::number,     for_animate},
    // [[lapped]]: the patches (lapped.hpp)
    {"field",           "--field",           Section::output, Kind::text,       for_lapped},
    {"scale",           "--scale",           Section::output, Kind::number,     for_lapped},
    {"smooth",          "--smooth",          Section::output, Kind::integer,    for_lapped},
    {"max_stretch",     "--max-stretch",     Section::output, Kind::number,     for_lapped},
    {"seed",            "--seed",            Section::output, Kind::integer,    for_lapped},
    // [[export]]: the posed mesh (export.hpp); its --fps is a folder of frames' rate, as animate's --source-fps
    {"source_fps",      "--fps",             Section::output, Kind::number,     for_export},
    // [[curvature]]: the estimate and the file (curvature.hpp)
    {"smooth",          "--smooth",          Section::output, Kind::number,     for_curvature},
    {"smooth_edges",    "--smooth-edges",    Section::output, Kind::number,     for_curvature},
    {"threads",         "--threads",         Section::output, Kind::integer,    for_curvature},
    {"weld",            "--weld",            Section::output, Kind::flag,       for_curvature},
    {"ascii",           "--ascii",           Section::output, Kind::flag,       for_curvature},
    // [[lines]]: the output's format (lines.hpp)
    {"format",          "--format",          Section::output, Kind::text,       for_lines},
    // render, lines, animate: the line families, their thresholds and their strokes (line_options.hpp)
    {"lines",           "--lines",           Section::output, Kind::list,       for_strokes},
    {"visibility",      "--visibility",      Section::output, Kind::text,       for_strokes},
    {"hidden",          "--hidden",          Section::output, Kind::text,       for_strokes},
    {"sug_thresh",      "--sug-thresh",      Section::output, Kind::number,     for_strokes},
    {"sh_thresh",       "--sh-thresh",       Section::output, Kind::number,     for_strokes},
    {"sc_test",         "--sc-test",         Section::output, Kind::text,       for_strokes},
    {"device",          "--device",          Section::output, Kind::text,       for_strokes},
    {"ph_thresh",       "--ph-thresh",       Section::output, Kind::number,     for_strokes},
    {"ridge_thresh",    "--ridge-thresh",    Section::output, Kind::number,     for_strokes},
    {"ar_thresh",       "--ar-thresh",       Section::output, Kind::number,     for_strokes},
    {"crease_angle",    "--crease-angle",    Section::output, Kind::number,     for_strokes},
    {"light",           "--light",           Section::output, Kind::vec3,       for_strokes},
    {"isophote_levels", "--isophote-levels", Section::output, Kind::numbers,    for_strokes},
    {"spline",          "--spline",          Section::output, Kind::text,       for_strokes},
    {"line_spacing",    "--line-spacing",    Section::output, Kind::number,     for_strokes},
    {"line_width",      "--line-width",      Section::output, Kind::line_width, for_strokes},
    {"line_color",      "--line-color",      Section::output, Kind::line_color, for_strokes},
    {"fade",            "--fade",            Section::output, Kind::flag,       for_strokes},
    {"taper",           "--taper",           Section::output, Kind::number,     for_strokes},
    {"width_by",        "--width-by",        Section::output, Kind::text,       for_strokes},
    {"cap",             "--cap",             Section::output, Kind::text,       for_strokes},
};
// clang-format on

/// Options that are not keys of the table but have their place in a pipeline file: where each goes.
/// (-o and the movies' and OBJ's files are output names, templated; the instant is [input]'s; the rest are
/// the command line's alone.)
struct OtherOption {
    std::string_view option;
    std::string_view key;  // "" for an option a pipeline does not need (--force, --print-pipeline, --help)
    unsigned commands;
};
inline constexpr OtherOption other_options[] = {
    {"-o", "output", for_all},
    {"--output", "output", for_all},
    {"--apng", "apng", for_animate},
    {"--gif", "gif", for_animate},
    {"--uv-out", "uv_out", for_lapped},
    {"--style", "style", for_render},
    {"--animation", "animation", for_all},
    {"--time", "time", for_all},
    {"--frame", "frame", for_all},
    {"--force", "", for_all},
    {"--print-pipeline", "", for_all},
    {"-h", "", for_all},
    {"--help", "", for_all},
};

inline const OtherOption* other_option(std::string_view option, unsigned command) {
    for (const auto& o : other_options)
        if (o.option == option && (o.commands & command)) return &o;
    return nullptr;
}

inline const Key* key_named(std::string_view name, unsigned command = for_all) {
    for (const auto& k : keys)
        if (k.name == name && (k.commands & command)) return &k;
    return nullptr;
}

inline const Key* key_for_option(std::string_view option, unsigned command = for_all) {
    for (const auto& k : keys)
        if (k.option == option && (k.commands & command)) return &k;
    return nullptr;
}

/// What the value of `kind` looks like, for "expects ..." messages.
inline std::string_view kind_expects(Kind kind) {
    switch (kind) {
        case Kind::flag: return "true or false";
        case Kind::integer: return "an integer";
        case Kind::number: return "a number";
        case Kind::text: return "a string";
        case Kind::path: return "a file name (a string)";
        case Kind::list: return "an array of strings";
        case Kind::numbers: return "an array of numbers";
        case Kind::size: return "[WIDTH, HEIGHT] (two integers)";
        case Kind::vec3: return "[X, Y, Z] (three numbers)";
        case Kind::color4: return "[R, G, B, A] (four integers 0-255)";
        case Kind::line_color: return "[R, G, B], or a table of FAMILY = [R, G, B]";
        case Kind::line_width: return "a number, or a table of FAMILY = number";
    }
    return "a value";
}

/// A number as the shortest text that reads back as the same double (what a pipeline gives the option parser).
inline std::string number_text(double v) {
    char buf[64];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

// --- the other way: an option's text as a TOML value (--print-pipeline) -------------------------------------

/// `text` as a TOML basic string.
inline std::string toml_string(std::string_view text) {
    std::string out = "\"";
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') out += '\\', out += ch;
        else if (c < 0x20 || c == 0x7F) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04X", c);
            out += buf;
        } else out += ch;
    }
    return out + "\"";
}

/// Whether `text` is a TOML number that is also what the option parser reads (a decimal integer or float with
/// no leading zeros, no '+', no bare '.').
inline bool is_toml_number(std::string_view t) {
    std::size_t i = t.starts_with('-') ? 1 : 0;
    const auto digits = [&] {
        const std::size_t from = i;
        while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
        return i - from;
    };
    const std::size_t lead = i;
    const std::size_t whole = digits();
    if (whole == 0 || (whole > 1 && t[lead] == '0')) return false;
    if (i < t.size() && t[i] == '.') {
        ++i;
        if (digits() == 0) return false;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
        if (digits() == 0) return false;
    }
    return i == t.size();
}

/// `text` split at `separator` as a TOML array of numbers, or nothing when a part is not one.
inline std::optional<std::string> toml_number_array(std::string_view text, char separator, std::size_t count = 0) {
    std::vector<std::string_view> parts;
    for (std::size_t from = 0;;) {
        const std::size_t at = text.find(separator, from);
        parts.push_back(text.substr(from, at == std::string_view::npos ? std::string_view::npos : at - from));
        if (at == std::string_view::npos) break;
        from = at + 1;
    }
    if (count && parts.size() != count) return std::nullopt;
    std::string out = "[";
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (!is_toml_number(parts[i])) return std::nullopt;
        out += (i ? ", " : "") + std::string(parts[i]);
    }
    return out + "]";
}

/// The TOML value of key `k` for an option given as `text` (nothing for a flag): a typed value where the text
/// is one, else the text as a string (which the key also takes).
inline std::string toml_value(const Key& k, const std::optional<std::string>& text) {
    if (k.kind == Kind::flag || !text) return "true";
    const std::string& t = *text;
    std::optional<std::string> typed;
    switch (k.kind) {
        case Kind::integer:
        case Kind::number:
            if (is_toml_number(t)) typed = t;
            break;
        case Kind::size: typed = toml_number_array(t, 'x', 2); break;
        case Kind::vec3: typed = toml_number_array(t, ',', 3); break;
        case Kind::color4: typed = toml_number_array(t, ',', 4); break;
        case Kind::numbers: typed = toml_number_array(t, ','); break;
        case Kind::line_color:
            if (t.find(':') == std::string::npos) typed = toml_number_array(t, ',', 3);
            break;
        case Kind::line_width:
            if (t.find(':') == std::string::npos && is_toml_number(t)) typed = t;
            break;
        case Kind::list: {
            std::string out = "[";
            std::size_t n = 0;
            for (std::size_t from = 0; from <= t.size();) {
                std::size_t at = t.find(',', from);
                if (at == std::string::npos) at = t.size();
                if (at > from) out += (n++ ? ", " : "") + toml_string(t.substr(from, at - from));
                from = at + 1;
            }
            typed = out + "]";
            break;
        }
        default: break;
    }
    return typed ? *typed : toml_string(t);
}

}  // namespace zahir::cli::pipeline
