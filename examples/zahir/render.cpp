// zahir render and zahir gallery: the commands, and the pipelines every command that draws shares (render.hpp).

#include "render.hpp"

#include <array>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <sstream>
#include <variant>

#include "cli.hpp"
#include "instant_input.hpp"
#include "line_options.hpp"
#include "orient_input.hpp"
#include "print_pipeline.hpp"
#include "view_options.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/png.hpp"
#include "zahir/npr/tam_io.hpp"
#include "zahir/render/hatching.hpp"
#include "zahir/render/line_renderer.hpp"
#include "zahir/render/pipeline.hpp"

namespace zahir::cli {

template <class S>
using Shaded = render::Pipeline<Backend, render::ShadePass<Backend, S>>;
using EdgesPipeline =
    render::Pipeline<Backend, render::ShadePass<Backend, render::GoochShading>, render::GBufferPass<Backend>,
                     render::EdgePass<Backend>, render::CompositePass<Backend>>;
using LinesPipeline =
    render::Pipeline<Backend, render::GBufferPass<Backend>, render::EdgePass<Backend>, render::CompositePass<Backend>>;
/// The compiled pipelines the command line chooses among (visited once per frame).
using AnyPipeline =
    std::variant<Shaded<render::PhongShading>, Shaded<render::GoochShading>, Shaded<render::ToonShading>,
                 Shaded<render::TexturedShading>, Shaded<render::NormalShading>, Shaded<render::DepthShading>,
                 EdgesPipeline, LinesPipeline, Shaded<render::HatchingShading>>;

// Lines about 2 pixels wide up to 700 pixels high, wider in proportion above.
inline render::EdgeFilter edge_filter(const RenderOptions& o) {
    render::EdgeFilter edges;
    edges.width = std::max(1, int(std::lround(o.height / 700.0)));
    return edges;
}

/// Calls f(pass) with the shading pass of a shaded style (every style but edges and lines) and returns what f
/// returns: the one place that maps a style to its shading policy, for the plain and the --lines pipelines.
template <class F>
auto with_shade_pass(Backend& b, Style style, const RenderOptions& o, F&& f) {
    using namespace render;
    switch (style) {
        case Style::phong: return f(ShadePass<Backend, PhongShading>(b));
        case Style::gooch: return f(ShadePass<Backend, GoochShading>(b));
        case Style::toon: {
            ToonShading toon;
            toon.bands = o.bands;
            return f(ShadePass<Backend, ToonShading>(b, toon));
        }
        case Style::textured: return f(ShadePass<Backend, TexturedShading>(b, {o.texture}));
        case Style::normals: return f(ShadePass<Backend, NormalShading>(b));
        case Style::depth: return f(ShadePass<Backend, DepthShading>(b));
        case Style::hatching: {
            HatchingShading h;
            h.tam = o.tam;
            return f(ShadePass<Backend, HatchingShading>(b, h));
        }
        case Style::edges:
        case Style::lines: break;
    }
    throw UsageError("style has no shading pass");
}

inline AnyPipeline make_pipeline(Backend& b, Style style, const RenderOptions& o) {
    using namespace render;
    if (style == Style::edges)
        return EdgesPipeline(ShadePass<Backend, GoochShading>(b), GBufferPass<Backend>(b),
                             EdgePass<Backend>(b, edge_filter(o)), CompositePass<Backend>(b));
    if (style == Style::lines)
        return LinesPipeline(GBufferPass<Backend>(b), EdgePass<Backend>(b, edge_filter(o)), CompositePass<Backend>(b));
    return with_shade_pass(b, style, o,
                           [](auto pass) -> AnyPipeline { return Pipeline<Backend, decltype(pass)>(std::move(pass)); });
}

inline Image render_style(Backend& b, const render::GpuMesh<Backend>& mesh, Style style, const RenderOptions& o,
                          const render::View& view) {
    AnyPipeline pipeline = make_pipeline(b, style, o);
    return std::visit([&](auto& p) { return p.run(b, mesh, view, o.samples, o.background); }, pipeline);
}

// --- strokes over a style (--lines) ----------------------------------------------------------------------------

template <class S>
using ShadedLines =
    render::Pipeline<Backend, render::ShadePass<Backend, S>, render::LinePass<Backend>, render::CompositePass<Backend>>;
using StrokesPipeline = render::Pipeline<Backend, render::LinePass<Backend>, render::CompositePass<Backend>>;
using AnyLinePipeline =
    std::variant<ShadedLines<render::PhongShading>, ShadedLines<render::GoochShading>, ShadedLines<render::ToonShading>,
                 ShadedLines<render::TexturedShading>, ShadedLines<render::NormalShading>,
                 ShadedLines<render::DepthShading>, ShadedLines<render::HatchingShading>, StrokesPipeline>;

template <class S>
LineDrawing line_drawing(const S& s, const LineOptions& o, const render::View& view) {
    return {stroke_builder(o, s), extract_lines(s, o, view.camera)};
}

inline AnyLinePipeline make_line_pipeline(Backend& b, Style style, const RenderOptions& o, const LineDrawing& d) {
    using namespace render;
    if (style == Style::edges)
        throw UsageError("--lines does not combine with --style edges (image-space edges); use gooch or lines");
    if (style == Style::lines)
        return StrokesPipeline(LinePass<Backend>(b, d.builder, d.lines), CompositePass<Backend>(b));
    return with_shade_pass(b, style, o, [&](auto pass) -> AnyLinePipeline {
        return Pipeline<Backend, decltype(pass), LinePass<Backend>, CompositePass<Backend>>(
            std::move(pass), LinePass<Backend>(b, d.builder, d.lines), CompositePass<Backend>(b));
    });
}

/// `style` with the strokes of `lines` over it.
inline Image render_style(Backend& b, const render::GpuMesh<Backend>& mesh, Style style, const RenderOptions& o,
                          const render::View& view, const LineDrawing& lines) {
    AnyLinePipeline pipeline = make_line_pipeline(b, style, o, lines);
    return std::visit([&](auto& p) { return p.run(b, mesh, view, o.samples, o.background); }, pipeline);
}

/// The picture `zahir render` draws: `style`, with the strokes of `line_options` over it when it names families.
Image draw_picture(Backend& b, const render::GpuMesh<Backend>& mesh, const StaticSurface& surface, Style style,
                   const RenderOptions& o, const LineOptions& line_options, const render::View& view) {
    if (line_options.any()) return render_style(b, mesh, style, o, view, line_drawing(surface, line_options, view));
    return render_style(b, mesh, style, o, view);
}

/// Model units one tile of the tonal art map spans: --stroke-scale pixels at the distance of the model's
/// centre, or by default half the bounding radius at 800 pixels and below that as much of the picture (more
/// of the model): small pictures get fewer, relatively larger strokes, as a hand would draw them.
inline float hatch_tile(const RenderOptions& o, const BoundingSphere& sphere) {
    if (o.stroke_scale > 0.0f) {
        const render::View v = make_view(o, sphere);
        const float distance = glm::length(v.camera.eye - sphere.center);
        const float per_pixel =
            (v.camera.ortho_height > 0.0f ? v.camera.ortho_height
                                          : 2.0f * distance * std::tan(glm::radians(v.camera.fov_y) / 2.0f)) /
            float(o.height);
        return o.stroke_scale * per_pixel;
    }
    return 0.5f * sphere.radius * std::max(1.0f, 800.0f / float(std::min(o.width, o.height)));
}

/// The per-corner attributes a style reads beyond position, normal and uv (hatching's stroke coordinates).
template <Surface S>
std::vector<render::CornerAttribute> style_attributes(bool hatching, const S& s, const RenderOptions& o) {
    if (!hatching) return {};
    npr::HatchFieldOptions field;
    field.tile = hatch_tile(o, s.bounding_sphere());
    // Large meshes take seconds (the field and the stripe phases: multigrid solves beyond 120k vertices): say
    // so on stderr.
    const bool large = s.num_faces() > 200000;
    const auto start = std::chrono::steady_clock::now();
    if (large) std::cerr << "zahir: hatching: stroke field of " << s.num_faces() << " faces...\n";
    // The default tonal art map (made once per process, seconds) is made meanwhile on another thread.
    auto tam = o.tam ? std::future<void>() : std::async(std::launch::async, [] { render::default_tam(); });
    auto attributes = render::hatch_attributes(npr::hatch_coordinates(s, field));
    if (tam.valid()) tam.get();
    if (large)
        std::cerr << "zahir: hatching: stroke field done in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
    return attributes;
}

template std::vector<render::CornerAttribute> style_attributes(bool, const StaticSurface&, const RenderOptions&);
template std::vector<render::CornerAttribute> style_attributes(bool, const SkinnedSurface<LinearBlend>&,
                                                               const RenderOptions&);
template std::vector<render::CornerAttribute> style_attributes(bool, const SkinnedSurface<DualQuaternion>&,
                                                               const RenderOptions&);
template std::vector<render::CornerAttribute> style_attributes(bool, const LinearKeyframes&, const RenderOptions&);
template std::vector<render::CornerAttribute> style_attributes(bool, const SplineKeyframes&, const RenderOptions&);

struct StylePipeline::Impl {
    std::variant<AnyPipeline, AnyLinePipeline> pipeline;
};

StylePipeline::StylePipeline(Backend& b, Style style, const RenderOptions& o)
    : impl_(new Impl{make_pipeline(b, style, o)}) {}
StylePipeline::StylePipeline(Backend& b, Style style, const RenderOptions& o, const LineDrawing& lines)
    : impl_(new Impl{make_line_pipeline(b, style, o, lines)}) {}
StylePipeline::StylePipeline(StylePipeline&&) noexcept = default;
StylePipeline& StylePipeline::operator=(StylePipeline&&) noexcept = default;
StylePipeline::~StylePipeline() = default;

void StylePipeline::set_lines(std::vector<Polyline> lines) {
    std::visit([&](auto& p) { p.template pass<render::LinePass<Backend>>().set_lines(std::move(lines)); },
               std::get<AnyLinePipeline>(impl_->pipeline));
}

Image StylePipeline::run(Backend& b, const render::GpuMesh<Backend>& mesh, const render::View& view,
                         const RenderOptions& o) {
    return std::visit(
        [&](auto& any) {
            return std::visit([&](auto& p) { return p.run(b, mesh, view, o.samples, o.background); }, any);
        },
        impl_->pipeline);
}

int run_render(std::span<const std::string_view> argv) {
    Args args("render", argv);
    if (args.help()) {
        std::cout << render_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto style_name = args.value("--style").value_or("phong");
    const RenderOptions options = parse_render_options("render", args);
    const LineOptions line_options = parse_line_options("render", args, "");
    const bool force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const Instant instant = Instant::parse(args);
    const auto files = args.finish();
    if (files.empty()) throw UsageError("render: missing FILE");
    if (files.size() > 1) throw UsageError("render: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("render: missing -o OUT.png");
    const std::filesystem::path output = *out;
    refuse_stdout("render", output, "a PNG");
    const auto it = std::find(style_names.begin(), style_names.end(), style_name);
    if (it == style_names.end())
        throw UsageError("render: unknown style '" + style_name +
                         "' (phong, gooch, toon, textured, normals, depth, edges, lines, hatching)");
    const Style style = Style(it - style_names.begin());
    if (line_options.any() && style == Style::edges)
        throw UsageError("render: --lines does not combine with --style edges (image-space edges); use gooch or lines");
    refuse_orthographic_lines("render", options, line_options.families);
    if (print_pipeline) {
        write_stdout(pipeline::pipeline_text("render", args, files[0]));
        return exit_ok;
    }
    std::vector<std::filesystem::path> inputs{files[0]};
    if (options.texture) inputs.emplace_back(*options.texture);
    check_output(output, inputs, force);

    const StaticSurface surface = surface_at(files[0], instant, "render", options.input);
    check_coordinates(files[0], surface.positions());
    check_not_inputs(std::span(&output, 1), material_files(surface.materials()));
    if (style == Style::textured) check_textures(files[0], surface, options);
    auto backend = open_backend();
    check_gl_size(backend, options);
    const render::GpuMesh<Backend> mesh(backend, surface, style_attributes(style == Style::hatching, surface, options));
    const render::View view = make_render_view(options, surface.bounding_sphere());
    io::write_png(output, draw_picture(backend, mesh, surface, style, options, line_options, view));
    return exit_ok;
}

int run_gallery(std::span<const std::string_view> argv) {
    Args args("gallery", argv);
    if (args.help()) {
        std::cout << gallery_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto name = args.value("--name");
    const RenderOptions options = parse_render_options("gallery", args);
    const LineOptions line_options = parse_line_options("gallery", args, "");
    const bool force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const Instant instant = Instant::parse(args);
    const auto files = args.finish();
    if (files.empty()) throw UsageError("gallery: missing FILE");
    if (files.size() > 1) throw UsageError("gallery: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("gallery: missing -o DIR");
    refuse_orthographic_lines("gallery", options, line_options.families);
    const std::filesystem::path dir = *out;
    refuse_stdout("gallery", dir, "a folder of PNGs");
    const std::string stem = name ? *name : std::filesystem::path(files[0]).stem().string();
    if (stem.empty() || stem.find('/') != std::string::npos)
        throw UsageError("gallery: --name must be a plain file name");
    // The textured style is drawn when the model has UVs and a texture for every material (or --texture).
    const auto can_texture = [&](const StaticSurface& surface) {
        const auto& materials = surface.materials();
        return surface.has_uvs() &&
               (options.texture || std::all_of(materials.begin(), materials.end(),
                                               [](const Material& m) { return !m.diffuse_texture.empty(); }));
    };
    if (print_pipeline) {  // the styles it would draw: the model is loaded to see whether textured is one
        const bool textured = can_texture(surface_at(files[0], instant, "gallery", options.input));
        std::vector<std::string> styles;
        for (const auto style : style_names)
            if (style != "textured" || textured) styles.emplace_back(style);
        write_stdout(pipeline::gallery_pipeline_text(args, files[0], dir / (stem + "-{style}.png"), styles));
        return exit_ok;
    }
    // Every output is checked before anything is loaded or drawn, so a refusal leaves the folder as it was.
    std::vector<std::filesystem::path> inputs{files[0]};
    if (options.texture) inputs.emplace_back(*options.texture);
    std::vector<std::filesystem::path> outputs;
    for (const auto style_name : style_names) outputs.push_back(dir / (stem + "-" + std::string(style_name) + ".png"));
    detail::check_output_folder(dir, true);
    for (const auto& path : outputs) check_output(path, inputs, force, true);

    const StaticSurface surface = surface_at(files[0], instant, "gallery", options.input);
    check_coordinates(files[0], surface.positions());
    check_not_inputs(outputs, material_files(surface.materials()));
    const bool textured = can_texture(surface);
    if (textured) check_textures(files[0], surface, options);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw WriteError(dir.string() + ": cannot create folder (" + ec.message() + ")");
    auto backend = open_backend();
    check_gl_size(backend, options);
    const render::GpuMesh<Backend> mesh(backend, surface, style_attributes(true, surface, options));
    const render::View view = make_render_view(options, surface.bounding_sphere());
    std::optional<LineDrawing> drawing;
    if (line_options.any()) drawing = line_drawing(surface, line_options, view);
    for (std::size_t i = 0; i < style_names.size(); ++i) {
        const Style style = Style(i);
        if (style == Style::textured && !textured) {
            std::cerr << "zahir: gallery: skipping textured (" << files[0]
                      << (surface.has_uvs() ? " has no map_Kd; give --texture PNG)\n" : " has no UVs)\n");
            continue;
        }
        const auto& path = outputs[i];
        if (drawing && style != Style::edges)
            io::write_png(path, render_style(backend, mesh, style, options, view, *drawing));
        else io::write_png(path, render_style(backend, mesh, style, options, view));
        std::cout << path.string() << "\n";
    }
    return exit_ok;
}

}  // namespace zahir::cli
