// A line family of the user's own is named by its type (issue 18): its name and colour travel with its lines into
// SVG, JSON and strokes, it sorts after the built-ins, and it is never mistaken for a built-in of the same name.

#include <doctest/doctest.h>

#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "zahir/contour/contour_extractor.hpp"
#include "zahir/io/lines_json.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/render/camera.hpp"
#include "zahir/render/strokes.hpp"
#include "zahir/render/svg.hpp"
#include "zahir/surface/static_surface.hpp"

namespace {

using namespace zahir;

// The curve where the sphere turns away from the eye at acos(0.3): a ring inside the silhouette.
struct Slant {
    static constexpr LineFamily family{"slant", 0x2060c0};
    static constexpr bool cull_back_faces = false;
    template <class S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        for (std::size_t v = 0; v < out.size(); ++v) out[v] = terms.ndotv[v] - 0.3f;
    }
};

std::vector<Polyline> slant_and_silhouette(const StaticSurface& s, const LineView& view) {
    const ViewTerms terms = compute_view_terms(s, view);
    auto lines = ContourExtractor<Slant>{}.extract(s, view, terms);
    for (auto& l : ContourExtractor<Silhouette>{}.extract(s, view, terms)) lines.push_back(std::move(l));
    return lines;
}

}  // namespace

TEST_CASE("LineFamily: a user's family is its own, after the built-ins") {
    constexpr LineFamily mine{"ridge", 0x123456};  // a user's family that happens to be called "ridge"
    static_assert(!(mine == LineFamily::ridge));
    static_assert(LineFamily::silhouette < LineFamily::apparent_ridge);
    static_assert(LineFamily::apparent_ridge < Slant::family);  // every built-in before every user family
    static_assert(LineFamily{"alpha"} < LineFamily{"beta"});
    static_assert(Slant::family == LineFamily{"slant", 0x000000});  // the colour is a default, not the identity
    CHECK(name(Slant::family) == "slant");
    const Vec3 c = Slant::family.color();
    CHECK(c.r == doctest::Approx(0x20 / 255.0f));
    CHECK(c.g == doctest::Approx(0x60 / 255.0f));
    CHECK(c.b == doctest::Approx(0xc0 / 255.0f));
}

TEST_CASE("A user's family names its lines in SVG, JSON and strokes") {
    const StaticSurface s(mesh::icosphere(3));
    const LineView view{Vec3(0, 0, 3), {}};
    const auto lines = slant_and_silhouette(s, view);
    std::size_t slant = 0;
    for (const auto& l : lines)
        if (l.family == Slant::family) ++slant;
    REQUIRE(slant > 0);
    CHECK(slant < lines.size());

    render::Camera camera;
    camera.eye = view.eye;
    const glm::mat4 vp = camera.projection(1.0f) * camera.view();
    std::ostringstream svg;
    io::write_lines_svg(svg, lines, vp, 200, 200);
    const std::string text = svg.str();
    const auto slant_group = text.find("<g id=\"slant\" fill=\"none\" stroke=\"#2060c0\"");
    const auto silhouette_group = text.find("<g id=\"silhouette\" fill=\"none\" stroke=\"#000000\"");
    REQUIRE(slant_group != std::string::npos);
    REQUIRE(silhouette_group != std::string::npos);
    CHECK(silhouette_group < slant_group);  // built-ins first

    std::ostringstream json;
    io::write_lines_json(json, lines, view.eye, s.feature_size(), s.bounding_sphere());
    CHECK(json.str().find("\"slant\"") != std::string::npos);
    CHECK(json.str().find("\"silhouette\"") != std::string::npos);

    // The stroke style draws it in its own colour; the built-ins keep the style's (overridable) table.
    render::AttributeStyle style;
    style.colors[std::size_t(LineFamily::silhouette.builtin)] = Vec3(1, 0, 0);
    for (const auto& l : lines) {
        const auto p = style.control(l, l.points.front(), 1.0f);
        if (l.family == Slant::family) CHECK(p.color == Slant::family.color());
        else CHECK(p.color == Vec3(1, 0, 0));
    }
}
