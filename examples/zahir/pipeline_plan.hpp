#pragma once
// A pipeline's outputs as the option structs render and lines parse (their own parsers, fed the options the keys
// stand for), so that `zahir run` draws with the same code as those commands; animate, lapped, curvature and
// export outputs as those commands' command lines, checked by their parsers before any work. Which output type a table
// is, is chosen at run time among the compiled ones (a std::variant, no virtual dispatch).

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "animate.hpp"
#include "curvature.hpp"
#include "export.hpp"
#include "lapped.hpp"
#include "lines.hpp"
#include "pipeline_file.hpp"
#include "print_pipeline.hpp"
#include "render.hpp"

namespace zahir::cli::pipeline {

/// One picture per job: `zahir render` with these options.
struct RenderPlan {
    Style style{};
    std::string style_name;
    RenderOptions options;
    LineOptions lines;
    const OutputSpec* spec = nullptr;  // its shader, when it has one
};

/// One JSON or SVG per job: `zahir lines` with these options.
struct LinesPlan {
    LineOptions lines;
    ViewOptions view;
    std::string ext;  // ".json" or ".svg"
};

/// [[animate]], [[lapped]], [[curvature]], [[export]]: the command itself (run_animate...), run for each job
/// on its command line: the options the keys stand for, then FILE, the instant and the job's files.
struct CommandPlan {
    int (*run)(std::span<const std::string_view>) = nullptr;
    std::vector<std::string> words;  // the options
    std::string style_name;          // {style}: animate's style, else the command's name
    bool instant = false;            // given the job's --time or --frame (lapped, export)
    bool per_view = true;            // false: written once per input and frame (curvature, export)
};

struct OutputPlan {
    std::variant<RenderPlan, LinesPlan, CommandPlan> what;
    std::string name;  // the name template
    std::size_t line = 0;
    std::vector<std::pair<std::string, std::string>> names;  // every file written: (option, name template)
};

/// The command-line words of the options an output's keys stand for.
inline std::vector<std::string> option_words(const OutputSpec& o) {
    std::vector<std::string> words;
    for (const auto& a : o.args) {
        if (a.value) words.push_back(a.option + "=" + *a.value);
        else words.push_back(a.option);
    }
    return words;
}

/// A command's UsageError about the options of `o`, rethrown naming the key whose option its message names
/// (else the key one of whose values it quotes, else the output's line).
[[noreturn]] inline void rethrow_at(const Pipeline& p, const OutputSpec& o, const std::string& command,
                                    const UsageError& e) {
    std::string message = e.what();
    if (message.starts_with(command + ": ")) message.erase(0, command.size() + 2);
    for (const auto& a : o.args)
        if (message.find(a.option) != std::string::npos) throw error_at(p.file, a.line, a.key, message);
    // No option named: the key one of whose values the message quotes ('ridgez' of lines = [..., "ridgez"]).
    for (const auto& a : o.args)
        for (const auto& piece : split_list(a.value.value_or(""), ','))
            if (message.find("'" + piece + "'") != std::string::npos) throw error_at(p.file, a.line, a.key, message);
    throw error_at(p.file, o.line, "", message);
}

/// A LoadError of a file an option names, read as it is parsed (--tam DIR), rethrown at its key.
[[noreturn]] inline void rethrow_load_at(const Pipeline& p, const OutputSpec& o, const LoadError& e) {
    for (const auto& a : o.args)
        if (a.option == "--tam") throw error_at(p.file, a.line, a.key, e.what());
    throw e;
}

/// `args` as a command line, parsed by `parse`; a UsageError from it is rethrown at its key (rethrow_at).
template <class F>
auto parse_options(const Pipeline& p, const OutputSpec& o, const std::string& command, F&& parse) {
    const std::vector<std::string> words = option_words(o);
    const std::vector<std::string_view> views(words.begin(), words.end());
    Args args(command, views);
    try {
        auto out = parse(args);
        args.finish();
        return out;
    } catch (const UsageError& e) {
        rethrow_at(p, o, command, e);
    } catch (const LoadError& e) {
        rethrow_load_at(p, o, e);
    }
}

/// An [[animate]] or [[lapped]] table checked by its command's own parser (pipeline::options_only: it stops
/// before reading or writing anything), on the first input with the files' templates.
inline CommandPlan plan_command(const Pipeline& p, const OutputSpec& o) {
    const bool animate = o.command == Command::animate;
    const std::string command(command_names[int(o.command)]);
    using Run = int (*)(std::span<const std::string_view>);
    constexpr Run runs[] = {nullptr, nullptr, run_animate, run_lapped, run_curvature, run_export};
    CommandPlan plan{runs[int(o.command)], option_words(o), animate ? "phong" : command,
                     o.command == Command::lapped || o.command == Command::export_,
                     o.command == Command::animate || o.command == Command::lapped};
    for (const auto& a : o.args)
        if (a.option == "--style") plan.style_name = *a.value;
    // curvature reads one mesh file (no instant of an animation).
    std::error_code ec;
    if (o.command == Command::curvature)
        for (const auto& in : p.inputs)
            if (is_gltf_path(in) || is_md2_path(in) || std::filesystem::is_directory(in, ec))
                throw error_at(p.file, o.line, "output",
                               in.string() +
                                   " is animated; [[curvature]] reads one mesh "
                                   "(write the pose with [[export]], then run on it)");
    std::vector<std::string> words = plan.words;
    words.push_back(p.inputs.front().string());
    for (const auto& [option, name] : o.names) words.push_back(option + "=" + name);
    const std::vector<std::string_view> views(words.begin(), words.end());
    struct OnlyOptions {
        OnlyOptions() { options_only() = true; }
        ~OnlyOptions() { options_only() = false; }
    };
    try {
        const OnlyOptions only;
        plan.run(views);
    } catch (const UsageError& e) {
        rethrow_at(p, o, command, e);
    } catch (const LoadError& e) {
        rethrow_load_at(p, o, e);
    }
    // What the command checks only once it runs: the files' kinds.
    for (const auto& [option, name] : o.names) {
        const std::string ext = io::detail::lowercase(std::filesystem::path(name).extension().string());
        std::vector<std::string> want{option == "--uv-out" ? ".obj" : option == "--gif" ? ".gif" : ".png"};
        if (option == "-o" && o.command == Command::curvature) want = {".csv", ".ply"};
        if (option == "-o" && o.command == Command::export_) want = {".ply", ".obj", ".off"};
        if ((option != "-o" || !animate) && std::find(want.begin(), want.end(), ext) == want.end()) {
            std::string names;
            for (const auto& w : want) names += (names.empty() ? "" : " or ") + w.substr(1);
            throw error_at(p.file, o.line, other_option(option, for_all)->key, name + ": write " + names);
        }
    }
    return plan;
}

/// What would fail only once a job draws, found now (after the parsers have checked each value's form): a camera whose
/// eye is its target, or whose up is zero or along the view direction (for every view of the pipeline whose direction
/// is known before the model is loaded), and a --texture that cannot be read. Each an error at its key.
inline void check_job_values(const Pipeline& p, const OutputSpec& o) {
    const OptionArg *eye = nullptr, *target = nullptr, *up = nullptr;
    std::optional<float> azimuth, elevation;
    for (const auto& a : o.args) {
        if (a.option == "--eye") eye = &a;
        else if (a.option == "--target") target = &a;
        else if (a.option == "--up") up = &a;
        else if (a.option == "--azimuth") azimuth = std::stof(*a.value);
        else if (a.option == "--elevation") elevation = std::stof(*a.value);
        else if (a.option == "--texture") {
            std::uintmax_t size = 0;
            if (const auto why = io::detail::unreadable_reason(*a.value, io::detail::max_input_bytes, size))
                throw error_at(p.file, a.line, a.key, *a.value + ": " + *why);
        }
    }
    const auto vec = [](const OptionArg* a) { return detail::parse_vec3(a->option, *a->value); };
    if (up && !(glm::length(vec(up)) > 0.0f)) throw error_at(p.file, up->line, up->key, "must not be zero");
    if (eye && target && vec(eye) == vec(target))
        throw error_at(p.file, target->line, target->key, "is the eye's point (the camera looks nowhere)");
    if (!up) return;
    std::vector<Vec3> directions;  // from the target to the eye
    if (eye && target) directions.push_back(vec(eye) - vec(target));
    else if (!eye && !target)
        for (const auto& v : p.views) {
            const float az = glm::radians(v.azimuth.value_or(azimuth.value_or(30.0f)));
            const float el = glm::radians(std::clamp(v.elevation.value_or(elevation.value_or(15.0f)), -89.0f, 89.0f));
            directions.emplace_back(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
        }
    for (const auto& d : directions)
        if (glm::length(glm::cross(d, vec(up))) == 0.0f)
            throw error_at(p.file, up->line, up->key, "is along the view direction (the picture would have no up)");
}

inline std::vector<OutputPlan> plan_outputs(const Pipeline& p) {
    std::vector<OutputPlan> out;
    for (const auto& o : p.outputs) {
        if (o.command == Command::lines) {
            LinesPlan plan = parse_options(p, o, "lines", [](Args& args) {
                LinesPlan l;
                l.lines = parse_line_options("lines", args, "silhouette,boundary");
                l.view = parse_view_options("lines", args);
                if (const auto f = args.value("--format")) {
                    if (*f != "json" && *f != "svg")
                        throw UsageError("lines: --format must be json or svg, got '" + *f + "'");
                    l.ext = "." + *f;
                }
                parse_input_options(args);
                refuse_orthographic_lines("lines", l.view, l.lines.families);
                return l;
            });
            const std::string ext = io::detail::lowercase(std::filesystem::path(o.name).extension().string());
            if (ext != ".json" && ext != ".svg")
                throw error_at(p.file, o.line, "output", o.name + ": write .json or .svg");
            if (!plan.ext.empty() && plan.ext != ext)
                throw error_at(p.file, o.line, "output",
                               "format " + plan.ext.substr(1) + " but " + o.name + " is " + ext.substr(1));
            plan.ext = ext;
            out.push_back({plan, o.name, o.line, o.names});
            continue;
        }
        if (o.command != Command::render) {
            out.push_back({plan_command(p, o), o.name, o.line, o.names});
            continue;
        }
        for (const auto& style_name : o.styles) {
            const auto it = std::find(style_names.begin(), style_names.end(), style_name);
            if (it == style_names.end())
                throw error_at(p.file, o.line, "style",
                               "unknown style '" + style_name +
                                   "' (phong, gooch, toon, textured, normals, depth, edges, lines, hatching)");
            RenderPlan plan = parse_options(p, o, "render", [](Args& args) {
                RenderPlan r;
                r.options = parse_render_options("render", args);
                r.lines = parse_line_options("render", args, "");
                refuse_orthographic_lines("render", r.options, r.lines.families);
                return r;
            });
            plan.style = Style(it - style_names.begin());
            plan.style_name = style_name;
            plan.spec = &o;
            if (plan.lines.any() && plan.style == Style::edges)
                throw error_at(p.file, o.line, "style",
                               "lines do not combine with style edges (image-space edges); use gooch or lines");
            if (io::detail::lowercase(std::filesystem::path(o.name).extension().string()) != ".png")
                throw error_at(p.file, o.line, "output", o.name + ": [[render]] writes PNG (name it .png)");
            out.push_back({plan, o.name, o.line, o.names});
        }
    }
    for (const auto& o : p.outputs) check_job_values(p, o);  // after the parsers: the values are well formed
    return out;
}

/// How the input is read, from [input]'s orient and up_axis (the same for every output).
inline InputOptions plan_orient(const Pipeline& p) {
    InputOptions input;
    for (const auto& a : p.outputs.front().args)
        if (a.option == "--orient" || a.option == "--up-axis") {
            const std::vector<std::string_view> words{a.option, *a.value};
            Args args("run", words);
            try {
                const InputOptions one = parse_input_options(args);
                if (a.option == "--orient") input.orient = one.orient;
                else input.up_axis = one.up_axis;
            } catch (const UsageError& e) {
                throw error_at(p.file, a.line, a.key, e.what());
            }
        }
    return input;
}

}  // namespace zahir::cli::pipeline
