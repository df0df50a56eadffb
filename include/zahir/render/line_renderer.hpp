#pragma once
// LineRenderer<B> draws a StrokeSet's ribbons; LinePass<B, Curve, Stroke, Style> builds the strokes of a frame
// (visibility from the lines, or a depth test against the surface) and draws them into frame.edges, which a
// CompositePass then lays over the shaded surface or the background.

#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "zahir/gl/resources.hpp"
#include "zahir/render/pipeline.hpp"
#include "zahir/render/strokes.hpp"

namespace zahir::render {

namespace detail {

inline constexpr std::string_view stroke_vertex_glsl = R"(#version 450 core
layout(location = 0) in vec3 a_position;  // pixels (x right, y down), layer depth in [0, 1]
layout(location = 1) in vec4 a_color;     // premultiplied
uniform float u_width;
uniform float u_height;
out vec4 v_color;
void main() {
    gl_Position = vec4(a_position.x / u_width * 2.0 - 1.0, 1.0 - a_position.y / u_height * 2.0,
                       a_position.z * 2.0 - 1.0, 1.0);
    v_color = a_color;
}
)";

inline constexpr std::string_view stroke_fragment_glsl = R"(#version 450 core
in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = v_color; }
)";

}  // namespace detail

/// Attribute locations of the stroke program.
inline constexpr std::uint32_t stroke_position_location = 0, stroke_color_location = 1;

template <gl::GlBackend B>
class LineRenderer {
public:
    explicit LineRenderer(B& b) : backend_(&b) {
        program_ = gl::make_program(b, "lines/strokes", detail::stroke_vertex_glsl, detail::stroke_fragment_glsl);
    }

    /// Draws the strokes into the framebuffer bound now (premultiplied over; its depth buffer must be cleared,
    /// as the layers' depths keep overlapping ribbons from blending twice).
    void draw(const StrokeSet& set) {
        const std::vector<float> vertices = stroke_triangles(set);
        if (vertices.empty()) return;
        B& b = *backend_;
        const auto buffer = gl::make_buffer(b, std::span<const float>(vertices));
        const auto vao = gl::make_vertex_array(
            b, gl::VertexLayout{buffer.get(), 7, {{stroke_position_location, 3, 0}, {stroke_color_location, 4, 3}}});
        b.set_uniform(program_.get(), "u_width", float(set.width));
        b.set_uniform(program_.get(), "u_height", float(set.height));
        b.draw(program_.get(), vao.get(), 0, int(vertices.size() / 7), gl::DrawState{true, true});
    }

private:
    B* backend_;
    gl::Program<B> program_;
};

/// Reads a geometry-buffer target's depth (alpha) back as a DepthImage, top row first.
template <gl::GlBackend B>
DepthImage read_depth_image(B& b, const RenderTarget<B>& target) {
    const auto texels = b.read_rgba32f(target.framebuffer(), 0, target.width(), target.height());
    DepthImage d;
    d.width = target.width();
    d.height = target.height();
    d.depth.resize(std::size_t(d.width) * std::size_t(d.height));
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x)
            d.depth[std::size_t(y) * std::size_t(d.width) + std::size_t(x)] =
                texels[(std::size_t(d.height - 1 - y) * std::size_t(d.width) + std::size_t(x)) * 4 + 3];
    return d;
}

/// Draws strokes of the frame's lines into frame.edges (premultiplied, multisampled like the surface), and
/// makes them the frame's output. With `depth_test` set in the builder, the surface's depth is rendered
/// (one sample a pixel, GBufferShading) and every stroke sample is tested against it; otherwise the lines'
/// own visibility (e.g. RayCastVisibility's) is drawn. strokes() keeps the last frame's strokes, so an SVG of
/// the same frame shows the same points, widths and visibility.
template <gl::GlBackend B, class Curve = AnyCurve, StrokePolicy Stroke = RibbonStroke,
          StrokeStyle Style = AttributeStyle>
class LinePass {
public:
    using Builder = StrokeBuilder<Curve, Stroke, Style>;

    LinePass(B& b, Builder builder, std::vector<Polyline> lines = {})
        : backend_(&b),
          builder_(std::move(builder)),
          lines_(std::move(lines)),
          renderer_(b),
          depth_(b, SurfaceRenderer<B, GBufferShading>(b), gl::TextureFormat::rgba32f) {}

    /// The lines to draw (in the mesh's coordinates, extracted for the frame's view).
    void set_lines(std::vector<Polyline> lines) { lines_ = std::move(lines); }
    Builder& builder() { return builder_; }
    const StrokeSet& strokes() const { return strokes_; }

    void run(Frame<B>& f) {
        std::optional<DepthImage> depth;
        if (builder_.depth_test) {
            const auto& t = depth_.render(f.mesh, f.view, gl::ClearValue{}, 1);
            depth = read_depth_image(*backend_, t);
        }
        strokes_ = builder_.build(lines_, f.view, depth ? &*depth : nullptr);
        if (!target_ || target_->width() != f.view.width || target_->height() != f.view.height ||
            target_->samples() != std::clamp(f.samples, 1, std::max(1, backend_->capabilities().max_samples)))
            target_.emplace(*backend_, f.view.width, f.view.height, gl::TextureFormat::rgba8, f.samples, true);
        target_->begin(gl::ClearValue{Vec4(0.0f), 1.0f});
        renderer_.draw(strokes_);
        target_->end();
        f.edges = target_->texture();
        f.output = &*target_;
    }

private:
    B* backend_;
    Builder builder_;
    std::vector<Polyline> lines_;
    LineRenderer<B> renderer_;
    RenderToTexture<B, SurfaceRenderer<B, GBufferShading>> depth_;
    std::optional<RenderTarget<B>> target_;
    StrokeSet strokes_;
};

}  // namespace zahir::render
