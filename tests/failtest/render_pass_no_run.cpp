// Must not compile: a pass whose member is not called `run` is not a zahir::render::RenderPass, and Pipeline
// names the member it needs. With ZAHIR_FAILTEST_CONTROL the same file compiles.

#include "zahir/gl/null_backend.hpp"
#include "zahir/render/pipeline.hpp"

template <zahir::gl::GlBackend B>
struct Nothing {
#ifdef ZAHIR_FAILTEST_CONTROL
    void run(zahir::render::Frame<B>&) {}
#else
    void execute(zahir::render::Frame<B>&) {}
#endif
};

int main() {
    using B = zahir::gl::NullBackend;
    zahir::render::Pipeline<B, Nothing<B>, Nothing<B>> pipeline(Nothing<B>{}, Nothing<B>{});
    return static_cast<int>(pipeline.size()) - 2;
}
