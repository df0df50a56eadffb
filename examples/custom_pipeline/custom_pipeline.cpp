// A rendering pipeline of your own, composed at compile time: a shading model you write in GLSL, the mesh's
// silhouettes and suggestive contours drawn as strokes over it, and an image pass of your own at the end.
//
//   custom_pipeline MESH OUT.png
//
// render::Pipeline<Backend, Passes...> runs its passes in order over one Frame (the mesh, the view, and the
// textures earlier passes made); a pass is any type with run(Frame&). Nothing is chosen at run time.

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <zahir/contour/extractor.hpp>
#include <zahir/contour/visibility.hpp>
#include <zahir/gl/egl_backend.hpp>
#include <zahir/io/load.hpp>
#include <zahir/io/png.hpp>
#include <zahir/render/line_renderer.hpp>
#include <zahir/render/pipeline.hpp>

namespace render = zahir::render;
namespace gl = zahir::gl;
using Backend = gl::EglBackend;

/// A shading model: its GLSL defines shade(n, v, l, uv, depth) with the surface renderer's uniforms (u_kd, the
/// material's diffuse colour; u_light_color), and set_uniforms feeds its own. Three flat tones and a rim light.
struct RimToonShading {
    static constexpr std::string_view name = "rim-toon";
    float rim = 0.6f;

    static std::string glsl() {
        return R"(
uniform float u_rim;
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    float ndl = dot(n, l);
    float tone = ndl > 0.5 ? 1.0 : (ndl > 0.05 ? 0.72 : 0.48);
    float rim = u_rim * pow(1.0 - max(dot(n, v), 0.0), 4.0);
    return vec4(u_kd * u_light_color * tone + vec3(rim), 1.0);
}
)";
    }
    template <gl::GlBackend B>
    void set_uniforms(B& b, gl::ProgramId p, const render::View&) const {
        b.set_uniform(p, "u_rim", rim);
    }
};
static_assert(render::ShadingModel<RimToonShading>);

/// An image filter: a full-screen fragment program over its inputs (u_input0 here): paper grain and a
/// vignette multiplied into the finished picture (premultiplied colour, so alpha is kept).
struct PaperFilter {
    static constexpr std::string_view name = "paper";
    static constexpr int inputs = 1;
    static std::string glsl() {
        return R"(#version 450 core
in vec2 v_uv;
uniform sampler2D u_input0;
layout(location = 0) out vec4 o_color;
float hash(vec2 p) { return fract(sin(dot(p, vec2(12.9898, 78.233))) * 43758.5453); }
void main() {
    vec4 c = texelFetch(u_input0, ivec2(gl_FragCoord.xy), 0);
    float grain = 0.94 + 0.06 * hash(floor(gl_FragCoord.xy / 2.0));
    float vignette = 1.0 - 0.35 * pow(length(v_uv - 0.5) * 1.4, 3.0);
    o_color = vec4(c.rgb * grain * vignette, c.a);
}
)";
    }
};
static_assert(render::ImageFilter<PaperFilter>);

/// A render pass: PaperFilter over whatever the earlier passes made the frame's output.
template <gl::GlBackend B>
class PaperPass {
public:
    explicit PaperPass(B& b) : paper_(b) {}
    void run(render::Frame<B>& f) {
        const gl::TextureId in[] = {f.output->texture()};
        f.output = &paper_.render(in, f.view.width, f.view.height);
    }

private:
    render::ImageRenderer<B, PaperFilter> paper_;
};

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s MESH OUT.png\n", argv[0]);
        return 2;
    }
    try {
        const zahir::io::LoadedSurface loaded = zahir::io::load_surface(argv[1]);
        const zahir::StaticSurface& s = loaded.surface;
        render::View view;
        view.width = view.height = 512;
        view.camera = render::frame_sphere(s.bounding_sphere(), view.aspect(), 210.0f, 15.0f);

        // The lines for this view: silhouettes and suggestive contours from one sign pass, hidden parts removed.
        const zahir::FrameExtractor<> frame({zahir::Silhouette{}, zahir::SuggestiveContour{s.feature_size()}});
        const zahir::RayCastVisibility visibility(s);
        std::vector<zahir::Polyline> lines;
        for (auto& family : frame.extract(s, zahir::LineView{view.camera.eye, {}})) {
            visibility.apply(s, zahir::LineView{view.camera.eye, {}}, family);
            for (auto& l : family) lines.push_back(std::move(l));
        }
        render::StrokeBuilder<> strokes;
        strokes.style.width = 2.0f;
        strokes.style.fade = true;
        strokes.style.feature_size = s.feature_size();

        Backend b;  // an offscreen EGL context (a GPU's, or Mesa's llvmpipe)
        const render::GpuMesh<Backend> mesh(b, s);
        render::Pipeline<Backend, render::ShadePass<Backend, RimToonShading>, render::LinePass<Backend>,
                         render::CompositePass<Backend>, PaperPass<Backend>>
            pipeline(render::ShadePass<Backend, RimToonShading>(b), render::LinePass<Backend>(b, strokes, lines),
                     render::CompositePass<Backend>(b), PaperPass<Backend>(b));
        const zahir::Image image = pipeline.run(b, mesh, view, 4, gl::Vec4(1.0f));
        zahir::io::write_png(argv[2], image);
        std::printf("%s: %zu polylines drawn over rim-toon shading, paper pass -> %s (%dx%d)\n", argv[1], lines.size(),
                    argv[2], image.width, image.height);
        return 0;
    } catch (const zahir::LoadError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", argv[2], e.what());
        return 1;
    }
}
