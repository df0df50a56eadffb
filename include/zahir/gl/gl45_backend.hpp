#pragma once
// Gl45Backend: the GlBackend and ComputeBackend operations in OpenGL 4.5 direct state access, on the context
// current on the calling thread, whoever made it (gl/context.hpp: Zahir's EglContext, or a caller's own window
// or toolkit). It neither makes nor destroys a context: the caller keeps the one it was made on current while
// using it. With gl/egl_context.hpp this is the only header that includes GL; entry points come from libepoxy,
// which resolves them per context.

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include <glm/gtc/type_ptr.hpp>

#include "zahir/gl/backend.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gl/context.hpp"

namespace zahir::gl {

namespace detail {

inline const char* gl_error_name(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        default: return "GL error";
    }
}

struct FormatInfo {
    GLenum internal, format, type;
};
inline FormatInfo format_info(TextureFormat f) {
    switch (f) {
        case TextureFormat::r8: return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
        case TextureFormat::rgba8: return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE};
        case TextureFormat::rgba16f: return {GL_RGBA16F, GL_RGBA, GL_FLOAT};
        case TextureFormat::rgba32f: return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
        case TextureFormat::depth32f: return {GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT};
    }
    return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE};
}

}  // namespace detail

/// Creates, uses and destroys GL objects on the current context. One backend per context and thread.
class Gl45Backend {
public:
    /// On the context current now (CurrentContext::check() asks EGL; ::assume for GLX or WGL). Throws
    /// ContextError when the context is not OpenGL 4.5 core or better.
    explicit Gl45Backend(const CurrentContext& current = CurrentContext::check()) {
        if (!epoxy_is_desktop_gl() || epoxy_gl_version() < 45)
            throw ContextError("the current context (" + current.description() +
                               ") is not desktop OpenGL 4.5 or "
                               "better (version " +
                               std::to_string(epoxy_gl_version()) + ")");
        caps_.platform = current.description();
        query_capabilities();
    }
    Gl45Backend(const Gl45Backend&) = delete;
    Gl45Backend& operator=(const Gl45Backend&) = delete;

    /// The caller's context is the caller's to make current: nothing to do here.
    void make_current() {}

    const Capabilities& capabilities() const { return caps_; }
    std::size_t live_resources() const {
        std::size_t n = 0;
        for (auto c : live_) n += c;
        return n;
    }
    std::size_t live(ResourceKind k) const { return live_[static_cast<int>(k)]; }

    BufferId create_buffer(std::span<const float> data) {
        GLuint b = 0;
        glCreateBuffers(1, &b);
        // Dynamic storage, so update_buffer can rewrite it (animated meshes re-upload positions each frame).
        glNamedBufferStorage(b, static_cast<GLsizeiptr>(data.size_bytes()), data.empty() ? nullptr : data.data(),
                             GL_DYNAMIC_STORAGE_BIT);
        ++live_[0];
        return {b};
    }
    void update_buffer(BufferId b, std::span<const float> data) {
        GLint64 size = 0;
        glGetNamedBufferParameteri64v(b.id, GL_BUFFER_SIZE, &size);
        if (static_cast<std::uint64_t>(size) != data.size_bytes())
            throw GlError("update_buffer: " + std::to_string(data.size_bytes()) + " bytes for a buffer of " +
                          std::to_string(size));
        if (!data.empty()) glNamedBufferSubData(b.id, 0, static_cast<GLsizeiptr>(data.size_bytes()), data.data());
    }
    VertexArrayId create_vertex_array(const VertexLayout& layout) {
        GLuint v = 0;
        glCreateVertexArrays(1, &v);
        if (layout.buffer) {
            glVertexArrayVertexBuffer(v, 0, layout.buffer.id, 0, layout.stride * GLsizei(sizeof(float)));
            for (const auto& a : layout.attributes) {
                glEnableVertexArrayAttrib(v, a.location);
                glVertexArrayAttribFormat(v, a.location, a.components, GL_FLOAT, GL_FALSE,
                                          GLuint(a.offset * sizeof(float)));
                glVertexArrayAttribBinding(v, a.location, 0);
            }
        }
        ++live_[1];
        return {v};
    }
    TextureId create_texture(const TextureDesc& d, std::span<const std::uint8_t> data) {
        const auto f = detail::format_info(d.format);
        if (!data.empty() && data.size() != texture_bytes(d))
            throw GlError("create_texture: " + std::to_string(data.size()) + " bytes given, the description needs " +
                          std::to_string(texture_bytes(d)));
        GLuint t = 0;
        if (d.samples > 1) {
            glCreateTextures(GL_TEXTURE_2D_MULTISAMPLE, 1, &t);
            glTextureStorage2DMultisample(t, d.samples, f.internal, d.width, d.height, GL_TRUE);
        } else {
            glCreateTextures(GL_TEXTURE_2D, 1, &t);
            int levels = 1;
            if (d.levels > 0) levels = d.levels;
            else if (d.mipmaps)
                for (int s = std::max(d.width, d.height); s > 1; s /= 2) ++levels;
            glTextureStorage2D(t, levels, f.internal, d.width, d.height);
            if (!data.empty()) {
                glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
                if (d.levels > 0) {
                    // The caller's own chain, level by level (texture_bytes is its layout).
                    std::size_t offset = 0;
                    int w = d.width, h = d.height;
                    for (int l = 0; l < d.levels; ++l) {
                        glTextureSubImage2D(t, l, 0, 0, w, h, f.format, f.type, data.data() + offset);
                        offset += std::size_t(w) * std::size_t(h) * std::size_t(bytes_per_texel(d.format));
                        w = std::max(1, w / 2), h = std::max(1, h / 2);
                    }
                } else {
                    glTextureSubImage2D(t, 0, 0, 0, d.width, d.height, f.format, f.type, data.data());
                    if (levels > 1) glGenerateTextureMipmap(t);
                }
            }
            const GLint mag = d.filter == Filter::nearest ? GL_NEAREST : GL_LINEAR;
            const GLint min =
                d.filter == Filter::nearest ? GL_NEAREST : (levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
            const GLint wrap = d.wrap == Wrap::repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
            glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, min);
            glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, mag);
            glTextureParameteri(t, GL_TEXTURE_WRAP_S, wrap);
            glTextureParameteri(t, GL_TEXTURE_WRAP_T, wrap);
        }
        ++live_[2];
        return {t};
    }
    FramebufferId create_framebuffer(std::span<const TextureId> colors, TextureId depth) {
        GLuint fb = 0;
        glCreateFramebuffers(1, &fb);
        std::vector<GLenum> buffers;
        for (std::size_t i = 0; i < colors.size(); ++i) {
            glNamedFramebufferTexture(fb, GLenum(GL_COLOR_ATTACHMENT0 + i), colors[i].id, 0);
            buffers.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
        }
        if (depth) glNamedFramebufferTexture(fb, GL_DEPTH_ATTACHMENT, depth.id, 0);
        glNamedFramebufferDrawBuffers(fb, GLsizei(buffers.size()), buffers.data());
        ++live_[3];
        const GLenum status = glCheckNamedFramebufferStatus(fb, GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            destroy(FramebufferId{fb});
            std::ostringstream s;
            s << "framebuffer incomplete (status 0x" << std::hex << status << ")";
            throw GlError(s.str());
        }
        return {fb};
    }
    ProgramId create_program(std::string_view name, std::string_view vertex, std::string_view fragment) {
        const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex);
        GLuint fs = 0;
        try {
            fs = compile(name, GL_FRAGMENT_SHADER, fragment);
        } catch (...) {
            glDeleteShader(vs);
            throw;
        }
        return link(name, {vs, fs});
    }

    void destroy(BufferId h) { glDeleteBuffers(1, &h.id), --live_[0]; }
    void destroy(VertexArrayId h) { glDeleteVertexArrays(1, &h.id), --live_[1]; }
    void destroy(TextureId h) { glDeleteTextures(1, &h.id), --live_[2]; }
    void destroy(FramebufferId h) { glDeleteFramebuffers(1, &h.id), --live_[3]; }
    void destroy(ProgramId h) { glDeleteProgram(h.id), --live_[4]; }
    void destroy(QueryId h) { glDeleteQueries(1, &h.id), --live_[5]; }

    // ComputeBackend (gl/compute.hpp).
    BufferId create_storage_buffer(std::size_t bytes) {
        GLuint b = 0;
        glCreateBuffers(1, &b);
        // GL refuses an empty store: a zero-byte buffer gets 4 (buffer_bytes still says 0 is usable).
        glNamedBufferStorage(b, static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 4)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
        glClearNamedBufferData(b, GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, nullptr);
        ++live_[0];
        return {b};
    }
    std::size_t buffer_bytes(BufferId b) const {
        GLint64 size = 0;
        glGetNamedBufferParameteri64v(b.id, GL_BUFFER_SIZE, &size);
        return static_cast<std::size_t>(size);
    }
    void write_buffer(BufferId b, std::size_t offset, std::span<const std::byte> data) {
        check_range("write_buffer", b, offset, data.size());
        if (!data.empty())
            glNamedBufferSubData(b.id, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(data.size()),
                                 data.data());
    }
    void read_buffer(BufferId b, std::size_t offset, std::span<std::byte> out) {
        check_range("read_buffer", b, offset, out.size());
        if (!out.empty())
            glGetNamedBufferSubData(b.id, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(out.size()),
                                    out.data());
    }
    ProgramId create_compute_program(std::string_view name, std::string_view source) {
        const GLuint cs = compile(name, GL_COMPUTE_SHADER, source);
        return link(name, {cs});
    }
    void bind_storage_buffer(int binding, BufferId b) {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, GLuint(binding), b.id);
    }
    void dispatch(ProgramId p, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
        glUseProgram(p.id);
        if (x && y && z) glDispatchCompute(x, y, z);
    }
    void dispatch_indirect(ProgramId p, BufferId args, std::size_t offset) {
        check_range("dispatch_indirect", args, offset, 12);
        glUseProgram(p.id);
        glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, args.id);
        glDispatchComputeIndirect(static_cast<GLintptr>(offset));
        glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, 0);
    }
    void draw_indirect(ProgramId p, VertexArrayId vao, BufferId args, std::size_t offset, const DrawState& s) {
        check_range("draw_indirect", args, offset, 16);
        apply(p, vao, s);
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, args.id);
        glDrawArraysIndirect(GL_TRIANGLES, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset)));
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
    }
    void memory_barrier(Barrier bits) {
        GLbitfield b = 0;
        if (has(bits, Barrier::storage)) b |= GL_SHADER_STORAGE_BARRIER_BIT;
        if (has(bits, Barrier::command)) b |= GL_COMMAND_BARRIER_BIT;
        if (has(bits, Barrier::buffer_update)) b |= GL_BUFFER_UPDATE_BARRIER_BIT;
        if (has(bits, Barrier::vertex_attrib)) b |= GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT;
        if (b) glMemoryBarrier(b);
    }
    QueryId create_timer() {
        GLuint q = 0;
        glCreateQueries(GL_TIME_ELAPSED, 1, &q);
        ++live_[5];
        return {q};
    }
    void begin_timer(QueryId q) { glBeginQuery(GL_TIME_ELAPSED, q.id); }
    void end_timer(QueryId) { glEndQuery(GL_TIME_ELAPSED); }
    std::uint64_t timer_ns(QueryId q) {
        GLuint64 ns = 0;
        glGetQueryObjectui64v(q.id, GL_QUERY_RESULT, &ns);
        return ns;
    }

    // A uniform the driver optimised away has location -1 and is skipped, as GL itself does.
    void set_uniform(ProgramId p, std::string_view n, float v) { glProgramUniform1f(p.id, loc(p, n), v); }
    void set_uniform(ProgramId p, std::string_view n, int v) { glProgramUniform1i(p.id, loc(p, n), v); }
    void set_uniform(ProgramId p, std::string_view n, Vec3 v) { glProgramUniform3fv(p.id, loc(p, n), 1, &v.x); }
    void set_uniform(ProgramId p, std::string_view n, Vec4 v) { glProgramUniform4fv(p.id, loc(p, n), 1, &v.x); }
    void set_uniform(ProgramId p, std::string_view n, const Mat3& m) {
        glProgramUniformMatrix3fv(p.id, loc(p, n), 1, GL_FALSE, glm::value_ptr(m));
    }
    void set_uniform(ProgramId p, std::string_view n, const Mat4& m) {
        glProgramUniformMatrix4fv(p.id, loc(p, n), 1, GL_FALSE, glm::value_ptr(m));
    }

    void bind_framebuffer(FramebufferId fb, int width, int height) {
        glBindFramebuffer(GL_FRAMEBUFFER, fb.id);
        glViewport(0, 0, width, height);
    }
    void clear(const ClearValue& c) {
        glClearColor(c.color.r, c.color.g, c.color.b, c.color.a);
        glClearDepthf(c.depth);
        glDepthMask(GL_TRUE);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    void bind_texture(int unit, TextureId t) { glBindTextureUnit(GLuint(unit), t.id); }
    void draw(ProgramId p, VertexArrayId vao, int first, int count, const DrawState& s) {
        apply(p, vao, s);
        glDrawArrays(GL_TRIANGLES, first, count);
    }
    void resolve(FramebufferId from, FramebufferId to, int width, int height) {
        glNamedFramebufferReadBuffer(from.id, GL_COLOR_ATTACHMENT0);
        glBlitNamedFramebuffer(from.id, to.id, 0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                               GL_NEAREST);
    }
    std::vector<std::uint8_t> read_rgba8(FramebufferId fb, int attachment, int width, int height) {
        std::vector<std::uint8_t> out(std::size_t(width) * height * 4);
        read(fb, attachment, width, height, GL_UNSIGNED_BYTE, out.data());
        return out;
    }
    std::vector<float> read_rgba32f(FramebufferId fb, int attachment, int width, int height) {
        std::vector<float> out(std::size_t(width) * height * 4);
        read(fb, attachment, width, height, GL_FLOAT, out.data());
        return out;
    }

    /// Throws GlError naming `where` and every error flag GL has raised since the last check.
    void check_error(std::string_view where) {
        std::string errors;
        for (GLenum e; (e = glGetError()) != GL_NO_ERROR;)
            errors += std::string(errors.empty() ? "" : ", ") + detail::gl_error_name(e);
        if (!errors.empty()) throw GlError(std::string(where) + ": " + errors);
    }

private:
    /// The program, vertex array and fixed-function state of a draw.
    static void apply(ProgramId p, VertexArrayId vao, const DrawState& s) {
        glUseProgram(p.id);
        glBindVertexArray(vao.id);
        if (s.depth_test) glEnable(GL_DEPTH_TEST), glDepthFunc(s.depth_equal ? GL_LEQUAL : GL_LESS);
        else glDisable(GL_DEPTH_TEST);
        if (s.blend) glEnable(GL_BLEND), glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
        else glDisable(GL_BLEND);
    }
    void query_capabilities() {
        const auto str = [](GLenum e) {
            const auto* s = reinterpret_cast<const char*>(glGetString(e));
            return std::string(s ? s : "");
        };
        caps_.vendor = str(GL_VENDOR);
        caps_.renderer = str(GL_RENDERER);
        caps_.version = str(GL_VERSION);
        GLint samples = 1, color = 1, depth = 1;
        glGetIntegerv(GL_MAX_SAMPLES, &samples);
        glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &color);
        glGetIntegerv(GL_MAX_DEPTH_TEXTURE_SAMPLES, &depth);
        caps_.max_samples = std::max(1, std::min({samples, color, depth}));
        GLint texture = 0, renderbuffer = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texture);
        glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
        caps_.max_texture_size = std::max(0, std::min(texture, renderbuffer));
        const int version = epoxy_gl_version();
        caps_.compute_shaders = version >= 43;
        caps_.timer_queries = version >= 33;
        check_error("context creation");
    }
    /// The info log of a shader or program (glGetShaderiv and glGetShaderInfoLog, or the program's pair).
    template <class GetIv, class GetLog>
    static std::string info_log(GLuint id, GetIv get_iv, GetLog get_log) {
        GLint n = 0;
        get_iv(id, GL_INFO_LOG_LENGTH, &n);
        std::string log(std::size_t(std::max(n, 1)), '\0');
        get_log(id, n, nullptr, log.data());
        return log.c_str();
    }
    /// Links the compiled `shaders` into a program (and deletes them); throws ShaderError with the log.
    ProgramId link(std::string_view name, std::initializer_list<GLuint> shaders) {
        const GLuint p = glCreateProgram();
        for (const GLuint s : shaders) glAttachShader(p, s);
        glLinkProgram(p);
        for (const GLuint s : shaders) glDeleteShader(s);
        GLint ok = 0;
        glGetProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            const std::string log = info_log(p, glGetProgramiv, glGetProgramInfoLog);
            glDeleteProgram(p);
            throw ShaderError(std::string(name), "link", log);
        }
        ++live_[4];
        return {p};
    }
    void check_range(const char* op, BufferId b, std::size_t offset, std::size_t bytes) const {
        const std::size_t size = buffer_bytes(b);
        if (offset > size || bytes > size - offset)
            throw GlError(std::string(op) + ": bytes [" + std::to_string(offset) + ", " +
                          std::to_string(offset + bytes) + ") outside a buffer of " + std::to_string(size));
    }
    GLint loc(ProgramId p, std::string_view name) const {
        return glGetUniformLocation(p.id, std::string(name).c_str());
    }
    GLuint compile(std::string_view name, GLenum stage, std::string_view source) {
        const GLuint s = glCreateShader(stage);
        const GLchar* text = source.data();
        const GLint length = GLint(source.size());
        glShaderSource(s, 1, &text, &length);
        glCompileShader(s);
        GLint ok = 0;
        glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            const std::string log = info_log(s, glGetShaderiv, glGetShaderInfoLog);
            glDeleteShader(s);
            throw ShaderError(std::string(name),
                              stage == GL_VERTEX_SHADER    ? "vertex"
                              : stage == GL_COMPUTE_SHADER ? "compute"
                                                           : "fragment",
                              log);
        }
        return s;
    }
    void read(FramebufferId fb, int attachment, int width, int height, GLenum type, void* out) {
        glNamedFramebufferReadBuffer(fb.id, GLenum(GL_COLOR_ATTACHMENT0 + attachment));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fb.id);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, width, height, GL_RGBA, type, out);
    }

    Capabilities caps_;
    std::size_t live_[resource_kinds] = {};
};

template <>
struct BackendTraits<Gl45Backend> {
    static constexpr std::string_view name = "gl45";
    static constexpr bool draws_pixels = true;
    static constexpr bool computes = true;
};

static_assert(GlBackend<Gl45Backend>);
static_assert(ComputeBackend<Gl45Backend>);

}  // namespace zahir::gl
