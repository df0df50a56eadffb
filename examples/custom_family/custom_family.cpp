// A line family of your own, extracted like the built-in ones and drawn to SVG with hidden parts left out.
//
//   custom_family MESH OUT.svg
//
// Two families, each a small policy type that the ContourExtractor template takes:
// - AngleContour: the zero set of n.v - c, the curve where the surface turns away from the eye at angle
//   acos(c) (c = 0 is the silhouette; c > 0 draws an inner outline at a fixed slant).
// - ParabolicLines: the zero set of Gaussian curvature k1 k2 on front faces, where the surface changes from
//   convex to saddle-shaped (Koenderink's parabolic lines), from the surface's cached curvature.
// A family states its values per vertex, whether back faces are culled, and its own name and stroke colour (a
// zahir::LineFamily: the SVG group id, the JSON "type"). ContourExtractor then finds the zero
// crossings on edges, chains them through each face's neighbours and applies the visibility policy.

#include <cstdio>
#include <exception>
#include <span>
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
    float c = 0.3f;

    template <zahir::Surface S>
    void values(const S&, const zahir::ViewTerms& terms, std::span<float> out) const {
        for (std::size_t v = 0; v < out.size(); ++v) out[v] = terms.ndotv[v] - c;
    }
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
        const zahir::ViewTerms terms = zahir::compute_view_terms(s, view);  // n.v at every vertex, for this eye

        // Visibility is a policy too: rays from each line point to the eye, against the surface's BVH.
        const zahir::RayCastVisibility visibility(s);
        std::vector<zahir::Polyline> lines;
        const auto add = [&](std::vector<zahir::Polyline> more) {
            for (auto& l : more) lines.push_back(std::move(l));
        };
        add(zahir::ContourExtractor<zahir::Silhouette, zahir::LinearCrossing, zahir::RayCastVisibility>({}, {},
                                                                                                        visibility)
                .extract(s, view, terms));
        add(zahir::ContourExtractor<AngleContour, zahir::LinearCrossing, zahir::RayCastVisibility>(AngleContour{0.3f},
                                                                                                   {}, visibility)
                .extract(s, view, terms));
        add(zahir::ContourExtractor<ParabolicLines, zahir::LinearCrossing, zahir::RayCastVisibility>({}, {}, visibility)
                .extract(s, view, terms));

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
