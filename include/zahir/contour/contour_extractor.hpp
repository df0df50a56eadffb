#pragma once
// ContourExtractor: one family's lines for a view, from its per-vertex function (zero set) or its segments,
// through a visibility policy.

#include <span>
#include <utility>
#include <vector>

#include "zahir/contour/family_checks.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/contour/functions.hpp"
#include "zahir/contour/gradients.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/contour/zero_set.hpp"

namespace zahir {

/// Visibility policies mark each point's `visible` (and `invisibility`); see contour/visibility.hpp.
template <class V, class S>
concept VisibilityPolicy = requires(const V& vis, const S& s, const LineView& view, std::vector<Polyline>& lines) {
    vis.apply(s, view, lines);
};

/// Every point visible: the lines as the mesh has them, occluded or not.
struct NoVisibility {
    template <class S>
    void apply(const S&, const LineView&, std::vector<Polyline>&) const {}
};

/// Extracts one family: `Function` says what (silhouette, suggestive...), `Crossing` where on an edge,
/// `Visibility` what can be seen. Several extractors share one ViewTerms per view.
template <class Function, class Crossing = LinearCrossing, class Visibility = NoVisibility>
class ContourExtractor {
    static_assert(detail::check_zero_crossing<Crossing>());  // names what the crossing type lacks

public:
    explicit ContourExtractor(Function function = {}, Crossing crossing = {}, Visibility visibility = {})
        : function_(std::move(function)), crossing_(std::move(crossing)), visibility_(std::move(visibility)) {}

    template <TopologicalSurface S>
    std::vector<Polyline> extract(const S& surface, const LineView& view, const ViewTerms& terms) const {
        static_assert(detail::check_line_family<Function, S>());  // names the missing member, if one is
        static_assert(detail::check_visibility_policy<Visibility, S>());
        std::vector<Polyline> lines;
        if constexpr (SegmentFamily<Function, S>) lines = function_.lines(surface, terms);
        else lines = zero_set(surface, view, terms);
        visibility_.apply(surface, view, lines);
        return lines;
    }

    /// Without view terms: the frame path (n.v, kr and D_w kr only where the lines are; see FrameExtractor) for
    /// a FrameFunction (built-in or yours) with a linear crossing, else the full view terms (with curvature when the
    /// family needs it). Extract several families of one view with one FrameExtractor, or from one ViewTerms.
    template <TopologicalSurface S>
    std::vector<Polyline> extract(const S& surface, const LineView& view) const {
        static_assert(detail::check_line_family<Function, S>());
        static_assert(detail::check_visibility_policy<Visibility, S>());
        if constexpr (FrameFunction<Function> && !HermiteZeroCrossing<Crossing>) {
            detail::extract_frame(surface, view, std::span<const Function>(&function_, 1), crossing_, frame_scratch_,
                                  frame_out_);
            std::vector<Polyline> lines = std::move(frame_out_[0]);
            visibility_.apply(surface, view, lines);
            return lines;
        } else if constexpr (needs_curvature<Function> && requires { surface.view_terms(view.eye); }) {
            return extract(surface, view, surface.view_terms(view.eye));
        } else {
            return extract(surface, view, compute_view_terms(surface, view));
        }
    }

    const Function& function() const { return function_; }

private:
    template <TopologicalSurface S>
    std::vector<Polyline> zero_set(const S& surface, const LineView& view, const ViewTerms& terms) const {
        const std::size_t nv = surface.positions().size();
        values_.resize(nv);
        function_.values(surface, terms, std::span<float>(values_));
        ZeroSetInput in{surface.positions(),
                        surface.normals(),
                        surface.triangles(),
                        surface.face_neighbors(),
                        values_,
                        {},
                        terms.ndotv,
                        view.eye,
                        Function::cull_back_faces,
                        Function::family,
                        {},
                        test_rule_of(function_)};
        if constexpr (FilteredContourFunction<Function, S>) {
            tests_.resize(nv);
            function_.tests(surface, terms, std::span<float>(tests_));
            in.tests = tests_;
        }
        if constexpr (HermiteZeroCrossing<Crossing>) {
            detail::vertex_gradients(surface.positions(), surface.triangles(), values_, gradients_);
            in.gradients = gradients_;
        }
        return extract_zero_set(in, crossing_, scratch_);
    }

    [[no_unique_address]] Function function_;
    [[no_unique_address]] Crossing crossing_;
    [[no_unique_address]] Visibility visibility_;
    // Scratch reused between frames (an extractor is not shared between threads).
    mutable std::vector<float> values_, tests_;
    mutable std::vector<Vec3> gradients_;
    mutable ZeroSetScratch scratch_;
    mutable FrameScratch frame_scratch_;
    mutable std::vector<std::vector<Polyline>> frame_out_;
};

}  // namespace zahir
