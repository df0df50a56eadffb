#pragma once
// zahir lines: the line families and visibility modes the command offers, by name.

#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "zahir/contour/apparent_ridges.hpp"
#include "zahir/contour/edge_lines.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/ridges.hpp"
#include "zahir/contour/visibility.hpp"
#include "zahir/gl/egl_backend.hpp"
#include "zahir/render/depth_visibility.hpp"
#include "zahir/surface/static_surface.hpp"

namespace zahir::cli {

/// Thresholds and parameters of the families, in RTSC's units (feature size fs).
struct LineFamilyOptions {
    float sug_thresh = 0.01f;                  // suggestive contours, / fs^2
    TestRule sc_rule = TestRule::nonnegative;  // --sc-test: Zahir's test >= 0, or RTSC's test / n.v >= 0
    float sh_thresh = 0.02f;                   // suggestive highlights, / fs^2
    float ph_thresh = 0.04f;                   // principal highlights, / fs^2
    float ridge_thresh = 0.1f;                 // ridges and valleys, / fs
    float ar_thresh = 0.1f;                    // apparent ridges, / fs^2
    float crease_angle = 30.0f;
    Vec3 light{0.0f, 0.0f, 1.0f};
    std::vector<float> isophote_levels;
};

/// The families append_family draws.
inline bool family_available(const std::string& family) {
    return family == "silhouette" || family == "suggestive" || family == "suggestive_highlight" || family == "ridge" ||
           family == "valley" || family == "principal_highlight" || family == "boundary" || family == "crease" ||
           family == "isophote" || family == "apparent_ridge";
}

inline bool family_needs_curvature(const std::string& family) {
    return family == "suggestive" || family == "suggestive_highlight" || family == "ridge" || family == "valley" ||
           family == "principal_highlight" || family == "apparent_ridge";
}

/// The library's frame path (FrameExtractor: one sign pass, one face scan, view terms only where the lines are)
/// draws these families; the others go through append_family with the frame's view terms.
inline std::optional<FrameFamily> frame_family(const std::string& family, float feature_size,
                                               const LineFamilyOptions& o) {
    if (family == "silhouette") return Silhouette{};
    if (family == "suggestive") return SuggestiveContour{feature_size, o.sug_thresh, o.sc_rule};
    if (family == "suggestive_highlight") return SuggestiveHighlight{feature_size, o.sh_thresh, o.sc_rule};
    return std::nullopt;
}

/// Appends the polylines of one family (by its CLI and JSON name) for this view; UsageError for a name it
/// does not know.
template <class S>
void append_family(const std::string& family, const S& s, const LineView& view, const ViewTerms& terms,
                   const LineFamilyOptions& o, std::vector<Polyline>& lines) {
    const auto append = [&](std::vector<Polyline>&& more) {
        lines.insert(lines.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
    };
    const float fs = family_needs_curvature(family) ? s.feature_size() : 1.0f;
    if (family == "silhouette") {
        append(ContourExtractor<Silhouette>().extract(s, view, terms));
    } else if (family == "suggestive") {
        append(ContourExtractor<SuggestiveContour>(SuggestiveContour{fs, o.sug_thresh, o.sc_rule})
                   .extract(s, view, terms));
    } else if (family == "suggestive_highlight") {
        append(ContourExtractor<SuggestiveHighlight>(SuggestiveHighlight{fs, o.sh_thresh, o.sc_rule})
                   .extract(s, view, terms));
    } else if (family == "ridge") {
        append(ContourExtractor<Ridge>(Ridge{fs, o.ridge_thresh}).extract(s, view, terms));
    } else if (family == "valley") {
        append(ContourExtractor<Valley>(Valley{fs, o.ridge_thresh}).extract(s, view, terms));
    } else if (family == "principal_highlight") {
        append(ContourExtractor<PrincipalHighlight>(PrincipalHighlight{fs, o.ph_thresh}).extract(s, view, terms));
    } else if (family == "apparent_ridge") {
        append(ContourExtractor<ApparentRidge>(ApparentRidge{fs, o.ar_thresh}).extract(s, view, terms));
    } else if (family == "boundary") {
        append(boundary_lines(s, terms));
    } else if (family == "crease") {
        append(crease_lines(s, terms, o.crease_angle));
    } else if (family == "isophote") {
        for (const float level : o.isophote_levels)
            append(ContourExtractor<Isophote>(Isophote{o.light, level}).extract(s, view, terms));
    } else {
        bool known = false;
        for (const auto& [f, text] : line_family_names) known |= text == family;
        throw UsageError("lines: " +
                         (known ? "'" + family + "' is not available yet" : "unknown line family '" + family + "'"));
    }
}

/// Marks the lines' visibility: ray casting against the mesh, or the depth buffer of the mesh rendered
/// offscreen (EGL) with `camera` at width x height (render::DepthBufferVisibility, for the points a JSON file
/// lists; strokes drawn to SVG or PNG are depth-tested per sample by the stroke builder instead).
template <class S>
void apply_visibility(const std::string& mode, const S& s, const LineView& view, const render::Camera& camera,
                      int width, int height, std::vector<Polyline>& lines) {
    if (mode == "raycast") {
        RayCastVisibility(s).apply(s, view, lines);
    } else if (mode == "depth") {
        std::optional<gl::EglBackend> backend;
        try {
            backend.emplace();
        } catch (const gl::ContextError& e) {
            throw UsageError(std::string("cannot render: ") + e.what() +
                             " (lines --visibility depth needs an OpenGL context; raycast does not)");
        }
        render::View rv;
        rv.camera = camera;
        rv.width = width;
        rv.height = height;
        render::DepthBufferVisibility<gl::EglBackend>(*backend, s, rv).apply(s, view, lines);
    }
}

}  // namespace zahir::cli
