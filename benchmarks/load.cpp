// Loading cost per format, on real meshes and on a written 1M-face torus (issue 17, point 6).
//   parse/...  the reader alone: file bytes to polygons (load_polygons)
//   load/...   what a command pays: read, parse, triangulate, face-neighbour table, normals, orientation and the
//              dirty-mesh report (load_surface; the OpenMesh half-edge copy is built only when asked for)
// CPU time is the process's (all threads), as the neighbour table and normals run in parallel_for.
// Bytes/s is the file's size over the time; the floor (floor/triad) is the memory bandwidth of the same run.
// The torus files are written once into a temporary directory that is removed at the end.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bandwidth.hpp"
#include "zahir/io/load.hpp"
#include "zahir/io/write_mesh.hpp"

namespace {

namespace fs = std::filesystem;

template <bool Full>
void load_mesh(benchmark::State& state, const fs::path& path) {
    if (!fs::exists(path)) {
        state.SkipWithError(("absent: " + path.string()).c_str());
        return;
    }
    std::size_t faces = 0;
    for (auto _ : state) {
        if constexpr (Full) {
            auto loaded = zahir::io::load_surface(path);
            faces = loaded.surface.num_faces();
            benchmark::DoNotOptimize(loaded);
        } else {
            auto soup = zahir::io::load_polygons(path);
            faces = soup.num_polygons();
            benchmark::DoNotOptimize(soup);
        }
    }
    state.counters["faces"] = static_cast<double>(faces);
    state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(fs::file_size(path)));
}

/// A torus of `rings` x `segments` quads split into 2 triangles each: 2 * rings * segments faces, closed.
zahir::mesh::PolygonSoup torus(std::size_t rings, std::size_t segments) {
    zahir::mesh::PolygonSoup soup;
    const double pi = 3.14159265358979323846;
    for (std::size_t i = 0; i < rings; ++i)
        for (std::size_t j = 0; j < segments; ++j) {
            const double u = 2 * pi * static_cast<double>(i) / static_cast<double>(rings);
            const double v = 2 * pi * static_cast<double>(j) / static_cast<double>(segments);
            const double r = 1.0 + 0.3 * std::cos(v);
            soup.positions.emplace_back(static_cast<float>(r * std::cos(u)), static_cast<float>(r * std::sin(u)),
                                        static_cast<float>(0.3 * std::sin(v)));
        }
    const auto at = [&](std::size_t i, std::size_t j) {
        return static_cast<zahir::Index>((i % rings) * segments + (j % segments));
    };
    for (std::size_t i = 0; i < rings; ++i)
        for (std::size_t j = 0; j < segments; ++j) {
            const zahir::Index a[3] = {at(i, j), at(i + 1, j), at(i + 1, j + 1)};
            const zahir::Index b[3] = {at(i, j), at(i + 1, j + 1), at(i, j + 1)};
            soup.add_polygon(a);
            soup.add_polygon(b);
        }
    return soup;
}

/// STL writers (io/write_mesh.hpp writes no STL): binary, and ASCII with %.9g coordinates.
void write_stl(const fs::path& path, const zahir::StaticSurface& s, bool binary) {
    const auto p = s.positions();
    const auto t = s.triangles();
    std::string out;
    if (binary) {
        out.assign(80, ' ');
        const auto n = static_cast<std::uint32_t>(t.size());
        out.append(reinterpret_cast<const char*>(&n), 4);
        for (const auto& tri : t) {
            float v[12] = {};
            for (int c = 0; c < 3; ++c)
                for (int k = 0; k < 3; ++k) v[3 + 3 * c + k] = p[tri[c]][k];
            out.append(reinterpret_cast<const char*>(v), sizeof v);
            out.append(2, '\0');
        }
    } else {
        out = "solid torus\n";
        char line[128];
        for (const auto& tri : t) {
            out += "facet normal 0 0 0\nouter loop\n";
            for (int c = 0; c < 3; ++c) {
                std::snprintf(line, sizeof line, "vertex %.9g %.9g %.9g\n", double(p[tri[c]].x), double(p[tri[c]].y),
                              double(p[tri[c]].z));
                out += line;
            }
            out += "endloop\nendfacet\n";
        }
        out += "endsolid torus\n";
    }
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(out.data(), 1, out.size(), f) != out.size())
        throw std::runtime_error("cannot write " + path.string());
    std::fclose(f);
}

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("zahir-bench-load-" + std::to_string(std::random_device{}()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

}  // namespace

int main(int argc, char** argv) {
    zahir::map_large_blocks();  // as the CLI does (core/huge_pages.hpp)
    const fs::path shared = ZAHIR_SHARED_DATA_DIR;
    const fs::path bundled = ZAHIR_BUNDLED_DATA_DIR;
    TempDir temp;
    std::vector<std::pair<std::string, fs::path>> meshes = {
        {"obj/spot", bundled / "spot/spot_triangulated.obj"},
        {"off/bunny_pmp", shared / "static/bunny/bunny_pmp.off"},
        {"ply/bun_zipper", shared / "static/bunny/bun_zipper.ply"},
        {"obj/armadillo", shared / "static/armadillo/armadillo_libigl.obj"},
        {"ply_binary/armadillo_loop2", shared / "static/armadillo/armadillo_loop2.ply"},
    };
    // The 1M-face torus (500 x 1000 quads) in every format, written with Zahir's writers (%.9g text).
    {
        const zahir::StaticSurface t(torus(500, 1000));
        const fs::path d = temp.path;
        zahir::io::write_obj(d / "torus.obj", t);
        zahir::io::write_off(d / "torus.off", t);
        zahir::io::write_ply(d / "torus_ascii.ply", t, {}, {.binary = false, .normals = false});
        zahir::io::write_ply(d / "torus_binary.ply", t, {}, {.binary = true, .normals = false});
        write_stl(d / "torus_binary.stl", t, true);
        write_stl(d / "torus_ascii.stl", t, false);
        for (const char* f :
             {"torus.obj", "torus.off", "torus_ascii.ply", "torus_binary.ply", "torus_binary.stl", "torus_ascii.stl"}) {
            const std::string name = f;
            const std::string ext = name.substr(name.find('.') + 1);
            const std::string stem = name.substr(0, name.find('.'));
            meshes.emplace_back(ext + "/" + stem + "_1M", d / f);
        }
        // The large real mesh as text too, so that the text readers meet real coordinates.
        const fs::path big = shared / "static/armadillo/armadillo_loop2.ply";
        if (fs::exists(big)) {
            const auto arm = zahir::io::load_surface(big);
            zahir::io::write_off(d / "armadillo_loop2.off", arm.surface);
            zahir::io::write_obj(d / "armadillo_loop2.obj", arm.surface);
        }
        meshes.emplace_back("off/armadillo_loop2", d / "armadillo_loop2.off");
        meshes.emplace_back("obj/armadillo_loop2", d / "armadillo_loop2.obj");
    }
    for (const auto& [name, path] : meshes) {
        // CPU time of the whole process: the neighbour table and normals run on every thread (parallel_for).
        benchmark::RegisterBenchmark(("parse/" + name).c_str(), load_mesh<false>, path)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime();
        benchmark::RegisterBenchmark(("load/" + name).c_str(), load_mesh<true>, path)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime();
    }
    return zahir::bench::run_with_floor(argc, argv);
}
