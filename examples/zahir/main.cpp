// zahir: the command-line tool. It uses only Zahir's public headers; each subcommand is one function.

#include <cstring>
#include <exception>
#include <iostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/zahir.hpp"
#include "zahir/io/json.hpp"

namespace {

constexpr int exit_ok = 0;
constexpr int exit_failure = 1;     // an internal error: a bug to report
constexpr int exit_bad_input = 2;   // bad file or bad command line

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

constexpr std::string_view main_help = R"(usage: zahir [--help] <command> [options]

Zahir: non-photorealistic rendering of triangle meshes.

commands:
  info FILE      print what a mesh file holds, as one JSON object
  help COMMAND   describe a command and its options

Run 'zahir COMMAND --help' for a command's options.
Exit codes: 0 success, 2 bad input (the message names the file and the problem), 1 internal error.
)";

constexpr std::string_view info_help = R"(usage: zahir info [options] FILE

Loads FILE (.obj with .mtl, .off, .ply ASCII or binary, .stl ASCII or binary) and prints one JSON object:
  file, format, vertices, faces, boundary_edges, components, materials (names), has_uvs,
  bbox {min, max}, bounding_sphere {center, radius} (smallest enclosing sphere, Welzl),
  feature_size (median edge length, in model units), feature_size_definition,
  dirty {degenerate_faces, duplicate_vertices, isolated_vertices, non_manifold_triangles_dropped,
         repeated_vertex_triangles_dropped, polygons_triangulated, welded_vertices},
  warnings (list of strings: problems that did not stop the load).
Vertex order is the file's; polygons are triangulated; OpenMesh refuses non-manifold triangles,
which are counted and reported.

options:
  --weld     merge vertices at identical positions before building the mesh
  -h, --help this text
)";

void write_vec3(zahir::io::JsonWriter& json, std::string_view key, zahir::Vec3 v) {
    json.key(key).begin_array().value(v.x).value(v.y).value(v.z).end_array();
}

std::string format_name(const std::string& file) {
    const std::string ext = zahir::io::detail::lowercase(std::filesystem::path(file).extension().string());
    return ext.empty() ? "unknown" : ext.substr(1);
}

int run_info(std::span<const std::string_view> args) {
    zahir::io::LoadOptions options;
    std::string file;
    for (const std::string_view a : args) {
        if (a == "-h" || a == "--help") {
            std::cout << info_help;
            return exit_ok;
        }
        if (a == "--weld") options.weld = true;
        else if (a.starts_with("-")) throw UsageError("info: unknown option '" + std::string(a) + "'");
        else if (!file.empty()) throw UsageError("info: one FILE only (got '" + file + "' and '" + std::string(a) + "')");
        else file = std::string(a);
    }
    if (file.empty()) throw UsageError("info: missing FILE");

    const auto loaded = zahir::io::load_surface(file, options);
    const auto& s = loaded.surface;
    const zahir::MeshReport report = zahir::analyze(s);
    const auto& build = s.build_report();
    const auto& sphere = s.bounding_sphere();

    zahir::io::JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", file).field("format", format_name(file));
    json.field("vertices", report.vertices).field("faces", report.faces);
    json.field("boundary_edges", report.boundary_edges).field("components", report.components);
    json.key("materials").begin_array();
    for (const auto& m : s.materials()) json.value(m.name);
    json.end_array();
    json.field("has_uvs", s.has_uvs());
    json.key("bbox").begin_object();
    write_vec3(json, "min", report.bbox_min);
    write_vec3(json, "max", report.bbox_max);
    json.end_object();
    json.key("bounding_sphere").begin_object();
    write_vec3(json, "center", sphere.center);
    json.field("radius", sphere.radius);
    json.end_object();
    json.field("feature_size", s.feature_size());
    json.field("feature_size_definition", "median edge length");
    json.key("dirty").begin_object();
    json.field("degenerate_faces", report.degenerate_faces);
    json.field("duplicate_vertices", report.duplicate_vertices);
    json.field("isolated_vertices", report.isolated_vertices);
    json.field("non_manifold_triangles_dropped", build.dropped_non_manifold);
    json.field("repeated_vertex_triangles_dropped", build.dropped_repeated_vertex);
    json.field("polygons_triangulated", build.non_triangles);
    json.field("welded_vertices", loaded.welded);
    json.end_object();
    json.key("warnings").begin_array();
    for (const auto& w : loaded.warnings) json.value(w);
    json.end_array();
    json.end_object();
    return exit_ok;
}

struct Command {
    std::string_view name;
    std::string_view help;
    int (*run)(std::span<const std::string_view>);
};

constexpr Command commands[] = {
    {"info", info_help, run_info},
};

const Command* find_command(std::string_view name) {
    for (const auto& c : commands)
        if (c.name == name) return &c;
    return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string_view> args(argv + 1, argv + argc);
    try {
        if (args.empty()) throw UsageError("missing command (see zahir --help)");
        if (args[0] == "-h" || args[0] == "--help") {
            std::cout << main_help;
            return exit_ok;
        }
        if (args[0] == "help") {
            if (args.size() < 2) {
                std::cout << main_help;
                return exit_ok;
            }
            const Command* c = find_command(args[1]);
            if (!c) throw UsageError("unknown command '" + std::string(args[1]) + "'");
            std::cout << c->help;
            return exit_ok;
        }
        const Command* c = find_command(args[0]);
        if (!c) throw UsageError("unknown command '" + std::string(args[0]) + "' (see zahir --help)");
        return c->run(std::span(args).subspan(1));
    } catch (const UsageError& e) {
        std::cerr << "zahir: " << e.what() << "\n";
        return exit_bad_input;
    } catch (const zahir::LoadError& e) {
        std::cerr << "zahir: " << e.what() << "\n";
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        std::cerr << "zahir: out of memory\n";
        return exit_failure;
    } catch (const std::exception& e) {
        std::cerr << "zahir: internal error: " << e.what() << "\n";
        return exit_failure;
    }
}
