// Must not compile: GL handles are typed, so a texture cannot be owned (or destroyed) as a buffer.
// With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include "zahir/gl/null_backend.hpp"
#include "zahir/gl/resources.hpp"

int main() {
    zahir::gl::NullBackend b;
    const zahir::gl::TextureId t = b.create_texture({4, 4}, {});
#ifdef ZAHIR_FAILTEST_CONTROL
    zahir::gl::Texture<zahir::gl::NullBackend> owned(b, t);
#else
    zahir::gl::Buffer<zahir::gl::NullBackend> owned(b, t);
#endif
    return static_cast<int>(b.live_resources() != 1);
}
