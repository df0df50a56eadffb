// A line family of your own, extracted like the built-in ones and drawn to SVG with hidden parts left out.
//
//   custom_family MESH OUT.svg
//
// Two families, each a small policy type:
// - AngleContour: the zero set of n.v - c, the curve where the surface turns away from the eye at angle
//   acos(c) (c = 0 is the silhouette; c > 0 draws an inner outline at a fixed slant). Its value at a vertex is a
//   function of that vertex's n.v (a zahir::FrameFunction), so it goes through the frame path beside the built-in
//   silhouette: FrameExtractor makes one pass of signs over the vertices and one scan of the faces for both, and
//   computes n.v again only at the corners of the faces the lines cross.
// - ParabolicLines: the zero set of Gaussian curvature k1 k2 on front faces, where the surface changes from
//   convex to saddle-shaped (Koenderink's parabolic lines), from the surface's cached curvature: its values read
//   the surface itself, so it is a zahir::ContourFunction, extracted by ContourExtractor from per-vertex values.
// A family states its value, whether back faces are culled, and its own name and stroke colour (a
// zahir::LineFamily: the SVG group id, the JSON "type"). The extractors find the zero crossings on edges and chain
// them through each face's neighbours; the visibility policy then marks what the eye sees.

#include <cstdio>
#include <exception>
#include <span>
#include <variant>
#include <vector>

#include <zahir/contour/extractor.hpp>
#include <zahir/contour/ridges.hpp>  // CurvedSurface: a surface with cached curvature
#include <zahir/contour/visibility.hpp>
#include <zahir/io/load.hpp>
#include <zahir/render/camera.hpp>
#include <zahir/render/svg.hpp>

struct AngleContour {
    static constexpr zahir::LineFamily family{"angle_contour", 0x2060c0};  // its name and default colour
    static constexpr bool cull_back_faces = false;
    // Where the face scan reads the sign of the value: from value_at itself, at every vertex.
    static constexpr zahir::SignSource sign_source = zahir::SignSource::value;
    float c = 0.3f;

    float value_at(const zahir::VertexViewTerms& t) const { return t.ndotv - c; }
};

struct ParabolicLines {
    static constexpr zahir::LineFamily family{"parabolic", 0xa04010};
    static constexpr bool cull_back_faces = true;

    template <zahir::CurvedSurface S>
    void values(const S& s, const zahir::ViewTerms&, std::span<float> out) const {
        const zahir::PrincipalCurvatures& k = s.curvature();
        for (std::size_t v = 0; v < out.size(); ++v) out[v] = k.k1[v] * k.k2[v];
    }
};

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s MESH OUT.svg\n", argv[0]);
        return 2;
    }
    try {
        const zahir::io::LoadedSurface loaded = zahir::io::load_surface(argv[1]);
        const zahir::StaticSurface& s = loaded.surface;
        const int width = 600, height = 600;
        const zahir::render::Camera camera = zahir::render::frame_sphere(s.bounding_sphere(), 1.0f, 210.0f, 15.0f);
        const zahir::LineView view{camera.eye, {}};

        // Visibility is a policy too: rays from each line point to the eye, against the surface's BVH.
        const zahir::RayCastVisibility visibility(s);
        std::vector<zahir::Polyline> lines;
        const auto add = [&](std::vector<zahir::Polyline> more) {
            visibility.apply(s, view, more);
            for (auto& l : more) lines.push_back(std::move(l));
        };
        // The built-in silhouette and yours through one frame path: one list of lines per family, in order.
        using Families = std::variant<zahir::Silhouette, AngleContour>;
        const zahir::FrameExtractor<zahir::LinearCrossing, Families> frame({zahir::Silhouette{}, AngleContour{0.3f}});
        for (auto& family : frame.extract(s, view)) add(std::move(family));
        // A family whose values read the surface: per-vertex values over the view terms (n.v at every vertex).
        const zahir::ViewTerms terms = zahir::compute_view_terms(s, view);
        add(zahir::ContourExtractor<ParabolicLines>().extract(s, view, terms));

        std::size_t points = 0;
        for (const auto& l : lines) points += l.points.size();
        const glm::mat4 vp = camera.projection(1.0f) * camera.view();
        zahir::io::write_lines_svg(argv[2], lines, vp, width, height);
        std::printf("%s: %zu polylines, %zu points -> %s\n", argv[1], lines.size(), points, argv[2]);
        return lines.empty() ? 1 : 0;
    } catch (const zahir::LoadError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", argv[2], e.what());
        return 1;
    }
}
