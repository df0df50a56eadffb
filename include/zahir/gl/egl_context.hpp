#pragma once
// EglContext: an offscreen OpenGL 4.5 core context made through EGL (no window, no display server), current on
// the thread that made it. The context provider behind EglBackend (gl/egl_backend.hpp); gl/context.hpp says
// what the providers are.
//
// EGL entry points come from libepoxy: it loads libEGL at run time (so a missing library is an error we can
// report, not a link failure) and resolves extension functions, and is packaged and kept up to date by Debian
// (libepoxy-dev). GLVND's libOpenGL would do for GL, but we would then write the extension loading for
// EGL_EXT_device_enumeration and friends ourselves.

#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <epoxy/egl.h>

#include "zahir/gl/context.hpp"

namespace zahir::gl {

enum class EglPlatform { device, surfaceless };

inline std::string_view to_string(EglPlatform p) { return p == EglPlatform::device ? "device" : "surfaceless"; }

/// The platforms to try, in order. The default is the EGL device platform (EGL_EXT_platform_device: an NVIDIA
/// GPU, a Mesa render node or Mesa's software device), then Mesa's surfaceless platform. The environment variable
/// ZAHIR_EGL_PLATFORM, a comma-separated list of "device" and "surfaceless", overrides the order.
inline std::vector<EglPlatform> egl_platform_order() {
    const char* env = std::getenv("ZAHIR_EGL_PLATFORM");
    if (!env || !*env) return {EglPlatform::device, EglPlatform::surfaceless};
    std::vector<EglPlatform> out;
    std::stringstream in(env);
    for (std::string item; std::getline(in, item, ',');) {
        if (item == "device") out.push_back(EglPlatform::device);
        else if (item == "surfaceless") out.push_back(EglPlatform::surfaceless);
        else throw ContextError("ZAHIR_EGL_PLATFORM: unknown platform '" + item + "' (use device, surfaceless)");
    }
    if (out.empty()) throw ContextError("ZAHIR_EGL_PLATFORM is set but names no platform");
    return out;
}

namespace detail {

inline std::string egl_error_name(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: {
            std::ostringstream s;
            s << "EGL error 0x" << std::hex << e;
            return s.str();
        }
    }
}

inline bool has_extension(const char* list, std::string_view name) {
    if (!list) return false;
    std::string_view all(list);
    for (std::size_t pos = 0; (pos = all.find(name, pos)) != std::string_view::npos; pos += name.size()) {
        const bool starts = pos == 0 || all[pos - 1] == ' ';
        const bool ends = pos + name.size() == all.size() || all[pos + name.size()] == ' ';
        if (starts && ends) return true;
    }
    return false;
}

/// EGL displays are per-process singletons: eglTerminate on one ends every context on it. Count users so the
/// last backend on a display terminates it.
inline std::map<EGLDisplay, int>& display_users() {
    static std::map<EGLDisplay, int> users;
    return users;
}

}  // namespace detail

/// Owns an EGL display reference and a GL 4.5 core context on it, made current on construction.
class EglContext {
public:
    /// Makes the context, trying each platform of `order` in turn. Throws ContextError saying what each try found.
    explicit EglContext(std::vector<EglPlatform> order = egl_platform_order()) {
        if (!epoxy_has_egl())
            throw ContextError(
                "no EGL library (libEGL.so.1 not found; on Debian: apt-get install libegl1 "
                "libgl1-mesa-dri)");
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        std::string why;
        for (const auto p : order) {
            std::string reason;
            if (p == EglPlatform::device ? try_devices(client, reason) : try_surfaceless(client, reason)) break;
            why += (why.empty() ? "" : "; ") + std::string(to_string(p)) + ": " + reason;
        }
        if (!context_) throw ContextError("no OpenGL 4.5 core context: " + why);
    }
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    ~EglContext() {
        if (eglGetCurrentContext() == context_)
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
        if (--detail::display_users()[display_] == 0) {
            detail::display_users().erase(display_);
            eglTerminate(display_);
        }
    }

    /// Makes this context current on the calling thread again (after another context was made or used).
    void make_current() {
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            throw ContextError("eglMakeCurrent failed (" + detail::egl_error_name(eglGetError()) + ")");
    }
    /// The platform and device it was made on, with the EGL version: "device 0 (EGL 1.5)", "surfaceless (...)".
    const std::string& platform() const { return platform_; }
    EGLDisplay display() const { return display_; }
    EGLContext context() const { return context_; }

private:
    bool try_devices(const char* client, std::string& reason) {
        if (!detail::has_extension(client, "EGL_EXT_platform_device") ||
            !detail::has_extension(client, "EGL_EXT_device_enumeration")) {
            reason = "EGL_EXT_platform_device or EGL_EXT_device_enumeration missing";
            return false;
        }
        EGLint n = 0;
        EGLDeviceEXT devices[16];
        if (!eglQueryDevicesEXT(16, devices, &n) || n == 0) {
            reason = "no EGL device";
            return false;
        }
        for (EGLint i = 0; i < n; ++i) {
            const EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
            std::string r;
            if (d != EGL_NO_DISPLAY && try_display(d, "device " + std::to_string(i), r)) return true;
            reason += (reason.empty() ? "" : ", ") + ("device " + std::to_string(i) + ": ") +
                      (d == EGL_NO_DISPLAY ? "no display" : r);
        }
        return false;
    }
    bool try_surfaceless(const char* client, std::string& reason) {
        if (!detail::has_extension(client, "EGL_MESA_platform_surfaceless")) {
            reason = "EGL_MESA_platform_surfaceless missing";
            return false;
        }
        const EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d == EGL_NO_DISPLAY) {
            reason = "no display";
            return false;
        }
        return try_display(d, "surfaceless", reason);
    }
    bool try_display(EGLDisplay d, const std::string& platform, std::string& reason) {
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor)) {
            reason = "eglInitialize failed (" + detail::egl_error_name(eglGetError()) + ")";
            return false;
        }
        ++detail::display_users()[d];
        const auto fail = [&](std::string why) {
            reason = std::move(why);
            if (--detail::display_users()[d] == 0) {
                detail::display_users().erase(d);
                eglTerminate(d);
            }
            return false;
        };
        if (!detail::has_extension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
            return fail("EGL_KHR_surfaceless_context missing");
        if (!eglBindAPI(EGL_OPENGL_API)) return fail("desktop OpenGL not supported by this EGL");
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint configs = 0;
        if (!eglChooseConfig(d, config_attribs, &config, 1, &configs) || configs == 0)
            return fail("no EGL config for desktop OpenGL");
        const EGLint context_attribs[] = {
            EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        const EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, context_attribs);
        if (c == EGL_NO_CONTEXT)
            return fail("no OpenGL 4.5 core context (" + detail::egl_error_name(eglGetError()) + ")");
        if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
            eglDestroyContext(d, c);
            return fail("eglMakeCurrent failed (" + detail::egl_error_name(eglGetError()) + ")");
        }
        display_ = d;
        context_ = c;
        platform_ = platform + " (EGL " + std::to_string(major) + "." + std::to_string(minor) + ")";
        return true;
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string platform_;
};

}  // namespace zahir::gl
