// zahir tam: the command (its help and entry point are declared in tam.hpp).

#include "tam.hpp"

#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include "cli.hpp"
#include "zahir/io/png.hpp"
#include "zahir/npr/tam.hpp"

namespace zahir::cli {

int run_tam(std::span<const std::string_view> argv) {
    Args args("tam", argv);
    if (args.help()) {
        std::cout << tam_help;
        return exit_ok;
    }
    const auto out = args.output();
    npr::TamOptions o;
    if (const auto v = args.value("--tones")) {
        const auto count = std::size_t(std::count(v->begin(), v->end(), ',') + 1);
        const auto t = detail::parse_numbers("tam: --tones", *v, count, ',');
        o.targets.assign(t.begin(), t.end());
    }
    if (const auto v = args.number<int>("--size")) o.finest = *v;
    if (const auto v = args.number<int>("--levels")) o.levels = *v;
    if (const auto v = args.number<float>("--width")) o.stroke_width = *v;
    if (const auto v = args.number<std::uint64_t>("--seed")) o.seed = *v;
    const bool force = args.flag("--force");
    const auto files = args.finish();
    if (!files.empty()) throw UsageError("tam: takes no FILE (got '" + files[0] + "')");
    if (!out) throw UsageError("tam: missing -o DIR");
    try {
        npr::check_tam_options(o);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("tam: ") + e.what());
    }
    const std::filesystem::path dir = *out;
    refuse_stdout("tam", dir, "a folder of PNGs");
    std::vector<std::filesystem::path> paths;
    for (std::size_t t = 0; t < o.targets.size(); ++t)
        for (int l = 0; l < o.levels; ++l)
            paths.push_back(dir / ("tam-" + std::to_string(t) + "-" + std::to_string(l) + ".png"));
    paths.push_back(dir / "tam-sheet.png");
    detail::check_output_folder(dir, true);
    for (const auto& p : paths) check_output(p, {}, force, true);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw WriteError(dir.string() + ": cannot create folder (" + ec.message() + ")");

    const npr::TonalArtMap tam = npr::generate_tam(o);
    std::size_t k = 0;
    for (int t = 0; t < tam.tones(); ++t)
        for (int l = 0; l < tam.levels(); ++l) {
            io::write_png(paths[k], tam.image(t, l));
            std::cout << paths[k++].string() << "\n";
        }
    io::write_png(paths[k], tam.sheet());
    std::cout << paths[k].string() << "\n";
    return exit_ok;
}

}  // namespace zahir::cli
