// Per-frame line extraction cost over several views, on a torus of about 100k and 1M faces, one and two threads:
// `silhouette_frame` is silhouettes chained (ContourExtractor<Silhouette> without view terms: the frame path);
// `frame` (the measure, RTSC's loop) is silhouettes and suggestive contours chained, through the
// library's FrameExtractor: one sign pass over the vertices (position, normal, d1, k1, k2: 44 bytes per vertex),
// one scan of the triangles (12 bytes per face), n.v, kr and Dw kr only at the vertices of crossed faces.
// `frame_generic` is the same lines from the full view terms (n.v, kr, Dw kr at every vertex, reading 72 bytes
// per vertex), as before the frame path. `frame_phase` times the frame's three phases apart. The floor is those
// bytes at the triad bandwidth. `scan_frame/MESH` is `frame` on real meshes (and the 1M-face torus) over
// the 16-view orbit that issue 16 compared with RTSC.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bandwidth.hpp"
#include "zahir/bench/orbit.hpp"
#include "zahir/bench/shared_meshes.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/io/load.hpp"
#include "zahir/mesh/primitives.hpp"
#include "zahir/surface/static_surface.hpp"

namespace {

using namespace zahir;

const StaticSurface& torus_of(int n) {
    static std::map<int, StaticSurface> cache;
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, StaticSurface(mesh::torus(n, n))).first;
    return it->second;
}

std::vector<LineView> views() {
    std::vector<LineView> out;
    for (int k = 0; k < 8; ++k) {
        const float a = 0.7f * static_cast<float>(k);
        out.push_back({Vec3(3.0f * std::cos(a), 3.0f * std::sin(a), 1.0f + 0.3f * static_cast<float>(k)), {}});
    }
    return out;
}

void silhouette_frame(benchmark::State& state) {
    const StaticSurface& s = torus_of(static_cast<int>(state.range(0)));
    set_default_threads(static_cast<unsigned>(state.range(1)));
    const auto vs = views();
    ContourExtractor<Silhouette> extractor;
    std::size_t k = 0, points = 0;
    for (auto _ : state) {
        const LineView& view = vs[k++ % vs.size()];
        const auto lines = extractor.extract(s, view);
        points = count_points(lines);
        benchmark::DoNotOptimize(lines.data());
    }
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["points"] = static_cast<double>(points);
    // Bytes the frame must read at least once: positions + normals per vertex, three indices per face (the sign
    // pass writes a byte per vertex and the face scan reads it back, from cache).
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(24 * s.num_vertices() + 12 * s.num_faces()));
    set_default_threads(0);
}

/// The frame through the library's frame path: silhouettes and suggestive contours, both chained.
void frame(benchmark::State& state) {
    const StaticSurface& s = torus_of(static_cast<int>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    set_default_threads(threads);
    (void)s.curvature_derivatives();  // cached before the loop, as in frame_generic
    const auto vs = views();
    const FrameExtractor<> extractor({Silhouette{}, SuggestiveContour{s.feature_size()}});
    std::size_t k = 0, points = 0, sc_points = 0;
    std::vector<std::vector<Polyline>> lines;
    for (auto _ : state) {
        const LineView& view = vs[k++ % vs.size()];
        extractor.extract(s, view, lines);
        points = count_points(lines[0]);
        sc_points = count_points(lines[1]);
        benchmark::DoNotOptimize(lines.data());
    }
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["points"] = static_cast<double>(points);
    state.counters["sc_points"] = static_cast<double>(sc_points);
    // Bytes the frame must read at least once: position, normal, d1, k1, k2 per vertex, three indices per face.
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(44 * s.num_vertices() + 12 * s.num_faces()));
    set_default_threads(0);
}

/// The same lines from the full view terms (n.v, kr, Dw kr at every vertex): the path before FrameExtractor.
void frame_generic(benchmark::State& state) {
    const StaticSurface& s = torus_of(static_cast<int>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    set_default_threads(threads);
    const auto& curv = s.curvature();
    const auto& deriv = s.curvature_derivatives();
    const auto vs = views();
    ContourExtractor<Silhouette> silhouettes;
    ContourExtractor<SuggestiveContour> suggestive(SuggestiveContour{s.feature_size()});
    std::size_t k = 0, points = 0, sc_points = 0;
    ViewTerms terms;
    for (auto _ : state) {
        const LineView& view = vs[k++ % vs.size()];
        compute_view_terms(s.positions(), s.normals(), curv, deriv, view.eye, terms, threads);
        const auto lines = silhouettes.extract(s, view, terms);
        const auto sc = suggestive.extract(s, view, terms);
        points = count_points(lines);
        sc_points = count_points(sc);
        benchmark::DoNotOptimize(lines.data());
        benchmark::DoNotOptimize(sc.data());
    }
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["points"] = static_cast<double>(points);
    state.counters["sc_points"] = static_cast<double>(sc_points);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(72 * s.num_vertices() + 12 * s.num_faces()));
    set_default_threads(0);
}

/// What the frame's phases start from, for each of the 8 views: the families (silhouettes and suggestive
/// contours), the sign pass's inputs, and the signs and crossed faces a frame computes (frame_phase, face_scan).
/// The surface's compact copy is made first (at the second request), as in a still surface's later frames.
struct PhaseInputs {
    std::vector<LineView> vs;
    std::vector<FrameFamily> families;
    std::vector<SignSelect> sel;
    std::vector<SignPassInput> inputs;
    std::vector<FrameScratch> per_view;

    PhaseInputs(const StaticSurface& s, unsigned threads)
        : vs(views()),
          families{Silhouette{}, SuggestiveContour{s.feature_size()}},
          sel(detail::frame_selects(families)),
          per_view(vs.size()) {
        (void)s.curvature_derivatives();
        (void)s.still_view_geometry(true);
        (void)s.still_view_geometry(true);
        for (std::size_t v = 0; v < vs.size(); ++v) {
            inputs.push_back(detail::frame_sign_input(s, vs[v], families, false));
            detail::frame_signs_and_faces(s, inputs[v], sel, per_view[v], threads);
        }
    }
};

/// The frame's phases on their own, on the same views, for the breakdown: 0 sign pass (from the surface's compact
/// copy, as every frame after the first on a still surface), 1 face scan, 2 chaining (both families; on two
/// threads, one family each), 3 the sign pass from the float inputs (a surface's first frame, a moving
/// surface), with the previous phases' results computed before the loop
/// for each of the 8 views (so the chaining finds its inputs colder in cache than right after the scan).
void frame_phase(benchmark::State& state) {
    const StaticSurface& s = torus_of(static_cast<int>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    const int phase = static_cast<int>(state.range(2));
    set_default_threads(threads);
    PhaseInputs prepared(s, threads);
    auto& [vs, families, sel, inputs, per_view] = prepared;
    FrameScratch scratch;
    std::vector<std::vector<Polyline>> lines;
    detail::CrossedFaces c0, c1;
    detail::CrossedFaces* crossed[2] = {&c0, &c1};
    std::size_t k = 0;
    for (auto _ : state) {
        const std::size_t v = k++ % vs.size();
        if (phase == 0 || phase == 3) {
            SignPassInput in = inputs[v];
            if (phase == 3) in.compact = nullptr;
            scratch.signs.resize(s.num_vertices());
            sign_pass(in, scratch.signs, threads);
            benchmark::DoNotOptimize(scratch.signs.data());
        } else if (phase == 1) {
            detail::scan_faces(s.triangles(), per_view[v].signs.data(), sel, crossed, threads);
            benchmark::DoNotOptimize(c0.faces.data());
        } else {
            detail::frame_chain(s, vs[v], families, LinearCrossing{}, inputs[v], per_view[v], lines, threads);
            benchmark::DoNotOptimize(lines.data());
        }
    }
    state.counters["faces"] = static_cast<double>(s.num_faces());
    set_default_threads(0);
}

/// The face scan alone on one thread with each of its loops (0 scalar, 1 AVX2, 2 AVX-512; a loop the CPU lacks
/// is skipped), on the signs of the same 8 views: phase 1 of frame_phase with the loop chosen.
void face_scan(benchmark::State& state) {
    const StaticSurface& s = torus_of(static_cast<int>(state.range(0)));
    const auto isa = static_cast<detail::ScanIsa>(state.range(1));
    if (!isa_available(isa)) {
        state.SkipWithError("this CPU lacks the loop");
        return;
    }
    const PhaseInputs prepared(s, 1);
    const auto& sel = prepared.sel;
    const auto& per_view = prepared.per_view;
    detail::CrossedFaces c0, c1;
    detail::CrossedFaces* crossed[2] = {&c0, &c1};
    std::size_t k = 0;
    for (auto _ : state) {
        const std::size_t v = k++ % per_view.size();
        detail::scan_faces(s.triangles(), per_view[v].signs.data(), sel, crossed, 1, isa);
        benchmark::DoNotOptimize(c0.faces.data());
    }
    state.counters["faces"] = static_cast<double>(s.num_faces());
    state.counters["crossed"] = static_cast<double>(c0.size() + c1.size());
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(12 * s.num_faces()));
}

/// A mesh of ../shared/data (loaded once), or the torus (R = 1, r = 0.4, 750 x 675 x 2 = 1,012,500 faces)
/// for "torus"; nullptr when the file is absent.
const StaticSurface* real_mesh(const std::string& path) {
    if (path != "torus") return bench::shared_surface(path);  // loaded once, nullptr when absent
    static const StaticSurface torus(mesh::torus(750, 675));
    return &torus;
}

/// Issue 16's measure on the meshes users bring: silhouettes and suggestive contours (sug_thresh 0.01) chained
/// through FrameExtractor over the 16-view orbit of bench::orbit_views (3 radii, 15 degrees up), the views taken
/// in turn. Counters, as means over the 16 views: `crossed` faces (both families, before the suggestive test),
/// `segments` that survive it (points - 1 of each polyline, both families). Bytes: what a frame must read (44 B
/// a vertex from the floats, 12 B a face), for the floor. `skip` 1: the chaining leaves out the faces the suggestive
/// test drops whole (the default); 0: it chains the whole zero set and trims after (as before), the same lines;
/// `skipped` counts the faces left out per view, `rejected` those of them left out by the test at their three
/// corners, before any crossing is computed.
void scan_frame(benchmark::State& state, const std::string& path) {
    const StaticSurface* s = real_mesh(path);
    if (!s) {
        state.SkipWithError("absent (../shared/data)");
        return;
    }
    const unsigned threads = static_cast<unsigned>(state.range(0));
    set_default_threads(threads);
    (void)s->curvature_derivatives();
    const auto vs = bench::orbit_views(s->bounding_sphere());
    const std::vector<FrameFamily> families{Silhouette{}, SuggestiveContour{s->feature_size()}};
    FrameExtractor<> extractor(families);
    extractor.skip_dropped_faces(state.range(1) != 0);
    std::vector<std::vector<Polyline>> lines;
    double crossed = 0.0, segments = 0.0, skipped = 0.0, rejected = 0.0;
    {
        const auto sel = detail::frame_selects(families);
        FrameScratch scratch;
        for (const LineView& view : vs) {
            const SignPassInput in = detail::frame_sign_input(*s, view, families, false);
            detail::frame_signs_and_faces(*s, in, sel, scratch, threads);
            for (const auto& c : scratch.crossed) crossed += static_cast<double>(c.size());
            extractor.extract(*s, view, lines);
            for (const std::size_t n : extractor.skipped_faces()) skipped += static_cast<double>(n);
            for (const std::size_t n : extractor.corner_rejected_faces()) rejected += static_cast<double>(n);
            for (const auto& family : lines)
                for (const auto& l : family)
                    segments += static_cast<double>(l.points.size() - (l.points.empty() ? 0 : 1));
        }
    }
    std::size_t k = 0;
    for (auto _ : state) {
        extractor.extract(*s, vs[k++ % vs.size()], lines);
        benchmark::DoNotOptimize(lines.data());
    }
    state.counters["faces"] = static_cast<double>(s->num_faces());
    state.counters["crossed"] = crossed / static_cast<double>(vs.size());
    state.counters["segments"] = segments / static_cast<double>(vs.size());
    state.counters["skipped"] = skipped / static_cast<double>(vs.size());
    state.counters["rejected"] = rejected / static_cast<double>(vs.size());
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(44 * s->num_vertices() + 12 * s->num_faces()));
    set_default_threads(0);
}

}  // namespace

int main(int argc, char** argv) {
    // 224^2 * 2 = 100,352 faces; 732^2 * 2 = 1,071,648 faces (the reference sizes).
    benchmark::RegisterBenchmark("contours/silhouette_frame", silhouette_frame)
        ->ArgsProduct({{224, 732}, {1, 2}})
        ->ArgNames({"n", "threads"})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("contours/frame", frame)
        ->ArgsProduct({{224, 732}, {1, 2}})
        ->ArgNames({"n", "threads"})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("contours/frame_generic", frame_generic)
        ->ArgsProduct({{224, 732}, {1, 2}})
        ->ArgNames({"n", "threads"})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("contours/frame_phase", frame_phase)
        ->ArgsProduct({{732}, {1, 2}, {0, 1, 2, 3}})
        ->ArgNames({"n", "threads", "phase"})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("contours/face_scan", face_scan)
        ->ArgsProduct({{732}, {0, 1, 2}})
        ->ArgNames({"n", "isa"})
        ->Unit(benchmark::kMillisecond);
    // Real meshes beside the torus (issue 16): a torus crosses a few hundred faces a view, a scan about 20%.
    const std::filesystem::path shared = ZAHIR_SHARED_DATA_DIR;
    const std::pair<const char*, std::filesystem::path> meshes[] = {
        {"bunny_pmp", shared / "static/bunny/bunny_pmp.off"},
        {"armadillo_libigl", shared / "static/armadillo/armadillo_libigl.obj"},
        {"max-planck", shared / "static/maxplanck/max-planck.obj"},
        {"armadillo_loop2", shared / "static/armadillo/armadillo_loop2.ply"},
        {"torus_1012500", "torus"}};
    for (const auto& [name, path] : meshes)
        benchmark::RegisterBenchmark((std::string("contours/scan_frame/") + name).c_str(), scan_frame, path.string())
            ->ArgsProduct({{1, 2}, {0, 1}})
            ->ArgNames({"threads", "skip"})
            ->Unit(benchmark::kMillisecond);
    return zahir::bench::run_with_floor(argc, argv);
}
