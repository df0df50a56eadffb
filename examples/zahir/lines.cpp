// zahir lines: the command (its help and entry point are declared in lines.hpp).

#include "lines.hpp"

#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "instant_input.hpp"
#include "line_options.hpp"
#include "print_pipeline.hpp"
#include "view_options.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/io/lines_json.hpp"
#include "zahir/render/svg.hpp"

#include "zahir/render/camera.hpp"
#include "zahir/render/line_renderer.hpp"

namespace zahir::cli {

/// The surface's depth for --visibility depth, from a GL context made for it.
template <class S>
render::DepthImage surface_depth(const S& s, const render::View& view) {
    std::optional<gl::EglBackend> b;
    try {
        b.emplace();
    } catch (const gl::ContextError& e) {
        throw UsageError(std::string("lines: --visibility depth cannot render: ") + e.what());
    }
    const render::GpuMesh<gl::EglBackend> mesh(*b, s);
    render::RenderToTexture<gl::EglBackend, render::SurfaceRenderer<gl::EglBackend, render::GBufferShading>> rtt(
        *b, render::SurfaceRenderer<gl::EglBackend, render::GBufferShading>(*b), gl::TextureFormat::rgba32f);
    const auto& target = rtt.render(mesh, view, gl::ClearValue{}, 1);
    auto depth = render::read_depth_image(*b, target);
    b->check_error("lines: depth");
    return depth;
}

template <class S>
LinesText lines_text(const S& s, const LineOptions& line_options, const ViewOptions& view_options,
                     const std::string& ext) {
    const render::View view = make_view(view_options, s.bounding_sphere());
    auto lines = extract_lines(s, line_options, view.camera);
    // JSON lists points: with --visibility depth they are marked against the rendered depth here (strokes get
    // their own per-sample depth test below).
    std::ostringstream text;
    if (ext == ".json") {
        if (line_options.visibility == "depth") {
            LineView line_view;
            line_view.eye = view.camera.eye;
            apply_visibility("depth", s, line_view, view.camera, view.width, view.height, lines);
        }
        io::write_lines_json(text, lines, view.camera.eye, s.feature_size(), s.bounding_sphere());
    } else {
        const auto builder = stroke_builder(line_options, s);
        std::optional<render::DepthImage> depth;
        if (builder.depth_test) depth = surface_depth(s, view);
        io::write_strokes_svg(text, builder.build(lines, view, depth ? &*depth : nullptr));
    }
    return {text.str(), lines.size(), count_points(lines)};
}

template LinesText lines_text(const StaticSurface&, const LineOptions&, const ViewOptions&, const std::string&);
template LinesText lines_text(const SkinnedSurface<LinearBlend>&, const LineOptions&, const ViewOptions&,
                              const std::string&);
template LinesText lines_text(const LinearKeyframes&, const LineOptions&, const ViewOptions&, const std::string&);

int run_lines(std::span<const std::string_view> argv) {
    Args args("lines", argv);
    if (args.help()) {
        std::cout << lines_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto format = args.value("--format");
    const LineOptions line_options = parse_line_options("lines", args, "silhouette,boundary");
    const ViewOptions view_options = parse_view_options("lines", args);
    const bool force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const Instant instant = Instant::parse(args);
    const InputOptions input_options = parse_input_options(args);
    const auto files = args.finish();
    refuse_orthographic_lines("lines", view_options, line_options.families);
    if (files.size() != 1) throw UsageError("lines: expected one FILE");
    if (!out) throw UsageError("lines: missing -o OUT.json");
    if (format && *format != "json" && *format != "svg")
        throw UsageError("lines: --format must be json or svg, got '" + *format + "'");
    std::string ext = is_stdout(*out) ? "." + format.value_or("json")
                                      : io::detail::lowercase(std::filesystem::path(*out).extension().string());
    if (ext != ".json" && ext != ".svg") throw UsageError("lines: " + *out + ": write .json or .svg");
    if (format && ext != "." + *format)
        throw UsageError("lines: --format " + *format + " but " + *out + " is " + ext.substr(1));
    const std::filesystem::path input = files[0], output = *out;
    if (print_pipeline) {
        refuse_stdout("lines --print-pipeline", output, "the pipeline's output");
        write_stdout(pipeline::pipeline_text("lines", args, input));
        return exit_ok;
    }
    check_output(output, std::span(&input, 1), force);

    std::size_t polylines = 0, points = 0;
    visit_instant(input, instant, "lines", input_options, [&](const auto& s) {
        check_coordinates(input.string(), s.positions());
        check_not_inputs(std::span(&output, 1), material_files(s.materials()));
        const LinesText text = lines_text(s, line_options, view_options, ext);
        if (is_stdout(output)) write_stdout(text.text);
        else io::detail::write_file_atomically(output, text.text);
        polylines = text.polylines;
        points = text.points;
    });
    if (ext == ".json") note_up_axis(input, input_options);  // the points are in the turned model's space
    std::cerr << "lines: " << polylines << " polylines, " << points << " points -> "
              << (is_stdout(output) ? std::string("standard output") : output.string()) << "\n";
    return exit_ok;
}

}  // namespace zahir::cli
