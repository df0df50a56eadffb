// Must not compile: an image filter whose set_uniforms has a ShadingModel's signature (with a View) would never
// be called by ImageRenderer, which says so and names the signature it calls. With ZAHIR_FAILTEST_CONTROL the
// same file compiles.

#include <string>
#include <string_view>

#include "zahir/gl/null_backend.hpp"
#include "zahir/render/image_renderer.hpp"

struct Tint {
    static constexpr std::string_view name = "tint";
    static constexpr int inputs = 1;
    static std::string glsl() { return "#version 450 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"; }
    float amount = 0.5f;
    template <zahir::gl::GlBackend B>
#ifdef ZAHIR_FAILTEST_CONTROL
    void set_uniforms(B& b, zahir::gl::ProgramId p) const {
#else
    void set_uniforms(B& b, zahir::gl::ProgramId p, const zahir::render::View&) const {
#endif
        b.set_uniform(p, "u_amount", amount);
}
}
;

int main() {
    zahir::gl::NullBackend b;
    zahir::render::ImageRenderer<zahir::gl::NullBackend, Tint> r(b);
    return static_cast<int>(r.filter().amount);
}
