// Must not compile: a shading policy without its GLSL is not a zahir::render::ShadingModel, and the renderer
// says so. With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include "zahir/gl/null_backend.hpp"
#include "zahir/render/surface_renderer.hpp"

struct NoGlsl {
    static constexpr std::string_view name = "no-glsl";
#ifdef ZAHIR_FAILTEST_CONTROL
    static std::string glsl() { return "vec4 shade(vec3 n, vec3 v, vec3 l, vec2 uv, float d) { return vec4(1); }\n"; }
#endif
};

int main() {
    zahir::gl::NullBackend b;
    zahir::render::SurfaceRenderer<zahir::gl::NullBackend, NoGlsl> r(b);
    return static_cast<int>(r.program().id == 0);
}
