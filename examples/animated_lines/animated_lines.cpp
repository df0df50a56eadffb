// Lines on a moving surface: an MD2 character (keyframes) or a skinned glTF (Fox, CesiumMan) stepped through
// time, its silhouettes and suggestive contours extracted anew at every frame, one SVG a frame.
//
//   animated_lines MODEL.md2|MODEL.glb|MODEL.gltf OUT_PREFIX [FRAMES [SECONDS]]
//
// Both surface kinds model the same concept: set_time(t) deforms the mesh on the CPU, after which positions,
// normals and curvature are those of the mesh at t, so every algorithm (here the frame extractor) runs on it
// unchanged. The camera stays where it framed the first frame.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <zahir/contour/extractor.hpp>
#include <zahir/contour/visibility.hpp>
#include <zahir/io/gltf.hpp>
#include <zahir/io/md2.hpp>
#include <zahir/render/camera.hpp>
#include <zahir/render/svg.hpp>
#include <zahir/surface/keyframe_surface.hpp>

template <class S>
int draw_frames(S& surface, const std::string& prefix, int frames, double seconds) {
    surface.set_time(0.0);
    zahir::BoundingSphere sphere = surface.bounding_sphere();
    sphere.radius *= 1.2f;  // room for the motion
    const zahir::render::Camera camera = zahir::render::frame_sphere(sphere, 1.0f, 60.0f, 10.0f);
    const glm::mat4 vp = camera.projection(1.0f) * camera.view();
    const zahir::LineView view{camera.eye, {}};
    for (int i = 0; i < frames; ++i) {
        surface.set_time(seconds * i / frames);
        // Made per frame: the feature size (the suggestive threshold's unit) and the ray-cast BVH follow the
        // deformed mesh.
        const zahir::FrameExtractor<> extract({zahir::Silhouette{}, zahir::SuggestiveContour{surface.feature_size()}});
        const zahir::RayCastVisibility visibility(surface);
        std::vector<zahir::Polyline> lines;
        for (auto& family : extract.extract(surface, view)) {
            visibility.apply(surface, view, family);
            for (auto& l : family) lines.push_back(std::move(l));
        }
        char name[32];
        std::snprintf(name, sizeof name, "_%03d.svg", i);
        zahir::io::write_lines_svg(prefix + name, lines, vp, 480, 480);
        std::printf("t = %.3f s: %zu polylines -> %s%s\n", seconds * i / frames, lines.size(), prefix.c_str(), name);
        if (lines.empty()) return 1;
    }
    return 0;
}

int main(int argc, char** argv) {
    if (argc < 3 || argc > 5) {
        std::fprintf(stderr, "usage: %s MODEL.md2|MODEL.glb|MODEL.gltf OUT_PREFIX [FRAMES [SECONDS]]\n", argv[0]);
        return 2;
    }
    const std::filesystem::path model = argv[1];
    const int frames = argc > 3 ? std::atoi(argv[3]) : 8;
    const double seconds = argc > 4 ? std::atof(argv[4]) : 1.0;
    if (frames < 1 || frames > 10000 || !(seconds >= 0.0 && seconds < 1e6)) {
        std::fprintf(stderr, "FRAMES must be 1-10000 and SECONDS 0-1e6\n");
        return 2;
    }
    try {
        if (model.extension() == ".md2") {
            zahir::KeyframeSurface<> surface(zahir::io::load_md2(model).model);
            return draw_frames(surface, argv[2], frames, seconds);
        }
        auto surface = zahir::io::load_skinned_surface(model);
        return draw_frames(surface, argv[2], frames, seconds);
    } catch (const zahir::LoadError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
        return 1;
    }
}
