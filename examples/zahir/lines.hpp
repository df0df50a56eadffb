#pragma once
// zahir lines: line drawings of a mesh for one view, as JSON or SVG.

#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "instant_input.hpp"
#include "line_options.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/io/lines_json.hpp"
#include "zahir/io/svg.hpp"

#include "zahir/render/camera.hpp"
#include "zahir/render/line_renderer.hpp"

namespace zahir::cli {

inline const std::string lines_help = std::string(R"(usage: zahir lines [options] FILE -o OUT.json|OUT.svg

FILE is a mesh (.obj, .off, .ply, .stl), or an animated model (.md2, .gltf/.glb with a skin, a folder of
frame files) at one instant (--animation, --time). Extracts line families for one view, each polyline
chained across the mesh (open or closed), and writes
  .json  {"eye", "feature_size", "bounding_sphere", "lines": [{"type", "closed", "points": [[x, y, z], ...],
         "visible": [bool, ...]}]}, points in object space;
  .svg   the lines' strokes as zahir render --lines draws them (the same curves, widths and visibility, for
         the same options), filled ribbons grouped by family.

options:
  -o, --output PATH       where to write (.json or .svg)
  (--lines defaults to silhouette,boundary)
)") + std::string(line_families_help) + std::string(instant_help) + std::string(orient_help) + R"(
  The camera is zahir render's (the same options and defaults give the same view):
  --eye X,Y,Z             eye point in object space; otherwise an orbit framing the bounding sphere:
  --azimuth DEG           about +y: 0 looks from +z, 90 from +x (default 30)
  --elevation DEG         above the xz plane (default 15)
  --target X,Y,Z          where the camera looks (default the bounding sphere's centre)
  --up X,Y,Z              (default 0,1,0)
  --fov DEG               vertical field of view (default 30)
  --size WxH              SVG size in pixels (default 800x800)
  --force                 replace OUT if it exists
  -h, --help              this text
)";

/// The surface's depth for --visibility depth, from a GL context made for it.
template <class S>
render::DepthImage surface_depth(const S& s, const render::View& view) {
    std::optional<gl::EglBackend> b;
    try {
        b.emplace();
    } catch (const gl::ContextError& e) {
        throw UsageError(std::string("lines: --visibility depth cannot render: ") + e.what());
    }
    const render::GpuMesh<gl::EglBackend> mesh(*b, s);
    render::RenderToTexture<gl::EglBackend, render::SurfaceRenderer<gl::EglBackend, render::GBufferShading>> rtt(
        *b, render::SurfaceRenderer<gl::EglBackend, render::GBufferShading>(*b), gl::TextureFormat::rgba32f);
    const auto& target = rtt.render(mesh, view, gl::ClearValue{}, 1);
    auto depth = render::read_depth_image(*b, target);
    b->check_error("lines: depth");
    return depth;
}

inline int run_lines(std::span<const std::string_view> argv) {
    Args args("lines", argv);
    if (args.help()) {
        std::cout << lines_help;
        return exit_ok;
    }
    auto out = args.value("-o");
    if (auto o = args.value("--output")) out = o;
    const LineOptions line_options = parse_line_options("lines", args, "silhouette,boundary");
    const auto eye_text = args.value("--eye");
    const float azimuth = args.number<float>("--azimuth").value_or(30.0f);
    const float elevation = args.number<float>("--elevation").value_or(15.0f);
    const auto target_text = args.value("--target");
    const auto up_text = args.value("--up");
    const float fov = args.number<float>("--fov").value_or(30.0f);
    const std::string size_text = args.value("--size").value_or("800x800");
    const bool force = args.flag("--force");
    const Instant instant = Instant::parse(args);
    const Orient orient = parse_orient(args);
    const auto files = args.finish();
    if (files.size() != 1) throw UsageError("lines: expected one FILE");
    if (!out) throw UsageError("lines: missing -o OUT.json");
    const std::string ext = io::detail::lowercase(std::filesystem::path(*out).extension().string());
    if (ext != ".json" && ext != ".svg") throw UsageError("lines: " + *out + ": write .json or .svg");
    if (!(fov > 1.0f && fov < 179.0f)) throw UsageError("lines: --fov must be between 1 and 179 degrees");
    int width = 0, height = 0;
    if (std::sscanf(size_text.c_str(), "%dx%d", &width, &height) != 2 || width < 1 || height < 1 || width > 16384 ||
        height > 16384)
        throw UsageError("lines: --size expects WxH (1 to 16384), got '" + size_text + "'");
    const std::filesystem::path input = files[0];
    check_output(*out, std::span(&input, 1), force);

    std::size_t polylines = 0, points = 0;
    visit_instant(input, instant, "lines", orient, [&](const auto& s) {
        const float aspect = static_cast<float>(width) / static_cast<float>(height);
        render::Camera camera = render::frame_sphere(s.bounding_sphere(), aspect, azimuth, elevation, fov);
        if (eye_text) camera.eye = detail::parse_vec3("lines: --eye", *eye_text);
        if (target_text) camera.target = detail::parse_vec3("lines: --target", *target_text);
        if (up_text) camera.up = detail::parse_vec3("lines: --up", *up_text);
        camera.fit_depth(s.bounding_sphere());
        auto lines = extract_lines(s, line_options, camera.eye);
        // JSON lists points: with --visibility depth they are marked against the rendered depth here (strokes get
        // their own per-sample depth test below).
        if (ext == ".json" && line_options.visibility == "depth") {
            LineView line_view;
            line_view.eye = camera.eye;
            apply_visibility("depth", s, line_view, camera, width, height, lines);
        }
        if (ext == ".json") {
            io::write_lines_json(*out, lines, camera.eye, s.feature_size(), s.bounding_sphere());
        } else {
            render::View view;
            view.camera = camera;
            view.width = width;
            view.height = height;
            const auto builder = stroke_builder(line_options, s);
            std::optional<render::DepthImage> depth;
            if (builder.depth_test) depth = surface_depth(s, view);
            io::write_strokes_svg(*out, builder.build(lines, view, depth ? &*depth : nullptr));
        }
        polylines = lines.size();
        points = count_points(lines);
    });
    std::cerr << "lines: " << polylines << " polylines, " << points << " points -> " << *out << "\n";
    return exit_ok;
}

}  // namespace zahir::cli
