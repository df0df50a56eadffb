#pragma once
// DepthBufferVisibility<Backend>: line visibility from the surface's depth, rendered once through a GL backend.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "zahir/contour/visibility.hpp"
#include "zahir/render/render_target.hpp"
#include "zahir/render/shading.hpp"
#include "zahir/render/surface_renderer.hpp"

namespace zahir::render {

/// Renders the surface's view-axis depth (GBufferShading's alpha, in a float target) for one camera and marks a
/// line point hidden where the surface in front of it is nearer than the point.
///
/// A line lies on the surface it is tested against, so the test needs an offset, and a plain constant offset
/// (glPolygonOffset's) fails at occluding contours: there the surface turns edge-on, one pixel spans a large
/// depth range, and the pixel under a silhouette point shows the same surface well in front of the point, which
/// would hide ("swallow") the silhouette. So a point is compared with the farthest depth in the
/// (2 window + 1)^2 pixels around it: at a contour that neighbourhood reaches past the rim (the background, or
/// what lies behind), while a point behind an occluder sees the occluder in every pixel around it. The depth
/// tolerance is `tolerance` pixel footprints at the point's depth, for the facets between pixel centres.
/// The price: a hidden point within `window` pixels of an occluder's outline counts as visible.
template <gl::GlBackend B>
class DepthBufferVisibility {
public:
    template <Surface S>
    DepthBufferVisibility(B& backend, const S& surface, const View& view, int window = 1, float tolerance = 2.0f)
        : view_(view), window_(window), tolerance_(tolerance) {
        const GpuMesh<B> mesh(backend, surface);
        RenderToTexture<B, SurfaceRenderer<B, GBufferShading>> rtt(backend, SurfaceRenderer<B, GBufferShading>(backend),
                                                                   gl::TextureFormat::rgba32f);
        const RenderTarget<B>& target = rtt.render(mesh, view, gl::ClearValue{}, 1);
        const std::vector<float> rgba = backend.read_rgba32f(target.framebuffer(), 0, view.width, view.height);
        depth_.resize(std::size_t(view.width) * std::size_t(view.height));
        for (std::size_t i = 0; i < depth_.size(); ++i) depth_[i] = rgba[4 * i + 3];  // 0: no surface
        view_matrix_ = view.camera.view();
        clip_ = view.camera.projection(view.aspect()) * view_matrix_;
        footprint_ = 2.0f * std::tan(glm::radians(view.camera.fov_y) / 2.0f) / float(view.height);
    }

    /// The eye of `line_view` must be the camera's (the lines were extracted for it).
    template <class S>
    void apply(const S&, const LineView& line_view, std::vector<Polyline>& lines) const {
        const float scale = std::max(1.0f, glm::length(view_.camera.eye));
        if (glm::length(line_view.eye - view_.camera.eye) > 1e-4f * scale)
            throw std::invalid_argument(
                "zahir: DepthBufferVisibility: the lines' eye is not the eye the depth was "
                "rendered from");
        zahir::detail::mark_and_refine(lines, [&](LinePoint& p) { mark(p); });
    }

    /// View-axis depth per pixel, rows bottom-up; 0 where no surface was drawn.
    const std::vector<float>& depth() const { return depth_; }

private:
    void mark(LinePoint& p) const {
        const glm::vec4 c = clip_ * glm::vec4(p.position, 1.0f);
        const float z = -(view_matrix_ * glm::vec4(p.position, 1.0f)).z;
        bool visible = true;  // outside the image nothing drawn can hide it
        if (c.w > 0.0f) {
            const float x = (c.x / c.w * 0.5f + 0.5f) * float(view_.width);
            const float y = (c.y / c.w * 0.5f + 0.5f) * float(view_.height);
            const int px = int(std::floor(x)), py = int(std::floor(y));
            if (px >= 0 && py >= 0 && px < view_.width && py < view_.height) {
                float farthest = 0.0f;
                bool open = false;  // a pixel of the neighbourhood shows no surface (or lies off the image)
                for (int dy = -window_; dy <= window_ && !open; ++dy)
                    for (int dx = -window_; dx <= window_; ++dx) {
                        const int qx = px + dx, qy = py + dy;
                        if (qx < 0 || qy < 0 || qx >= view_.width || qy >= view_.height) {
                            open = true;
                            break;
                        }
                        const float d = depth_[std::size_t(qy) * std::size_t(view_.width) + std::size_t(qx)];
                        if (d <= 0.0f) {
                            open = true;
                            break;
                        }
                        farthest = std::max(farthest, d);
                    }
                visible = open || z <= farthest + tolerance_ * footprint_ * z;
            }
        }
        p.visible = visible;
        p.invisibility = visible ? 0 : 1;
    }

    View view_;
    int window_;
    float tolerance_;
    std::vector<float> depth_;
    glm::mat4 view_matrix_{1.0f}, clip_{1.0f};
    float footprint_ = 0.0f;  // pixel height over depth
};

}  // namespace zahir::render
