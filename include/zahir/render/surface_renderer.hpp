#pragma once
// SurfaceRenderer<Backend, Shading>: draws a GpuMesh into the bound framebuffer with one shading policy.

#include <string>
#include <vector>

#include <glm/matrix.hpp>

#include "zahir/gl/resources.hpp"
#include "zahir/io/png.hpp"
#include "zahir/render/gpu_mesh.hpp"
#include "zahir/render/render_checks.hpp"
#include "zahir/render/shading.hpp"
#include "zahir/render/vertex_glsl.hpp"
#include "zahir/render/view.hpp"

namespace zahir::render {

namespace detail {

inline constexpr std::string_view surface_fragment_prelude = R"(#version 450 core
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform vec3 u_ka;
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform float u_ns;
uniform float u_near;
uniform float u_far;
layout(location = 0) out vec4 o_color;
// Blinn 1977; zero where the light is behind the surface.
vec3 specular(vec3 n, vec3 v, vec3 l, vec3 ks, float ns) {
    if (dot(n, l) <= 0.0) return vec3(0.0);
    return ks * pow(max(dot(n, normalize(l + v)), 0.0), max(ns, 1e-3));
}
)";

inline constexpr std::string_view surface_fragment_main = R"(
void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;  // the inside of an open mesh
    vec3 v = normalize(-v_position);
    o_color = shade(n, v, normalize(u_light_dir), v_uv, -v_position.z);
}
)";

}  // namespace detail

/// Texture units surface programs use; a policy's own textures() take units from policy_texture_unit on.
inline constexpr int texture_unit = 0, ramp_unit = 1, policy_texture_unit = 2;

template <gl::GlBackend B, class S>
class SurfaceRenderer {
    static_assert(detail::check_shading_model<S, B>());  // names the missing member or the mistyped hook

public:
    explicit SurfaceRenderer(B& backend, S shading = {}) : backend_(&backend), shading_(std::move(shading)) {
        const std::string fragment =
            std::string(detail::surface_fragment_prelude) + S::glsl() + std::string(detail::surface_fragment_main);
        std::string vertex = surface_vertex_glsl();
        if constexpr (zahir::detail::member_named_vertex_glsl<S>) vertex = S::vertex_glsl();
        program_ = gl::make_program(backend, std::string("surface/") + std::string(S::name), vertex, fragment);
        if constexpr (zahir::detail::member_named_textures<S>) {
            int unit = policy_texture_unit;
            for (const ShaderTexture& t : shading_.textures()) {
                const int levels = int(t.levels.size());
                std::vector<std::uint8_t> bytes;
                for (const auto& l : t.levels) bytes.insert(bytes.end(), l.begin(), l.end());
                const gl::TextureDesc desc{t.width,  t.height, gl::TextureFormat::rgba8, 1,
                                           t.filter, t.wrap,   t.mipmaps || levels > 1,  levels > 1 ? levels : 0};
                policy_textures_.push_back(gl::make_texture(backend, desc, bytes));
                backend.set_uniform(program_.get(), t.uniform, unit++);
            }
        }
        if constexpr (zahir::detail::member_named_ramp<S>) {
            const Image r = shading_.ramp();
            ramp_ = gl::make_texture(backend, {r.width, r.height, gl::TextureFormat::rgba8, 1, gl::Filter::nearest},
                                     r.rgba);
            backend.set_uniform(program_.get(), "u_ramp", ramp_unit);
        }
        backend.set_uniform(program_.get(), "u_texture", texture_unit);
    }

    const S& shading() const { return shading_; }
    gl::ProgramId program() const { return program_.get(); }

    /// Draws `mesh` as `view` sees it into the framebuffer bound now (depth test on).
    void draw(const GpuMesh<B>& mesh, const View& view) {
        B& b = *backend_;
        const gl::ProgramId p = program_.get();
        const glm::mat4 mv = view.camera.view();
        b.set_uniform(p, "u_model_view", mv);
        b.set_uniform(p, "u_projection", view.camera.projection(view.aspect()));
        b.set_uniform(p, "u_normal_matrix", glm::mat3(glm::transpose(glm::inverse(mv))));
        b.set_uniform(p, "u_light_dir", glm::normalize(view.light.direction));
        b.set_uniform(p, "u_light_color", view.light.color);
        b.set_uniform(p, "u_ambient", view.light.ambient);
        b.set_uniform(p, "u_near", view.camera.near_plane);
        b.set_uniform(p, "u_far", view.camera.far_plane);
        if constexpr (zahir::detail::member_named_set_uniforms<S>) shading_.set_uniforms(b, p, view);
        if (ramp_) b.bind_texture(ramp_unit, ramp_.get());
        for (std::size_t i = 0; i < policy_textures_.size(); ++i)
            b.bind_texture(policy_texture_unit + int(i), policy_textures_[i].get());
        if constexpr (zahir::detail::member_named_texture_sources<S>) prepare_textures(mesh);
        for (const auto& r : mesh.ranges()) {
            const Material& m = mesh.materials()[std::min<std::size_t>(r.material, mesh.materials().size() - 1)];
            b.set_uniform(p, "u_ka", m.ambient);
            b.set_uniform(p, "u_kd", m.diffuse);
            b.set_uniform(p, "u_ks", m.specular);
            b.set_uniform(p, "u_ns", m.shininess);
            if (!slots_.empty())
                b.bind_texture(texture_unit,
                               textures_[slots_[std::min<std::size_t>(r.material, slots_.size() - 1)]].get());
            b.draw(p, mesh.vertex_array(), r.first, r.count, gl::DrawState{});
        }
    }

private:
    // Images load once per mesh; materials that share a file (or an in-memory image) share the texture.
    void prepare_textures(const GpuMesh<B>& mesh) {
        if (prepared_for_ == &mesh) return;
        textures_.clear();
        slots_.clear();
        const auto sources = shading_.texture_sources(mesh.materials(), mesh.has_uvs());
        std::vector<TextureSource> loaded;
        for (const auto& source : sources) {
            const auto it = std::find(loaded.begin(), loaded.end(), source);
            if (it != loaded.end()) {
                slots_.push_back(std::size_t(it - loaded.begin()));
                continue;
            }
            Image file_image;
            const Image* image = nullptr;
            if (const auto* path = std::get_if<std::filesystem::path>(&source)) {
                file_image = io::read_png(*path);
                image = &file_image;
            } else {
                image = std::get<std::shared_ptr<const Image>>(source).get();
                if (!image || image->width <= 0 || image->height <= 0 ||
                    image->rgba.size() != std::size_t(image->width) * std::size_t(image->height) * 4)
                    throw LoadError("texture", "an in-memory texture is empty or its size does not match its pixels");
            }
            // OBJ's v = 0 is the image's bottom row; GL's t = 0 is the first row uploaded.
            const auto rows = flip_rows(image->rgba, image->width, image->height);
            textures_.push_back(gl::make_texture(
                *backend_,
                {image->width, image->height, gl::TextureFormat::rgba8, 1, gl::Filter::linear, gl::Wrap::repeat, true},
                rows));
            loaded.push_back(source);
            slots_.push_back(textures_.size() - 1);
        }
        prepared_for_ = &mesh;
    }

    B* backend_;
    [[no_unique_address]] S shading_;
    gl::Program<B> program_;
    gl::Texture<B> ramp_;
    std::vector<gl::Texture<B>> policy_textures_;  // the policy's textures(), in its order
    std::vector<gl::Texture<B>> textures_;         // one per distinct image
    std::vector<std::size_t> slots_;               // material -> textures_ index
    const GpuMesh<B>* prepared_for_ = nullptr;
};

}  // namespace zahir::render
