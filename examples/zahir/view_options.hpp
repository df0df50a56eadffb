#pragma once
// The camera options of the zahir tool (--size, --azimuth, --elevation, --eye, --target, --up, --fov), which
// render, gallery, animate, lapped and lines share, and the view they make for a model's bounding sphere.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "cli.hpp"
#include "zahir/render/camera.hpp"
#include "zahir/render/view.hpp"

namespace zahir::cli {

/// The camera options render, gallery, animate, lapped and lines share (parse_view_options).
inline constexpr std::string_view view_help = R"(
view:
  --size WxH           image size in pixels (default 800x800, at most 8192x8192)
  --azimuth DEG        orbit about +Y: 0 looks from +Z, 90 from +X (default 30)
  --elevation DEG      orbit above the XZ plane (default 15)
  --eye X,Y,Z          camera position in the model's coordinates (instead of --azimuth and --elevation)
  --target X,Y,Z       point looked at (default: the bounding sphere's centre)
  --up X,Y,Z           up direction (default 0,1,0)
  --fov DEG            vertical field of view in degrees (default 30)
  --projection P       perspective (default) or orthographic (line families then use the view direction,
                       the same at every point; not principal_highlight or apparent_ridge yet)
  --ortho-height H     orthographic: model units the picture spans vertically (default: the bounding sphere
                       with a 5% margin on the narrower side)
  By default the camera frames the model's bounding sphere.
)";

/// The largest --size side, and the most pixels x samples a picture may have: one multisampled float target
/// (16 bytes a sample) then stays within 1 GiB, Mesa llvmpipe's limit on one texture, which GL cannot be asked
/// for (16384x16384 ended in "framebuffer incomplete" after 15 s and 1.1 GB).
inline constexpr int max_render_side = 8192;
inline constexpr long long max_render_samples = 8192LL * 8192LL;

/// The camera: what `lines` shares with the commands that draw.
struct ViewOptions {
    int width = 800, height = 800;
    float azimuth = 30.0f, elevation = 15.0f, fov = 30.0f;
    std::optional<Vec3> eye, target, up;
    bool orthographic = false;
    std::optional<float> ortho_height;
};

/// Refuses, with an orthographic camera, the line families whose extraction still takes an eye point
/// (the others use the view direction: extract_lines).
inline void refuse_orthographic_lines(const std::string& command, const ViewOptions& o,
                                      const std::vector<std::string>& families) {
    if (!o.orthographic) return;
    for (const auto& f : families)
        if (f == "principal_highlight" || f == "apparent_ridge")
            throw UsageError(command + ": --lines " + f +
                             " does not go with --projection orthographic yet (its "
                             "extraction needs the eye point of a perspective camera)");
}

inline ViewOptions parse_view_options(const std::string& command, Args& args) {
    ViewOptions o;
    if (const auto s = args.value("--size")) {
        const auto v = detail::parse_numbers(command + ": --size", *s, 2, 'x');
        if (v[0] < 1 || v[1] < 1 || v[0] > max_render_side || v[1] > max_render_side || v[0] != std::floor(v[0]) ||
            v[1] != std::floor(v[1]))
            throw UsageError(command + ": --size expects WxH, whole numbers from 1 to " +
                             std::to_string(max_render_side) + ", got '" + *s + "'");
        o.width = int(v[0]), o.height = int(v[1]);
    }
    const auto azimuth = args.number<float>("--azimuth"), elevation = args.number<float>("--elevation");
    if (azimuth) o.azimuth = *azimuth;
    if (elevation) o.elevation = *elevation;
    if (const auto v = args.number<float>("--fov")) {
        if (!(*v > 0.0f && *v < 180.0f)) throw UsageError(command + ": --fov must be between 0 and 180 degrees");
        o.fov = *v;
    }
    if (const auto v = args.value("--eye")) o.eye = detail::parse_vec3(command + ": --eye", *v);
    if (o.eye && (azimuth || elevation))
        throw UsageError(command + ": --eye places the camera; it does not go with --" +
                         (azimuth ? "azimuth" : "elevation"));
    if (const auto v = args.value("--target")) o.target = detail::parse_vec3(command + ": --target", *v);
    if (const auto v = args.value("--up")) o.up = detail::parse_vec3(command + ": --up", *v);
    if (const auto v = args.value("--projection")) {
        if (*v != "perspective" && *v != "orthographic")
            throw UsageError(command + ": --projection must be perspective or orthographic, got '" + *v + "'");
        o.orthographic = *v == "orthographic";
    }
    if (const auto v = args.number<float>("--ortho-height")) {
        if (!o.orthographic) throw UsageError(command + ": --ortho-height is for --projection orthographic");
        if (!(*v > 0.0f)) throw UsageError(command + ": --ortho-height must be positive");
        o.ortho_height = *v;
    }
    return o;
}

inline render::View make_view(const ViewOptions& o, const BoundingSphere& sphere) {
    render::View view;
    view.width = o.width;
    view.height = o.height;
    if (o.eye || o.target || o.up) {
        view.camera = render::frame_sphere(sphere, view.aspect(), o.azimuth, o.elevation, o.fov);
        if (o.eye) view.camera.eye = *o.eye;
        if (o.target) view.camera.target = *o.target;
        if (o.up) view.camera.up = *o.up;
        if (glm::length(view.camera.eye - view.camera.target) == 0.0f)
            throw UsageError("--eye and --target are the same point");
        if (glm::length(glm::cross(view.camera.eye - view.camera.target, view.camera.up)) == 0.0f)
            throw UsageError("--up is parallel to the view direction (or zero)");
        view.camera.fit_depth(sphere);
    } else {
        view.camera = render::frame_sphere(sphere, view.aspect(), o.azimuth, o.elevation, o.fov);
    }
    if (o.orthographic)
        view.camera.ortho_height =
            o.ortho_height.value_or(2.1f * std::max(sphere.radius, 1e-6f) * std::max(1.0f, 1.0f / view.aspect()));
    return view;
}

}  // namespace zahir::cli
