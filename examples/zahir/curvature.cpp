// zahir curvature: the command (its help and entry point are declared in curvature.hpp).

#include "curvature.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>
#include "cli.hpp"
#include "model_cache.hpp"
#include "orient_input.hpp"
#include "print_pipeline.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/write_mesh.hpp"
#include "zahir/surface/curvature.hpp"
#include "zahir/surface/feature_size.hpp"

namespace zahir::cli {

int run_curvature(std::span<const std::string_view> argv) {
    Args args("curvature", argv);
    if (args.help()) {
        std::cout << curvature_help;
        return exit_ok;
    }
    const auto out = args.output();
    const auto smooth = args.number<float>("--smooth");
    const auto smooth_edges = args.number<float>("--smooth-edges");
    const auto threads = args.number<unsigned>("--threads");
    io::LoadOptions load_options;
    load_options.weld = args.flag("--weld");
    const InputOptions input_options = parse_input_options(args);
    load_options.orient = input_options.orient;
    const bool ascii = args.flag("--ascii");
    const bool force = args.flag("--force");
    const bool print_pipeline = args.flag("--print-pipeline");
    const auto files = args.finish();
    if (files.empty()) throw UsageError("curvature: missing FILE");
    if (files.size() > 1) throw UsageError("curvature: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    if (!out) throw UsageError("curvature: missing -o OUT.csv or -o OUT.ply");
    if (smooth && smooth_edges) throw UsageError("curvature: give --smooth or --smooth-edges, not both");
    for (const auto& s : {smooth, smooth_edges})
        if (s && !(*s >= 0.0f && std::isfinite(*s)))
            throw UsageError("curvature: the smoothing width must be a finite number >= 0");
    if (print_pipeline) refuse_stdout("curvature --print-pipeline", *out, "the pipeline's output");
    // zahir run checks a [[curvature]] table's options with options_only (prints nothing).
    if (print_pipeline || pipeline::options_only()) return pipeline::print_pipeline("curvature", args, files[0]);
    const std::filesystem::path out_path(*out);
    const std::filesystem::path input(files[0]);
    check_output(out_path, std::span(&input, 1), force);
    const std::string ext = is_stdout(out_path) ? ".csv" : io::detail::lowercase(out_path.extension().string());
    if (ext != ".csv" && ext != ".ply")
        throw UsageError("curvature: " + *out + ": unknown output format (use .csv or .ply)");

    load_options.up_axis = up_axis_of(input, input_options);
    const auto loaded = cached_surface(input, load_options);
    const auto& s = loaded.surface;
    check_coordinates(input.string(), s.positions());
    check_not_inputs(std::span(&out_path, 1), material_files(s.materials()));
    CurvatureOptions options;
    if (threads) options.threads = *threads;
    if (smooth) options.smoothing_sigma = *smooth * s.feature_size();
    if (smooth_edges) options.smoothing_sigma = *smooth_edges * median_edge_length(s);
    const SurfaceCurvature c = compute_curvature(s, options);
    for (const auto& w : loaded.warnings) print_warning("warning: " + w);

    const std::size_t nv = s.num_vertices();
    const auto& k = c.curvature;
    if (ext == ".csv") {
        std::string text = "vertex,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,c0,c1,c2,c3\n";
        text.reserve(text.size() + nv * 160);
        char buf[32];
        const auto num = [&](float x) {
            text.push_back(',');
            const int len = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
            text.append(buf, static_cast<std::size_t>(len));
        };
        for (std::size_t v = 0; v < nv; ++v) {
            text += std::to_string(v);
            num(k.k1[v]), num(k.k2[v]);
            for (int i = 0; i < 3; ++i) num(k.d1[v][i]);
            for (int i = 0; i < 3; ++i) num(k.d2[v][i]);
            for (float x : c.derivatives.c[v]) num(x);
            text.push_back('\n');
        }
        if (is_stdout(out_path)) write_stdout(text);
        else io::detail::write_file_atomically(out_path, text);
    } else {
        // Columns as flat arrays, one per property.
        std::vector<std::vector<float>> cols(10, std::vector<float>(nv));
        for (std::size_t v = 0; v < nv; ++v) {
            for (int i = 0; i < 3; ++i) cols[static_cast<std::size_t>(i)][v] = k.d1[v][i];
            for (int i = 0; i < 3; ++i) cols[static_cast<std::size_t>(3 + i)][v] = k.d2[v][i];
            for (int i = 0; i < 4; ++i)
                cols[static_cast<std::size_t>(6 + i)][v] = c.derivatives.c[v][static_cast<std::size_t>(i)];
        }
        const char* names[] = {"d1x", "d1y", "d1z", "d2x", "d2y", "d2z", "c0", "c1", "c2", "c3"};
        std::vector<io::VertexProperty> props = {{"k1", k.k1}, {"k2", k.k2}};
        for (std::size_t i = 0; i < 10; ++i) props.push_back({names[i], cols[i]});
        io::PlyWriteOptions ply;
        ply.binary = !ascii;
        io::write_ply(out_path, s, props, ply);
    }
    note_up_axis(input, input_options);
    return exit_ok;
}

}  // namespace zahir::cli
