#pragma once
// A pipeline's jobs: one per input x frame x view, in that order (so a model is loaded once, and posed once a
// frame), numbered from 0; each job writes every output, named by the output's template. The list is the same
// on every machine, which is what --shard K/N splits (jobs whose index mod N is K).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pipeline_plan.hpp"

namespace zahir::cli::pipeline {

struct Job {
    std::size_t index = 0, input = 0, frame = 0, view = 0;
    std::string id;                              // MODEL/FRAME/VIEW
    std::vector<std::filesystem::path> outputs;  // every file of every OutputPlan, in plan order
    std::vector<std::size_t> first;              // plan k's files: outputs[first[k]] to outputs[first[k + 1]]

    const std::filesystem::path& output(std::size_t plan) const { return outputs[first[plan]]; }
};

/// The {style} of an output: render's style, lines' format, animate's style, "lapped".
inline std::string style_field(const OutputPlan& o) {
    if (const auto* r = std::get_if<RenderPlan>(&o.what)) return r->style_name;
    if (const auto* l = std::get_if<LinesPlan>(&o.what)) return l->ext.substr(1);
    return std::get<CommandPlan>(o.what).style_name;
}

/// `name` (a template of `o`) with {model}, {view}, {style}, {frame} and {time} replaced; another {...} is an
/// error at the output's line.
inline std::string expand_name(const Pipeline& p, const OutputPlan& o, const std::string& name,
                               const std::string& model, const std::string& view, const FrameSpec& frame) {
    std::string out;
    for (std::size_t i = 0; i < name.size(); ++i) {
        if (name[i] != '{') {
            out += name[i];
            continue;
        }
        const std::size_t end = name.find('}', i);
        const std::string field = name.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
        if (field == "model") out += model;
        else if (field == "view") out += view;
        else if (field == "frame") out += frame.name;
        else if (field == "time") out += number_text(frame.time.value_or(0.0));
        else if (field == "style") out += style_field(o);
        else
            throw error_at(
                p.file, o.line, "output",
                "unknown field {" + field + "} in '" + name + "' ({model}, {view}, {style}, {frame}, {time})");
        i = end;
    }
    return out;
}

/// Every job of the pipeline. Two jobs (or two outputs of one) that would write one file are an error naming
/// the output's line: its template needs another field.
inline std::vector<Job> make_jobs(const Pipeline& p, const std::vector<OutputPlan>& plans) {
    std::vector<Job> jobs;
    std::map<std::filesystem::path, std::string> written;
    for (std::size_t i = 0; i < p.inputs.size(); ++i) {
        const std::string model = p.inputs[i].stem().string();
        for (std::size_t f = 0; f < p.frames.size(); ++f)
            for (std::size_t v = 0; v < p.views.size(); ++v) {
                Job job{jobs.size(), i, f, v, model + "/" + p.frames[f].name + "/" + p.views[v].name, {}, {}};
                for (const auto& o : plans) {
                    job.first.push_back(job.outputs.size());
                    // A file of the model at this instant, not of a view: written by the instant's first job.
                    if (const auto* c = std::get_if<CommandPlan>(&o.what); c && !c->per_view && v > 0) continue;
                    for (const auto& [option, name] : o.names) {
                        std::filesystem::path path = expand_name(p, o, name, model, p.views[v].name, p.frames[f]);
                        path = path.lexically_normal();
                        const auto [it, fresh] = written.emplace(path, job.id);
                        if (!fresh)
                            throw error_at(p.file, o.line, other_option(option, for_all)->key,
                                           path.string() + " would be written by job " + it->second + " and by job " +
                                               job.id + "; add {model}, {view}, {frame} or {style} to the name");
                        job.outputs.push_back(path);
                    }
                }
                job.first.push_back(job.outputs.size());
                jobs.push_back(std::move(job));
            }
    }
    return jobs;
}

/// --shard K/N: (K, N), 0 <= K < N.
inline std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    std::size_t k = 0, n = 0;
    const auto num = [](std::string_view s, std::size_t& v) {
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc() && end == s.data() + s.size() && !s.empty();
    };
    if (slash == std::string::npos || !num(std::string_view(text).substr(0, slash), k) ||
        !num(std::string_view(text).substr(slash + 1), n) || n == 0 || k >= n)
        throw UsageError("run: --shard expects K/N with 0 <= K < N (a job array's index and count), got '" + text +
                         "'");
    return {k, n};
}

}  // namespace zahir::cli::pipeline
