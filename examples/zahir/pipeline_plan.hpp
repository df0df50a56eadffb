#pragma once
// A pipeline's outputs as the option structs render and lines parse (their own parsers, fed the options the keys
// stand for), so that `zahir run` draws with the same code as those commands. Which output type a table is, is
// chosen at run time among the compiled ones (a std::variant, no virtual dispatch).

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "lines.hpp"
#include "pipeline_file.hpp"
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

struct OutputPlan {
    std::variant<RenderPlan, LinesPlan> what;
    std::string name;  // the name template
    std::size_t line = 0;
};

/// `args` as a command line, parsed by `parse`; a UsageError from it is rethrown naming the key whose option
/// its message names (else the output's line).
template <class F>
auto parse_options(const Pipeline& p, const OutputSpec& o, const std::string& command, F&& parse) {
    std::vector<std::string> words;
    for (const auto& a : o.args) {
        if (a.value) words.push_back(a.option + "=" + *a.value);
        else words.push_back(a.option);
    }
    const std::vector<std::string_view> views(words.begin(), words.end());
    Args args(command, views);
    try {
        auto out = parse(args);
        args.finish();
        return out;
    } catch (const UsageError& e) {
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
                return l;
            });
            const std::string ext = io::detail::lowercase(std::filesystem::path(o.name).extension().string());
            if (ext != ".json" && ext != ".svg")
                throw error_at(p.file, o.line, "output", o.name + ": write .json or .svg");
            if (!plan.ext.empty() && plan.ext != ext)
                throw error_at(p.file, o.line, "output", "format " + plan.ext.substr(1) + " but " + o.name + " is " +
                                                             ext.substr(1));
            plan.ext = ext;
            out.push_back({plan, o.name, o.line});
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
            out.push_back({plan, o.name, o.line});
        }
    }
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
