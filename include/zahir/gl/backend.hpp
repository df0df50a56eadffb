#pragma once
// The GlBackend concept: the GL operations Zahir's renderers use, with handles, descriptions and traits.
//
// Renderers are templates on a backend and call nothing else, so the same renderer runs on a real context
// (EglBackend) or on NullBackend, which hands out fake handles and records calls (after bgfx's noop renderer and
// Filament's NoopDriver). This header includes no GL header: unit tests use it with no context.

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "zahir/core/types.hpp"

namespace zahir::gl {

using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;

enum class ResourceKind { buffer, vertex_array, texture, framebuffer, program, query };
inline constexpr std::size_t resource_kinds = 6;

inline constexpr std::string_view to_string(ResourceKind k) {
    constexpr std::string_view names[] = {"buffer", "vertex_array", "texture", "framebuffer", "program", "query"};
    return names[static_cast<int>(k)];
}

/// A backend's name for one object; 0 is "none". Typed so a texture cannot be passed where a buffer is meant.
template <ResourceKind K>
struct Handle {
    std::uint32_t id = 0;
    static constexpr ResourceKind kind = K;
    explicit operator bool() const { return id != 0; }
    friend bool operator==(Handle, Handle) = default;
};
using BufferId = Handle<ResourceKind::buffer>;
using VertexArrayId = Handle<ResourceKind::vertex_array>;
using TextureId = Handle<ResourceKind::texture>;
using FramebufferId = Handle<ResourceKind::framebuffer>;
using ProgramId = Handle<ResourceKind::program>;
using QueryId = Handle<ResourceKind::query>;  // a GPU timer (gl/compute.hpp)

enum class TextureFormat { r8, rgba8, rgba16f, rgba32f, depth32f };
enum class Filter { nearest, linear };
enum class Wrap { clamp, repeat };

inline constexpr int bytes_per_texel(TextureFormat f) {
    switch (f) {
        case TextureFormat::r8: return 1;
        case TextureFormat::rgba8: return 4;
        case TextureFormat::rgba16f: return 8;
        case TextureFormat::rgba32f: return 16;
        case TextureFormat::depth32f: return 4;
    }
    return 0;
}

struct TextureDesc {
    int width = 0;
    int height = 0;
    TextureFormat format = TextureFormat::rgba8;
    int samples = 1;  // > 1: a multisample texture (render target only; no data, no filtering)
    Filter filter = Filter::linear;
    Wrap wrap = Wrap::clamp;
    bool mipmaps = false;  // for image textures minified on screen
    /// > 0: `data` holds this many mipmap levels made by the caller, finest first, each half the size of the one
    /// before (at least 1), RGBA8 or R8 texels (a tonal art map's levels are not a filtered level 0);
    /// 0: one level, with the rest generated from it when `mipmaps` is set.
    int levels = 0;
};

/// Bytes of the mipmap chain `d.levels` describes (or of level 0 alone when it is 0).
inline std::size_t texture_bytes(const TextureDesc& d) {
    std::size_t n = 0;
    int w = d.width, h = d.height;
    for (int l = 0; l < std::max(d.levels, 1); ++l) {
        n += std::size_t(w) * std::size_t(h) * std::size_t(bytes_per_texel(d.format));
        w = std::max(1, w / 2), h = std::max(1, h / 2);
    }
    return n;
}

/// One float attribute of an interleaved float vertex buffer.
struct VertexAttribute {
    std::uint32_t location = 0;
    int components = 3;
    int offset = 0;  // in floats
};

struct VertexLayout {
    BufferId buffer;
    int stride = 0;  // in floats
    std::vector<VertexAttribute> attributes;
};

struct DrawState {
    bool depth_test = true;
    bool blend = false;        // premultiplied "over"
    bool depth_equal = false;  // pass at the stored depth too (GL_LEQUAL): faces drawn again, lapped patches
};

struct ClearValue {
    Vec4 color{0.0f};
    float depth = 1.0f;
};

/// What the context can do, queried once at creation.
struct Capabilities {
    int max_samples = 1;
    int max_texture_size = 0;  // the smaller of GL_MAX_TEXTURE_SIZE and GL_MAX_RENDERBUFFER_SIZE (0: unknown)
    bool compute_shaders = false;
    bool timer_queries = false;
    std::string vendor;
    std::string renderer;
    std::string version;
    std::string platform;  // how the context was made (EGL platform), or "null"
};

/// A GL failure the program did not expect: a framebuffer that is not complete, an error flag after a call.
class GlError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A shader that did not compile or a program that did not link: names the program and stage, and carries the
/// driver's log.
class ShaderError : public GlError {
public:
    ShaderError(std::string program, std::string stage, std::string log)
        : GlError("shader '" + program + "' (" + stage + "): " + log),
          program_(std::move(program)),
          stage_(std::move(stage)),
          log_(std::move(log)) {}
    const std::string& program() const noexcept { return program_; }
    const std::string& stage() const noexcept { return stage_; }  // "vertex", "fragment", "compute" or "link"
    const std::string& log() const noexcept { return log_; }

private:
    std::string program_, stage_, log_;
};

/// Compile-time facts about a backend. Each model specialises this beside its definition.
template <class B>
struct BackendTraits;

/// What renderers may ask of a backend. Pixel rows read back are bottom-up (GL's origin).
template <class B>
concept GlBackend = requires(B& b, const B& cb, std::span<const float> floats, std::span<const std::uint8_t> bytes,
                             const VertexLayout& layout, const TextureDesc& desc, std::span<const TextureId> colors,
                             std::string_view text, const DrawState& state, const ClearValue& clear, BufferId buf,
                             VertexArrayId vao, TextureId tex, FramebufferId fb, ProgramId prog, float f, int i,
                             Vec3 v3, Vec4 v4, Mat3 m3, Mat4 m4) {
    { b.create_buffer(floats) } -> std::same_as<BufferId>;
    b.update_buffer(buf, floats);  // replaces the buffer's contents; the same size it was created with
    { b.create_vertex_array(layout) } -> std::same_as<VertexArrayId>;
    { b.create_texture(desc, bytes) } -> std::same_as<TextureId>;
    { b.create_framebuffer(colors, tex) } -> std::same_as<FramebufferId>;
    { b.create_program(text, text, text) } -> std::same_as<ProgramId>;
    b.destroy(buf);
    b.destroy(vao);
    b.destroy(tex);
    b.destroy(fb);
    b.destroy(prog);
    b.set_uniform(prog, text, f);
    b.set_uniform(prog, text, i);
    b.set_uniform(prog, text, v3);
    b.set_uniform(prog, text, v4);
    b.set_uniform(prog, text, m3);
    b.set_uniform(prog, text, m4);
    b.bind_framebuffer(fb, i, i);
    b.clear(clear);
    b.bind_texture(i, tex);
    b.draw(prog, vao, i, i, state);
    b.resolve(fb, fb, i, i);
    { b.read_rgba8(fb, i, i, i) } -> std::same_as<std::vector<std::uint8_t>>;
    { b.read_rgba32f(fb, i, i, i) } -> std::same_as<std::vector<float>>;
    {b.check_error(text)};
    { cb.capabilities() } -> std::convertible_to<const Capabilities&>;
    { cb.live_resources() } -> std::same_as<std::size_t>;
    { BackendTraits<B>::name } -> std::convertible_to<std::string_view>;
    { BackendTraits<B>::draws_pixels } -> std::convertible_to<bool>;
};

}  // namespace zahir::gl
