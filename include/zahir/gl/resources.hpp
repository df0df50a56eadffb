#pragma once
// RAII ownership of backend objects: Buffer, VertexArray, Texture, Framebuffer, Program, Query.

#include <utility>

#include "zahir/gl/backend.hpp"

namespace zahir::gl {

/// Owns one handle of backend B and destroys it with the owner. Move-only; the backend must outlive it.
template <GlBackend B, ResourceKind K>
class Owned {
public:
    Owned() = default;
    Owned(B& backend, Handle<K> handle) : backend_(&backend), handle_(handle) {}
    Owned(Owned&& o) noexcept : backend_(o.backend_), handle_(std::exchange(o.handle_, {})) {}
    Owned& operator=(Owned&& o) noexcept {
        if (this != &o) {
            reset();
            backend_ = o.backend_;
            handle_ = std::exchange(o.handle_, {});
        }
        return *this;
    }
    Owned(const Owned&) = delete;
    Owned& operator=(const Owned&) = delete;
    ~Owned() { reset(); }

    void reset() {
        if (handle_) backend_->destroy(std::exchange(handle_, {}));
    }
    Handle<K> get() const { return handle_; }
    explicit operator bool() const { return static_cast<bool>(handle_); }

private:
    B* backend_ = nullptr;
    Handle<K> handle_{};
};

template <GlBackend B>
using Buffer = Owned<B, ResourceKind::buffer>;
template <GlBackend B>
using VertexArray = Owned<B, ResourceKind::vertex_array>;
template <GlBackend B>
using Texture = Owned<B, ResourceKind::texture>;
template <GlBackend B>
using Framebuffer = Owned<B, ResourceKind::framebuffer>;
template <GlBackend B>
using Program = Owned<B, ResourceKind::program>;
template <GlBackend B>
using Query = Owned<B, ResourceKind::query>;  // a GPU timer (gl/compute.hpp)

template <GlBackend B>
Buffer<B> make_buffer(B& b, std::span<const float> data) {
    return {b, b.create_buffer(data)};
}
template <GlBackend B>
VertexArray<B> make_vertex_array(B& b, const VertexLayout& layout) {
    return {b, b.create_vertex_array(layout)};
}
template <GlBackend B>
Texture<B> make_texture(B& b, const TextureDesc& desc, std::span<const std::uint8_t> data = {}) {
    return {b, b.create_texture(desc, data)};
}
template <GlBackend B>
Framebuffer<B> make_framebuffer(B& b, std::span<const TextureId> colors, TextureId depth) {
    return {b, b.create_framebuffer(colors, depth)};
}
template <GlBackend B>
Program<B> make_program(B& b, std::string_view name, std::string_view vertex, std::string_view fragment) {
    return {b, b.create_program(name, vertex, fragment)};
}

}  // namespace zahir::gl
