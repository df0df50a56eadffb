// zahir run: the command (its help and entry point are declared in run.hpp).

#include "run.hpp"

#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>
#include "manifest.hpp"
#include "model_cache.hpp"
#include "pipeline_jobs.hpp"
#include "shader_pass.hpp"

namespace zahir::cli {

namespace detail {

/// FNV-1a 64 of a file's bytes, or of a folder's files (by name) in name order; "" when unreadable.
inline std::string input_hash(const std::filesystem::path& input) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(input, ec)) {
        for (const auto& e : std::filesystem::directory_iterator(input, ec))
            if (e.is_regular_file(ec)) files.push_back(e.path());
        std::sort(files.begin(), files.end());
    } else {
        files.push_back(input);
    }
    std::uint64_t h = pipeline::fnv1a64("");
    try {
        for (const auto& f : files) {
            h = pipeline::fnv1a64(f.filename().string(), h);
            h = pipeline::fnv1a64(io::detail::read_file(f), h);
        }
    } catch (const std::exception&) {
        return "";
    }
    return pipeline::hex64(h);
}

/// Writes a run's manifest as it goes: each line flushed once its job ends, so a killed run leaves the jobs done.
class ManifestWriter {
public:
    ManifestWriter() = default;
    explicit ManifestWriter(const std::filesystem::path& path) : path_(path), out_(path, std::ios::trunc) {
        if (!out_) throw WriteError(path.string() + ": cannot write the manifest");
    }
    void write(const ManifestEntry& e) {
        if (path_.empty()) return;
        out_ << manifest_line(e);
        out_.flush();
        if (!out_) throw WriteError(path_.string() + ": write failed (disk full?)");
    }

private:
    std::filesystem::path path_;
    std::ofstream out_;
};

}  // namespace detail

/// The run: the checked pipeline, its plans and jobs, and what this process does of them.
class PipelineRun {
public:
    PipelineRun(pipeline::Pipeline p, std::size_t shard, std::size_t shards)
        : p_(std::move(p)),
          plans_(pipeline::plan_outputs(p_)),
          orient_(pipeline::plan_orient(p_)),
          jobs_(pipeline::make_jobs(p_, plans_)),
          shard_(shard),
          shards_(shards) {
        for (const auto& j : jobs_)
            if (j.index % shards_ == shard_) mine_.push_back(j.index);
    }

    std::string progress = "text";

    /// Reads the old manifest (--resume) and keeps its ok entries that still hold; hashes the inputs.
    void resume_from(const std::optional<std::filesystem::path>& manifest, bool resume) {
        std::set<std::size_t> used;
        for (const auto j : mine_) used.insert(jobs_[j].input);
        for (const auto i : used) hashes_[i] = detail::input_hash(p_.inputs[i]);
        if (!resume || !std::filesystem::exists(*manifest)) return;
        for (auto& e : read_manifest(*manifest)) {
            if (e.job >= jobs_.size() || e.job % shards_ != shard_ || e.status != "ok") continue;
            const auto want = entry_for(jobs_[e.job]);
            bool same = e.pipeline == want.pipeline && e.of == want.of && e.inputs == want.inputs &&
                        e.outputs == want.outputs && e.id == want.id;
            for (const auto& o : e.outputs) same = same && std::filesystem::exists(o);
            if (same) kept_[e.job] = std::move(e);
        }
    }

    /// Refuses, before any work, outputs that cannot be written (folders included), or that exist without
    /// --force or --resume, naming the output's line.
    void check_outputs(bool replace) const {
        std::vector<std::filesystem::path> inputs = p_.inputs;  // and the pipeline, its shaders and textures
        inputs.push_back(p_.file);
        for (const auto& o : p_.outputs)
            if (o.shader) inputs.push_back(*o.shader);
        for (const auto& o : plans_)
            if (const auto* r = std::get_if<pipeline::RenderPlan>(&o.what); r && r->options.texture)
                inputs.push_back(*r->options.texture);
        for (const auto j : mine_) {
            if (kept_.count(j)) continue;
            const pipeline::Job& job = jobs_[j];
            for (std::size_t o = 0; o < plans_.size(); ++o)
                for (std::size_t f = job.first[o]; f < job.first[o + 1]; ++f) {
                    const auto& [option, name] = plans_[o].names[f - job.first[o]];
                    try {
                        // animate's -o is the folder of its frames, which it makes.
                        if (option == "-o" && std::holds_alternative<pipeline::CommandPlan>(plans_[o].what) &&
                            std::get<pipeline::CommandPlan>(plans_[o].what).run == run_animate) {
                            detail::check_output_folder(job.outputs[f], true);
                            if (!replace && std::filesystem::exists(job.outputs[f]))
                                throw UsageError(job.outputs[f].string() +
                                                 ": exists; pass --force to replace its frames");
                        } else {
                            check_output(job.outputs[f], inputs, replace, true);
                        }
                    } catch (const UsageError& e) {
                        throw pipeline::error_at(p_.file, plans_[o].line,
                                                 pipeline::other_option(option, pipeline::for_all)->key, e.what());
                    }
                }
        }
    }

    /// Makes the GL context when a job draws, and checks what needs one before any work: the pictures' sizes,
    /// the shaders (a compile error is FILE:LINE: message).
    void prepare() {
        shaders_.resize(plans_.size());
        if (todo() == 0 || !std::any_of(plans_.begin(), plans_.end(), [](const auto& o) {
                return std::holds_alternative<pipeline::RenderPlan>(o.what);
            }))
            return;
        backend_.reset(new Backend(open_backend()));
        for (std::size_t k = 0; k < plans_.size(); ++k)
            if (const auto* r = std::get_if<pipeline::RenderPlan>(&plans_[k].what)) {
                check_gl_size(*backend_, r->options);
                if (!r->spec->shader) continue;
                std::vector<ShaderUniform> uniforms;
                for (const auto& [name, values] : r->spec->uniforms) uniforms.push_back({name, values});
                try {
                    shaders_[k].emplace(*backend_, *r->spec->shader, r->spec->shader_source, std::move(uniforms));
                } catch (const UsageError& e) {
                    throw pipeline::error_at(p_.file, r->spec->shader_line, "shader", e.what());
                }
            }
    }

    /// Runs the jobs not kept; the number that failed.
    std::size_t run(detail::ManifestWriter& manifest) {
        for (const auto& [j, e] : kept_) manifest.write(e);
        // The commands the jobs call draw with the run's context (and make it, if no [[render]] did).
        struct Shared {
            explicit Shared(std::unique_ptr<Backend>& b) { run_context() = &b; }
            ~Shared() { run_context() = nullptr; }
        } const shared(backend_);
        Backend* backend = backend_.get();
        stop_after_ =
            std::getenv("ZAHIR_TEST_STOP_AFTER_JOBS") ? std::atoi(std::getenv("ZAHIR_TEST_STOP_AFTER_JOBS")) : -1;
        for (std::size_t i = 0; i < p_.inputs.size(); ++i) run_input(i, backend, manifest);
        if (progress == "text" && ::isatty(STDERR_FILENO)) std::cerr << "\n";
        std::cerr << "run: " << mine_.size() << " jobs" << (shards_ > 1 ? " (shard " + shard_text() + ")" : "") << ": "
                  << done_ - failed_ << " done, " << kept_.size() << " kept from the manifest, " << failed_
                  << " failed; "
                  << "model files read: " << ModelCache::files_read() << ", GL contexts made: " << contexts_made()
                  << "\n";
        return failed_;
    }

    const pipeline::Pipeline& pipeline() const { return p_; }

private:
    std::size_t todo() const { return mine_.size() - kept_.size(); }
    std::string shard_text() const { return std::to_string(shard_) + "/" + std::to_string(shards_); }

    ManifestEntry entry_for(const pipeline::Job& j) const {
        ManifestEntry e;
        e.job = j.index;
        e.of = jobs_.size();
        e.id = j.id;
        e.shard = shard_text();
        e.pipeline = pipeline::hex64(p_.hash);
        e.inputs.emplace_back(p_.inputs[j.input].string(), hashes_.at(j.input));
        for (const auto& o : j.outputs) e.outputs.push_back(o.string());
        return e;
    }

    void finish(const pipeline::Job& j, double seconds, const std::string& failure, detail::ManifestWriter& manifest) {
        ManifestEntry e = entry_for(j);
        e.seconds = seconds;
        e.status = failure.empty() ? "ok" : "failed";
        e.message = failure;
        manifest.write(e);
        ++done_;
        if (!failure.empty()) {
            ++failed_;
            print_warning("run: job " + j.id + " failed: " + failure);
        }
        if (progress == "json") {
            std::cerr << nlohmann::ordered_json{{"done", done_}, {"of", todo()},       {"job", j.index},
                                                {"id", j.id},    {"status", e.status}, {"seconds", e.seconds}}
                             .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                      << "\n";
        } else if (progress == "text" && ::isatty(STDERR_FILENO)) {
            std::cerr << "\rrun: " << done_ << "/" << todo() << " " << printable(j.id, 60) << "\033[K" << std::flush;
        }
        // A test's stand-in for a kill: the process ends at once, as after SIGKILL (no cleanup, no summary).
        if (stop_after_ >= 0 && done_ >= std::size_t(stop_after_)) std::_Exit(137);
    }

    /// The jobs of input i this process runs, model loaded once and posed once a frame.
    void run_input(std::size_t i, Backend* backend, detail::ManifestWriter& manifest) {
        std::vector<std::size_t> todo;
        for (const auto j : mine_)
            if (jobs_[j].input == i && !kept_.count(j)) todo.push_back(j);
        if (todo.empty()) return;
        std::size_t next = 0;
        auto start = std::chrono::steady_clock::now();
        const auto seconds = [&] {
            const auto now = std::chrono::steady_clock::now();
            const double s = std::chrono::duration<double>(now - start).count();
            start = now;
            return s;
        };
        const std::string file = p_.inputs[i].string();
        // The commands of [[animate]], [[lapped]], [[curvature]] and [[export]] take the model from the run's
        // load of this input (ModelCache), which holds it until the input's jobs are done.
        const bool commands = std::any_of(plans_.begin(), plans_.end(), [](const auto& o) {
            return std::holds_alternative<pipeline::CommandPlan>(o.what);
        });
        std::optional<ModelCache::Scope> shared;
        if (commands) shared.emplace();
        // Only command outputs: the commands load the model (once, through the cache).
        if (std::all_of(plans_.begin(), plans_.end(),
                        [](const auto& o) { return std::holds_alternative<pipeline::CommandPlan>(o.what); })) {
            for (; next < todo.size(); ++next) {
                const pipeline::Job& job = jobs_[todo[next]];
                std::string failure;
                try {
                    make_folders(job);
                    for (std::size_t k = 0; k < plans_.size(); ++k)
                        run_command(std::get<pipeline::CommandPlan>(plans_[k].what), job, k);
                } catch (const std::bad_alloc&) {
                    throw;
                } catch (const std::exception& e) {
                    failure = e.what();
                }
                finish(job, seconds(), failure, manifest);
            }
            return;
        }
        try {
            const auto& first = p_.frames[jobs_[todo[0]].frame];
            Instant at{p_.animation, first.time, first.keyframe};
            visit_instant(p_.inputs[i], at, "run", orient_, [&](auto& s) {
                check_coordinates(file, s.positions());
                while (next < todo.size()) {
                    const std::size_t frame = jobs_[todo[next]].frame;
                    if constexpr (requires { s.set_time(0.0); })
                        if (p_.frames[frame].time) s.set_time(*p_.frames[frame].time);
                    run_frame(s, file, frame, todo, next, backend, seconds, manifest);
                }
            });
        } catch (const std::exception& e) {
            for (; next < todo.size(); ++next) finish(jobs_[todo[next]], seconds(), e.what(), manifest);
        }
    }

    template <class S, class Seconds>
    void run_frame(const S& s, const std::string& file, std::size_t frame, const std::vector<std::size_t>& todo,
                   std::size_t& next, Backend* backend, Seconds& seconds, detail::ManifestWriter& manifest) {
        std::optional<StaticSurface> copy;
        if constexpr (!std::is_same_v<S, StaticSurface>)
            if (backend) copy.emplace(static_copy(s));
        const StaticSurface* still = nullptr;
        if constexpr (std::is_same_v<S, StaticSurface>) still = &s;
        else still = copy ? &*copy : nullptr;
        std::vector<std::filesystem::path> outputs;
        for (std::size_t k = next; k < todo.size() && jobs_[todo[k]].frame == frame; ++k)
            outputs.insert(outputs.end(), jobs_[todo[k]].outputs.begin(), jobs_[todo[k]].outputs.end());
        check_not_inputs(outputs, material_files(s.materials()));
        for (const auto& o : plans_)
            if (const auto* r = std::get_if<pipeline::RenderPlan>(&o.what); r && r->style == Style::textured)
                check_textures(file, *still, r->options);
        std::map<int, render::GpuMesh<Backend>> meshes;  // by hatching tile (the picture's smaller side), 0: none
        for (; next < todo.size() && jobs_[todo[next]].frame == frame; ++next) {
            const pipeline::Job& job = jobs_[todo[next]];
            std::string failure;
            try {
                run_job(s, still, job, backend, meshes);
            } catch (const std::bad_alloc&) {
                throw;
            } catch (const std::exception& e) {
                failure = e.what();
            }
            finish(job, seconds(), failure, manifest);
        }
    }

    template <class S>
    void run_job(const S& s, const StaticSurface* still, const pipeline::Job& job, Backend* backend,
                 std::map<int, render::GpuMesh<Backend>>& meshes) {
        const auto& v = p_.views[job.view];
        const auto aim = [&](ViewOptions& o) {
            if (v.azimuth) o.azimuth = *v.azimuth;
            if (v.elevation) o.elevation = *v.elevation;
        };
        make_folders(job);
        for (std::size_t k = 0; k < plans_.size(); ++k) {
            const auto& path = job.output(k);
            if (const auto* c = std::get_if<pipeline::CommandPlan>(&plans_[k].what)) {
                run_command(*c, job, k);
                continue;
            }
            if (const auto* r = std::get_if<pipeline::RenderPlan>(&plans_[k].what)) {
                RenderOptions o = r->options;
                aim(o);
                const bool hatching = r->style == Style::hatching;
                const int key = hatching ? std::min(o.width, o.height) : 0;
                auto it = meshes.find(key);
                if (it == meshes.end())
                    it = meshes.try_emplace(key, *backend, *still, style_attributes(hatching, *still, o)).first;
                const render::View view = make_render_view(o, still->bounding_sphere());
                Image picture = draw_picture(*backend, it->second, *still, r->style, o, r->lines, view);
                if (shaders_[k]) picture = shaders_[k]->apply(picture);
                io::write_png(path, picture);
            } else {
                const auto& l = std::get<pipeline::LinesPlan>(plans_[k].what);
                ViewOptions o = l.view;
                aim(o);
                io::detail::write_file_atomically(path, lines_text(s, l.lines, o, l.ext).text);
            }
        }
    }

    static void make_folders(const pipeline::Job& job) {
        for (const auto& path : job.outputs) {
            std::error_code ec;
            if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
        }
    }

    /// An [[animate]], [[lapped]], [[curvature]] or [[export]] output of a job: the command on its command line,
    /// its summary on stdout dropped. It draws with the run's GL context and loads through the run's ModelCache.
    void run_command(const pipeline::CommandPlan& c, const pipeline::Job& job, std::size_t k) {
        if (job.first[k] == job.first[k + 1]) return;  // written by another view's job
        std::vector<std::string> words = c.words;
        words.push_back(p_.inputs[job.input].string());
        if (p_.animation && c.run != run_curvature) words.push_back("--animation=" + *p_.animation);
        if (c.instant) {
            const auto& frame = p_.frames[job.frame];
            if (frame.time) words.push_back("--time=" + pipeline::number_text(*frame.time));
            if (frame.keyframe) words.push_back("--frame=" + std::to_string(*frame.keyframe));
        }
        for (std::size_t f = job.first[k]; f < job.first[k + 1]; ++f)
            words.push_back(plans_[k].names[f - job.first[k]].first + "=" + job.outputs[f].string());
        words.push_back("--force");  // the run checked its outputs before any work
        const std::vector<std::string_view> views(words.begin(), words.end());
        struct Quiet {
            std::ostringstream sink;
            std::streambuf* was = std::cout.rdbuf(sink.rdbuf());
            ~Quiet() { std::cout.rdbuf(was); }
        };
        const Quiet quiet;
        c.run(views);
    }

    pipeline::Pipeline p_;
    std::vector<pipeline::OutputPlan> plans_;
    InputOptions orient_;  // [input]'s orient and up_axis
    std::vector<pipeline::Job> jobs_;
    std::size_t shard_, shards_;
    std::vector<std::size_t> mine_;
    std::map<std::size_t, std::string> hashes_;
    std::map<std::size_t, ManifestEntry> kept_;
    std::size_t done_ = 0, failed_ = 0;
    long stop_after_ = -1;
    std::unique_ptr<Backend> backend_;  // one GL context a process (not movable: held by pointer)
    std::vector<std::optional<FileShaderPass<Backend>>> shaders_;  // by plan
};

/// zahir run --check-keys: every option the parsers of render, lines, animate, lapped, curvature and export ask for
/// (each run on no arguments, so that it asks for all of them and stops at "missing FILE") that has no place in a
/// pipeline file, one "COMMAND OPTION" line each; exit 3 when there is one.
inline int check_pipeline_keys() {
    const std::pair<std::string_view, int (*)(std::span<const std::string_view>)> commands[] = {
        {"render", run_render}, {"lines", run_lines},         {"animate", run_animate},
        {"lapped", run_lapped}, {"curvature", run_curvature}, {"export", run_export}};
    std::size_t missing = 0;
    for (const auto& [name, run] : commands) {
        std::vector<std::string> asked;
        std::string stopped;
        Args::asked_log() = &asked;
        try {
            run({});
        } catch (const UsageError& e) {
            stopped = e.what();
        }
        Args::asked_log() = nullptr;
        if (stopped != std::string(name) + ": missing FILE" && stopped != std::string(name) + ": expected one FILE")
            throw std::runtime_error("run --check-keys: " + std::string(name) + " stopped at '" + stopped +
                                     "', not at its missing FILE: its options were not all asked for");
        const auto unkeyed = pipeline::unkeyed(pipeline::command_mask(name), asked);
        for (const auto& option : unkeyed) std::cout << name << " " << option << "\n";
        std::cerr << "run --check-keys: " << name << ": " << asked.size() << " options asked for, " << unkeyed.size()
                  << " without a pipeline key\n";
        missing += unkeyed.size();
    }
    return missing ? exit_jobs_failed : exit_ok;
}

int run_run(std::span<const std::string_view> argv) {
    Args args("run", argv);
    if (args.help()) {
        std::cout << run_help;
        return exit_ok;
    }
    if (args.flag("--check-keys")) {
        if (!args.finish().empty()) throw UsageError("run: --check-keys takes no PIPELINE");
        return check_pipeline_keys();
    }
    const auto shard_text = args.value("--shard");
    const auto manifest_arg = args.value("--manifest");
    const bool resume = args.flag("--resume");
    const bool force = args.flag("--force");
    const std::string progress = args.value("--progress").value_or("text");
    const auto files = args.finish();
    if (files.size() != 1) throw UsageError("run: expected one PIPELINE.toml");
    if (progress != "text" && progress != "json" && progress != "none")
        throw UsageError("run: --progress must be text, json or none, got '" + progress + "'");
    const auto [shard, shards] =
        shard_text ? pipeline::parse_shard(*shard_text) : std::pair<std::size_t, std::size_t>{0, 1};

    PipelineRun run{pipeline::PipelineReader(files[0]).read(), shard, shards};
    run.progress = progress;
    std::optional<std::filesystem::path> manifest;
    if (manifest_arg) manifest = *manifest_arg;
    else if (run.pipeline().manifest) manifest = *run.pipeline().manifest;
    if (manifest) {
        std::string m = manifest->string();
        if (const auto at = m.find("{shard}"); at != std::string::npos) m.replace(at, 7, std::to_string(shard));
        manifest = m;
        refuse_stdout("run", *manifest, "the manifest");
        std::vector<std::filesystem::path> inputs = run.pipeline().inputs;
        inputs.push_back(run.pipeline().file);
        check_output(*manifest, inputs, true, true);
    }
    if (resume && !manifest) throw UsageError("run: --resume needs the manifest of the run (--manifest FILE)");
    run.resume_from(manifest, resume);
    run.check_outputs(force || resume);
    run.prepare();
    std::optional<detail::ManifestWriter> writer;
    if (manifest) {
        std::error_code ec;
        if (manifest->has_parent_path()) std::filesystem::create_directories(manifest->parent_path(), ec);
        writer.emplace(*manifest);
    } else {
        writer.emplace();
    }
    return run.run(*writer) == 0 ? exit_ok : exit_jobs_failed;
}

}  // namespace zahir::cli
