#pragma once
// --print-pipeline (zahir render, zahir lines): the pipeline file that does what the command line does; `zahir
// run` on it writes the same bytes. Paths are written absolute, so the file runs from anywhere.

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "pipeline_keys.hpp"

namespace zahir::cli::pipeline {

/// The pipeline of `command` (render or lines) with the options `args` was given, FILE `input` and -o `output`.
inline std::string pipeline_text(const std::string& command, const Args& args, const std::filesystem::path& input,
                                 const std::filesystem::path& output) {
    namespace fs = std::filesystem;
    std::string sections[3];  // input, camera, output
    sections[0] = "files = [" + toml_string(fs::absolute(input).lexically_normal().string()) + "]\n";
    sections[2] = "output = " + toml_string(fs::absolute(output).lexically_normal().string()) + "\n";
    for (const auto& [option, value] : args.given()) {
        if (option == "-o" || option == "--output" || option == "--force" || option == "--print-pipeline") continue;
        if (option == "--style") sections[2] += "style = " + toml_string(*value) + "\n";
        else if (option == "--animation") sections[0] += "animation = " + toml_string(*value) + "\n";
        else if (option == "--time")
            sections[0] += "time = " + (is_toml_number(*value) ? *value : number_text(std::stod(*value))) + "\n";
        else if (const Key* k = key_for_option(option)) {
            const std::optional<std::string> text =
                k->kind == Kind::path ? std::optional(fs::absolute(*value).lexically_normal().string()) : value;
            sections[int(k->section)] += std::string(k->name) + " = " + toml_value(*k, text) + "\n";
        } else
            throw UsageError(command + ": --print-pipeline: the pipeline has no key for " + option + " yet");
    }
    return "# zahir run FILE: what `zahir " + command + "` does with these options\n[input]\n" + sections[0] +
           "\n[camera]\n" + sections[1] + "\n[[" + command + "]]\n" + sections[2];
}

}  // namespace zahir::cli::pipeline
