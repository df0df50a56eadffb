#pragma once
// The line-drawing options zahir lines, render and gallery share: which families, their visibility, and how
// their strokes look (curve, width, colour, fade, taper, hidden lines); extraction for one eye; the stroke
// builder they configure.

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "gpu_lines.hpp"
#include "line_families.hpp"
#include "zahir/contour/edge_lines.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/render/strokes.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::cli {

/// The default stroke colours as the help lists them, from render::default_family_colors (so they cannot differ),
/// families of one colour together: "silhouette, boundary 0,0,0; suggestive 32,32,32; ...", wrapped into lines
/// led by `indent` spaces.
inline std::string default_colors_help(std::size_t indent, std::size_t width = 110) {
    const auto colors = render::default_family_colors();
    const auto text = [](const Vec3& c) {
        const auto b = [](float x) { return std::to_string(int(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f))); };
        return b(c.r) + "," + b(c.g) + "," + b(c.b);
    };
    std::vector<std::pair<std::string, std::string>> groups;  // (colour, families)
    for (const auto& [family, name] : line_family_names) {
        const std::string c = text(colors[std::size_t(family.builtin)]);
        auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == c; });
        if (it == groups.end()) groups.emplace_back(c, std::string(name));
        else it->second += ", " + std::string(name);
    }
    std::string out, line;
    for (std::size_t i = 0; i < groups.size(); ++i) {
        const std::string item = groups[i].second + " " + groups[i].first + (i + 1 < groups.size() ? ";" : "");
        if (!line.empty() && indent + line.size() + 1 + item.size() > width) {
            out += std::string(indent, ' ') + line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + item;
    }
    return out + std::string(indent, ' ') + line + "\n";
}

inline const std::string line_families_help =
    std::string(R"(  --lines LIST            comma-separated families:
                            silhouette  all occluding contours, n.v = 0
                            suggestive  suggestive contours (DeCarlo 2003): kr = 0 where
                                        tan(theta) Dw kr > T / feature_size^2 (needs curvature)
                            suggestive_highlight  kr = 0 where -tan(theta) Dw kr > --sh-thresh / fs^2
                            ridge       maxima of the largest |curvature| k along its direction, k > 0,
                                        where |k| > --ridge-thresh / feature_size
                            valley      the same where k < 0
                            principal_highlight  v.d1 = 0 where (k1^2 - k2^2) cos(theta) > --ph-thresh / fs^2
                            boundary    mesh boundary edges
                            crease      edges whose faces' normals differ by more than --crease-angle
                            isophote    n.l = c for each of --isophote-levels, on front faces
                            apparent_ridge  apparent ridges (Judd 2007): maxima of the view-dependent
                                        curvature where its square > --ar-thresh / fs^2 (needs curvature)
  --visibility MODE       none | raycast | depth (default raycast): raycast marks points the mesh hides by
                          casting rays; depth tests every stroke sample against the rendered surface's depth
                          (needs a GL context)
  --device DEVICE         cpu | gpu: where silhouette, suggestive and suggestive_highlight are extracted
                          (default cpu); gpu runs their sign pass, face scan and segments as GL compute
                          shaders (needs an OpenGL 4.5 context) and gives the same lines; it takes those
                          three families only, and a perspective view
  --hidden MODE           none | dashed | faint: leave hidden lines out, draw them dashed and faint, or
                          draw them faint (default none)
  --sug-thresh T          suggestive contour threshold T (default 0.01, RTSC's)
  --sh-thresh T           suggestive highlight threshold (default 0.02, RTSC's)
  --sc-test RULE          zahir | rtsc: where the suggestive contours' and highlights' test keeps a line:
                          zahir (default) where the test is >= 0; rtsc, as RTSC 1.6, where the test and n.v
                          have the same sign (the same lines where n.v > 0; behind, on partly back-facing
                          faces, rtsc keeps the pieces with a negative test and drops the others)
  --ph-thresh T           principal highlight threshold (default 0.04, RTSC's)
  --ridge-thresh T        ridge and valley threshold (default 0.1, RTSC's)
  --ar-thresh T           apparent ridge threshold (default 0.1, RTSC's)
  --crease-angle DEG      (default 30)
  --light X,Y,Z           direction towards the light, for isophotes (default: the view direction)
  --isophote-levels LIST  comma-separated n.l levels (default 0.25,0.5,0.75)
strokes (the same in PNG and SVG):
  --spline CURVE          none | catmull-rom | catmull-rom-uniform | bspline: the polyline as extracted,
                          the centripetal or the uniform Catmull-Rom spline through its points, or the
                          uniform cubic B-spline of them (default none)
  --line-spacing PX       resample strokes every PX pixels along the curve (default 2)
  --line-width PX         stroke width in pixels (default 2), or FAMILY:PX[/FAMILY:PX...] for some families
  --line-color COLOR      R,G,B (0-255) for every family, or FAMILY:R,G,B[/FAMILY:R,G,B...] for some;
                          the defaults:
)") +
    default_colors_help(26) + R"(  --fade                  fade suggestive contours in by their strength (DeCarlo 2004)
  --taper PX              narrow open ends to a point over PX pixels (default 0: none)
  --width-by MODE         constant | depth | curvature: wider when nearer, or thinner round tight bends
                          (default constant)
  --cap CAP               round | flat: the ends of open strokes (default round)
)";

struct LineOptions {
    std::vector<std::string> families;
    std::string visibility = "raycast";
    std::string device = "cpu";  // --device: where the frame path's families are extracted
    render::HiddenLines hidden = render::HiddenLines::none;
    float sug_thresh = 0.01f;
    TestRule sc_rule = TestRule::nonnegative;
    float sh_thresh = 0.02f, ph_thresh = 0.04f, ridge_thresh = 0.1f, ar_thresh = 0.1f;
    float crease_angle = 30.0f;
    std::optional<Vec3> light;
    std::vector<float> isophote_levels{0.25f, 0.5f, 0.75f};
    std::string spline = "none";
    float spacing = 2.0f;
    float width = 2.0f;
    std::array<float, line_family_names.size()> widths{};  // per family from --line-width FAMILY:PX (0: width)
    std::array<Vec3, line_family_names.size()> colors = render::default_family_colors();
    bool fade = false;
    float taper = 0.0f;
    render::WidthBy width_by = render::WidthBy::constant;
    render::Cap cap = render::Cap::round;

    bool any() const { return !families.empty(); }
};

inline std::vector<std::string> split_list(const std::string& s, char separator = ',') {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, separator);)
        if (!item.empty()) out.push_back(item);
    return out;
}

namespace detail {

inline Vec3 parse_color(const std::string& option, const std::string& text) {
    const auto c = parse_numbers(option, text, 3, ',');
    for (float x : c)
        if (x < 0 || x > 255 || x != std::floor(x))
            throw UsageError(option + " expects three integers 0-255, got '" + text + "'");
    return Vec3(c[0], c[1], c[2]) / 255.0f;
}

inline std::optional<LineFamily> family_named(const std::string& text) {
    for (const auto& [f, n] : line_family_names)
        if (n == text) return f;
    return std::nullopt;
}

}  // namespace detail

/// Reads the options above; `default_families` is what --lines means when absent ("" for none).
inline LineOptions parse_line_options(const std::string& command, Args& args, const std::string& default_families) {
    LineOptions o;
    o.families = split_list(args.value("--lines").value_or(default_families));
    for (const auto& f : o.families)
        if (!family_available(f))
            throw UsageError(
                command + ": " +
                (detail::family_named(f) ? "'" + f + "' is not available yet" : "unknown line family '" + f + "'"));
    if (const auto v = args.value("--visibility")) {
        if (*v != "none" && *v != "raycast" && *v != "depth")
            throw UsageError(command + ": --visibility must be none, raycast or depth, got '" + *v + "'");
        o.visibility = *v;
    }
    if (const auto v = args.value("--device")) {
        if (*v != "cpu" && *v != "gpu") throw UsageError(command + ": --device must be cpu or gpu, got '" + *v + "'");
        o.device = *v;
    }
    if (o.device == "gpu")
        for (const auto& f : o.families)
            if (!gpu_family(f))
                throw UsageError(command +
                                 ": --device gpu computes silhouette, suggestive and suggestive_highlight, not '" + f +
                                 "' (choose with --lines, or use --device cpu)");
    if (const auto v = args.value("--hidden")) {
        if (*v == "none") o.hidden = render::HiddenLines::none;
        else if (*v == "dashed") o.hidden = render::HiddenLines::dashed;
        else if (*v == "faint") o.hidden = render::HiddenLines::faint;
        else throw UsageError(command + ": --hidden must be none, dashed or faint, got '" + *v + "'");
    }
    if (o.visibility == "none" && o.hidden != render::HiddenLines::none)
        throw UsageError(command + ": --hidden dashed or faint needs --visibility raycast or depth");
    if (const auto v = args.number<float>("--sug-thresh")) o.sug_thresh = *v;
    if (const auto v = args.number<float>("--sh-thresh")) o.sh_thresh = *v;
    if (const auto v = args.value("--sc-test")) {
        if (*v == "zahir") o.sc_rule = TestRule::nonnegative;
        else if (*v == "rtsc") o.sc_rule = TestRule::rtsc;
        else throw UsageError(command + ": --sc-test must be zahir or rtsc, got '" + *v + "'");
    }
    if (const auto v = args.number<float>("--ph-thresh")) o.ph_thresh = *v;
    if (const auto v = args.number<float>("--ridge-thresh")) o.ridge_thresh = *v;
    if (const auto v = args.number<float>("--ar-thresh")) o.ar_thresh = *v;
    if (const auto v = args.number<float>("--crease-angle")) o.crease_angle = *v;
    if (const auto v = args.value("--light")) o.light = glm::normalize(detail::parse_vec3(command + ": --light", *v));
    if (const auto v = args.value("--isophote-levels")) {
        o.isophote_levels.clear();
        for (const auto& level : split_list(*v))
            o.isophote_levels.push_back(detail::parse_numbers(command + ": --isophote-levels", level, 1, ',')[0]);
    }
    if (const auto v = args.value("--spline")) {
        if (*v != "none" && *v != "catmull-rom" && *v != "catmull-rom-uniform" && *v != "bspline")
            throw UsageError(command + ": --spline must be none, catmull-rom, catmull-rom-uniform or bspline, got '" +
                             *v + "'");
        o.spline = *v;
    }
    const auto positive = [&](const char* name, float& field, float lo, float hi) {
        if (const auto v = args.number<float>(name)) {
            if (!(*v >= lo && *v <= hi))
                throw UsageError(command + ": " + name + " must be from " + std::to_string(lo).substr(0, 4) + " to " +
                                 std::to_string(int(hi)));
            field = *v;
        }
    };
    positive("--line-spacing", o.spacing, 0.25f, 100.0f);
    // FAMILY:VALUE[/FAMILY:VALUE...]: `set` gets each built-in family's index, its value text and the item.
    const auto per_family = [&](const char* option, const std::string& text, std::string_view expects,
                                const auto& set) {
        for (const auto& item : split_list(text, '/')) {
            const auto colon = item.find(':');
            const auto family = detail::family_named(item.substr(0, colon));
            if (colon == std::string::npos || !family)
                throw UsageError(command + ": " + option + " expects " + std::string(expects) + ", got '" + item + "'");
            set(std::size_t(family->builtin), item.substr(colon + 1), item);
        }
    };
    if (const auto v = args.value("--line-width"); v && v->find(':') != std::string::npos) {
        per_family("--line-width", *v, "PX or FAMILY:PX[/FAMILY:PX...]",
                   [&](std::size_t k, const std::string& value, const std::string& item) {
                       const float w = detail::parse_numbers(command + ": --line-width", value, 1, ',')[0];
                       if (!(w >= 0.1f && w <= 100.0f))
                           throw UsageError(command + ": --line-width " + item + ": a width must be from 0.1 to 100");
                       o.widths[k] = w;
                   });
    } else {
        positive("--line-width", o.width, 0.1f, 100.0f);
    }
    positive("--taper", o.taper, 0.0f, 10000.0f);
    if (const auto v = args.value("--line-color")) {
        if (v->find(':') == std::string::npos) {
            o.colors.fill(detail::parse_color(command + ": --line-color", *v));
        } else {
            per_family("--line-color", *v, "FAMILY:R,G,B",
                       [&](std::size_t k, const std::string& value, const std::string&) {
                           o.colors[k] = detail::parse_color(command + ": --line-color", value);
                       });
        }
    }
    o.fade = args.flag("--fade");
    if (const auto v = args.value("--width-by")) {
        if (*v == "constant") o.width_by = render::WidthBy::constant;
        else if (*v == "depth") o.width_by = render::WidthBy::depth;
        else if (*v == "curvature") o.width_by = render::WidthBy::curvature;
        else throw UsageError(command + ": --width-by must be constant, depth or curvature, got '" + *v + "'");
    }
    if (const auto v = args.value("--cap")) {
        if (*v == "round") o.cap = render::Cap::round;
        else if (*v == "flat") o.cap = render::Cap::flat;
        else throw UsageError(command + ": --cap must be round or flat, got '" + *v + "'");
    }
    return o;
}

/// The families of `o` seen by `camera`, with the visibility it asks for when that is raycast. `s` is any
/// surface with curvature (static, or an animated one at its current time). An orthographic camera's lines use
/// its direction towards the viewer as v at every point (n.v, kr, Dw kr), the families go through
/// append_family (the frame extractor takes an eye point), depth is measured along that direction from the
/// camera's plane, and the rays of raycast visibility run parallel to it.
template <class S>
std::vector<Polyline> extract_lines(const S& s, const LineOptions& o, const render::Camera& camera) {
    LineView view;
    view.eye = camera.eye;
    const bool ortho = camera.ortho_height > 0.0f;
    const Vec3 towards_viewer = glm::normalize(camera.eye - camera.target);
    const Vec3 light = o.light ? *o.light : glm::normalize(view.eye - s.bounding_sphere().center);
    // Curvature-based view terms when a family needs curvature (so every family sees the same n.v), else n.v
    // alone.
    bool curvature = false;
    for (const auto& family : o.families) curvature |= family_needs_curvature(family);
    LineFamilyOptions fo;
    fo.sug_thresh = o.sug_thresh;
    fo.sc_rule = o.sc_rule;
    fo.sh_thresh = o.sh_thresh;
    fo.ph_thresh = o.ph_thresh;
    fo.ridge_thresh = o.ridge_thresh;
    fo.ar_thresh = o.ar_thresh;
    fo.crease_angle = o.crease_angle;
    fo.light = light;
    fo.isophote_levels = o.isophote_levels;
    // Silhouettes and suggestive lines through one FrameExtractor (view terms only where its lines are); the
    // other families from full view terms, computed only when one of them is asked for.
    const float fs = curvature ? s.feature_size() : 1.0f;
    std::vector<FrameFamily> frame_families;
    std::vector<std::size_t> frame_slot(o.families.size(), o.families.size());
    for (std::size_t i = 0; i < o.families.size() && !ortho; ++i)
        if (auto f = frame_family(o.families[i], fs, fo)) {
            frame_slot[i] = frame_families.size();
            frame_families.push_back(*f);
        }
    std::vector<std::vector<Polyline>> frame_lines;
    if (o.device == "gpu" && ortho)
        throw UsageError("--device gpu needs a perspective view (the GPU frame path takes an eye point)");
    if (!frame_families.empty() && o.device == "gpu")
        frame_lines = gpu_frame_lines(s, std::move(frame_families), curvature, view);
    else if (!frame_families.empty())
        FrameExtractor<>(std::move(frame_families)).with_curvature_terms(curvature).extract(s, view, frame_lines);
    std::optional<ViewTerms> terms;
    std::vector<Polyline> lines;
    for (std::size_t i = 0; i < o.families.size(); ++i) {
        if (frame_slot[i] < o.families.size()) {
            auto& more = frame_lines[frame_slot[i]];
            lines.insert(lines.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
            continue;
        }
        if (!terms && ortho) {
            terms.emplace();
            if (curvature)
                compute_view_terms_along(s.normals(), s.curvature(), s.curvature_derivatives(), towards_viewer,
                                         camera.eye, *terms);
            else compute_view_terms_along(s, towards_viewer, camera.eye, *terms);
        }
        if (!terms) terms = curvature ? s.view_terms(view.eye) : compute_view_terms(s, view);
        append_family(o.families[i], s, view, *terms, fo, lines);
    }
    if (ortho)
        for (auto& line : lines)
            for (auto& p : line.points) p.depth = glm::dot(camera.eye - p.position, towards_viewer);
    if (o.visibility == "raycast") {
        // Out of the bounding sphere from any point of the model, with room for the rays' start off the surface.
        if (ortho) RayCastVisibility(s).apply_parallel(s, towards_viewer, 3.0f * s.bounding_sphere().radius, lines);
        else RayCastVisibility(s).apply(s, view, lines);
    }
    return lines;
}

/// The stroke builder the options describe (a depth test when --visibility depth).
template <class S>
render::StrokeBuilder<> stroke_builder(const LineOptions& o, const S& s) {
    render::StrokeBuilder<> b;
    if (o.spline == "catmull-rom") b.curve.curve = render::CatmullRomCurve{0.5f};
    else if (o.spline == "catmull-rom-uniform") b.curve.curve = render::CatmullRomCurve{0.0f};
    else if (o.spline == "bspline") b.curve.curve = render::BSplineCurve{};
    else b.curve.curve = render::PolylineCurve{};
    b.stroke.cap = o.cap;
    b.spacing = o.spacing;
    b.style.width = o.width;
    b.style.family_widths = o.widths;
    b.style.colors = o.colors;
    b.style.fade = o.fade;
    b.style.feature_size = s.feature_size();
    b.style.taper = o.taper;
    b.style.width_by = o.width_by;
    b.style.hidden = o.hidden;
    if (o.visibility == "depth") b.depth_test = render::DepthTest{};
    return b;
}

}  // namespace zahir::cli
