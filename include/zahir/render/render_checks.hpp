#pragma once
// Named checks of the render concepts (ShadingModel, ImageFilter, RenderPass), as Eigen's named static
// assertions: where a policy type is first used (SurfaceRenderer, ImageRenderer, Pipeline), one static_assert per
// member says which one is missing, and of which concept. Optional hooks are found by name: a policy that has no
// member of a hook's name goes without it; one that has the name with a signature the renderer cannot call is an
// error naming the signature, never a hook that compiles and is silently not called.

#include <concepts>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/image.hpp"
#include "zahir/core/material.hpp"
#include "zahir/core/member_named.hpp"
#include "zahir/gl/backend.hpp"
#include "zahir/render/shading.hpp"
#include "zahir/render/view.hpp"

ZAHIR_DEFINE_MEMBER_NAMED(set_uniforms)
ZAHIR_DEFINE_MEMBER_NAMED(ramp)
ZAHIR_DEFINE_MEMBER_NAMED(textures)
ZAHIR_DEFINE_MEMBER_NAMED(texture_sources)
ZAHIR_DEFINE_MEMBER_NAMED(vertex_glsl)

namespace zahir::render::detail {

/// Checks S against ShadingModel, then each optional hook S names. Always true: the assertions are the check.
template <class S, class B>
consteval bool check_shading_model() {
    static_assert(
        requires {
            { S::name } -> std::convertible_to<std::string_view>;
        },
        "zahir::render::ShadingModel: the shading type has no `static constexpr std::string_view name` "
        "(the program's name in logs and error messages)");
    static_assert(
        requires {
            { S::glsl() } -> std::convertible_to<std::string>;
        },
        "zahir::render::ShadingModel: the shading type has no `static std::string glsl()` (GLSL "
        "defining `vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth)`)");
    static_assert(std::copy_constructible<S>, "zahir::render::ShadingModel: the shading type must be copyable");
    if constexpr (zahir::detail::member_named_set_uniforms<S>)
        static_assert(
            requires(const S& s, B& b, gl::ProgramId p, const View& v) { s.set_uniforms(b, p, v); },
            "zahir::render::ShadingModel: the optional hook `set_uniforms` must be callable as "
            "`void set_uniforms(B& backend, gl::ProgramId program, const View& view) const` (an "
            "ImageFilter's takes no View); as written it would never be called");
    if constexpr (zahir::detail::member_named_ramp<S>)
        static_assert(
            requires(const S& s) {
                { s.ramp() } -> std::convertible_to<Image>;
            },
            "zahir::render::ShadingModel: the optional hook `ramp` must be `Image ramp() const` (a 1D "
            "lookup bound to u_ramp)");
    if constexpr (zahir::detail::member_named_textures<S>)
        static_assert(
            requires(const S& s) {
                { s.textures() } -> std::convertible_to<std::vector<ShaderTexture>>;
            },
            "zahir::render::ShadingModel: the optional hook `textures` must be "
            "`std::vector<ShaderTexture> textures() const` (the policy's own images)");
    if constexpr (zahir::detail::member_named_texture_sources<S>)
        static_assert(
            requires(const S& s, std::span<const Material> m) {
                { s.texture_sources(m, true) } -> std::convertible_to<std::vector<TextureSource>>;
            },
            "zahir::render::ShadingModel: the optional hook `texture_sources` must be "
            "`std::vector<TextureSource> texture_sources(std::span<const Material>, bool has_uvs) const` "
            "(one image per material)");
    if constexpr (zahir::detail::member_named_vertex_glsl<S>)
        static_assert(
            requires {
                { S::vertex_glsl() } -> std::convertible_to<std::string>;
            },
            "zahir::render::ShadingModel: the optional hook `vertex_glsl` must be `static std::string "
            "vertex_glsl()` (a vertex shader writing the default one's outputs)");
    return true;
}

/// Checks F against ImageFilter, and its optional set_uniforms hook.
template <class F, class B>
consteval bool check_image_filter() {
    static_assert(
        requires {
            { F::name } -> std::convertible_to<std::string_view>;
        },
        "zahir::render::ImageFilter: the filter type has no `static constexpr std::string_view name`");
    static_assert(
        requires {
            { F::glsl() } -> std::convertible_to<std::string>;
        },
        "zahir::render::ImageFilter: the filter type has no `static std::string glsl()` (a whole "
        "fragment shader reading u_input0, u_input1, ...)");
    static_assert(
        requires {
            { F::inputs } -> std::convertible_to<int>;
        },
        "zahir::render::ImageFilter: the filter type has no `static constexpr int inputs` (how many "
        "textures it reads)");
    static_assert(std::copy_constructible<F>, "zahir::render::ImageFilter: the filter type must be copyable");
    if constexpr (zahir::detail::member_named_set_uniforms<F>)
        static_assert(
            requires(const F& f, B& b, gl::ProgramId p) { f.set_uniforms(b, p); },
            "zahir::render::ImageFilter: the optional hook `set_uniforms` must be callable as "
            "`void set_uniforms(B& backend, gl::ProgramId program) const` (a ShadingModel's also takes "
            "the View; a filter's does not); as written it would never be called");
    return true;
}

}  // namespace zahir::render::detail
