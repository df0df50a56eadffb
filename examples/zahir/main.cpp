// zahir: the command-line tool. It uses only Zahir's public headers; each subcommand is its own translation unit
// (examples/zahir/NAME.cpp; NAME.hpp declares its help and entry point) and is listed once in `commands` below.

#include <exception>
#include <iostream>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "animate.hpp"
#include "cli.hpp"
#include "curvature.hpp"
#include "export.hpp"
#include "info.hpp"
#include "lapped.hpp"
#include "lines.hpp"
#include "manifest.hpp"
#include "pose.hpp"
#include "render.hpp"
#include "run.hpp"
#include "tam.hpp"
#include "zahir/core/error.hpp"

namespace {

using namespace zahir::cli;

struct Command {
    std::string_view name;
    std::string_view summary;
    std::string_view help;
    int (*run)(std::span<const std::string_view>);
};

const Command commands[] = {
    {"info", "print what a mesh file holds, as one JSON object", info_help, run_info},
    {"lines", "extract line drawings (silhouettes, suggestive contours, creases...) as JSON or SVG", lines_help,
     run_lines},
    {"curvature", "per-vertex principal curvatures, directions and derivatives to CSV or PLY", curvature_help,
     run_curvature},
    {"export", "write an animated surface at one time as PLY, OBJ or OFF", export_help, run_export},
    {"animate", "step an animated surface through time, one file per frame", animate_help, run_animate},
    {"pose", "write a skinned glTF mesh at one time of one animation", pose_help, run_pose},
    {"render", "draw a mesh offscreen in one NPR style into a PNG", render_help, run_render},
    {"gallery", "draw a mesh in every style into a folder of PNGs", gallery_help, run_gallery},
    {"lapped", "cover a mesh with lapped-texture patches and draw them into a PNG", lapped_help, run_lapped},
    {"run", "run a pipeline file (TOML): inputs x views x frames to PNG, SVG, JSON; shards, resume", run_help, run_run},
    {"manifest", "merge the manifests of a run's shards; report missing and failed jobs", manifest_help, run_manifest},
    {"tam", "generate a tonal art map (hatching textures) as PNG files", tam_help, run_tam},
};

const Command* find_command(std::string_view name) {
    for (const auto& c : commands)
        if (c.name == name) return &c;
    return nullptr;
}

void print_main_help(std::ostream& out) {
    out << "usage: zahir [--help | --version] <command> [options]\n\n"
           "Zahir: non-photorealistic rendering of triangle meshes.\n\ncommands:\n";
    for (const auto& c : commands) out << "  " << c.name << std::string(12 - c.name.size(), ' ') << c.summary << "\n";
    out << "  help CMD    describe a command and its options\n\n"
           "Run 'zahir COMMAND --help' for a command's options.\n"
           "Exit codes: 0 success, 2 bad input (one line on stderr names the file and the problem),\n"
           "1 internal error.\n"
           "'zahir --version' prints the version.\n";
}

/// Runs the command line; the exit code.
int run(std::span<const std::string_view> args) {
    if (args.empty()) throw UsageError("missing command (see zahir --help)");
    if (args[0] == "-h" || args[0] == "--help" || (args[0] == "help" && args.size() == 1)) {
        print_main_help(std::cout);
        return exit_ok;
    }
    if (args[0] == "--version") {
        std::cout << "zahir " << ZAHIR_VERSION << "\n";
        return exit_ok;
    }
    if (args[0] == "help") {
        const Command* c = find_command(args[1]);
        if (!c) throw UsageError("unknown command '" + std::string(args[1]) + "' (see zahir --help)");
        std::cout << c->help;
        return exit_ok;
    }
    const Command* c = find_command(args[0]);
    if (!c) throw UsageError("unknown command '" + std::string(args[0]) + "' (see zahir --help)");
    return c->run(args.subspan(1));
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string_view> args(argv + 1, argv + argc);
    try {
        const int code = run(args);
        // What went to standard output must have arrived (a full disk, a closed pipe): flushed and checked here.
        write_stdout({});
        return code;
    } catch (const UsageError& e) {
        std::cerr << "zahir: " << printable(e.what()) << "\n";
        return exit_bad_input;
    } catch (const zahir::LoadError& e) {
        std::cerr << "zahir: " << printable(e.what()) << "\n";
        return exit_bad_input;
    } catch (const zahir::WriteError& e) {
        std::cerr << "zahir: " << printable(e.what()) << "\n";
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        std::cerr << "zahir: out of memory\n";
        return exit_failure;
    } catch (const std::exception& e) {
        std::cerr << "zahir: internal error: " << printable(e.what()) << "\n";
        return exit_failure;
    }
}
