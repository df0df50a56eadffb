#pragma once
// --device gpu: the frame path's families (silhouette, suggestive, suggestive_highlight) extracted by the GPU
// frame path (gpu/frame_extractor.hpp: sign pass, face scans and segments as GL compute shaders), which gives the
// CPU's lines bit for bit. Each call makes its own EGL context and puts back the one the caller had current
// (zahir render's), so it serves zahir lines, render --lines and gallery alike.

#include <optional>
#include <string>
#include <vector>

#include <epoxy/egl.h>

#include "cli.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/gpu/frame_extractor.hpp"

namespace zahir::cli {

/// The families --device gpu computes, by their CLI names.
inline bool gpu_family(const std::string& family) {
    return family == "silhouette" || family == "suggestive" || family == "suggestive_highlight";
}

/// The context current on this thread when made, current again when destroyed.
struct KeepCurrentContext {
    EGLDisplay display = eglGetCurrentDisplay();
    EGLContext context = eglGetCurrentContext();
    EGLSurface draw = eglGetCurrentSurface(EGL_DRAW), read = eglGetCurrentSurface(EGL_READ);
    KeepCurrentContext() = default;
    KeepCurrentContext(const KeepCurrentContext&) = delete;
    KeepCurrentContext& operator=(const KeepCurrentContext&) = delete;
    ~KeepCurrentContext() {
        if (context != EGL_NO_CONTEXT) eglMakeCurrent(display, draw, read, context);
    }
};

/// FrameExtractor's lines for `families`, computed on the GPU.
template <class S>
std::vector<std::vector<Polyline>> gpu_frame_lines(const S& s, std::vector<FrameFamily> families, bool curvature,
                                                   const LineView& view) {
    const KeepCurrentContext keep;
    std::optional<gl::EglBackend> backend;
    try {
        backend.emplace();
    } catch (const gl::ContextError& e) {
        throw UsageError(std::string("cannot use the GPU: ") + e.what() +
                         " (--device gpu needs an OpenGL 4.5 context; --device cpu does not)");
    }
    gpu::GpuFrameExtractor<gl::EglBackend> extractor(*backend, std::move(families));
    extractor.with_curvature_terms(curvature);
    return extractor.extract(s, view);
}

}  // namespace zahir::cli
