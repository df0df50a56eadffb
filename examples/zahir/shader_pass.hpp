#pragma once
// An image pass whose fragment program comes from a file (a pipeline's [[render]] shader = "FILE.frag"), as the
// Zahir paper's image renderer applied Cg programs: it runs over the finished picture, which it reads as
// `uniform sampler2D u_input0` (straight RGBA, texelFetch at gl_FragCoord), with the pipeline's uniforms
// (numbers as float, [x, y, z] as vec3, [x, y, z, w] as vec4), and writes `out vec4` (straight RGBA). A program
// that does not compile is a UsageError FILE:LINE: message, from the driver's log.

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "zahir/core/image.hpp"
#include "zahir/gl/backend.hpp"
#include "zahir/gl/resources.hpp"
#include "zahir/render/image_renderer.hpp"
#include "zahir/render/render_target.hpp"

namespace zahir::cli {

struct ShaderUniform {
    std::string name;
    std::vector<float> values;  // 1, 3 or 4
};

/// `log`'s first error as FILE:LINE: message (Mesa and most drivers write "0:LINE(COL): error: ..." or
/// "0(LINE) : error ..."), or FILE: log when it has no line.
inline std::string shader_error(const std::filesystem::path& file, const std::string& log) {
    std::istringstream in(log);
    const std::regex mesa(R"(^\s*\d+:(\d+)\(\d+\):\s*(.*)$)"), nvidia(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");
    std::string first;
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_match(line, m, mesa) || std::regex_match(line, m, nvidia)) {
            const std::string text = file.string() + ":" + m[1].str() + ": " + m[2].str();
            if (m[2].str().find("error") != std::string::npos) return text;
            if (first.empty()) first = text;
        }
    }
    if (!first.empty()) return first;
    std::string flat = log;
    for (auto& c : flat)
        if (c == '\n') c = ' ';
    return file.string() + ": " + flat;
}

template <gl::GlBackend B>
class FileShaderPass {
public:
    FileShaderPass(B& b, const std::filesystem::path& file, const std::string& source,
                   std::vector<ShaderUniform> uniforms)
        : backend_(&b), uniforms_(std::move(uniforms)) {
        try {
            program_ = gl::make_program(b, "shader " + file.filename().string(), render::detail::fullscreen_vertex_glsl,
                                        source);
        } catch (const gl::ShaderError& e) {
            throw UsageError(shader_error(file, e.log()));
        }
        vao_ = gl::make_vertex_array(b, gl::VertexLayout{});
        b.set_uniform(program_.get(), "u_input0", 0);
        for (const auto& u : uniforms_) {
            if (u.values.size() == 1) b.set_uniform(program_.get(), u.name, u.values[0]);
            else if (u.values.size() == 3)
                b.set_uniform(program_.get(), u.name, Vec3(u.values[0], u.values[1], u.values[2]));
            else b.set_uniform(program_.get(), u.name, gl::Vec4(u.values[0], u.values[1], u.values[2], u.values[3]));
        }
        b.check_error("shader " + file.string());
    }

    /// The program run over `in` (top row first, as Image is; GL's rows go bottom up, so they are flipped).
    Image apply(const Image& in) {
        B& b = *backend_;
        gl::TextureDesc d;
        d.width = in.width;
        d.height = in.height;
        d.filter = gl::Filter::nearest;
        const auto rows = zahir::flip_rows(in.rgba, in.width, in.height);
        auto texture = gl::make_texture(b, d, rows);
        render::RenderTarget<B> target(b, in.width, in.height, gl::TextureFormat::rgba8, 1, false);
        target.begin(gl::ClearValue{});
        b.bind_texture(0, texture.get());
        b.draw(program_.get(), vao_.get(), 0, 3, gl::DrawState{false, false});
        target.end();
        b.check_error("shader pass");
        Image out(in.width, in.height);
        out.rgba = zahir::flip_rows(b.read_rgba8(target.framebuffer(), 0, in.width, in.height), in.width, in.height);
        return out;
    }

private:
    B* backend_;
    std::vector<ShaderUniform> uniforms_;
    gl::Program<B> program_;
    gl::VertexArray<B> vao_;
};

}  // namespace zahir::cli
