#pragma once
// The manifest of a run (JSON lines, one object a job: what it read, with hashes, what it wrote, how long it
// took, whether it worked), and `zahir manifest merge`, which joins the manifests of a run's shards and says
// which jobs are missing or failed.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "zahir/io/detail/read_file.hpp"

namespace zahir::cli {

/// Exit code of `zahir run` and `zahir manifest merge` when a job failed or is missing (the others ran).
inline constexpr int exit_jobs_failed = 3;

struct ManifestEntry {
    std::size_t job = 0, of = 0;
    std::string id, shard, pipeline;
    std::vector<std::pair<std::string, std::string>> inputs;  // (path, FNV-1a 64 in hex)
    std::vector<std::string> outputs;
    double seconds = 0;
    std::string status, message;  // "ok" or "failed"
};

inline std::string manifest_line(const ManifestEntry& e) {
    nlohmann::ordered_json j;
    j["job"] = e.job;
    j["of"] = e.of;
    j["id"] = e.id;
    j["shard"] = e.shard;
    j["pipeline"] = e.pipeline;
    j["inputs"] = nlohmann::ordered_json::array();
    for (const auto& [path, hash] : e.inputs) j["inputs"].push_back({{"path", path}, {"fnv1a64", hash}});
    j["outputs"] = e.outputs;
    j["seconds"] = std::round(e.seconds * 1000.0) / 1000.0;
    j["status"] = e.status;
    j["message"] = e.message;
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

/// The entries of a manifest file; a line that is not one is an error naming the file and the line.
inline std::vector<ManifestEntry> read_manifest(const std::filesystem::path& file) {
    std::string text;
    try {
        text = io::detail::read_file(file, std::uintmax_t{1} << 30);
    } catch (const LoadError& e) {
        throw UsageError(file.string() + ": " + e.reason());
    }
    std::vector<ManifestEntry> out;
    std::istringstream in(text);
    std::size_t number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        if (line.empty()) continue;
        try {
            const auto j = nlohmann::json::parse(line);
            ManifestEntry e;
            e.job = j.at("job").get<std::size_t>();
            e.of = j.at("of").get<std::size_t>();
            e.id = j.at("id").get<std::string>();
            e.shard = j.at("shard").get<std::string>();
            e.pipeline = j.at("pipeline").get<std::string>();
            for (const auto& i : j.at("inputs"))
                e.inputs.emplace_back(i.at("path").get<std::string>(), i.at("fnv1a64").get<std::string>());
            e.outputs = j.at("outputs").get<std::vector<std::string>>();
            e.seconds = j.at("seconds").get<double>();
            e.status = j.at("status").get<std::string>();
            e.message = j.at("message").get<std::string>();
            if (e.of == 0 || e.job >= e.of)
                throw std::out_of_range("job " + std::to_string(e.job) + " of " + std::to_string(e.of));
            out.push_back(std::move(e));
        } catch (const std::exception& e) {
            throw UsageError(file.string() + ":" + std::to_string(number) + ": not a manifest entry (" + e.what() +
                             ")");
        }
    }
    return out;
}

inline constexpr std::string_view manifest_help = R"(usage: zahir manifest merge A.jsonl B.jsonl ... [-o OUT.jsonl]

Joins the manifests of a run's shards (zahir run --manifest) into one, each job once, in job order (an ok
entry wins over a failed one), written to OUT.jsonl or standard output; says on stderr how many jobs are ok,
failed and missing, naming them. Exit 0 when every job is there and ok, 3 when one is missing or failed, 2 for
a file that is not a manifest or manifests of different pipelines.
)";

/// zahir manifest: the exit code.
int run_manifest(std::span<const std::string_view> argv);

}  // namespace zahir::cli
