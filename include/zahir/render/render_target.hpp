#pragma once
// RenderTarget: a colour + depth framebuffer, multisampled when asked, resolved into a plain texture; and
// RenderToTexture, which wraps any surface renderer and produces that texture (the paper's FBORenderer).

#include <algorithm>
#include <optional>

#include "zahir/gl/resources.hpp"
#include "zahir/render/gpu_mesh.hpp"
#include "zahir/render/view.hpp"

namespace zahir::render {

template <gl::GlBackend B>
class RenderTarget {
public:
    /// `samples` is clamped to what the backend allows; 1 (or 0) means no multisampling.
    RenderTarget(B& b, int width, int height, gl::TextureFormat format = gl::TextureFormat::rgba8, int samples = 1,
                 bool with_depth = true)
        : backend_(&b),
          width_(width),
          height_(height),
          samples_(std::clamp(samples, 1, std::max(1, b.capabilities().max_samples))),
          format_(format) {
        using gl::TextureDesc;
        const gl::Filter filter = format == gl::TextureFormat::rgba8 ? gl::Filter::linear : gl::Filter::nearest;
        resolved_ = gl::make_texture(b, TextureDesc{width, height, format, 1, filter});
        const gl::TextureId resolved[] = {resolved_.get()};
        if (samples_ > 1) {
            msaa_color_ = gl::make_texture(b, TextureDesc{width, height, format, samples_});
            if (with_depth)
                depth_ = gl::make_texture(b, TextureDesc{width, height, gl::TextureFormat::depth32f, samples_});
            const gl::TextureId colors[] = {msaa_color_.get()};
            draw_fb_ = gl::make_framebuffer(b, colors, depth_.get());
            resolved_fb_ = gl::make_framebuffer(b, resolved, gl::TextureId{});
        } else {
            if (with_depth)
                depth_ = gl::make_texture(
                    b, TextureDesc{width, height, gl::TextureFormat::depth32f, 1, gl::Filter::nearest});
            resolved_fb_ = gl::make_framebuffer(b, resolved, depth_.get());
        }
    }

    /// Binds the framebuffer to draw into and clears it.
    void begin(const gl::ClearValue& clear) {
        backend_->bind_framebuffer(samples_ > 1 ? draw_fb_.get() : resolved_fb_.get(), width_, height_);
        backend_->clear(clear);
    }
    /// Resolves the samples into texture().
    void end() {
        if (samples_ > 1) backend_->resolve(draw_fb_.get(), resolved_fb_.get(), width_, height_);
    }

    gl::TextureId texture() const { return resolved_.get(); }
    gl::FramebufferId framebuffer() const { return resolved_fb_.get(); }
    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    gl::TextureFormat format() const { return format_; }

private:
    B* backend_;
    int width_, height_, samples_;
    gl::TextureFormat format_;
    gl::Texture<B> resolved_, msaa_color_, depth_;
    gl::Framebuffer<B> draw_fb_, resolved_fb_;
};

/// Renders with `Renderer` (anything with draw(const GpuMesh<B>&, const View&)) into a texture of the view's
/// size, reallocating only when the size, samples or format change.
template <gl::GlBackend B, class Renderer>
class RenderToTexture {
public:
    RenderToTexture(B& b, Renderer renderer, gl::TextureFormat format = gl::TextureFormat::rgba8)
        : backend_(&b), renderer_(std::move(renderer)), format_(format) {}

    const RenderTarget<B>& render(const GpuMesh<B>& mesh, const View& view, const gl::ClearValue& clear, int samples) {
        if (!target_ || target_->width() != view.width || target_->height() != view.height ||
            target_->samples() != std::clamp(samples, 1, std::max(1, backend_->capabilities().max_samples)))
            target_.emplace(*backend_, view.width, view.height, format_, samples);
        target_->begin(clear);
        renderer_.draw(mesh, view);
        target_->end();
        return *target_;
    }
    Renderer& renderer() { return renderer_; }

private:
    B* backend_;
    Renderer renderer_;
    gl::TextureFormat format_;
    std::optional<RenderTarget<B>> target_;
};

}  // namespace zahir::render
