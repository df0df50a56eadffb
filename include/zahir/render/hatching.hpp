#pragma once
// HatchingShading: real-time hatching (Praun, Hoppe, Webb and Finkelstein 2001) as a shading policy: per-pixel
// tone from the light selects and blends the images of a tonal art map, sampled in stroke coordinates that follow
// the surface's principal-direction field (npr/hatch_field.hpp) or a parameterisation the mesh brings.
//
// The blend. Praun's hardware evaluated tone per vertex and blended 6 images across each face (two bracketing
// tones per vertex, three vertices), with the result 1 - sum w_k (1 - TAM_k) so that white is implicit. We
// evaluate tone per pixel, where only the two tones bracketing it are needed: the same formula, in the limit of
// fine faces, with the tone boundaries no longer following the tessellation (what Webb 2002 moved to). Tones
// are linear in mean darkness between the map's measured tones (0 for paper white), so a region's mean darkness
// is its lighting's darkness d = 1 - (a + (1 - a) max(0, (N.L + w) / (1 + w))) up to the darkest tone, where it stays.
//
// The stroke coordinates are one more per-corner attribute (location 3, in tiles of the map): from the
// principal-direction field (npr::hatch_coordinates) or a parameterisation the mesh brings
// (npr::hatch_coordinates_from_uvs: its corner UVs, or a lapped-texture patch's). Their screen derivatives select
// the mip level, so strokes keep their width in pixels at any distance (the point of a tonal art map).

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/npr/hatch_field.hpp"
#include "zahir/npr/tam.hpp"
#include "zahir/render/gpu_mesh.hpp"
#include "zahir/render/shading.hpp"
#include "zahir/render/vertex_glsl.hpp"

namespace zahir::render {

/// Attribute location of the stroke coordinates.
inline constexpr std::uint32_t hatch_uv_location = first_extra_location;

/// The GpuMesh attribute the hatching shader reads.
inline std::vector<CornerAttribute> hatch_attributes(const npr::HatchCoordinates& c) {
    std::vector<CornerAttribute> out(1);
    out[0].location = hatch_uv_location;
    out[0].components = 2;
    out[0].values.reserve(c.uv.size() * 2);
    for (const Vec2& uv : c.uv) out[0].values.insert(out[0].values.end(), {uv.x, uv.y});
    return out;
}

/// The tonal art map a default HatchingShading uses: generate_tam() with default options, made once per process.
inline std::shared_ptr<const npr::TonalArtMap> default_tam() {
    static const std::shared_ptr<const npr::TonalArtMap> tam =
        std::make_shared<const npr::TonalArtMap>(npr::generate_tam());
    return tam;
}

struct HatchingShading {
    static constexpr std::string_view name = "hatching";
    std::shared_ptr<const npr::TonalArtMap> tam;  // null: default_tam()
    float ambient = 0.1f;                         // brightness facing away from the light (0: darkest tone there)
    float wrap = 0.5f;  // wrapped diffuse, max(0, (N.L + wrap) / (1 + wrap)): the light reaches past the
                        // terminator, so single hatching covers more of the lit side (0: plain Lambert)

    const npr::TonalArtMap& map() const { return tam ? *tam : *default_tam(); }

    /// Mean darkness of each tone as the shader takes it: the finest level's, measured.
    std::vector<float> tones() const {
        std::vector<float> t;
        const auto& m = map();
        for (int k = 0; k < m.tones(); ++k) t.push_back(m.tone(k, m.levels() - 1));
        return t;
    }
    /// The darkness the light asks for at N.L (what a region's mean darkness should be, below the darkest tone).
    float darkness(float ndl) const {
        const float lit = std::max((ndl + wrap) / (1.0f + wrap), 0.0f);
        return 1.0f - std::clamp(ambient + (1.0f - ambient) * lit, 0.0f, 1.0f);
    }
    /// Weight of each tone (implicit white takes the rest) for darkness d: the two tones around d, linearly.
    std::vector<float> tone_weights(float d) const {
        const auto t = tones();
        std::vector<float> w(t.size(), 0.0f);
        if (t.empty()) return w;
        if (d >= t.back()) {
            w.back() = 1.0f;
            return w;
        }
        float lo = 0.0f;
        for (std::size_t k = 0; k < t.size(); ++k) {
            if (d <= t[k]) {
                const float x = (d - lo) / (t[k] - lo);
                w[k] = x;
                if (k > 0) w[k - 1] = 1.0f - x;
                return w;
            }
            lo = t[k];
        }
        return w;
    }

    /// The surface vertex shader passing a_hatch_uv (location 3) on as v_hatch_uv.
    static std::string vertex_glsl() { return surface_vertex_glsl({{3, "vec2", "hatch_uv"}}); }

    static std::string glsl() {
        return R"(
in vec2 v_hatch_uv;
uniform sampler2D u_tam_a;  // tones 1-4 in r, g, b, a (lightness: 1 is paper)
uniform sampler2D u_tam_b;  // tones 5-8
uniform float u_tone[8];    // mean darkness of each tone
uniform int u_tones;
uniform float u_hatch_ambient;
uniform float u_hatch_wrap;
vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float depth) {
    vec4 a = texture(u_tam_a, v_hatch_uv);
    vec4 b = u_tones > 4 ? texture(u_tam_b, v_hatch_uv) : vec4(1.0);
    float lightness[8] = float[8](a.r, a.g, a.b, a.a, b.r, b.g, b.b, b.a);
    float lit = max((dot(n, l) + u_hatch_wrap) / (1.0 + u_hatch_wrap), 0.0);
    float d = 1.0 - clamp(u_hatch_ambient + (1.0 - u_hatch_ambient) * lit, 0.0, 1.0);
    // 1 - sum w_k (1 - TAM_k) over the two tones around d (Praun 2001, sec. 3, per pixel).
    float ink = 0.0, lo = 0.0;
    bool found = false;
    for (int k = 0; k < u_tones; ++k) {
        if (!found && d <= u_tone[k]) {
            float x = (d - lo) / max(u_tone[k] - lo, 1e-6);
            ink = x * (1.0 - lightness[k]) + (k > 0 ? (1.0 - x) * (1.0 - lightness[k - 1]) : 0.0);
            found = true;
        }
        lo = u_tone[k];
    }
    if (!found) ink = 1.0 - lightness[u_tones - 1];
    return vec4(vec3(1.0 - ink), 1.0);
}
)";
    }

    /// The map as two RGBA textures of four tones each (a tone beyond the map's is white), with its own levels.
    std::vector<ShaderTexture> textures() const {
        const auto& m = map();
        std::vector<ShaderTexture> out;
        for (int t = 0; t < 2; ++t) {
            std::array<int, 4> channels{};
            for (int c = 0; c < 4; ++c) channels[std::size_t(c)] = 4 * t + c < m.tones() ? 4 * t + c : -1;
            out.push_back({t == 0 ? "u_tam_a" : "u_tam_b", m.options().finest, m.options().finest,
                           m.mip_chain(channels), gl::Filter::linear, gl::Wrap::repeat, true});
        }
        return out;
    }

    template <gl::GlBackend B>
    void set_uniforms(B& b, gl::ProgramId p, const View&) const {
        const auto t = tones();
        for (std::size_t k = 0; k < t.size(); ++k) b.set_uniform(p, "u_tone[" + std::to_string(k) + "]", t[k]);
        b.set_uniform(p, "u_tones", int(t.size()));
        b.set_uniform(p, "u_hatch_ambient", ambient);
        b.set_uniform(p, "u_hatch_wrap", wrap);
    }
};

static_assert(ShadingModel<HatchingShading>);

}  // namespace zahir::render
