// zahir animate: the command (its help and entry point are declared in animate.hpp).

#include "animate.hpp"

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <variant>
#include <vector>
#include "cli.hpp"
#include "frame_steps.hpp"
#include "gltf_info.hpp"
#include "keyframe_input.hpp"
#include "print_pipeline.hpp"
#include "render.hpp"
#include "skinned_input.hpp"
#include "zahir/io/apng.hpp"
#include "zahir/io/gif.hpp"
#include "zahir/io/gltf.hpp"
#include "zahir/io/write_mesh.hpp"

namespace zahir::cli {

/// What `zahir animate` writes, and how it draws.
struct AnimateOutputs {
    std::optional<std::filesystem::path> dir;   // frame files
    std::optional<std::filesystem::path> apng;  // one animated PNG
    std::optional<std::filesystem::path> gif;   // one animated GIF
    std::optional<std::string> mesh;            // ply|obj|off: meshes instead of pictures
    Style style = Style::phong;
    RenderOptions render;
    LineOptions lines;  // --lines: strokes over the style, extracted again at every frame's time
    bool force = false;
};

/// The smallest sphere holding spheres a and b.
inline BoundingSphere merge_spheres(const BoundingSphere& a, const BoundingSphere& b) {
    const Vec3 d = b.center - a.center;
    const float dist = glm::length(d);
    if (dist + b.radius <= a.radius) return a;
    if (dist + a.radius <= b.radius) return b;
    const float r = 0.5f * (dist + a.radius + b.radius);
    return {a.center + d * ((r - a.radius) / dist), r};
}

/// The sphere the fixed camera frames: around the surface's bounding sphere at every time of the schedule.
/// Leaves the surface at the schedule's first time.
/// Refuses (check_coordinates) a frame whose coordinates are beyond the tool's limit.
template <class S>
BoundingSphere animation_sphere(S& s, const FrameSchedule& schedule, const std::string& file) {
    BoundingSphere all;
    for (std::size_t i = 0; i < schedule.count; ++i) {
        s.set_time(schedule.time(i));
        check_coordinates(file, s.positions());
        all = i == 0 ? s.bounding_sphere() : merge_spheres(all, s.bounding_sphere());
    }
    s.set_time(schedule.time(0));
    return all;
}

/// Writes every frame of `schedule` of the animated surface `s` (anything with set_time) as `out` asks.
template <class S>
void animate_surface(S& s, const FrameSchedule& schedule, const AnimateOutputs& out, const std::string& file,
                     std::span<const std::filesystem::path> given_inputs) {
    // The inputs: FILE (its frames), --texture, and what loading read (an MTL, textures, a skin).
    std::vector<std::filesystem::path> inputs(given_inputs.begin(), given_inputs.end());
    for (auto& p : material_files(s.materials())) inputs.push_back(std::move(p));
    for (const auto& movie : {out.apng, out.gif})
        if (movie) check_not_inputs(std::span(&*movie, 1), inputs);
    ProgressBar progress(std::cerr, schedule.count, isatty(STDERR_FILENO) == 1);
    if (out.mesh) {
        run_frames(schedule, *out.dir, *out.mesh, inputs, out.force, progress,
                   [&](std::size_t, double t, const std::filesystem::path& path) {
                       s.set_time(t);
                       check_coordinates(file, s.positions());
                       io::write_mesh(path, s);
                   });
        return;
    }
    if (out.style == Style::textured) check_textures(file, s, out.render);
    const render::View view = make_render_view(out.render, animation_sphere(s, schedule, file));
    std::unique_ptr<Backend> own;
    Backend& backend = command_backend(own);
    check_gl_size(backend, out.render);
    // Hatching's stroke coordinates are made once, on the rest pose (a skinned mesh's bind pose, else the first
    // frame), and move with the surface after it: the strokes stick to the skin (tests/gl/test_gl_hatching_motion).
    if constexpr (requires { s.set_bind_pose(); }) {
        if (out.style == Style::hatching) s.set_bind_pose();
        else s.set_time(schedule.time(0));
    } else {
        s.set_time(schedule.time(0));
    }
    render::GpuMesh<Backend> mesh(backend, s, style_attributes(out.style == Style::hatching, s, out.render));
    // With --lines the pipeline has a line pass whose polylines are extracted again for every frame (the
    // curvature the families need is recomputed at each time: the surface's caches drop when it moves).
    StylePipeline pipeline(backend, out.style, out.render);
    // The line pass starts empty: draw() extracts each frame's lines, the first included.
    if (out.lines.any())
        pipeline = StylePipeline(backend, out.style, out.render, LineDrawing{stroke_builder(out.lines, s), {}});
    // Opened at the first frame, after run_frames has made DIR (so --apng DIR/anim.png works).
    std::optional<io::ApngWriter> apng;
    std::optional<io::GifWriter> gif;
    const auto draw = [&](double t) {
        s.set_time(t);
        mesh.update(backend, s);
        if (out.lines.any()) pipeline.set_lines(extract_lines(s, out.lines, view.camera));
        Image image = pipeline.run(backend, mesh, view, out.render);
        if (out.apng) {
            if (!apng) apng.emplace(*out.apng, out.render.width, out.render.height, schedule.count, schedule.fps);
            apng->add(image);
        }
        if (out.gif) {
            if (!gif) gif.emplace(*out.gif, out.render.width, out.render.height, schedule.fps);
            gif->add(image);
        }
        return image;
    };
    if (out.dir) {
        run_frames(schedule, *out.dir, "png", inputs, out.force, progress,
                   [&](std::size_t, double t, const std::filesystem::path& path) { io::write_png(path, draw(t)); });
    } else {
        for (std::size_t i = 0; i < schedule.count; ++i) {
            draw(schedule.time(i));
            progress.update(i + 1);
        }
    }
    if (apng) apng->finish();
    if (gif) gif->finish();
}

int run_animate(std::span<const std::string_view> argv) {
    Args args("animate", argv);
    if (args.help()) {
        std::cout << animate_help;
        return exit_ok;
    }
    AnimateOutputs out;
    if (const auto o = args.output()) out.dir = *o;
    if (const auto a = args.value("--apng")) out.apng = *a;
    if (const auto g = args.value("--gif")) out.gif = *g;
    out.mesh = args.value("--mesh");
    const auto style_name = args.value("--style");
    out.render = parse_render_options("animate", args);
    out.lines = parse_line_options("animate", args, "");
    const auto animation = args.value("--animation");
    const auto fps = args.number<double>("--fps");
    const auto duration = args.number<double>("--duration");
    const auto frames = args.number<long long>("--frames");
    const auto interpolation_given = args.value("--interpolation");
    const std::string interpolation = interpolation_given.value_or("linear");
    const std::string skinning = args.value("--skinning").value_or("lbs");
    const bool clamp = args.flag("--clamp");
    const double source_fps = args.number<double>("--source-fps").value_or(24.0);
    out.force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const auto files = args.finish();
    if (files.empty()) throw UsageError("animate: missing FILE");
    if (files.size() > 1) throw UsageError("animate: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (out.mesh) {
        if (*out.mesh != "ply" && *out.mesh != "obj" && *out.mesh != "off")
            throw UsageError("animate: --mesh must be ply, obj or off, got '" + *out.mesh + "'");
        if (!out.dir) throw UsageError("animate: --mesh needs -o DIR");
        if (out.apng) throw UsageError("animate: --apng draws pictures; it does not go with --mesh");
        if (out.gif) throw UsageError("animate: --gif draws pictures; it does not go with --mesh");
        if (style_name) throw UsageError("animate: --style draws pictures; it does not go with --mesh");
        if (out.lines.any()) throw UsageError("animate: --lines draws pictures; it does not go with --mesh");
    } else if (!out.dir && !out.apng && !out.gif) {
        throw UsageError("animate: missing -o DIR, --apng OUT.png or --gif OUT.gif");
    }
    if (style_name) {
        const auto it = std::find(style_names.begin(), style_names.end(), *style_name);
        if (it == style_names.end())
            throw UsageError("animate: unknown style '" + *style_name +
                             "' (phong, gooch, toon, textured, normals, depth, edges, lines, hatching)");
        out.style = Style(it - style_names.begin());
    }
    if (out.lines.any() && out.style == Style::edges)
        throw UsageError(
            "animate: --lines does not combine with --style edges (image-space edges); use gooch or lines");
    refuse_orthographic_lines("animate", out.render, out.lines.families);
    if (!(source_fps > 0.0) || !std::isfinite(source_fps)) throw UsageError("animate: --source-fps must be positive");
    // The schedule's own checks, before loading prints any warning about the file (make_schedule repeats them).
    if (duration && frames) throw UsageError("animate: give --duration or --frames, not both");
    if (fps && (!(*fps > 0.0) || !std::isfinite(*fps))) throw UsageError("animate: --fps must be a positive number");
    if (print_pipeline || pipeline::options_only()) return pipeline::print_pipeline("animate", args, files[0]);
    const std::string file = files[0];
    std::vector<std::filesystem::path> inputs = input_files(file);
    if (out.render.texture) inputs.emplace_back(*out.render.texture);
    // Every output before any work: DIR can be made, OUT.png and OUT.gif can be written (in DIR, made first).
    if (out.dir) {
        refuse_stdout("animate", *out.dir, "a folder of frames");
        detail::check_output_folder(*out.dir, true);
    }
    // An output whose folder is DIR or above it: that folder exists once DIR is made.
    const auto in_dir = [&](const std::filesystem::path& p) {
        if (!out.dir) return false;
        const auto folder = [](const std::filesystem::path& f) {
            return std::filesystem::absolute(f).lexically_normal();
        };
        const auto mine = folder(p).parent_path(), made = folder(*out.dir / "x").parent_path();
        return std::mismatch(mine.begin(), mine.end(), made.begin(), made.end()).first == mine.end();
    };
    if (out.apng)
        refuse_stdout("animate", *out.apng, "an APNG"), check_output(*out.apng, inputs, out.force, in_dir(*out.apng));
    if (out.gif)
        refuse_stdout("animate", *out.gif, "a GIF"), check_output(*out.gif, inputs, out.force, in_dir(*out.gif));
    if (out.apng && out.gif && std::filesystem::absolute(*out.apng) == std::filesystem::absolute(*out.gif))
        throw UsageError("animate: --apng and --gif name the same file");

    // Warnings come before any drawing, so a textured run that fails on a skin that did not load says why.
    const auto print_warnings = [&](const std::vector<std::string>& ws) {
        for (const auto& w : ws) print_warning(file + ": warning: " + w);
    };
    std::vector<std::string> warnings;
    std::string written;
    std::size_t count = 0;
    double rate = 0;
    if (is_gltf_path(file)) {
        if (interpolation_given)
            throw UsageError("animate: --interpolation is for keyframe files; a glTF clip uses its own samplers");
        io::GltfFile f = cached_gltf(file);
        apply_input_options(f.model, out.render.input, file);
        const std::size_t clip = find_clip(f.model, animation, "animate", file);
        print_warnings(clip_warnings(f.model.warnings, clip));
        const bool has_clips = !f.model.clips.empty();
        AnySkinned any = make_skinned_surface(std::move(f.model), skinning, Welding::exact, "animate");
        std::visit(
            [&](auto& s) {
                if (has_clips) s.select_clip(clip);
                s.set_playback(clamp ? Playback::clamp : Playback::loop);
                const double length = has_clips ? double(s.clips()[clip].duration()) : 0.0;
                const FrameSchedule schedule = make_schedule(length, clamp, 30.0, fps, duration, frames);
                animate_surface(s, schedule, out, file, inputs);
                written = has_clips
                              ? (s.clips()[clip].name.empty() ? "clip " + std::to_string(clip) : s.clips()[clip].name)
                              : "the bind pose";
                count = schedule.count, rate = schedule.fps;
            },
            any);
    } else {
        if (skinning != "lbs") throw UsageError("animate: --skinning is for glTF files");
        // Pictures and --mesh files alike show the model turned to its up axis (an MD2 Z-up by format), so a
        // written frame loads standing as the pictures show it.
        KeyframeModel model = load_keyframe_input(file, source_fps, warnings, out.render.input);
        print_warnings(warnings);
        AnyKeyframes any = make_keyframe_surface(std::move(model), interpolation);
        std::visit(
            [&](auto& s) {
                select_animation(s, animation, "animate", file);
                s.set_time_mode(clamp ? TimeMode::clamp : TimeMode::loop);
                const FrameSchedule schedule =
                    make_schedule(s.duration(), clamp, s.animation().fps, fps, duration, frames);
                animate_surface(s, schedule, out, file, inputs);
                written = s.animation().name;
                count = schedule.count, rate = schedule.fps;
            },
            any);
    }
    std::cout << "wrote " << count << " frames of '" << written << "'";
    if (out.dir) std::cout << " to " << out.dir->string();
    if (out.apng) std::cout << (out.dir ? " and " : " to ") << out.apng->string();
    if (out.gif) std::cout << (out.dir || out.apng ? " and " : " to ") << out.gif->string();
    std::cout << " (" << rate << " fps)\n";
    if (out.mesh) note_up_axis(file, out.render.input);
    return exit_ok;
}

}  // namespace zahir::cli
