// zahir lapped: the command (its help and entry point are declared in lapped.hpp).

#include "lapped.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include "cli.hpp"
#include "print_pipeline.hpp"
#include "render.hpp"
#include "zahir/io/write_mesh.hpp"
#include "zahir/npr/lapped.hpp"
#include "zahir/render/lapped_renderer.hpp"

namespace zahir::cli {

struct LappedCliOptions {
    std::string field = "principal";
    std::optional<float> scale;
    int smooth = 20;
    float max_stretch = 2.0f;
    std::uint64_t seed = 1;
};

/// "covered N/M faces" on stderr, redrawn in place at most every half second once a run has taken over a
/// second (a small mesh prints nothing); silent when stderr is not a terminal.
class LappedProgress {
public:
    LappedProgress(std::ostream& out, bool enabled) : out_(out), enabled_(enabled) {}
    void update(std::size_t covered, std::size_t faces) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(500)) return;
        last_ = now;
        shown_ = true;
        out_ << "\rzahir lapped: " << covered << "/" << faces << " faces covered ("
             << covered * 100 / std::max<std::size_t>(faces, 1) << "%)" << std::flush;
    }
    void finish() {
        if (shown_) out_ << "\n" << std::flush;
    }

private:
    std::ostream& out_;
    bool enabled_;
    bool shown_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

/// The splotch image: --texture (an image without alpha gets the default mask) or the built-in one.
inline Image lapped_texture(const RenderOptions& o) {
    if (!o.texture) return npr::example_texture();
    Image image = io::read_png(*o.texture);
    if (npr::fully_opaque(image)) npr::apply_splotch_mask(image);
    return image;
}

inline npr::TangentField lapped_field(const StaticSurface& s, const LappedCliOptions& o, float scale) {
    if (o.field == "principal" || o.field == "principal-max") {
        npr::PrincipalFieldOptions p;
        p.scale = scale;
        p.smoothing_iterations = o.smooth;
        p.follow = o.field == "principal" ? npr::PrincipalDirection::minimum : npr::PrincipalDirection::maximum;
        return npr::principal_direction_field(s, p);
    }
    if (o.field.rfind("axis:", 0) == 0) {
        const Vec3 axis = detail::parse_vec3("lapped: --field axis", o.field.substr(5));
        if (!(glm::length(axis) > 0.0f)) throw UsageError("lapped: --field axis:X,Y,Z must not be zero");
        return npr::axis_field(s.positions(), s.triangles(), axis, scale);
    }
    throw UsageError("lapped: unknown --field '" + o.field + "' (principal, principal-max, axis:X,Y,Z)");
}

int run_lapped(std::span<const std::string_view> argv) {
    Args args("lapped", argv);
    if (args.help()) {
        std::cout << lapped_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto uv_out = args.value("--uv-out");
    LappedCliOptions lo;
    if (const auto v = args.value("--field")) {
        lo.field = *v;
        if (lo.field.starts_with("axis:")) detail::parse_vec3("lapped: --field axis", lo.field.substr(5));
        else if (lo.field != "principal" && lo.field != "principal-max")
            throw UsageError("lapped: unknown --field '" + lo.field + "' (principal, principal-max, axis:X,Y,Z)");
    }
    if (const auto v = args.number<float>("--scale")) {
        if (!(*v > 0.0f) || !std::isfinite(*v)) throw UsageError("lapped: --scale must be positive");
        lo.scale = *v;
    }
    if (const auto v = args.number<int>("--smooth")) {
        if (*v < 0 || *v > 10000) throw UsageError("lapped: --smooth must be from 0 to 10000");
        lo.smooth = *v;
    }
    if (const auto v = args.number<float>("--max-stretch")) {
        if (!(*v > 1.0f) || !std::isfinite(*v)) throw UsageError("lapped: --max-stretch must be above 1");
        lo.max_stretch = *v;
    }
    if (const auto v = args.number<long long>("--seed")) {
        if (*v < 0) throw UsageError("lapped: --seed must not be negative");
        lo.seed = std::uint64_t(*v);
    }
    const RenderOptions options = parse_render_options("lapped", args, false);
    const bool force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const Instant instant = Instant::parse(args);
    const auto files = args.finish();
    if (files.empty()) throw UsageError("lapped: missing FILE");
    if (files.size() > 1) throw UsageError("lapped: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("lapped: missing -o OUT.png");
    const std::filesystem::path output = *out;
    refuse_stdout("lapped", output, "a PNG");
    if (print_pipeline || pipeline::options_only()) return pipeline::print_pipeline("lapped", args, files[0]);
    std::vector<std::filesystem::path> inputs{files[0]};
    if (options.texture) inputs.emplace_back(*options.texture);
    check_output(output, inputs, force);
    if (uv_out) {
        const std::string ext = io::detail::lowercase(std::filesystem::path(*uv_out).extension().string());
        if (ext != ".obj") throw UsageError("lapped: --uv-out writes OBJ (per-corner uvs); got '" + *uv_out + "'");
        refuse_stdout("lapped", *uv_out, "--uv-out's OBJ");
        check_output(*uv_out, inputs, force);
        if (std::filesystem::path(*uv_out) == output) throw UsageError("lapped: --uv-out and -o name the same file");
    }

    // Inputs first, so a bad texture is reported before any work.
    const Image texture = lapped_texture(options);
    const npr::Splotch splotch(texture, options.texture ? options.texture->string() : "built-in texture");
    const StaticSurface s = surface_at(files[0], instant, "lapped", options.input);
    if (s.num_faces() == 0) throw LoadError(files[0], "no faces to cover");
    check_coordinates(files[0], s.positions());
    // An animated input at --time: the patches and their uvs are made once on the rest pose (time 0 of the same
    // animation) and drawn on the posed surface, so they stick to the skin as it moves (the same faces, the
    // same uvs at every time).
    std::optional<StaticSurface> rest_pose;
    if (instant.time && *instant.time != 0.0) {
        rest_pose.emplace(surface_at(files[0], Instant{instant.animation, 0.0, std::nullopt}, "lapped", options.input));
        if (rest_pose->triangles().size() != s.triangles().size() ||
            !std::equal(s.triangles().begin(), s.triangles().end(), rest_pose->triangles().begin()))
            throw LoadError(files[0], "the faces at time 0 differ from those at --time: patches cannot be carried");
        check_coordinates(files[0], rest_pose->positions());
    }
    const StaticSurface& rest = rest_pose ? *rest_pose : s;
    std::vector<std::filesystem::path> outputs{output};
    if (uv_out) outputs.emplace_back(*uv_out);
    check_not_inputs(outputs, material_files(s.materials()));
    const float scale = lo.scale.value_or(0.4f * rest.bounding_sphere().radius);

    const auto start = std::chrono::steady_clock::now();
    const npr::TangentField field = lapped_field(rest, lo, scale);
    npr::LappedOptions opt;
    opt.seed = lo.seed;
    opt.max_stretch = lo.max_stretch;
    LappedProgress progress(std::cerr, isatty(STDERR_FILENO) == 1);
    opt.progress = [&](std::size_t covered, std::size_t faces) { progress.update(covered, faces); };
    const npr::LappedTextures lapped = npr::lapped_textures(rest, field, splotch, opt);
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::unique_ptr<Backend> own;
    Backend& backend = command_backend(own);
    check_gl_size(backend, options);
    render::LappedRenderer<Backend> renderer(backend, s, lapped, texture);
    const render::View view = make_view(options, s.bounding_sphere());
    io::write_png(output, renderer.render(view, options.samples, options.background));
    if (uv_out) io::write_obj(*uv_out, npr::LappedSurface(s, lapped));

    std::cout << "{\"patches\": " << lapped.patches.size() << ", \"faces\": " << s.num_faces()
              << ", \"draws_per_face\": " << double(lapped.patch_faces()) / double(s.num_faces())
              << ", \"forced_seeds\": " << lapped.forced_seeds << ", \"degenerate_faces\": " << lapped.degenerate_faces
              << ", \"scale\": " << scale << ", \"patches_from_time\": 0"
              << ", \"seconds\": " << seconds << "}\n";
    return exit_ok;
}

}  // namespace zahir::cli
