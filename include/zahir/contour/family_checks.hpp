#pragma once
// Named checks of the contour concepts (line families, crossings, visibility policies), as Eigen's named static
// assertions: where a family type is first used (ContourExtractor::extract), a static_assert per member says which one
// is missing and of which concept, instead of "no matching function" or a constraint trace that names the member only
// with -fconcepts-diagnostics-depth=3.

#include <concepts>
#include <span>
#include <string_view>
#include <vector>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"
#include "zahir/contour/view.hpp"

namespace zahir::detail {

/// A family's name is an SVG id and a JSON string the CLI reads back: letters, digits, '_' and '-', not empty.
constexpr bool valid_family_name(std::string_view name) {
    if (name.empty()) return false;
    for (const char c : name)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
            return false;
    return true;
}

/// Checks F against ContourFunction<F, S> (or SegmentFamily<F, S> when F has a `lines` member, which is how a
/// segment family is told apart), one static_assert per member. Always true: the assertions are the check.
template <class F, class S>
consteval bool check_line_family() {
    static_assert(
        requires {
            { F::family } -> std::convertible_to<LineFamily>;
        },
        "zahir::ContourFunction / SegmentFamily: the family type has no `static constexpr LineFamily "
        "family` (which lines it draws, and their default style)");
    if constexpr (requires {
                      { F::family } -> std::convertible_to<LineFamily>;
                  })
        static_assert(valid_family_name(LineFamily(F::family).name),
                      "zahir::LineFamily: a family's name must be letters, digits, '_' or '-' (it is an SVG id and a "
                      "JSON string)");
    if constexpr (requires(const F& f, const S& s, const ViewTerms& t) { f.lines(s, t); }) {
        static_assert(
            requires(const F& f, const S& s, const ViewTerms& t) {
                { f.lines(s, t) } -> std::same_as<std::vector<Polyline>>;
            },
            "zahir::SegmentFamily: `lines(const S&, const ViewTerms&) const` must return "
            "std::vector<Polyline>");
    } else {
        static_assert(
            requires {
                { F::cull_back_faces } -> std::convertible_to<bool>;
            },
            "zahir::ContourFunction: the function type has no `static constexpr bool cull_back_faces` "
            "(whether faces with no corner towards the eye are skipped)");
        static_assert(
            requires(const F& f, const S& s, const ViewTerms& t, std::span<float> out) { f.values(s, t, out); },
            "zahir::ContourFunction: the function type has no member `void values(const S& surface, const "
            "ViewTerms& terms, std::span<float> out) const` (one value per vertex; its zero set is the "
            "line). A segment family has `lines(surface, terms)` instead");
        if constexpr (
            requires { &F::test; } || requires { &F::test_values; })
            static_assert(
                requires(const F& f, const S& s, const ViewTerms& t, std::span<float> out) { f.tests(s, t, out); },
                "zahir::FilteredContourFunction: a test is named `tests(const S&, const ViewTerms&, "
                "std::span<float>) const` (one value per vertex, the line kept where >= 0)");
    }
    return true;
}

/// Checks Z against ZeroCrossing: a call giving t in [0, 1] from the two end values (or with their derivatives).
template <class Z>
consteval bool check_zero_crossing() {
    static_assert(ZeroCrossing<Z>,
                  "zahir::ZeroCrossing: the crossing type has no `float operator()(float fa, float fb) const` (where "
                  "on an edge the zero lies, t in [0, 1] from a to b), nor the Hermite form `float operator()(float "
                  "fa, float fb, float da, float db) const`");
    return true;
}

/// Checks V against VisibilityPolicy for surfaces of type S.
template <class V, class S>
consteval bool check_visibility_policy() {
    static_assert(
        requires(const V& v, const S& s, const LineView& view, std::vector<Polyline>& lines) {
            v.apply(s, view, lines);
        },
        "zahir::VisibilityPolicy: the visibility type has no member `void apply(const S& surface, const "
        "LineView& view, std::vector<Polyline>& lines) const` (it sets each point's `visible`)");
    return true;
}

}  // namespace zahir::detail
