#pragma once
// ImageRenderer<Backend, Filter>: a full-screen pass that reads textures through a GLSL fragment program and
// writes a texture. Filters: CopyFilter, EdgeFilter (image-space edges from normals and depth), CompositeFilter.

#include <string>
#include <string_view>

#include "zahir/gl/resources.hpp"
#include "zahir/render/render_checks.hpp"
#include "zahir/render/render_target.hpp"

namespace zahir::render {

using gl::Vec4;

namespace detail {

// One triangle that covers the viewport, from gl_VertexID alone (no vertex buffer).
inline constexpr std::string_view fullscreen_vertex_glsl = R"(#version 450 core
out vec2 v_uv;
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

}  // namespace detail

/// Draws the input texture unchanged (the image renderer with no program of its own).
struct CopyFilter {
    static constexpr std::string_view name = "copy";
    static constexpr int inputs = 1;
    static std::string glsl() {
        return R"(#version 450 core
in vec2 v_uv;
uniform sampler2D u_input0;
layout(location = 0) out vec4 o_color;
void main() { o_color = texelFetch(u_input0, ivec2(gl_FragCoord.xy), 0); }
)";
    }
};

/// Image-space edges over a geometry buffer (GBufferShading: normal in rgb, view depth in a, a = 0 for
/// background), after Saito and Takahashi 1990 ("Comprehensible rendering of 3-D shapes") and Decaudin 1996:
/// - depth: the second difference of depth across the pixel, |d(-o) + d(+o) - 2 d(0)| / d(0), along the four
///   pixel directions; a plane (even at a grazing angle) has none, an occluding contour has a large one;
/// - normals: 1 - n(0).n(o) over the 8 neighbours, which marks creases;
/// - a pixel next to the background is an edge (the silhouette).
/// Each test ramps from its threshold to twice it, so lines are softly anti-aliased. Output is premultiplied:
/// colour * coverage, coverage.
struct EdgeFilter {
    static constexpr std::string_view name = "edges";
    static constexpr int inputs = 1;
    float depth_threshold = 0.01f;
    float normal_threshold = 0.25f;
    int width = 1;  // neighbour distance in pixels: lines are about 2 * width wide
    Vec3 color{0.0f};

    static std::string glsl() {
        return R"(#version 450 core
in vec2 v_uv;
uniform sampler2D u_input0;
uniform float u_depth_threshold;
uniform float u_normal_threshold;
uniform int u_width;
uniform vec3 u_edge_color;
layout(location = 0) out vec4 o_color;
vec4 g(ivec2 o) {
    ivec2 p = clamp(ivec2(gl_FragCoord.xy) + o * u_width, ivec2(0), textureSize(u_input0, 0) - 1);
    return texelFetch(u_input0, p, 0);
}
void main() {
    vec4 c = g(ivec2(0));
    const ivec2 dirs[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
    float silhouette = 0.0, depth_edge = 0.0, normal_edge = 0.0;
    for (int i = 0; i < 4; ++i) {
        vec4 a = g(dirs[i]), b = g(-dirs[i]);
        bool surface_c = c.a > 0.0, surface_a = a.a > 0.0, surface_b = b.a > 0.0;
        if (surface_c != surface_a || surface_c != surface_b) silhouette = 1.0;
        if (surface_c && surface_a && surface_b) {
            depth_edge = max(depth_edge, abs(a.a + b.a - 2.0 * c.a) / c.a);
            normal_edge = max(normal_edge, max(1.0 - dot(a.rgb, c.rgb), 1.0 - dot(b.rgb, c.rgb)));
        }
    }
    float e = max(silhouette, max(smoothstep(u_depth_threshold, 2.0 * u_depth_threshold, depth_edge),
                                  smoothstep(u_normal_threshold, 2.0 * u_normal_threshold, normal_edge)));
    o_color = vec4(u_edge_color * e, e);
}
)";
    }
    template <gl::GlBackend B>
    void set_uniforms(B& b, gl::ProgramId p) const {
        b.set_uniform(p, "u_depth_threshold", depth_threshold);
        b.set_uniform(p, "u_normal_threshold", normal_threshold);
        b.set_uniform(p, "u_width", width);
        b.set_uniform(p, "u_edge_color", color);
    }
};

/// Premultiplied `over`: input 1 (lines) over input 0 (a shaded image), or over a flat colour when
/// `flat_under` is set (input 0 is then not read).
struct CompositeFilter {
    static constexpr std::string_view name = "composite";
    static constexpr int inputs = 2;
    bool flat_under = false;
    Vec4 under{0.0f};  // premultiplied

    static std::string glsl() {
        return R"(#version 450 core
in vec2 v_uv;
uniform sampler2D u_input0;
uniform sampler2D u_input1;
uniform int u_flat_under;
uniform vec4 u_under;
layout(location = 0) out vec4 o_color;
void main() {
    vec4 under = u_flat_under != 0 ? u_under : texelFetch(u_input0, ivec2(gl_FragCoord.xy), 0);
    vec4 over = texelFetch(u_input1, ivec2(gl_FragCoord.xy), 0);
    o_color = vec4(over.rgb + under.rgb * (1.0 - over.a), over.a + under.a * (1.0 - over.a));
}
)";
    }
    template <gl::GlBackend B>
    void set_uniforms(B& b, gl::ProgramId p) const {
        b.set_uniform(p, "u_flat_under", flat_under ? 1 : 0);
        b.set_uniform(p, "u_under", under);
    }
};

template <class F>
concept ImageFilter = std::copy_constructible<F> && requires {
    { F::name } -> std::convertible_to<std::string_view>;
    { F::glsl() } -> std::convertible_to<std::string>;
    { F::inputs } -> std::convertible_to<int>;
};

template <gl::GlBackend B, class F>
class ImageRenderer {
    static_assert(detail::check_image_filter<F, B>());  // names the missing member or the mistyped hook

public:
    explicit ImageRenderer(B& b, F filter = {}) : backend_(&b), filter_(std::move(filter)) {
        program_ = gl::make_program(b, std::string("image/") + std::string(F::name), detail::fullscreen_vertex_glsl,
                                    F::glsl());
        vao_ = gl::make_vertex_array(b, gl::VertexLayout{});
        for (int i = 0; i < F::inputs; ++i) b.set_uniform(program_.get(), "u_input" + std::to_string(i), i);
    }

    F& filter() { return filter_; }
    const F& filter() const { return filter_; }

    /// Runs the filter over `inputs` (all of the output's size) into a texture of `format`.
    const RenderTarget<B>& render(std::span<const gl::TextureId> inputs, int width, int height,
                                  gl::TextureFormat format = gl::TextureFormat::rgba8) {
        if (!target_ || target_->width() != width || target_->height() != height || target_->format() != format)
            target_.emplace(*backend_, width, height, format, 1, false);
        target_->begin(gl::ClearValue{});
        if constexpr (zahir::detail::member_named_set_uniforms<F>) filter_.set_uniforms(*backend_, program_.get());
        for (std::size_t i = 0; i < inputs.size(); ++i) backend_->bind_texture(int(i), inputs[i]);
        backend_->draw(program_.get(), vao_.get(), 0, 3, gl::DrawState{false, false});
        target_->end();
        return *target_;
    }

private:
    B* backend_;
    [[no_unique_address]] F filter_;
    gl::Program<B> program_;
    gl::VertexArray<B> vao_;
    std::optional<RenderTarget<B>> target_;
};

}  // namespace zahir::render
