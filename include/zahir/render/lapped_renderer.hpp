#pragma once
// LappedRenderer<Backend>: pastes lapped-texture patches at run time (Praun 2000, sec. 5): a depth pass of the
// surface in the texture's mean colour, then every patch's faces in order with their own uvs, alpha-blended.

#include <array>
#include <string>
#include <vector>

#include <glm/matrix.hpp>

#include "zahir/core/image.hpp"
#include "zahir/gl/resources.hpp"
#include "zahir/npr/lapped.hpp"
#include "zahir/render/gpu_mesh.hpp"
#include "zahir/render/render_target.hpp"
#include "zahir/render/vertex_glsl.hpp"
#include "zahir/render/view.hpp"

namespace zahir::render {

namespace detail {

inline constexpr std::string_view lapped_fragment_glsl = R"(#version 450 core
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D u_texture;
uniform int u_base;          // 1: the depth pass, opaque in u_base_color
uniform vec3 u_base_color;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform vec3 u_ambient;
layout(location = 0) out vec4 o_color;
void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    float ndl = max(dot(n, normalize(u_light_dir)), 0.0);
    vec4 t = texture(u_texture, v_uv);
    // Alpha from the finest level only (bilinear): the mipmaps would blur the opaque rim when the patch is seen
    // small, and the patch loop counts a face as covered, and drops what a later patch hides, by that level.
    t.a = textureLod(u_texture, v_uv, 0.0).a;
    // Outside the unit square the splotch is empty (the texture clamps; its edge texels need not be clear).
    if (any(lessThan(v_uv, vec2(0.0))) || any(greaterThan(v_uv, vec2(1.0)))) t.a = 0.0;
    vec3 albedo = u_base == 1 ? u_base_color : t.rgb;
    float a = u_base == 1 ? 1.0 : t.a;
    if (a <= 0.0) discard;
    vec3 c = albedo * (u_ambient + u_light_color * ndl);
    o_color = vec4(c * a, a);  // premultiplied, for the backend's "over"
}
)";

/// One vertex per patch corner (position, normal, that patch's uv), patches in order; then every face of the
/// surface once, for the base pass (uv unused).
template <Surface S>
std::vector<float> lapped_vertices(const S& s, const npr::LappedTextures& lapped) {
    const auto pos = std::span<const Vec3>(s.positions());
    const auto nrm = std::span<const Vec3>(s.normals());
    const auto tri = std::span<const Triangle>(s.triangles());
    std::vector<float> out;
    out.reserve((lapped.patch_faces() + tri.size()) * 3 * 8);
    const auto corner = [&](Index v, Vec2 uv) {
        const Vec3 p = pos[v], n = nrm[v];
        out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    };
    for (const auto& patch : lapped.patches)
        for (std::size_t k = 0; k < patch.faces.size(); ++k)
            for (int c = 0; c < 3; ++c) corner(tri[patch.faces[k]][c], patch.uvs[3 * k + c]);
    for (const Triangle& t : tri)
        for (Index v : t) corner(v, Vec2(-1.0f));
    return out;
}

/// The mean colour of the texture's opaque texels: what shows where no patch is opaque yet (the base pass).
inline Vec3 mean_opaque_color(const Image& image) {
    DVec3 sum(0.0);
    double w = 0.0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        const double a = image.rgba[i + 3] / 255.0;
        sum += a * DVec3(image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]) / 255.0;
        w += a;
    }
    return w > 0.0 ? Vec3(sum / w) : Vec3(0.5f);
}

}  // namespace detail

template <gl::GlBackend B>
class LappedRenderer {
public:
    /// Uploads the patches of `lapped` over `surface` and the splotch `texture` (rows top first; uv v = 0 is its
    /// bottom row, as in OBJ).
    template <Surface S>
    LappedRenderer(B& backend, const S& surface, const npr::LappedTextures& lapped, const Image& texture)
        : backend_(&backend), base_color_(detail::mean_opaque_color(texture)) {
        const auto vertices = detail::lapped_vertices(surface, lapped);
        corners_ = int(lapped.patch_faces() * 3);
        base_corners_ = int(vertices.size() / 8) - corners_;
        if (!vertices.empty()) {
            buffer_ = gl::make_buffer(backend, vertices);
            vao_ = gl::make_vertex_array(
                backend,
                gl::VertexLayout{
                    buffer_.get(), 8, {{position_location, 3, 0}, {normal_location, 3, 3}, {uv_location, 2, 6}}});
        }
        // The base pass and the patch pass draw each face from the same positions with this one program; an
        // invariant gl_Position makes their depth equal bit for bit, so GL_LEQUAL lets a patch paint over the
        // surface it lies on (and nothing behind it).
        program_ = gl::make_program(backend, "lapped", surface_vertex_glsl({}, /*invariant_position=*/true),
                                    detail::lapped_fragment_glsl);
        const auto rows = flip_rows(texture.rgba, texture.width, texture.height);
        texture_ = gl::make_texture(
            backend,
            {texture.width, texture.height, gl::TextureFormat::rgba8, 1, gl::Filter::linear, gl::Wrap::clamp, true},
            rows);
        backend.set_uniform(program_.get(), "u_texture", 0);
        if constexpr (requires { surface.bounding_sphere(); }) sphere_ = surface.bounding_sphere();
        else sphere_ = zahir::bounding_sphere(surface.positions());
    }

    /// Patch corners drawn per frame (3 per patch face).
    int corners() const { return corners_; }
    const BoundingSphere& bounding_sphere() const { return sphere_; }
    Vec3 base_color() const { return base_color_; }
    /// The base pass's colour (default: the texture's mean opaque colour). Tests set a colour the texture lacks
    /// to see every pixel where no patch is opaque.
    void set_base_color(Vec3 c) { base_color_ = c; }

    /// Draws into the framebuffer bound now: the base pass (depth, mean colour), then the patches in order.
    void draw(const View& view) {
        if (corners_ + base_corners_ == 0) return;
        B& b = *backend_;
        const gl::ProgramId p = program_.get();
        const glm::mat4 mv = view.camera.view();
        b.set_uniform(p, "u_model_view", mv);
        b.set_uniform(p, "u_projection", view.camera.projection(view.aspect()));
        b.set_uniform(p, "u_normal_matrix", glm::mat3(glm::transpose(glm::inverse(mv))));
        b.set_uniform(p, "u_light_dir", glm::normalize(view.light.direction));
        b.set_uniform(p, "u_light_color", view.light.color);
        b.set_uniform(p, "u_ambient", view.light.ambient);
        b.set_uniform(p, "u_base_color", base_color_);
        b.bind_texture(0, texture_.get());
        b.set_uniform(p, "u_base", 1);
        if (base_corners_ > 0) b.draw(p, vao_.get(), corners_, base_corners_, gl::DrawState{true, false, false});
        // One call: GL blends primitives in submission order, so later patches land over earlier ones.
        b.set_uniform(p, "u_base", 0);
        if (corners_ > 0) b.draw(p, vao_.get(), 0, corners_, gl::DrawState{true, true, true});
    }

    /// Draws into an offscreen target of the view's size and reads it back (straight alpha, top row first).
    Image render(const View& view, int samples = 4, gl::Vec4 background = gl::Vec4(1.0f)) {
        B& b = *backend_;
        RenderTarget<B> target(b, view.width, view.height, gl::TextureFormat::rgba8, samples);
        target.begin(gl::ClearValue{gl::Vec4(Vec3(background) * background.a, background.a), 1.0f});
        draw(view);
        target.end();
        b.check_error("lapped renderer");
        const auto rows = b.read_rgba8(target.framebuffer(), 0, view.width, view.height);
        Image image(view.width, view.height);
        image.rgba = flip_rows(rows, view.width, view.height);
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
            const int a = image.rgba[i + 3];
            if (a == 0 || a == 255) continue;
            for (int c = 0; c < 3; ++c)
                image.rgba[i + c] = std::uint8_t(std::min(255, (image.rgba[i + c] * 255 + a / 2) / a));
        }
        return image;
    }

private:
    B* backend_;
    Vec3 base_color_;
    gl::Buffer<B> buffer_;
    gl::VertexArray<B> vao_;
    gl::Program<B> program_;
    gl::Texture<B> texture_;
    BoundingSphere sphere_;
    int corners_ = 0;       // patch corners, first in the buffer
    int base_corners_ = 0;  // the surface's corners, after them
};

}  // namespace zahir::render
