#pragma once
// zahir render and zahir gallery: draw a mesh offscreen (EGL) in one NPR style, or in all of them, to PNG files.
// The options and the drawing animate, lapped and run share are declared here; the pipelines and the commands
// are compiled once, in render.cpp.

#include <array>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cli.hpp"
#include "instant_input.hpp"
#include "line_options.hpp"
#include "orient_input.hpp"
#include "view_options.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/npr/tam_io.hpp"
#include "zahir/render/gpu_mesh.hpp"
#include "zahir/render/shading.hpp"

namespace zahir::cli {

inline constexpr std::string_view image_help = R"(image:
  --samples N          multisamples per pixel, 1 for none (default 4; clamped to what the GL allows);
                       width x height x N is at most 67108864 (4096x4096 at 4 samples, 8192x8192 at 1)
  --background R,G,B,A four integers 0-255; alpha 0 gives a transparent background (default 255,255,255,255)
)";

inline constexpr std::string_view egl_help = R"(
Renders offscreen through EGL (the device platform, then Mesa's surfaceless one; set ZAHIR_EGL_PLATFORM=
surfaceless,device to change the order). Colours are written linearly, 8-bit RGBA.
)";

inline const std::string render_common_help = std::string(view_help) + std::string(image_help) + R"(styles:
  --texture PNG        textured: the diffuse texture, for every material (default: each material's map_Kd)
  --bands N            toon: number of tones (default 3)
  --light X,Y,Z        the direction toward the light, in model coordinates, for every shaded style (and
                       the isophotes of --lines); default: a key light fixed to the camera, upper left, in front
  --stroke-scale PX    hatching: one tile of the tonal art map spans PX pixels at the model's centre
                       (default: half the bounding radius, at most 800 pixels' worth of the picture)
  --tam DIR            hatching: the tonal art map `zahir tam -o DIR` wrote (default: generated, 8 tones)
model:
)" + std::string(orient_help) + std::string(up_axis_help) +
                                              std::string(instant_help) + R"(  -h, --help           this text

lines (extracted for the view and drawn as strokes over the style; with --style lines, alone over the
background; `zahir lines` writes the same strokes as SVG):
)" + line_families_help + std::string(egl_help);

inline const std::string render_help = std::string(R"(usage: zahir render FILE -o OUT.png [--style STYLE] [options]

Draws FILE (any format zahir info reads; an animated one at --animation and --time) into a PNG.
  --style STYLE        phong (Blinn-Phong with the MTL's Kd, Ks, Ns), gooch (Gooch 1998 cool-to-warm),
                       toon (Lake 2000 quantised diffuse), textured (map_Kd at the UVs), normals (view-space
                       normals as RGB), depth (near white, far black), edges (image-space edges from normals
                       and depth, composited over gooch), lines (the same edges alone, over the background;
                       with --lines, the strokes alone), hatching (Praun 2001 tonal art map strokes along the
                       principal-direction field). --lines adds strokes to every style but edges.
                       Default phong.
  -o, --output OUT.png the file to write
  --force              replace OUT.png if it exists (an input is never replaced)
  --print-pipeline     print the pipeline file (zahir run) that draws the same bytes, and draw nothing
)") + std::string(render_common_help);

inline const std::string gallery_help = std::string(R"(usage: zahir gallery FILE -o DIR [options]

Draws FILE in every style into DIR/NAME-STYLE.png, with one GL context, and prints the files written.
The textured style is skipped, with a note, when FILE has no UVs or no texture is known. With --lines,
every style but edges has the strokes drawn over it (lines: the strokes alone).
  -o, --output DIR     the folder to write (created if missing)
  --name NAME          the files' prefix (default: FILE's stem)
  --force              replace existing DIR/NAME-STYLE.png files (without it, nothing is drawn if one exists)
  --print-pipeline     print the pipeline file (zahir run) that writes the same files, and write nothing
)") + std::string(render_common_help);

enum class Style { phong, gooch, toon, textured, normals, depth, edges, lines, hatching };
inline constexpr std::array<std::string_view, 9> style_names = {"phong", "gooch", "toon",  "textured", "normals",
                                                                "depth", "edges", "lines", "hatching"};

/// Everything `render` and `gallery` share.
struct RenderOptions : ViewOptions {
    int samples = 4;
    gl::Vec4 background{1.0f};
    std::optional<std::filesystem::path> texture;
    int bands = 3;
    InputOptions input;                           // --orient, --up-axis
    std::optional<Vec3> light;                    // toward the light, model space (unnormalised)
    float stroke_scale = 0.0f;                    // pixels per map tile; 0: the default rule
    std::shared_ptr<const npr::TonalArtMap> tam;  // --tam DIR; null: the default map
};

/// The view options, then the image's (`toon`: with --bands, and --texture for the textured style).
inline RenderOptions parse_render_options(const std::string& command, Args& args, bool styles = true) {
    RenderOptions o;
    o.input = parse_input_options(args);
    static_cast<ViewOptions&>(o) = parse_view_options(command, args);
    if (const auto v = args.number<int>("--samples")) {
        if (*v < 1 || *v > 64) throw UsageError(command + ": --samples must be from 1 to 64");
        o.samples = *v;
    }
    if (const long long n = (long long)o.width * o.height * o.samples; n > max_render_samples)
        throw UsageError(command + ": " + std::to_string(o.width) + "x" + std::to_string(o.height) + " pixels x " +
                         std::to_string(o.samples) + " samples is " + std::to_string(n) + " samples; at most " +
                         std::to_string(max_render_samples) + " (lower --size or --samples)");
    if (const auto v = args.value("--background")) {
        const auto c = detail::parse_numbers(command + ": --background", *v, 4, ',');
        for (float x : c)
            if (x < 0 || x > 255 || x != std::floor(x))
                throw UsageError(command + ": --background expects four integers 0-255, got '" + *v + "'");
        o.background = gl::Vec4(c[0], c[1], c[2], c[3]) / 255.0f;
    }
    if (const auto v = args.value("--texture")) o.texture = *v;
    if (!styles) return o;
    if (const auto v = args.number<int>("--bands")) {
        if (*v < 2 || *v > 32) throw UsageError(command + ": --bands must be from 2 to 32");
        o.bands = *v;
    }
    if (const auto v = args.value("--light")) {
        const auto c = detail::parse_numbers(command + ": --light", *v, 3, ',');
        const Vec3 l(c[0], c[1], c[2]);
        if (!(glm::length(l) > 0.0f) || !std::isfinite(glm::length(l)))
            throw UsageError(command + ": --light must be a nonzero direction, got '" + *v + "'");
        o.light = l;
    }
    if (const auto v = args.number<float>("--stroke-scale")) {
        if (!(*v >= 4.0f && *v <= 100000.0f)) throw UsageError(command + ": --stroke-scale must be 4 to 100000 pixels");
        o.stroke_scale = *v;
    }
    if (const auto v = args.value("--tam")) o.tam = std::make_shared<const npr::TonalArtMap>(npr::load_tam(*v));
    return o;
}

/// make_view with --light applied (turned from model into view space, where the shaders light).
inline render::View make_render_view(const RenderOptions& o, const BoundingSphere& sphere) {
    render::View view = make_view(o, sphere);
    if (o.light) view.light.direction = glm::normalize(glm::mat3(view.camera.view()) * glm::normalize(*o.light));
    return view;
}

using Backend = gl::EglBackend;

/// What --lines draws over a style: the polylines extracted for the view, and how their strokes look.
struct LineDrawing {
    render::StrokeBuilder<> builder;
    std::vector<Polyline> lines;
};

/// A style's pipeline, made once and run for every picture (animate: every frame); with a LineDrawing, the strokes
/// of its lines over the style. The compiled pipelines the command line chooses among are in render.cpp.
class StylePipeline {
public:
    StylePipeline(Backend& b, Style style, const RenderOptions& o);
    StylePipeline(Backend& b, Style style, const RenderOptions& o, const LineDrawing& lines);
    StylePipeline(StylePipeline&&) noexcept;
    StylePipeline& operator=(StylePipeline&&) noexcept;
    ~StylePipeline();

    /// The polylines the line pass draws next (a pipeline made with a LineDrawing).
    void set_lines(std::vector<Polyline> lines);
    Image run(Backend& b, const render::GpuMesh<Backend>& mesh, const render::View& view, const RenderOptions& o);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The picture `zahir render` draws: `style`, with the strokes of `line_options` over it when it names families.
Image draw_picture(Backend& b, const render::GpuMesh<Backend>& mesh, const StaticSurface& surface, Style style,
                   const RenderOptions& o, const LineOptions& line_options, const render::View& view);

/// The per-corner attributes a style reads beyond position, normal and uv (hatching's stroke coordinates).
/// Defined in render.cpp for StaticSurface and the surfaces animate steps (skinned and keyframed).
template <Surface S>
std::vector<render::CornerAttribute> style_attributes(bool hatching, const S& s, const RenderOptions& o);

/// GL contexts this process has made (zahir run's summary says how many: one, however many jobs draw).
inline std::size_t& contexts_made() {
    static std::size_t n = 0;
    return n;
}

inline Backend open_backend() {
    try {
        ++contexts_made();
        return Backend();
    } catch (const gl::ContextError& e) {
        --contexts_made();
        throw UsageError(std::string("cannot render: ") + e.what());
    }
}

/// While zahir run runs its jobs, the place of its one GL context (null otherwise): the commands it calls for
/// [[animate]] and [[lapped]] draw with it, and the first that draws makes it when no [[render]] did.
inline std::unique_ptr<Backend>*& run_context() {
    static std::unique_ptr<Backend>* slot = nullptr;
    return slot;
}

/// The GL context a command draws with: the run's when a run called the command, else `own`, made here.
inline Backend& command_backend(std::unique_ptr<Backend>& own) {
    std::unique_ptr<Backend>& slot = run_context() ? *run_context() : own;
    if (!slot) slot.reset(new Backend(open_backend()));
    return *slot;
}

/// Refuses, before anything is drawn, pictures of o.width x o.height larger than the GL makes textures
/// (GL_MAX_TEXTURE_SIZE and GL_MAX_RENDERBUFFER_SIZE, the smaller).
inline void check_gl_size(const Backend& b, const ViewOptions& o) {
    const int limit = b.capabilities().max_texture_size;
    if (limit > 0 && std::max(o.width, o.height) > limit)
        throw UsageError("--size " + std::to_string(o.width) + "x" + std::to_string(o.height) + ": this GL (" +
                         b.capabilities().renderer + ") draws at most " + std::to_string(limit) + " pixels a side");
}

/// The textured style's images, checked before a context is made: the mesh has UVs, every material has an
/// image (its map_Kd or --texture), and every image file exists.
template <class S>
void check_textures(const std::string& file, const S& s, const RenderOptions& o) {
    std::vector<std::filesystem::path> paths;
    try {
        paths = render::TexturedShading{o.texture}.texture_paths(s.materials(), s.has_uvs());
    } catch (const LoadError& e) {
        throw LoadError(file, e.reason());
    }
    std::uintmax_t size = 0;
    for (const auto& p : paths)
        if (const auto why = io::detail::unreadable_reason(p, io::detail::max_input_bytes, size))
            throw LoadError(p.string(), *why + " (the textured style's image)");
}

/// zahir render: the exit code.
int run_render(std::span<const std::string_view> argv);

/// zahir gallery: the exit code.
int run_gallery(std::span<const std::string_view> argv);

}  // namespace zahir::cli
