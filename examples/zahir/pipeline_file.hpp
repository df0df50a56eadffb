#pragma once
// A pipeline file (zahir run) read and checked: its inputs, its views, its frames and its outputs, each output
// with the command-line options it stands for (pipeline_keys.hpp). Every error names the file, the line and the
// key: FILE:LINE: key 'x': message, a UsageError (exit 2), raised before any work.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "cli.hpp"
#include "gltf_info.hpp"
#include "keyframe_input.hpp"
#include "pipeline_keys.hpp"
#include "zahir/io/detail/read_file.hpp"

namespace zahir::cli::pipeline {

/// FILE:LINE: key 'KEY': MESSAGE (the key left out when there is none).
inline UsageError error_at(const std::filesystem::path& file, std::size_t line, std::string_view key,
                           const std::string& message) {
    std::string where = file.string() + ":" + std::to_string(line) + ": ";
    if (!key.empty()) where += "key '" + std::string(key) + "': ";
    return UsageError(where + message);
}

/// FNV-1a, 64 bits: a simple, stable hash of a file's bytes for the manifest (not against tampering).
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 0xcbf29ce484222325ULL) {
    for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
    return h;
}

inline std::string hex64(std::uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

/// An option a key stands for, and where the key was written (to name it in the option parser's errors).
struct OptionArg {
    std::string option;
    std::optional<std::string> value;  // none for a flag
    std::string key;
    std::size_t line = 0;
};

/// The output tables, in command_names' order.
enum class Command { render, lines, animate, lapped, curvature, export_ };

/// One [[render]], [[lines]], [[animate]] or [[lapped]] table: what each job writes.
struct OutputSpec {
    Command command = Command::render;
    std::string name;  // the output's name template (the first of `names`)
    std::size_t line = 0;
    // Every file (or, for animate's -o, folder) the output writes: (option, name template), -o first when
    // given, then animate's --apng and --gif, lapped's --uv-out.
    std::vector<std::pair<std::string, std::string>> names;
    std::vector<std::string> styles;  // render: one picture per style ({style})
    std::vector<OptionArg> args;      // [input]'s, [camera]'s (those of this command) and the table's
    // render: an image pass over the picture, its GLSL from a file (shader_pass.hpp)
    std::optional<std::filesystem::path> shader;
    std::string shader_source;
    std::size_t shader_line = 0;
    std::vector<std::pair<std::string, std::vector<float>>> uniforms;
};

struct ViewSpec {
    std::string name;
    std::optional<float> azimuth, elevation;
};

struct FrameSpec {
    std::string name;  // {frame}
    std::optional<double> time;
    std::optional<long long> keyframe;  // [input] frame = N: keyframe N exactly (--frame)
};

struct Pipeline {
    std::filesystem::path file;
    std::uint64_t hash = 0;
    std::vector<std::filesystem::path> inputs;
    std::optional<std::string> animation;
    std::vector<FrameSpec> frames;
    std::vector<ViewSpec> views;
    std::vector<OutputSpec> outputs;
    std::optional<std::filesystem::path> manifest;
};

/// The reader: one pipeline file, its folder (which relative paths start from) and what the checks found.
class PipelineReader {
public:
    explicit PipelineReader(std::filesystem::path file) : file_(std::move(file)) {
        // Absolute, so that the manifest's paths do not depend on the folder a shard was started in.
        std::error_code ec;
        base_ = std::filesystem::absolute(file_, ec).parent_path().lexically_normal();
    }

    Pipeline read() {
        std::string text;
        try {
            text = io::detail::read_file(file_, 1u << 20);
        } catch (const LoadError& e) {
            throw UsageError(file_.string() + ": " + e.reason());
        }
        Pipeline p;
        p.file = file_;
        p.hash = fnv1a64(text);
        toml::table root;
        try {
            root = toml::parse(text, file_.string());
        } catch (const toml::parse_error& e) {
            throw error_at(file_, e.source().begin.line, "", "not TOML: " + std::string(e.description()));
        }
        for (auto&& [k, v] : root) {
            const std::string name(k.str());
            if (name != "input" && name != "camera" && name != "manifest" && !command_mask(name))
                throw error_at(file_, line(k), name,
                               "unknown key (a pipeline has [input], [camera], [[render]], "
                               "[[lines]], [[animate]], [[lapped]], [[curvature]], [[export]] "
                               "and manifest)");
        }
        if (const auto* m = root.get("manifest")) p.manifest = path_value("manifest", *m);
        const toml::table* input = table_at(root, "input", true);
        const toml::table* camera = table_at(root, "camera", false);
        read_input(*input, p);
        std::vector<OptionArg> input_args, camera_args;
        options_of(*input, Section::input, for_all, input_args);
        if (camera) {
            read_views(*camera, p);
            options_of(*camera, Section::camera, for_all, camera_args);
        }
        if (p.views.empty()) p.views.push_back({"view", {}, {}});
        for (const std::string_view command_name : command_names) {
            const std::string command(command_name);
            const toml::node* node = root.get(command);
            if (!node) continue;
            const toml::array* list = node->as_array();
            if (!list || !list->is_array_of_tables())
                throw error_at(file_, line(*node), command, "expects tables ([[" + command + "]], one per output)");
            for (const auto& t : *list)
                p.outputs.push_back(read_output(*t.as_table(), command, input_args, camera_args));
            // animate steps through time itself: the instants of [input] are render's, lines' and lapped's.
            if (command == "animate")
                for (const char* k : {"time", "times", "frames", "frame"})
                    if (const auto* n = input->get(k))
                        throw error_at(file_, line(*n), k,
                                       "does not go with [[animate]] (which writes every frame "
                                       "of its fps, duration or frames)");
        }
        if (p.outputs.empty())
            throw error_at(file_, 1, "",
                           "no outputs: give a [[render]] (PNG), [[lines]] (JSON, SVG), [[animate]] "
                           "(frames), [[lapped]] (PNG), [[curvature]] (CSV, PLY) or [[export]] "
                           "(a posed mesh) table");
        return p;
    }

    std::size_t line(const toml::node& n) const { return n.source().begin.line; }
    std::size_t line(const toml::key& k) const { return k.source().begin.line; }
    const std::filesystem::path& file() const { return file_; }

private:
    const toml::table* table_at(const toml::table& root, const char* name, bool required) {
        const toml::node* n = root.get(name);
        if (!n) {
            if (required) throw error_at(file_, 1, name, "missing: a pipeline needs [" + std::string(name) + "]");
            return nullptr;
        }
        if (!n->is_table()) throw error_at(file_, line(*n), name, "expects a table ([" + std::string(name) + "])");
        return n->as_table();
    }

    UsageError wrong_type(const std::string& key, const toml::node& n, std::string_view expects) const {
        return error_at(file_, line(n), key,
                        "expects " + std::string(expects) + ", got " +
                            std::string(toml::impl::node_type_friendly_names[int(n.type())]));
    }

    std::string string_value(const std::string& key, const toml::node& n) const {
        if (!n.is_string()) throw wrong_type(key, n, "a string");
        return std::string(*n.value<std::string_view>());
    }

    std::filesystem::path path_value(const std::string& key, const toml::node& n) const {
        const std::filesystem::path p = string_value(key, n);
        return p.is_absolute() ? p : base_ / p;
    }

    double number_value(const std::string& key, const toml::node& n) const {
        if (!n.is_number()) throw wrong_type(key, n, "a number");
        const double v = *n.value<double>();
        if (!std::isfinite(v)) throw error_at(file_, line(n), key, "expects a finite number");
        return v;
    }

    std::int64_t integer_value(const std::string& key, const toml::node& n, std::int64_t lo, std::int64_t hi) const {
        if (!n.is_integer()) throw wrong_type(key, n, "an integer");
        const auto v = *n.value<std::int64_t>();
        if (v < lo || v > hi)
            throw error_at(file_, line(n), key, "must be from " + std::to_string(lo) + " to " + std::to_string(hi));
        return v;
    }

    /// A string, or an array of strings.
    std::vector<std::string> strings_value(const std::string& key, const toml::node& n) const {
        if (n.is_string()) return {string_value(key, n)};
        const toml::array* a = n.as_array();
        if (!a) throw wrong_type(key, n, "a string or an array of strings");
        std::vector<std::string> out;
        for (const auto& item : *a) out.push_back(string_value(key, item));
        return out;
    }

    /// The text of an option's value from a key's value (Kind says which TOML values it takes).
    std::string option_text(const Key& k, const std::string& name, const toml::node& n) const {
        if (n.is_string()) {
            const std::string s(*n.value<std::string_view>());
            return k.kind == Kind::path ? path_value(name, n).string() : s;
        }
        const auto numbers = [&](const toml::node& arr, std::size_t count, const char* sep) {
            const toml::array* a = arr.as_array();
            if (!a || (count && a->size() != count)) throw wrong_type(name, arr, kind_expects(k.kind));
            std::string out;
            for (std::size_t i = 0; i < a->size(); ++i) {
                const toml::node& x = *a->get(i);
                if (!x.is_number()) throw wrong_type(name, x, "a number");
                out += (i ? sep : "") +
                       (x.is_integer() ? std::to_string(*x.value<std::int64_t>()) : number_text(*x.value<double>()));
            }
            return out;
        };
        switch (k.kind) {
            case Kind::integer:
                if (n.is_integer()) return std::to_string(*n.value<std::int64_t>());
                break;
            case Kind::number:
                if (n.is_integer()) return std::to_string(*n.value<std::int64_t>());
                if (n.is_floating_point()) return number_text(number_value(name, n));
                break;
            case Kind::list: {
                std::string out;
                for (const auto& s : strings_value(name, n)) out += (out.empty() ? "" : ",") + s;
                return out;
            }
            case Kind::numbers: return numbers(n, 0, ",");
            case Kind::size: return numbers(n, 2, "x");
            case Kind::vec3: return numbers(n, 3, ",");
            case Kind::color4: return numbers(n, 4, ",");
            case Kind::line_color:
                if (const toml::table* t = n.as_table()) {
                    std::string out;
                    for (auto&& [family, color] : *t)
                        out += (out.empty() ? "" : "/") + std::string(family.str()) + ":" + numbers(color, 3, ",");
                    return out;
                }
                return numbers(n, 3, ",");
            case Kind::line_width:
                if (const toml::table* t = n.as_table()) {
                    std::string out;
                    for (auto&& [family, w] : *t) {
                        if (!w.is_number()) throw wrong_type(name + "." + std::string(family.str()), w, "a number");
                        out += (out.empty() ? "" : "/") + std::string(family.str()) + ":" +
                               number_text(number_value(name, w));
                    }
                    return out;
                }
                if (n.is_number()) return number_text(number_value(name, n));
                break;
            default: break;
        }
        throw wrong_type(name, n, kind_expects(k.kind));
    }

    /// The options the keys of `t` in `section` stand for, for `commands`; a key of the section that the table
    /// gives but no such command takes is left to the caller's unknown-key check.
    void options_of(const toml::table& t, Section section, unsigned commands, std::vector<OptionArg>& out) const {
        for (auto&& [k, v] : t) {
            const std::string name(k.str());
            const Key* key = key_named(name, commands);
            if (!key || key->section != section) continue;
            OptionArg a{std::string(key->option), std::nullopt, name, line(k)};
            if (key->kind == Kind::flag) {
                if (!v.is_boolean()) throw wrong_type(name, v, kind_expects(key->kind));
                if (!*v.value<bool>()) continue;
            } else {
                a.value = option_text(*key, name, v);
            }
            out.push_back(std::move(a));
        }
    }

    /// Refuses a key of `t` that is neither one of `own` nor one of the table's option keys.
    void check_keys(const toml::table& t, const std::string& table, Section section, unsigned commands,
                    std::span<const std::string_view> own) const {
        for (auto&& [k, v] : t) {
            const std::string_view name = k.str();
            if (std::find(own.begin(), own.end(), name) != own.end()) continue;
            const Key* key = key_named(name, commands);
            if (key && key->section == section) continue;
            throw error_at(file_, line(k), name, "unknown key in [" + table + "]");
        }
    }

    void add_input(Pipeline& p, const std::filesystem::path& path, const std::string& key, std::size_t at) const {
        std::uintmax_t size = 0;
        std::error_code ec;
        if (!std::filesystem::is_directory(path, ec))
            if (const auto why = io::detail::unreadable_reason(path, io::detail::max_input_bytes, size))
                throw error_at(file_, at, key, path.string() + ": " + *why);
        p.inputs.push_back(path);
    }

    /// Files of `pattern`'s folder whose names match its last part (* any run of characters, ? one), sorted.
    static std::vector<std::filesystem::path> glob(const std::filesystem::path& pattern) {
        const std::string name = pattern.filename().string();
        const auto match = [](std::string_view p, std::string_view s) {
            std::size_t pi = 0, si = 0, star = std::string_view::npos, mark = 0;
            while (si < s.size()) {
                if (pi < p.size() && (p[pi] == '?' || p[pi] == s[si])) ++pi, ++si;
                else if (pi < p.size() && p[pi] == '*') star = pi++, mark = si;
                else if (star != std::string_view::npos) pi = star + 1, si = ++mark;
                else return false;
            }
            while (pi < p.size() && p[pi] == '*') ++pi;
            return pi == p.size();
        };
        std::vector<std::filesystem::path> out;
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(pattern.parent_path(), ec))
            if (match(name, e.path().filename().string())) out.push_back(e.path());
        std::sort(out.begin(), out.end());
        return out;
    }

    void read_input(const toml::table& t, Pipeline& p) {
        static constexpr std::string_view own[] = {"files", "glob",   "list", "animation", "time",
                                                   "times", "frames", "fps",  "frame"};
        check_keys(t, "input", Section::input, for_all, own);
        if (const auto* n = t.get("files"))
            for (const auto& f : strings_value("files", *n))
                add_input(p, f.starts_with('/') ? std::filesystem::path(f) : base_ / f, "files", line(*n));
        if (const auto* n = t.get("glob"))
            for (const auto& g : strings_value("glob", *n)) {
                const auto found = glob(g.starts_with('/') ? std::filesystem::path(g) : base_ / g);
                if (found.empty()) throw error_at(file_, line(*n), "glob", "'" + g + "' matches no file");
                for (const auto& f : found) add_input(p, f, "glob", line(*n));
            }
        if (const auto* n = t.get("list")) {
            const auto list = path_value("list", *n);
            std::string text;
            try {
                text = io::detail::read_file(list, 64u << 20);
            } catch (const LoadError& e) {
                throw error_at(file_, line(*n), "list", list.string() + ": " + e.reason());
            }
            std::istringstream in(text);
            for (std::string s; std::getline(in, s);) {
                while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
                if (s.empty() || s[0] == '#') continue;
                add_input(p, s[0] == '/' ? std::filesystem::path(s) : list.parent_path() / s, "list", line(*n));
            }
        }
        if (p.inputs.empty()) throw error_at(file_, line(t), "files", "no inputs: give files, glob or list");
        if (const auto* n = t.get("animation"))
            p.animation = n->is_integer() ? std::to_string(integer_value("animation", *n, 0, 1 << 20))
                                          : string_value("animation", *n);
        read_frames(t, p);
    }

    void read_frames(const toml::table& t, Pipeline& p) {
        const char* given = nullptr;
        for (const char* k : {"time", "times", "frames", "frame"})
            if (t.get(k)) {
                if (given) throw error_at(file_, line(*t.get(k)), k, std::string("does not go with '") + given + "'");
                given = k;
            }
        if (const auto* n = t.get("fps"); n && std::string_view(given ? given : "") != "frames")
            throw error_at(file_, line(*n), "fps", "is for 'frames' (frame numbers to seconds)");
        // Times and animations are for animated inputs; a static mesh among the inputs is refused at the key.
        if (const char* key = given ? given : t.get("animation") ? "animation" : nullptr) {
            std::error_code ec;
            for (const auto& in : p.inputs)
                if (!is_gltf_path(in) && !is_md2_path(in) && !std::filesystem::is_directory(in, ec))
                    throw error_at(file_, line(*t.get(key)), key,
                                   in.string() + " is one mesh; '" + key +
                                       "' is for animated inputs (.md2, .gltf, "
                                       ".glb, a folder of frames)");
        }
        if (given && std::string_view(given) == "frame") {
            const auto n = integer_value("frame", *t.get("frame"), 0, 1 << 24);
            p.frames.push_back({std::to_string(n), std::nullopt, n});
        } else if (!given || std::string_view(given) == "time") {
            const auto* n = t.get("time");
            p.frames.push_back({"0", n ? std::optional(number_value("time", *n)) : std::nullopt, std::nullopt});
        } else if (std::string_view(given) == "times") {
            const toml::array* a = t.get("times")->as_array();
            if (!a || a->empty()) throw wrong_type("times", *t.get("times"), "a non-empty array of seconds");
            for (std::size_t i = 0; i < a->size(); ++i)
                p.frames.push_back({std::to_string(i), number_value("times", *a->get(i)), std::nullopt});
        } else {
            const toml::node& n = *t.get("frames");
            const toml::array* a = n.as_array();
            if (!a || a->size() < 2 || a->size() > 3)
                throw wrong_type("frames", n, "[FIRST, LAST] or [FIRST, LAST, STEP]");
            const auto first = integer_value("frames", *a->get(0), 0, 1 << 24);
            const auto last = integer_value("frames", *a->get(1), first, first + 100000);
            const auto step = a->size() == 3 ? integer_value("frames", *a->get(2), 1, 100000) : 1;
            double fps = 24.0;
            if (const auto* f = t.get("fps")) fps = number_value("fps", *f);
            if (!(fps > 0)) throw error_at(file_, line(*t.get("fps")), "fps", "must be positive");
            for (auto f = first; f <= last; f += step)
                p.frames.push_back({std::to_string(f), double(f) / fps, std::nullopt});
        }
    }

    void read_views(const toml::table& t, Pipeline& p) {
        static constexpr std::string_view own[] = {"orbit", "views"};
        check_keys(t, "camera", Section::camera, for_all, own);
        const auto* orbit = t.get("orbit");
        const auto* views = t.get("views");
        for (const auto* n : {orbit, views})
            if (n && t.get("eye"))
                throw error_at(file_, line(*n), n == orbit ? "orbit" : "views",
                               "does not go with 'eye' (which places one camera)");
        if (orbit && views) throw error_at(file_, line(*views), "views", "does not go with 'orbit'");
        if (orbit) {
            const auto n = integer_value("orbit", *orbit, 1, 3600);
            const float azimuth = t.get("azimuth") ? float(number_value("azimuth", *t.get("azimuth"))) : 30.0f;
            const int width = int(std::to_string(n - 1).size());
            for (std::int64_t i = 0; i < n; ++i) {
                std::string index = std::to_string(i);
                index.insert(0, std::size_t(width) - index.size(), '0');
                p.views.push_back({"orbit" + index, azimuth + 360.0f * float(i) / float(n), std::nullopt});
            }
        }
        if (views) {
            static constexpr std::pair<std::string_view, std::array<float, 2>> named[] = {
                {"front", {0, NAN}},  {"back", {180, NAN}}, {"right", {90, NAN}},
                {"left", {-90, NAN}}, {"top", {0, 90}},     {"bottom", {0, -90}}};
            for (const auto& v : strings_value("views", *views)) {
                const auto* it =
                    std::find_if(std::begin(named), std::end(named), [&](auto& x) { return x.first == v; });
                if (it == std::end(named))
                    throw error_at(file_, line(*views), "views",
                                   "unknown view '" + v + "' (front, back, left, right, top, bottom)");
                // The side views keep the camera's elevation; top and bottom look straight down and up.
                const float el = it->second[1];
                p.views.push_back({v, it->second[0], std::isnan(el) ? std::nullopt : std::optional(el)});
            }
        }
    }

    /// shader = "FILE" (read now) and [render.uniforms]: NAME = number, [x, y, z] or [x, y, z, w].
    void read_shader(const toml::table& t, OutputSpec& o) const {
        const auto* uniforms = t.get("uniforms");
        const auto* shader = t.get("shader");
        if (uniforms && !shader) throw error_at(file_, line(*uniforms), "uniforms", "are for a shader (give shader)");
        if (!shader) return;
        o.shader = path_value("shader", *shader);
        o.shader_line = line(*shader);
        try {
            o.shader_source = io::detail::read_file(*o.shader, 1u << 20);
        } catch (const LoadError& e) {
            throw error_at(file_, o.shader_line, "shader", o.shader->string() + ": " + e.reason());
        }
        if (!uniforms) return;
        const toml::table* u = uniforms->as_table();
        if (!u) throw wrong_type("uniforms", *uniforms, "a table of NAME = value");
        for (auto&& [k, v] : *u) {
            const std::string name(k.str());
            std::vector<float> values;
            if (v.is_number()) values.push_back(float(number_value(name, v)));
            else if (const toml::array* a = v.as_array(); a && (a->size() == 3 || a->size() == 4))
                for (const auto& x : *a) values.push_back(float(number_value(name, x)));
            else throw wrong_type(name, v, "a number, [x, y, z] or [x, y, z, w]");
            o.uniforms.emplace_back(name, std::move(values));
        }
    }

    OutputSpec read_output(const toml::table& t, const std::string& command, const std::vector<OptionArg>& input_args,
                           const std::vector<OptionArg>& camera_args) {
        const unsigned mask = command_mask(command);
        OutputSpec o;
        o.command =
            Command(std::find(std::begin(command_names), std::end(command_names), command) - std::begin(command_names));
        o.line = line(t);
        // The table's own keys: the files it writes (name templates), render's styles and shader.
        std::vector<std::pair<std::string_view, std::string_view>> files{{"output", "-o"}};
        if (o.command == Command::animate) files.insert(files.end(), {{"apng", "--apng"}, {"gif", "--gif"}});
        if (o.command == Command::lapped) files.push_back({"uv_out", "--uv-out"});
        std::vector<std::string_view> own;
        for (const auto& f : files) own.push_back(f.first);
        if (o.command == Command::render) own.insert(own.end(), {"style", "shader", "uniforms"});
        check_keys(t, command, Section::output, mask, own);
        for (const auto& [key, option] : files)
            if (const auto* n = t.get(key)) {
                o.names.emplace_back(option, path_value(std::string(key), *n).string());
                if (o.names.size() == 1) o.line = line(*n);
            }
        // animate writes frames to -o DIR, or only the movies; every other output names its file.
        if (!t.get("output") && !(o.command == Command::animate && !o.names.empty()))
            throw error_at(file_, o.line, "output",
                           "missing: each [[" + command + "]] names its file" +
                               (o.command == Command::animate ? " (output = DIR of frames, apng or gif)" : ""));
        o.name = o.names.front().second;
        if (o.command == Command::render) {
            o.styles = t.get("style") ? strings_value("style", *t.get("style")) : std::vector<std::string>{"phong"};
            if (o.styles.empty()) throw error_at(file_, line(*t.get("style")), "style", "is empty");
            read_shader(t, o);
        }
        o.args = input_args;
        for (const auto& a : camera_args)
            if (key_named(a.key)->commands & mask) o.args.push_back(a);
        options_of(t, Section::output, mask, o.args);
        return o;
    }

    std::filesystem::path file_, base_;
};

}  // namespace zahir::cli::pipeline
