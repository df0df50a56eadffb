#pragma once
// --print-pipeline (zahir render, lines, animate, lapped): the pipeline file that does what the command line
// does; `zahir run` on it writes the same bytes. Paths are written absolute, so the file runs from anywhere.

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "pipeline_keys.hpp"

namespace zahir::cli::pipeline {

/// While set, animate and lapped return once their options are parsed and checked, before any output is
/// checked or any file read: zahir run checks an [[animate]] or [[lapped]] table with the command's own parser.
inline bool& options_only() {
    static bool only = false;
    return only;
}

inline std::string absolute_path(const std::string& p) {
    return std::filesystem::absolute(p).lexically_normal().string();
}

/// The lines of a pipeline file for `command` with the options `args` was given and FILE `input`.
struct PipelineSections {
    std::string input, camera, output;  // [input], [camera], the output table's keys but those of strokes
    std::string names;                  // the output table's files
    std::string strokes;                // the output table's line families and their strokes' keys
};

/// The sections of the pipeline of `command` with the options `args` was given and FILE `input`; `skip`: options
/// the caller writes itself.
inline PipelineSections pipeline_sections(const std::string& command, const Args& args,
                                          const std::filesystem::path& input,
                                          std::initializer_list<std::string_view> skip = {}) {
    const auto absolute = absolute_path;
    const unsigned mask = command_mask(command);
    PipelineSections out;
    std::string* sections[3] = {&out.input, &out.camera, &out.output};
    *sections[0] = "files = [" + toml_string(absolute(input.string())) + "]\n";
    std::string& names = out.names;
    for (const auto& [option, value] : args.given()) {
        if (std::find(skip.begin(), skip.end(), option) != skip.end()) continue;
        if (const OtherOption* o = other_option(option, mask)) {
            if (o->key.empty()) continue;
            if (o->key == "style" || o->key == "animation")
                *sections[o->key == "style" ? 2 : 0] += std::string(o->key) + " = " + toml_string(*value) + "\n";
            else if (o->key == "time")
                *sections[0] += "time = " + (is_toml_number(*value) ? *value : number_text(std::stod(*value))) + "\n";
            else if (o->key == "frame") *sections[0] += "frame = " + *value + "\n";
            else names += std::string(o->key) + " = " + toml_string(absolute(*value)) + "\n";
        } else if (const Key* k = key_for_option(option, mask)) {
            const std::optional<std::string> text = k->kind == Kind::path ? std::optional(absolute(*value)) : value;
            const bool stroke = k->section == Section::output && k->commands == for_strokes;
            (stroke ? out.strokes : *sections[int(k->section)]) +=
                std::string(k->name) + " = " + toml_value(*k, text) + "\n";
        } else throw UsageError(command + ": --print-pipeline: the pipeline has no key for " + option + " yet");
    }
    return out;
}

/// The pipeline of `command` with the options `args` was given and FILE `input` (its outputs are among them).
inline std::string pipeline_text(const std::string& command, const Args& args, const std::filesystem::path& input) {
    const PipelineSections s = pipeline_sections(command, args, input);
    return "# zahir run FILE: what `zahir " + command + "` does with these options\n[input]\n" + s.input +
           "\n[camera]\n" + s.camera + "\n[[" + command + "]]\n" + s.names + s.output + s.strokes;
}

/// zahir gallery's pipeline: [[render]] of `styles` into `output` (a {style} template), the strokes over every
/// style but edges (which does not take them: a table of its own).
inline std::string gallery_pipeline_text(const Args& args, const std::filesystem::path& input,
                                         const std::filesystem::path& output, const std::vector<std::string>& styles) {
    const PipelineSections s = pipeline_sections("render", args, input, {"-o", "--output", "--name"});
    const std::string names = "output = " + toml_string(absolute_path(output.string())) + "\n";
    const auto table = [&](const std::vector<std::string>& which, bool strokes) {
        std::string t = "\n[[render]]\n" + names + "style = [";
        for (std::size_t i = 0; i < which.size(); ++i) t += (i ? ", " : "") + toml_string(which[i]);
        return t + "]\n" + s.output + (strokes ? s.strokes : "");
    };
    std::string text = "# zahir run FILE: what `zahir gallery` does with these options\n[input]\n" + s.input +
                       "\n[camera]\n" + s.camera;
    const bool edges = std::find(styles.begin(), styles.end(), "edges") != styles.end();
    if (s.strokes.empty() || !edges) return text + table(styles, true);
    std::vector<std::string> stroked;
    for (const auto& style : styles)
        if (style != "edges") stroked.push_back(style);
    return text + table(stroked, true) + table({"edges"}, false);
}

/// --print-pipeline's end of a command (prints the pipeline), or options_only()'s (prints nothing).
inline int print_pipeline(const std::string& command, const Args& args, const std::filesystem::path& input) {
    if (!options_only()) write_stdout(pipeline_text(command, args, input));
    return exit_ok;
}

/// The options of `command` (mask) that no key stands for and no other place of a pipeline file takes: what
/// `zahir run --check-keys` lists. `asked`: every option the command's parser asked for.
inline std::vector<std::string> unkeyed(unsigned mask, const std::vector<std::string>& asked) {
    std::vector<std::string> out;
    for (const auto& option : asked)
        if (!other_option(option, mask) && !key_for_option(option, mask) &&
            std::find(out.begin(), out.end(), option) == out.end())
            out.push_back(option);
    return out;
}

}  // namespace zahir::cli::pipeline
