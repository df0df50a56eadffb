#pragma once
// EglBackend: Zahir's own offscreen context (EglContext, gl/egl_context.hpp) with the GL 4.5 backend over it
// (Gl45Backend, gl/gl45_backend.hpp). The default backend of the tool, the tests and the examples. A program
// with its own window or context uses Gl45Backend directly (gl/context.hpp).

#include <utility>
#include <vector>

#include "zahir/gl/egl_context.hpp"
#include "zahir/gl/gl45_backend.hpp"

namespace zahir::gl {

/// Makes an EGL context (trying each platform of `order`) and the backend on it; one per thread.
/// The context is the first base: made before the backend queries it, destroyed after the backend.
class EglBackend : private EglContext, public Gl45Backend {
public:
    explicit EglBackend(std::vector<EglPlatform> order = egl_platform_order())
        : EglContext(std::move(order)), Gl45Backend(CurrentContext::assume(EglContext::platform())) {}

    /// Makes this backend's context current on the calling thread again (after another backend was made or used).
    void make_current() { EglContext::make_current(); }
    using EglContext::platform;
};

template <>
struct BackendTraits<EglBackend> {
    static constexpr std::string_view name = "egl";
    static constexpr bool draws_pixels = true;
    static constexpr bool computes = true;
};

static_assert(GlBackend<EglBackend>);
static_assert(ComputeBackend<EglBackend>);

}  // namespace zahir::gl
