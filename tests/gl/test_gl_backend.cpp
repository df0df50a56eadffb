// The GL backends: the context they report, shader errors with the driver log, GL errors caught, RAII, and
// Gl45Backend on a context the caller made.

#include "gl_support.hpp"
#include "zahir/gl/resources.hpp"

#include <cstdlib>

using namespace zahir;

TEST_CASE_FIXTURE(test::GlTest, "the context is OpenGL 4.5 core and says what it runs on") {
    const auto& caps = b.capabilities();
    CHECK_FALSE(caps.vendor.empty());
    CHECK_FALSE(caps.renderer.empty());
    CHECK(caps.version.find("4.") == 0);
    CHECK(caps.version.find("Core") != std::string::npos);
    CHECK(caps.max_samples >= 1);
    CHECK(caps.max_texture_size >= 16384);  // GL 4.5's minimum for GL_MAX_TEXTURE_SIZE and GL_MAX_RENDERBUFFER_SIZE
    CHECK(caps.compute_shaders);
    MESSAGE("renderer: " << caps.renderer << ", platform: " << caps.platform << ", textures up to "
                         << caps.max_texture_size);
}

TEST_CASE_FIXTURE(test::GlTest, "a shader that does not compile names the program and stage, with the driver log") {
    const char* vs = "#version 450 core\nvoid main() { gl_Position = vec4(0.0); }\n";
    const char* fs = "#version 450 core\nout vec4 c;\nvoid main() { c = undeclared_thing; }\n";
    try {
        (void)b.create_program("test/broken", vs, fs);
        FAIL("no ShaderError");
    } catch (const gl::ShaderError& e) {
        CHECK(e.program() == "test/broken");
        CHECK(e.stage() == "fragment");
        CHECK(e.log().find("undeclared_thing") != std::string::npos);
    }
    // A link error: the fragment stage reads an input no vertex stage writes with a mismatched type.
    const char* vs2 = "#version 450 core\nout vec3 x;\nvoid main() { x = vec3(1); gl_Position = vec4(0.0); }\n";
    const char* fs2 = "#version 450 core\nin vec2 x;\nout vec4 c;\nvoid main() { c = vec4(x, 0, 1); }\n";
    CHECK_THROWS_AS((void)b.create_program("test/mismatch", vs2, fs2), gl::ShaderError);
}

TEST_CASE_FIXTURE(test::GlTest, "a GL error raised by a call is caught by check_error") {
    b.bind_texture(0, gl::TextureId{987654});  // not a texture name: GL_INVALID_OPERATION
    CHECK_THROWS_WITH_AS(b.check_error("bind"), doctest::Contains("GL_INVALID_OPERATION"), gl::GlError);
    CHECK_NOTHROW(b.check_error("after"));  // the flag is cleared once read
}

TEST_CASE_FIXTURE(test::GlTest, "RAII objects return to the driver, and an incomplete framebuffer is an error") {
    {
        auto t = gl::make_texture(b, {16, 16});
        auto d = gl::make_texture(b, {8, 8, gl::TextureFormat::depth32f});
        CHECK(b.live_resources() == live_before + 2);
        const gl::TextureId colors[] = {t.get()};
        // Attachments of different sizes are complete in GL 4.5; a depth texture as a colour attachment is not.
        const gl::TextureId bad[] = {d.get()};
        CHECK_THROWS_AS((void)b.create_framebuffer(bad, gl::TextureId{}), gl::GlError);
        auto fb = gl::make_framebuffer(b, colors, gl::TextureId{});
        CHECK(fb);
    }
    CHECK(b.live_resources() == live_before);
}

TEST_CASE("an unknown ZAHIR_EGL_PLATFORM is reported, not ignored") {
    ::setenv("ZAHIR_EGL_PLATFORM", "wayland", 1);
    CHECK_THROWS_WITH_AS(gl::egl_platform_order(), doctest::Contains("unknown platform 'wayland'"), gl::ContextError);
    ::setenv("ZAHIR_EGL_PLATFORM", "surfaceless,device", 1);
    const auto order = gl::egl_platform_order();
    CHECK(order == std::vector<gl::EglPlatform>{gl::EglPlatform::surfaceless, gl::EglPlatform::device});
    ::unsetenv("ZAHIR_EGL_PLATFORM");
}

TEST_CASE("a second context on either platform works beside the shared one") {
    (void)test::gl_backend();
    for (auto p : {gl::EglPlatform::surfaceless, gl::EglPlatform::device}) {
        try {
            gl::EglBackend other({p});
            CHECK(other.capabilities().platform.find(std::string(gl::to_string(p))) != std::string::npos);
        } catch (const gl::ContextError& e) {
            MESSAGE("platform " << gl::to_string(p) << " unavailable here: " << e.what());
        }
    }
    test::gl_backend().make_current();
    CHECK_NOTHROW(test::gl_backend().check_error("after a second context"));
}

// The caller's own context (issue 18): Gl45Backend draws on whatever context is current, made by someone else.
// Here "someone else" is an EglContext the test makes and owns, standing for a researcher's window or toolkit.
TEST_CASE("Gl45Backend renders on a context the caller made, and refuses when none is current") {
    (void)test::gl_backend();
    {
        gl::EglContext mine;  // current on this thread from here
        gl::Gl45Backend g;    // CurrentContext::check(): EGL sees the caller's context
        CHECK(g.capabilities().platform == "the caller's EGL context");
        CHECK(g.capabilities().version.find("4.") == 0);
        // A clear to a known colour, read back: the calls went to the caller's context.
        const gl::TextureDesc desc{4, 4};
        const gl::TextureId t = g.create_texture(desc, {});
        const gl::TextureId colors[] = {t};
        const gl::FramebufferId fb = g.create_framebuffer(colors, gl::TextureId{});
        g.bind_framebuffer(fb, 4, 4);
        g.clear({gl::Vec4(1.0f, 0.5f, 0.0f, 1.0f), 1.0f});
        const auto px = g.read_rgba8(fb, 0, 4, 4);
        CHECK(int(px[0]) == 255);
        CHECK(std::abs(int(px[1]) - 128) <= 1);  // 0.5 in 8 bits: 127 or 128 by the driver's rounding
        CHECK(int(px[2]) == 0);
        g.destroy(fb);
        g.destroy(t);
        CHECK(g.live_resources() == 0);
        CHECK_NOTHROW(g.check_error("caller's context"));
        // Nothing current: check() refuses in one line instead of calling GL without a context.
        eglMakeCurrent(mine.display(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        CHECK_THROWS_WITH_AS(gl::Gl45Backend{}, doctest::Contains("no OpenGL context is current"), gl::ContextError);
    }
    test::gl_backend().make_current();
    CHECK_NOTHROW(test::gl_backend().check_error("after the caller's context"));
}
