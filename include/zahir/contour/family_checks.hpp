#pragma once
// Named checks of the contour concepts (line families, frame families, crossings, visibility policies), as Eigen's
// named static assertions: where a family type is first used (ContourExtractor::extract, FrameExtractor), a
// static_assert per member says which one is missing and of which concept, instead of "no matching function" or a
// constraint trace that names the member only with -fconcepts-diagnostics-depth=3.

#include <concepts>
#include <span>
#include <string_view>
#include <type_traits>
#include <variant>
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

/// Checks F against FrameFunction (contour/functions.hpp), the door of the frame path, one static_assert per member.
/// Always true: the assertions are the check.
template <class F>
consteval bool check_frame_function() {
    static_assert(
        requires {
            { F::family } -> std::convertible_to<LineFamily>;
        },
        "zahir::FrameFunction: the family type has no `static constexpr LineFamily family` (which lines it draws, "
        "and their default style)");
    static_assert(
        requires {
            { F::cull_back_faces } -> std::convertible_to<bool>;
        },
        "zahir::FrameFunction: the family type has no `static constexpr bool cull_back_faces` (whether faces with "
        "no corner towards the eye are skipped)");
    static_assert(
        requires { typename std::integral_constant<SignSource, F::sign_source>; },
        "zahir::FrameFunction: the family type has no `static constexpr SignSource sign_source` (where the face "
        "scan reads its value's sign: SignSource::value, or ndotv / kr_sin2 when the value has that sign)");
    static_assert(
        requires(const F& f, const VertexViewTerms& t) {
            { f.value_at(t) } -> std::convertible_to<float>;
        },
        "zahir::FrameFunction: the family type has no member `float value_at(const VertexViewTerms& t) const` "
        "(its value at a vertex from t.ndotv, and t.kr and t.dwkr with needs_curvature; the line is its zero set)");
    if constexpr (
        requires { &F::test_at; } || requires { &F::test; })
        static_assert(
            requires(const F& f, const VertexViewTerms& t) {
                { f.test_at(t) } -> std::convertible_to<float>;
            },
            "zahir::FilteredSignPassFunction: a frame family's test is named `float test_at(const VertexViewTerms& "
            "t) const` (the line kept where it is >= 0)");
    if constexpr (requires { typename std::integral_constant<SignSource, F::sign_source>; })
        static_assert(F::sign_source != SignSource::kr_sin2 || needs_curvature<F>,
                      "zahir::FrameFunction: a family with sign_source SignSource::kr_sin2 reads kr: it needs "
                      "`static constexpr bool needs_curvature = true`");
    return true;
}

template <class T>
inline constexpr bool is_variant = false;
template <class... Ts>
inline constexpr bool is_variant<std::variant<Ts...>> = true;

/// Checks the family set of a FrameExtractor: one FrameFunction type, or a std::variant of them (each checked).
template <class Families>
consteval bool check_frame_families() {
    if constexpr (is_variant<Families>)
        return []<class... Fs>(std::variant<Fs...>*) {
            return (check_frame_function<Fs>() && ...);
        }(static_cast<Families*>(nullptr));
    else return check_frame_function<Families>();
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
