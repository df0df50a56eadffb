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
#include <sstream>
#include <string>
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

/// "0-3,7": the numbers in `v` (sorted) as ranges.
inline std::string ranges(const std::vector<std::size_t>& v) {
    std::string out;
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        out += (out.empty() ? "" : ",") + std::to_string(v[i]) + (j > i ? "-" + std::to_string(v[j]) : "");
        i = j + 1;
    }
    return out;
}

inline int run_manifest(std::span<const std::string_view> argv) {
    Args args("manifest", argv);
    if (args.help()) {
        std::cout << manifest_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto words = args.finish();
    if (words.empty() || words[0] != "merge")
        throw UsageError("manifest: expected 'merge' (see zahir manifest --help)");
    if (words.size() < 2) throw UsageError("manifest merge: give the shard manifests");
    std::map<std::size_t, ManifestEntry> jobs;
    std::optional<ManifestEntry> first;
    for (std::size_t i = 1; i < words.size(); ++i)
        for (auto& e : read_manifest(words[i])) {
            if (!first) first = e;
            if (e.pipeline != first->pipeline || e.of != first->of)
                throw UsageError("manifest merge: " + words[i] + ": job " + std::to_string(e.job) +
                                 " is of another pipeline (" + e.pipeline + ", " + std::to_string(e.of) +
                                 " jobs) than " + first->pipeline + " (" + std::to_string(first->of) + " jobs)");
            const auto it = jobs.find(e.job);
            if (it == jobs.end() || (it->second.status != "ok" && e.status == "ok")) jobs[e.job] = std::move(e);
        }
    std::string text;
    std::vector<std::size_t> missing, failed;
    const std::size_t of = first ? first->of : 0;
    for (std::size_t j = 0; j < of; ++j) {
        const auto it = jobs.find(j);
        if (it == jobs.end()) {
            missing.push_back(j);
            continue;
        }
        if (it->second.status != "ok") failed.push_back(j);
        text += manifest_line(it->second);
    }
    if (out && !is_stdout(*out)) {
        const std::vector<std::filesystem::path> inputs(words.begin() + 1, words.end());
        check_output(*out, inputs, true);
        io::detail::write_file_atomically(*out, text);
    } else {
        write_stdout(text);
    }
    std::cerr << "manifest: " << of << " jobs: " << (jobs.size() - failed.size()) << " ok, " << failed.size()
              << " failed, " << missing.size() << " missing\n";
    for (const auto j : failed)
        std::cerr << "manifest: failed: job " << j << " " << jobs[j].id << ": " << jobs[j].message << "\n";
    if (!missing.empty()) std::cerr << "manifest: missing: jobs " << ranges(missing) << "\n";
    return failed.empty() && missing.empty() ? exit_ok : exit_jobs_failed;
}

}  // namespace zahir::cli
