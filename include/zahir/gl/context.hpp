#pragma once
// The GL context a backend draws with: who makes it and who keeps it current. Two providers, one GL backend
// (gl/gl45_backend.hpp) over whichever is current:
// - EglContext (gl/egl_context.hpp): Zahir makes an offscreen context through EGL, on an EGL device (a GPU, a
//   Mesa render node, Mesa's software device) or Mesa's surfaceless platform. EglBackend pairs it with the
//   backend.
// - CurrentContext (here): the context already current on the calling thread, made by the caller's own window
//   or toolkit (GLFW, SDL, Qt, their own EGL code). Zahir neither makes nor destroys it.

#include <stdexcept>
#include <string>
#include <utility>

#include <epoxy/egl.h>

namespace zahir::gl {

/// No context could be made or found; `what()` says why (no EGL library, no platform, no device, no GL 4.5
/// core, nothing current).
class ContextError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The context current on this thread, described. `check()` asks EGL (whose contexts it can see) and refuses
/// when none is current; a context made through GLX or WGL is invisible to EGL, so a caller who made one says
/// so with `assume(...)`, and promises it stays current on this thread while the backend is used.
class CurrentContext {
public:
    static CurrentContext check() {
        if (!epoxy_has_egl() || eglGetCurrentContext() == EGL_NO_CONTEXT)
            throw ContextError(
                "no OpenGL context is current on this thread (asked EGL; for a GLX or WGL "
                "context use CurrentContext::assume)");
        return CurrentContext("the caller's EGL context");
    }
    static CurrentContext assume(std::string description) { return CurrentContext(std::move(description)); }
    const std::string& description() const { return description_; }

private:
    explicit CurrentContext(std::string d) : description_(std::move(d)) {}
    std::string description_;
};

}  // namespace zahir::gl
