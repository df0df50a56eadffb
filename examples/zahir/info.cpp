// zahir info: the command (its help and entry point are declared in info.hpp).

#include "info.hpp"

#include <filesystem>
#include <iostream>
#include "cli.hpp"
#include "gltf_info.hpp"
#include "md2_info.hpp"
#include "orient_input.hpp"
#include "summary.hpp"
#include "zahir/io/json.hpp"
#include "zahir/io/load.hpp"

namespace zahir::cli {

int run_info(std::span<const std::string_view> argv) {
    Args args("info", argv);
    if (args.help()) {
        std::cout << info_help;
        return exit_ok;
    }
    io::LoadOptions options;
    options.weld = args.flag("--weld");
    const InputOptions input = parse_input_options(args);
    options.orient = input.orient;
    const auto files = args.finish();
    if (files.empty()) throw UsageError("info: missing FILE");
    if (files.size() > 1) throw UsageError("info: one FILE only (got '" + files[0] + "' and '" + files[1] + "')");
    const std::string& file = files[0];
    options.up_axis = up_axis_of(file, input);
    if (is_md2_path(file)) return run_info_md2(file, options.up_axis);
    if (is_gltf_path(file)) return run_gltf_info(file, options.up_axis);

    const auto loaded = io::load_surface(file, options);
    const auto& s = loaded.surface;
    const MeshReport report = analyze(s);
    const auto& build = s.build_report();
    const std::string ext = io::detail::lowercase(std::filesystem::path(file).extension().string());

    io::JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", file).field("format", ext.empty() ? std::string("unknown") : ext.substr(1));
    json.field("vertices", report.vertices).field("faces", report.faces);
    json.field("boundary_edges", report.boundary_edges).field("components", report.components);
    json.key("materials").begin_array();
    for (const auto& m : s.materials()) json.value(m.name);
    json.end_array();
    json.field("has_uvs", s.has_uvs());
    write_up_axis(json, options.up_axis);
    // As the file winds its faces (before --orient): closed components by the sign of their volume.
    write_orientation(json, loaded.orientation);
    json.field("reversed_faces", loaded.reversed_faces);
    write_geometry_summary(json, s, report);
    write_dirty(json, report, build, [&] {
        json.field("polygons_triangulated", build.non_triangles);
        json.field("welded_vertices", loaded.welded);
    });
    json.key("warnings").begin_array();
    for (const auto& w : loaded.warnings) json.value(w);
    json.end_array();
    json.end_object();
    return exit_ok;
}

}  // namespace zahir::cli
