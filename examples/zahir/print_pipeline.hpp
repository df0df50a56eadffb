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

/// The pipeline of `command` with the options `args` was given and FILE `input` (its outputs are among them).
inline std::string pipeline_text(const std::string& command, const Args& args, const std::filesystem::path& input) {
    namespace fs = std::filesystem;
    const auto absolute = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
    const unsigned mask = command_mask(command);
    std::string sections[3];  // input, camera, output
    sections[0] = "files = [" + toml_string(absolute(input.string())) + "]\n";
    std::string names;  // the output's files first
    for (const auto& [option, value] : args.given()) {
        if (const OtherOption* o = other_option(option, mask)) {
            if (o->key.empty()) continue;
            if (o->key == "style" || o->key == "animation") sections[o->key == "style" ? 2 : 0] += std::string(o->key) + " = " + toml_string(*value) + "\n";
            else if (o->key == "time")
                sections[0] += "time = " + (is_toml_number(*value) ? *value : number_text(std::stod(*value))) + "\n";
            else if (o->key == "frame") sections[0] += "frame = " + *value + "\n";
            else names += std::string(o->key) + " = " + toml_string(absolute(*value)) + "\n";
        } else if (const Key* k = key_for_option(option, mask)) {
            const std::optional<std::string> text = k->kind == Kind::path ? std::optional(absolute(*value)) : value;
            sections[int(k->section)] += std::string(k->name) + " = " + toml_value(*k, text) + "\n";
        } else
            throw UsageError(command + ": --print-pipeline: the pipeline has no key for " + option + " yet");
    }
    return "# zahir run FILE: what `zahir " + command + "` does with these options\n[input]\n" + sections[0] +
           "\n[camera]\n" + sections[1] + "\n[[" + command + "]]\n" + names + sections[2];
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
