// zahir manifest: the command (its help and entry point are declared in manifest.hpp).

#include "manifest.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include "cli.hpp"
#include "zahir/io/detail/read_file.hpp"

namespace zahir::cli {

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

int run_manifest(std::span<const std::string_view> argv) {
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
