#pragma once
// Shading policies: one small type per style, each a GLSL `shade` function and the uniforms it reads.
// A new style is a new policy, not a new renderer (SurfaceRenderer<B, Shading> draws them all).
//
// Each policy's GLSL defines  vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth)
// with n the unit normal, v the unit vector to the eye and l the unit vector to the light, all in view space,
// and depth the distance along the view axis. Colours are written linearly (no sRGB encoding), so a test can
// check a pixel against the formula. The CPU functions beside the GLSL are the same formulas, for tests.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/core/material.hpp"
#include "zahir/gl/backend.hpp"
#include "zahir/render/view.hpp"

namespace zahir::render {

// --- the formulas, on the CPU --------------------------------------------------------------------------------

/// Blinn-Phong specular term: ks max(0, N.H)^n with H = normalize(L + V), and zero where N.L <= 0.
inline Vec3 blinn_phong_specular(Vec3 n, Vec3 v, Vec3 l, Vec3 ks, float ns) {
    if (glm::dot(n, l) <= 0.0f) return Vec3(0.0f);
    const Vec3 h = glm::normalize(l + v);
    return ks * std::pow(std::max(glm::dot(n, h), 0.0f), ns);
}

/// Blinn-Phong (Blinn 1977) with a material's Ka, Kd, Ks, Ns: Ka + Ia Kd + Il (Kd max(0, N.L) + specular).
inline Vec3 blinn_phong(Vec3 n, Vec3 v, const Light& light, const Material& m) {
    const float ndl = std::max(glm::dot(n, light.direction), 0.0f);
    return m.ambient + light.ambient * m.diffuse +
           light.color * (m.diffuse * ndl + blinn_phong_specular(n, v, light.direction, m.specular, m.shininess));
}

/// An image a shading policy samples (its `textures()` returns them; SurfaceRenderer uploads each once, binds it
/// to a unit from policy_texture_unit on and sets the sampler `uniform`). `levels` holds RGBA8 texels, rows from
/// t = 0, finest first: one level (mipmaps then generated when `mipmaps`), or a whole chain made by the policy.
struct ShaderTexture {
    std::string uniform;
    int width = 0, height = 0;
    std::vector<std::vector<std::uint8_t>> levels;
    gl::Filter filter = gl::Filter::linear;
    gl::Wrap wrap = gl::Wrap::repeat;
    bool mipmaps = true;
};

// --- the policies ---------------------------------------------------------------------------------------------

/// Blinn-Phong with the material's Kd, Ks, Ns (and Ka).
struct PhongShading {
    static constexpr std::string_view name = "phong";
    static std::string glsl() {
        return R"(
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    float ndl = max(dot(n, l), 0.0);
    vec3 c = u_ka + u_ambient * u_kd + u_light_color * (u_kd * ndl + specular(n, v, l, u_ks, u_ns));
    return vec4(c, 1.0);
}
)";
    }
};

/// Gooch, Gooch, Shirley and Cohen 1998, "A non-photorealistic lighting model for automatic technical
/// illustration": k_cool = (0,0,b) + alpha Kd, k_warm = (y,y,0) + beta Kd, t = (1 + N.L) / 2 unclamped.
/// The course notes weight k_cool by t, which makes the side facing the light cool; the paper's intent is warm
/// toward the light, so we use I = t k_warm + (1 - t) k_cool, plus a white Blinn-Phong highlight.
struct GoochShading {
    static constexpr std::string_view name = "gooch";
    float b = 0.4f;
    float y = 0.4f;
    float alpha = 0.2f;
    float beta = 0.6f;
    float highlight = 0.5f;  // strength of the white highlight (0: none)
    float highlight_exponent = 32.0f;

    Vec3 cool(Vec3 kd) const { return Vec3(0.0f, 0.0f, b) + alpha * kd; }
    Vec3 warm(Vec3 kd) const { return Vec3(y, y, 0.0f) + beta * kd; }
    /// The diffuse part of the model (without the highlight).
    Vec3 tone(Vec3 kd, float ndl) const {
        const float t = (1.0f + ndl) / 2.0f;
        return t * warm(kd) + (1.0f - t) * cool(kd);
    }

    static std::string glsl() {
        return R"(
uniform float u_b, u_y, u_alpha, u_beta, u_highlight, u_highlight_exponent;
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    vec3 cool = vec3(0.0, 0.0, u_b) + u_alpha * u_kd;
    vec3 warm = vec3(u_y, u_y, 0.0) + u_beta * u_kd;
    float t = (1.0 + dot(n, l)) / 2.0;
    vec3 c = t * warm + (1.0 - t) * cool + u_light_color * specular(n, v, l, vec3(u_highlight), u_highlight_exponent);
    return vec4(c, 1.0);
}
)";
    }
    template <gl::GlBackend B>
    void set_uniforms(B& b_, gl::ProgramId p, const View&) const {
        b_.set_uniform(p, "u_b", b);
        b_.set_uniform(p, "u_y", y);
        b_.set_uniform(p, "u_alpha", alpha);
        b_.set_uniform(p, "u_beta", beta);
        b_.set_uniform(p, "u_highlight", highlight);
        b_.set_uniform(p, "u_highlight_exponent", highlight_exponent);
    }
};

/// Lake, Marshall, Harris and Blackstein 2000, "Stylized rendering techniques for scalable real-time 3D
/// animation": the diffuse term max(L.N, 0) looked up with nearest filtering in a small 1D ramp that quantises
/// it into `bands` flat tones. Lake's darkest tone is the ambient terms only; we give it as `shadow`, the fraction
/// of Kd it keeps, so the dark side is not black under a weak ambient. With 2 bands the boundary is at 0.5, as
/// in the paper. Lake computes the coordinate per vertex (for 2000's hardware); we compute it per fragment, so
/// band boundaries do not follow the tessellation.
struct ToonShading {
    static constexpr std::string_view name = "toon";
    int bands = 3;
    float shadow = 0.35f;
    int ramp_size = 32;  // entries in the ramp (the GDMag "Loony" demo used 32)

    /// The tone for a diffuse term, as the ramp texture holds it.
    float tone(float ndl) const {
        const int n = std::max(bands, 2);
        const float t = std::clamp(ndl, 0.0f, 1.0f);
        const int entry = std::min(int(t * float(ramp_size)), ramp_size - 1);  // nearest: the texel t falls in
        const int band = std::min(entry * n / ramp_size, n - 1);
        return shadow + (1.0f - shadow) * float(band) / float(n - 1);
    }
    /// The ramp as an RGBA8 image one row high (the tone in every channel).
    Image ramp() const {
        Image r(ramp_size, 1);
        for (int i = 0; i < ramp_size; ++i) {
            const float t = (float(i) + 0.5f) / float(ramp_size);
            const auto v = std::uint8_t(std::lround(255.0f * tone(t)));
            std::fill_n(r.pixel(i, 0), 4, v);
        }
        return r;
    }

    static std::string glsl() {
        return R"(
uniform sampler2D u_ramp;
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    float k = texture(u_ramp, vec2(max(dot(n, l), 0.0), 0.5)).r;
    return vec4(u_ka + k * u_light_color * u_kd, 1.0);
}
)";
    }
};

/// Where a texture's pixels come from: an image file, or an image already in memory (Material::diffuse_image).
using TextureSource = std::variant<std::filesystem::path, std::shared_ptr<const Image>>;

/// Blinn-Phong with the diffuse colour taken from a texture (map_Kd) at the corner UVs. A texel replaces Kd
/// (rather than scaling it, as MTL says) because exporters often write a grey Kd beside map_Kd.
/// `texture`, when set, is used for every material; otherwise each material's decoded diffuse_image, or else its
/// map_Kd file, is.
struct TexturedShading {
    static constexpr std::string_view name = "textured";
    std::optional<std::filesystem::path> texture;

    static std::string glsl() {
        return R"(
uniform sampler2D u_texture;
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    vec3 albedo = texture(u_texture, uv).rgb;
    float ndl = max(dot(n, l), 0.0);
    vec3 c = u_ka + albedo * (u_ambient + u_light_color * ndl) + u_light_color * specular(n, v, l, u_ks, u_ns);
    return vec4(c, 1.0);
}
)";
    }
    /// The image for each material; throws LoadError when one has none.
    std::vector<TextureSource> texture_sources(std::span<const Material> materials, bool has_uvs) const {
        if (!has_uvs) throw LoadError("mesh", "textured style: the mesh has no texture coordinates");
        std::vector<TextureSource> out;
        for (const auto& m : materials) {
            if (texture) out.emplace_back(*texture);
            else if (m.diffuse_image) out.emplace_back(m.diffuse_image);
            else if (!m.diffuse_texture.empty()) out.emplace_back(std::filesystem::path(m.diffuse_texture));
            else
                throw LoadError("mesh", "textured style: material '" + m.name +
                                            "' has no map_Kd and no decoded image (give a texture with --texture PNG)");
        }
        return out;
    }
    /// The image files among texture_sources (what a caller checks exists before a context is made).
    std::vector<std::filesystem::path> texture_paths(std::span<const Material> materials, bool has_uvs) const {
        std::vector<std::filesystem::path> out;
        for (const auto& s : texture_sources(materials, has_uvs))
            if (const auto* p = std::get_if<std::filesystem::path>(&s)) out.push_back(*p);
        return out;
    }
};

/// View-space normals as colours, n * 0.5 + 0.5 (x right = red, y up = green, z toward the eye = blue).
struct NormalShading {
    static constexpr std::string_view name = "normals";
    static std::string glsl() {
        return "vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) { return vec4(n * 0.5 + 0.5, 1.0); }\n";
    }
};

/// Distance along the view axis as grey, white at the near plane and black at the far one (the planes hug the
/// bounding sphere, so the grey range spans the model).
struct DepthShading {
    static constexpr std::string_view name = "depth";
    static std::string glsl() {
        return R"(
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    float g = clamp((u_far - depth) / (u_far - u_near), 0.0, 1.0);
    return vec4(vec3(g), 1.0);
}
)";
    }
};

/// The geometry buffer image-space filters read (Saito and Takahashi 1990): the view-space unit normal in rgb and
/// the view-axis distance in a; rendered into a float target cleared to 0, so a = 0 marks "no surface".
/// The normal is the face's (from the screen derivatives of position), not the interpolated vertex normal: a
/// mesh whose vertex normals are averaged across a crease (most OFF and PLY files) still shows the crease as a
/// jump, while the small angles between the faces of a smooth tessellation stay below the edge threshold.
struct GBufferShading {
    static constexpr std::string_view name = "gbuffer";
    static std::string glsl() {
        return R"(
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    vec3 c = cross(dFdx(v_position), dFdy(v_position));
    vec3 f = dot(c, c) > 1e-30 ? normalize(c) : n;  // a face seen edge-on has no derivative frame
    if (dot(f, v) < 0.0) f = -f;
    return vec4(f, depth);
}
)";
    }
};

/// What SurfaceRenderer needs of a shading policy. Optional members: set_uniforms(B&, ProgramId, const View&),
/// ramp() (a 1D lookup bound to u_ramp), texture_sources(materials, has_uvs) (one image per material, u_texture),
/// textures() (the policy's own images, a std::vector<ShaderTexture>) and a static vertex_glsl() that replaces
/// the default vertex shader (to pass on extra attributes; it must write the default one's outputs).
template <class S>
concept ShadingModel = std::copy_constructible<S> && requires {
    { S::name } -> std::convertible_to<std::string_view>;
    { S::glsl() } -> std::convertible_to<std::string>;
};

static_assert(ShadingModel<PhongShading> && ShadingModel<GoochShading> && ShadingModel<ToonShading> &&
              ShadingModel<TexturedShading> && ShadingModel<NormalShading> && ShadingModel<DepthShading> &&
              ShadingModel<GBufferShading>);

}  // namespace zahir::render
