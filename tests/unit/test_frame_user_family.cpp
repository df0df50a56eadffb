// Families of a user's own through the frame path (issue 18: "any SignPassFunction the user writes goes through the
// frame path"): a copy of Silhouette written from contour/functions.hpp's FrameFunction alone gives the built-in's
// segments bit for bit, with the sign pass's n.v bit (SignSource::ndotv) or with its own value's sign
// (SignSource::value); a copy of SuggestiveContour with its own sign gives the built-in's; the zero set of n.v - c
// gives ContourExtractor's lines over the full view terms, alone or beside the built-ins, on any thread count.

#include <doctest/doctest.h>

#include <algorithm>
#include <span>
#include <stdexcept>
#include <variant>
#include <vector>

#include "support.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// The silhouette as a user writes it: the zero set of n.v, its sign the sign pass's n.v bit.
struct UserSilhouette {
    static constexpr LineFamily family = LineFamily::silhouette;
    static constexpr bool cull_back_faces = false;
    static constexpr SignSource sign_source = SignSource::ndotv;
    float value_at(const VertexViewTerms& t) const { return t.ndotv; }
    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        std::copy(terms.ndotv.begin(), terms.ndotv.end(), out.begin());
    }
};

/// The same, its sign bits from value_at at every vertex.
struct UserSilhouetteOwnSign : UserSilhouette {
    static constexpr SignSource sign_source = SignSource::value;
};

/// Suggestive contours as a user writes them (value kr sin^2 theta, the test of SuggestiveContour), with the sign
/// of their own value: the curvature path of the value bits.
struct UserSuggestive {
    static constexpr LineFamily family = LineFamily::suggestive;
    static constexpr bool cull_back_faces = true;
    static constexpr bool needs_curvature = true;
    static constexpr SignSource sign_source = SignSource::value;
    SuggestiveContour builtin;
    float value_at(const VertexViewTerms& t) const { return builtin.value_at(t); }
    float test_at(const VertexViewTerms& t) const { return builtin.test_at(t); }
};

/// The zero set of n.v - c (examples/custom_family's AngleContour), for both paths.
struct UserAngle {
    static constexpr LineFamily family{"user_angle", 0x2060c0};
    static constexpr bool cull_back_faces = false;
    static constexpr SignSource sign_source = SignSource::value;
    float c = 0.3f;
    float value_at(const VertexViewTerms& t) const { return t.ndotv - c; }
    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        for (std::size_t v = 0; v < out.size(); ++v) out[v] = value_at(VertexViewTerms{terms.ndotv[v], 0.0f, 0.0f});
    }
};

static_assert(FrameFunction<UserSilhouette> && FrameFunction<UserSuggestive> && FrameFunction<UserAngle>);
static_assert(detail::check_frame_families<std::variant<Silhouette, UserAngle>>());

/// Four of the benchmarks' 16-view orbit (3 radii away, 15 degrees up): cheap in Debug and ASan.
std::vector<LineView> user_family_eyes(const StaticSurface& s) {
    const auto orbit = bench::orbit_views(s.bounding_sphere());
    return {orbit[0], orbit[5], orbit[10], orbit[15]};
}

const StaticSurface& user_family_spot() {
    static const StaticSurface s = io::load_surface(test::bundled_data("spot/spot_triangulated.obj")).surface;
    return s;
}

}  // namespace

TEST_CASE("Frame path: a user's copy of Silhouette gives the built-in's segments bit for bit") {
    const StaticSurface torus(test::jittered_torus(48, 36));
    for (const StaticSurface* s : {&torus, &user_family_spot()}) {
        const FrameExtractor<> builtin({Silhouette{}});
        const FrameExtractor<LinearCrossing, UserSilhouette> yours({UserSilhouette{}});
        const FrameExtractor<LinearCrossing, UserSilhouetteOwnSign> own_sign({UserSilhouetteOwnSign{}});
        std::size_t points = 0;
        for (const LineView& view : user_family_eyes(*s)) {
            const auto a = builtin.extract(*s, view), b = yours.extract(*s, view), c = own_sign.extract(*s, view);
            const auto bits = test::line_bits(a[0]);
            CHECK(bits == test::line_bits(b[0]));
            CHECK(bits == test::line_bits(c[0]));
            // ContourExtractor without view terms takes the same door.
            CHECK(bits == test::line_bits(ContourExtractor<UserSilhouetteOwnSign>().extract(*s, view)));
            points += count_points(a[0]);
        }
        CHECK(points > 100);  // not vacuous
    }
}

TEST_CASE("Frame path: a user family with its own sign and curvature gives the built-in's lines") {
    const StaticSurface& s = user_family_spot();
    const float fs = s.feature_size();
    const FrameExtractor<> builtin({SuggestiveContour{fs}});
    const FrameExtractor<LinearCrossing, UserSuggestive> yours({UserSuggestive{SuggestiveContour{fs}}});
    std::size_t points = 0;
    for (const LineView& view : user_family_eyes(s)) {
        const auto a = builtin.extract(s, view), b = yours.extract(s, view);
        CHECK(test::line_bits(a[0]) == test::line_bits(b[0]));
        points += count_points(a[0]);
    }
    CHECK(points > 20);
}

TEST_CASE(
    "Frame path: the zero set of n.v - c beside the built-ins, as ContourExtractor gives it, on 1 and 2 threads") {
    const StaticSurface& s = user_family_spot();
    const float tol = 1e-6f * s.bounding_sphere().radius;  // check_same_lines' allowance for compiler contexts
    using Families = std::variant<Silhouette, UserAngle, SuggestiveContour>;
    const std::vector<Families> families{Silhouette{}, UserAngle{0.3f}, SuggestiveContour{s.feature_size()},
                                         UserAngle{-0.2f}};
    FrameExtractor<LinearCrossing, Families> one(families), two(families);
    one.threads(1), two.threads(2);
    std::size_t points = 0;
    for (const LineView& view : user_family_eyes(s)) {
        const auto a = one.extract(s, view), b = two.extract(s, view);
        REQUIRE(a.size() == 4);
        for (std::size_t k = 0; k < 4; ++k) CHECK(test::line_bits(a[k]) == test::line_bits(b[k]));
        const ViewTerms terms = compute_view_terms(s, view);
        test::check_same_lines(a[1], ContourExtractor<UserAngle>(UserAngle{0.3f}).extract(s, view, terms), tol);
        test::check_same_lines(a[3], ContourExtractor<UserAngle>(UserAngle{-0.2f}).extract(s, view, terms), tol);
        test::check_same_lines(a[0], ContourExtractor<Silhouette>().extract(s, view, terms), tol);
        CHECK(test::line_bits(a[2]) ==
              test::line_bits(FrameExtractor<>({SuggestiveContour{s.feature_size()}}).extract(s, view)[0]));
        points += count_points(a[1]) + count_points(a[3]);
        for (const Polyline& l : a[1]) CHECK(l.family == UserAngle::family);
    }
    CHECK(points > 100);
}

TEST_CASE("Frame path: more families with SignSource::value than the sign byte holds is one clear error") {
    const StaticSurface s(test::icosphere(2));
    const FrameExtractor<LinearCrossing, UserAngle> five(std::vector<UserAngle>(5));
    CHECK(five.extract(s, LineView{}).size() == 5);
    const FrameExtractor<LinearCrossing, UserAngle> six(std::vector<UserAngle>(6));
    CHECK_THROWS_WITH_AS(six.extract(s, LineView{}), doctest::Contains("more than 5 families with SignSource::value"),
                         std::invalid_argument);
}
