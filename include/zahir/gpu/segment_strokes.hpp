#pragma once
// Strokes drawn straight from the GPU frame's buffers (issue 22): each per-face segment that GpuSegments wrote
// (6 floats: two end points) becomes a screen-space quad of a given width in pixels, two triangles made by the
// vertex shader from gl_VertexID, and the number of segments never leaves the GPU: a one-invocation pass turns
// the face scan's counter into glDrawArraysIndirect's arguments. Nothing is read back, so the CPU does not wait
// for the frame; reading the segments (GpuFrame::read_segments) for SVG, JSON or chaining stays a separate step.
//
// The strokes are the raw segments, unchained and without visibility (a depth test against the surface's own
// depth buffer hides the back ones when the caller draws the surface first): the quick look at a deforming
// surface's lines, where the CPU path gives chained, visibility-tested polylines.

#include <stdexcept>
#include <string>
#include <string_view>

#include "zahir/gl/compute.hpp"
#include "zahir/gl/resources.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/glsl.hpp"

namespace zahir::gpu {

namespace detail {

/// One invocation: binding 0 the counter (segment count first), binding 1 the draw arguments it writes.
inline std::string stroke_args_source() {
    return glsl::header() + R"(
layout(std430, binding = 0) readonly buffer Counter { uint count_; };
layout(std430, binding = 1) writeonly buffer Args { uint args_[4]; };
void main() {
    if (zahir_index() != 0u) return;
    args_[0] = 6u * count_;  // vertices: two triangles a segment
    args_[1] = 1u;           // instances
    args_[2] = 0u;           // first vertex
    args_[3] = 0u;           // base instance
}
)";
}

/// Vertex shader: segment gl_VertexID / 6, corner gl_VertexID % 6 of the quad (a-, b-, b+) (a-, b+, a+), each end
/// pushed out by half the width along the segment too, so that segments meeting at a point leave no notch.
inline constexpr std::string_view stroke_vertex = R"(#version 450 core
layout(std430, binding = 0) readonly buffer Points { float point_[]; };
uniform mat4 view_projection;
uniform vec3 viewport;     // pixels in x and y (z unused: the backend sets vec3s)
uniform float half_width;  // pixels
const uint end_of[6] = uint[6](0u, 1u, 1u, 0u, 1u, 0u);
const float side_of[6] = float[6](-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);
vec4 end_point(uint s, uint e) {
    uint i = 6u * s + 3u * e;
    return view_projection * vec4(point_[i], point_[i + 1u], point_[i + 2u], 1.0);
}
void main() {
    uint s = uint(gl_VertexID) / 6u, corner = uint(gl_VertexID) % 6u;
    vec4 a = end_point(s, 0u), b = end_point(s, 1u);
    vec4 p = end_of[corner] == 0u ? a : b;
    vec2 half_view = 0.5 * viewport.xy;
    vec2 d = (b.xy / b.w - a.xy / a.w) * half_view;
    float l = length(d);
    vec2 dir = l > 0.0 ? d / l : vec2(1.0, 0.0);
    vec2 side = vec2(-dir.y, dir.x) * side_of[corner];
    vec2 along = dir * (end_of[corner] == 0u ? -1.0 : 1.0);
    vec2 offset = (side + along) * half_width / half_view;
    gl_Position = vec4(p.xy + offset * p.w, p.zw);
}
)";

inline constexpr std::string_view stroke_fragment = R"(#version 450 core
uniform vec4 color;
out vec4 frag;
void main() { frag = color; }
)";

}  // namespace detail

/// What a stroke looks like: its colour (premultiplied alpha when blending) and its width in pixels.
struct GpuStrokeStyle {
    gl::Vec4 color{0.0f, 0.0f, 0.0f, 1.0f};
    float width = 2.0f;
    bool depth_test = false;  // true: hidden where the bound framebuffer's depth is nearer
};

template <gl::ComputeBackend B>
class GpuSegmentStrokes {
public:
    explicit GpuSegmentStrokes(B& b)
        : b_(&b),
          args_program_(make_compute_program(b, "gpu stroke args", detail::stroke_args_source())),
          program_(gl::make_program(b, "gpu segment strokes", detail::stroke_vertex, detail::stroke_fragment)),
          vao_(gl::make_vertex_array(b, gl::VertexLayout{})),
          args_(make_storage(b, 16)) {}

    /// Draws into the bound framebuffer (of `width` x `height` pixels) the segments of `points` (6 floats each),
    /// as many as the first uint32 of `counter` says (a GpuFaceScan counter), seen through `view_projection`.
    void draw(gl::BufferId counter, gl::BufferId points, const gl::Mat4& view_projection, int width, int height,
              const GpuStrokeStyle& style = {}) {
        if (width <= 0 || height <= 0 || !(style.width > 0.0f))
            throw std::invalid_argument("zahir: GpuSegmentStrokes::draw: empty viewport or stroke width");
        bind_storage(*b_, {counter, args_.get()});
        b_->dispatch(args_program_.get(), 1, 1, 1);
        b_->memory_barrier(gl::Barrier::command | gl::Barrier::storage);
        b_->set_uniform(program_.get(), "view_projection", view_projection);
        b_->set_uniform(program_.get(), "viewport", Vec3(float(width), float(height), 0.0f));
        b_->set_uniform(program_.get(), "half_width", 0.5f * style.width);
        b_->set_uniform(program_.get(), "color", style.color);
        b_->bind_storage_buffer(0, points);
        gl::DrawState state;
        state.depth_test = style.depth_test;
        state.blend = style.color.a < 1.0f;
        b_->draw_indirect(program_.get(), vao_.get(), args_.get(), 0, state);
    }

    /// The draw arguments of the last draw (four uint32: vertices, instances, first, base instance).
    gl::BufferId args_buffer() const { return args_.get(); }

private:
    B* b_;
    gl::Program<B> args_program_, program_;
    gl::VertexArray<B> vao_;
    StorageBuffer<B> args_;
};

}  // namespace zahir::gpu
