// Curvature cost per stage, 1 and 2 threads: normals + areas, principal curvatures, derivatives, and all of
// them together (the figure the reference times; there the areas are made in the curvature's passes,
// compute_areas_and_curvatures, as compute_curvature and SurfaceBase do), on a regular torus (~100k and ~1M
// faces) and on bunny_pmp (70k faces) and bunny_pmp split 1:4 twice (1.1M faces). The vertex-to-corner table
// depends on the triangles only (it is cached across frames and deformations) and is timed on its own.
// The accuracy the goal asks for, k1 RMS relative error on the 100k torus, is printed before the runs.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "bandwidth.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/curvature.hpp"

namespace {

using namespace zahir;

struct Mesh {
    std::vector<Vec3> positions, normals;
    std::vector<Triangle> triangles;
    VertexCorners corners;
};

std::unique_ptr<Mesh> torus(int nu, int nv, double R = 1.0, double r = 0.4) {
    auto m = std::make_unique<Mesh>();
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2.0 * std::numbers::pi * i / nu, v = 2.0 * std::numbers::pi * j / nv;
            m->positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                      r * std::sin(v));
        }
    const auto id = [&](int i, int j) { return static_cast<Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            m->triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m->triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

// 1:4 midpoint split (positions stay on the original faces): a mesh 4x larger with the original's layout.
void split(Mesh& m) {
    std::map<std::pair<Index, Index>, Index> mid;
    const auto midpoint = [&](Index a, Index b) {
        const auto key = std::minmax(a, b);
        const auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        m.positions.push_back(0.5f * (m.positions[a] + m.positions[b]));
        return mid[key] = static_cast<Index>(m.positions.size() - 1);
    };
    std::vector<Triangle> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& t : m.triangles) {
        const Index a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
        next.push_back({t[0], a, c});
        next.push_back({t[1], b, a});
        next.push_back({t[2], c, b});
        next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
}

void finish(Mesh& m) {
    m.corners = build_vertex_corners(m.positions.size(), m.triangles);
    m.normals.resize(m.positions.size());
    vertex_normals_max1999(m.positions, m.triangles, m.corners, m.normals, 1);
}

std::map<std::string, std::unique_ptr<Mesh>>& meshes() {
    static std::map<std::string, std::unique_ptr<Mesh>> all;
    return all;
}

enum class Stage { topology, normals_areas, curvature, derivatives, all, view_terms };

void run(benchmark::State& state, const Mesh* m, Stage stage) {
    const unsigned threads = static_cast<unsigned>(state.range(0));
    std::vector<Vec3> normals(m->positions.size());
    PointAreas areas;
    PrincipalCurvatures curv;
    CurvatureDerivatives deriv;
    ViewTerms view;
    CurvatureScratch scratch;  // reused across iterations, as an animation's frames would
    // Inputs of the later stages, computed once outside the timing. Passing the scratch here also faults its
    // pages in (about 100 B per face) before the timing: at 1M faces a repetition is a single iteration, which
    // would otherwise pay those first-touch page faults (hundreds of ms on this machine kind) every time.
    compute_point_areas(m->positions, m->triangles, m->corners, areas, threads);
    compute_principal_curvatures(m->positions, m->normals, m->triangles, m->corners, areas, curv, threads, &scratch);
    compute_curvature_derivatives(m->positions, m->normals, m->triangles, m->corners, areas, curv, deriv, threads,
                                  &scratch);
    for (auto _ : state) {
        switch (stage) {
            case Stage::topology: {
                auto vc = build_vertex_corners(m->positions.size(), m->triangles);
                benchmark::DoNotOptimize(vc.corners.data());
                break;
            }
            case Stage::normals_areas:
                vertex_normals_max1999(m->positions, m->triangles, m->corners, normals, threads);
                compute_point_areas(m->positions, m->triangles, m->corners, areas, threads);
                break;
            case Stage::curvature:
                compute_principal_curvatures(m->positions, m->normals, m->triangles, m->corners, areas, curv, threads,
                                             &scratch);
                break;
            case Stage::derivatives:
                compute_curvature_derivatives(m->positions, m->normals, m->triangles, m->corners, areas, curv, deriv,
                                              threads, &scratch);
                break;
            case Stage::all:  // what compute_curvature and SurfaceBase run: areas made with the curvature
                vertex_normals_max1999(m->positions, m->triangles, m->corners, normals, threads);
                compute_areas_and_curvatures(m->positions, normals, m->triangles, m->corners, areas, curv, threads,
                                             &scratch);
                compute_curvature_derivatives(m->positions, normals, m->triangles, m->corners, areas, curv, deriv,
                                              threads, &scratch);
                break;
            case Stage::view_terms:
                compute_view_terms(m->positions, m->normals, curv, deriv, Vec3(3, 2, 1), view, threads);
                break;
        }
        benchmark::ClobberMemory();
    }
    state.counters["faces"] = static_cast<double>(m->triangles.size());
}

double torus_k1_rms(const Mesh& m, double r) {
    PointAreas areas;
    PrincipalCurvatures curv;
    compute_point_areas(m.positions, m.triangles, m.corners, areas);
    compute_principal_curvatures(m.positions, m.normals, m.triangles, m.corners, areas, curv);
    double sum = 0.0;
    for (float k : curv.k1) sum += std::pow((k - 1.0 / r) * r, 2);
    return std::sqrt(sum / static_cast<double>(curv.k1.size()));
}

}  // namespace

int main(int argc, char** argv) {
    auto& all = meshes();
    all["torus_100k"] = torus(355, 141);
    all["torus_1M"] = torus(1120, 448);
    const std::filesystem::path bunny = std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / "static/bunny/bunny_pmp.off";
    if (std::filesystem::exists(bunny)) {
        const auto s = io::load_surface(bunny).surface;
        auto m = std::make_unique<Mesh>();
        m->positions.assign(s.positions().begin(), s.positions().end());
        m->triangles.assign(s.triangles().begin(), s.triangles().end());
        auto big = std::make_unique<Mesh>(*m);
        split(*big), split(*big);
        all["bunny_70k"] = std::move(m);
        all["bunny_split_1M"] = std::move(big);
    }
    for (auto& [name, m] : all) finish(*m);
    std::printf("torus_100k (%zu faces): k1 RMS relative error %.3g\n", all["torus_100k"]->triangles.size(),
                torus_k1_rms(*all["torus_100k"], 0.4));

    const std::pair<const char*, Stage> stages[] = {{"topology", Stage::topology},
                                                    {"normals_areas", Stage::normals_areas},
                                                    {"curvature", Stage::curvature},
                                                    {"derivatives", Stage::derivatives},
                                                    {"all", Stage::all},
                                                    {"view_terms", Stage::view_terms}};
    for (const auto& [name, m] : all)
        for (const auto& [sname, stage] : stages) {
            auto* b = benchmark::RegisterBenchmark(("curvature/" + name + "/" + sname).c_str(), run, m.get(), stage);
            b->ArgName("threads")->UseRealTime()->Unit(benchmark::kMillisecond);
            if (stage == Stage::topology) b->Arg(1);  // serial by construction
            else b->Arg(1)->Arg(2);
        }
    return zahir::bench::run_with_floor(argc, argv);
}
