// The EGL backend: the context it reports, shader errors with the driver's log, GL errors caught, RAII.

#include "gl_support.hpp"
#include "zahir/gl/resources.hpp"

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
