#pragma once
// Multi-pass pipelines as types: Pipeline<B, Passes...> runs its passes in order over one Frame, e.g.
//   Pipeline<B, ShadePass<B, GoochShading>, GBufferPass<B>, EdgePass<B>, CompositePass<B>>
// (depth + normals -> edge filter -> composite over Gooch). Nothing dispatches at run time.

#include <tuple>
#include <utility>

#include "zahir/core/image.hpp"
#include "zahir/render/image_renderer.hpp"
#include "zahir/render/render_target.hpp"
#include "zahir/render/surface_renderer.hpp"

namespace zahir::render {

using gl::Vec4;

/// What the passes of one frame share: the inputs, and the textures earlier passes produced.
template <gl::GlBackend B>
struct Frame {
    const GpuMesh<B>& mesh;
    View view;
    int samples = 4;
    Vec4 background{1.0f, 1.0f, 1.0f, 1.0f};  // straight (not premultiplied) RGBA

    gl::TextureId color{};                    // the shaded image
    gl::TextureId gbuffer{};                  // normals and depth
    gl::TextureId edges{};                    // premultiplied lines
    const RenderTarget<B>* output = nullptr;  // what the pipeline returns
};

template <class P, class B>
concept RenderPass = requires(P& p, Frame<B>& f) {
    p.run(f);
};

namespace detail {
/// The named check of RenderPass, where Pipeline first uses a pass type.
template <class P, class B>
consteval bool check_render_pass() {
    static_assert(RenderPass<P, B>,
                  "zahir::render::RenderPass: a pass type of this Pipeline has no member `void run(Frame<B>& "
                  "frame)` (it reads the frame's textures and writes its own, and may set frame.output)");
    return true;
}
}  // namespace detail

/// Shades the surface with S into frame.color (multisampled, cleared to the background); the frame's output.
template <gl::GlBackend B, class S>
class ShadePass {
public:
    explicit ShadePass(B& b, S shading = {}) : rtt_(b, SurfaceRenderer<B, S>(b, std::move(shading))) {}
    void run(Frame<B>& f) {
        // Premultiplied: the resolved edge pixels of a transparent background then composite correctly.
        const Vec4 bg(Vec3(f.background) * f.background.a, f.background.a);
        const auto& t = rtt_.render(f.mesh, f.view, gl::ClearValue{bg, 1.0f}, f.samples);
        f.color = t.texture();
        f.output = &t;
    }

private:
    RenderToTexture<B, SurfaceRenderer<B, S>> rtt_;
};

/// Renders normals and depth into a float texture, one sample per pixel (filters need unblended values).
template <gl::GlBackend B>
class GBufferPass {
public:
    explicit GBufferPass(B& b) : rtt_(b, SurfaceRenderer<B, GBufferShading>(b), gl::TextureFormat::rgba32f) {}
    void run(Frame<B>& f) { f.gbuffer = rtt_.render(f.mesh, f.view, gl::ClearValue{}, 1).texture(); }

private:
    RenderToTexture<B, SurfaceRenderer<B, GBufferShading>> rtt_;
};

/// The edge filter over frame.gbuffer into frame.edges; the frame's output is the lines over the background.
template <gl::GlBackend B>
class EdgePass {
public:
    explicit EdgePass(B& b, EdgeFilter filter = {}) : edges_(b, filter) {}
    void run(Frame<B>& f) {
        const gl::TextureId in[] = {f.gbuffer};
        const auto& t = edges_.render(in, f.view.width, f.view.height);
        f.edges = t.texture();
        f.output = &t;
    }
    EdgeFilter& filter() { return edges_.filter(); }

private:
    ImageRenderer<B, EdgeFilter> edges_;
};

/// frame.edges over frame.color, or over the background when no pass shaded the surface.
template <gl::GlBackend B>
class CompositePass {
public:
    explicit CompositePass(B& b) : composite_(b) {}
    void run(Frame<B>& f) {
        composite_.filter().flat_under = !f.color;
        composite_.filter().under = Vec4(Vec3(f.background) * f.background.a, f.background.a);
        const gl::TextureId in[] = {f.color ? f.color : f.edges, f.edges};
        f.output = &composite_.render(in, f.view.width, f.view.height);
    }

private:
    ImageRenderer<B, CompositeFilter> composite_;
};

template <gl::GlBackend B, class... Passes>
class Pipeline {
    static_assert((detail::check_render_pass<Passes, B>() && ...));  // names the pass's missing member

public:
    explicit Pipeline(Passes... passes) : passes_(std::move(passes)...) {}

    /// Runs every pass in order; returns the last output read back as 8-bit RGBA, top row first (straight
    /// alpha, as PNG wants).
    Image run(B& b, const GpuMesh<B>& mesh, const View& view, int samples = 4, Vec4 background = Vec4(1.0f)) {
        Frame<B> f{mesh, view, samples, background};
        std::apply([&](auto&... p) { (p.run(f), ...); }, passes_);
        b.check_error("pipeline");
        const auto rows = b.read_rgba8(f.output->framebuffer(), 0, view.width, view.height);
        Image image(view.width, view.height);
        image.rgba = flip_rows(rows, view.width, view.height);
        unpremultiply(image);
        return image;
    }

    template <std::size_t I>
    auto& pass() {
        return std::get<I>(passes_);
    }
    /// The pass of type P (the pipeline must hold exactly one).
    template <class P>
    P& pass() {
        return std::get<P>(passes_);
    }
    static constexpr std::size_t size() { return sizeof...(Passes); }

private:
    static void unpremultiply(Image& image) {
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
            const int a = image.rgba[i + 3];
            if (a == 0 || a == 255) continue;
            for (int c = 0; c < 3; ++c)
                image.rgba[i + c] = std::uint8_t(std::min(255, (image.rgba[i + c] * 255 + a / 2) / a));
        }
    }
    std::tuple<Passes...> passes_;
};

/// Pipeline<B, Passes...> with the passes' types deduced.
template <gl::GlBackend B, class... Passes>
Pipeline<B, Passes...> make_pipeline(B&, Passes... passes) {
    return Pipeline<B, Passes...>(std::move(passes)...);
}

}  // namespace zahir::render
