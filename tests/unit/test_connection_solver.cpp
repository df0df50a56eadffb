// The connection solver's multigrid path (npr/connection_solver.hpp), forced onto small meshes (direct_limit 0)
// and compared with its LDLT path: the same solution, the same fields and singularities, the same stripes.

#include <complex>
#include <cstdio>

#include <doctest/doctest.h>

#include "support.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/io/load.hpp"
#include "zahir/npr/direction_field.hpp"
#include "zahir/npr/hatch_field.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// The multigrid path on any mesh: no direct solve above 300 unknowns.
npr::ConnectionSolverOptions forced_multigrid() {
    npr::ConnectionSolverOptions o;
    o.direct_limit = 0;
    o.coarse_limit = 300;
    return o;
}

std::size_t singularities(const StaticSurface& s, const npr::DirectionField& f, int& sum) {
    const auto sing = npr::field_singularities(f, s.positions(), s.triangles());
    sum = 0;
    for (const auto& x : sing) sum += x.index;
    return sing.size();
}

}  // namespace

TEST_CASE("connection solver: multigrid CG solves Spot's field system as LDLT does") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    const auto m = npr::detail::field_mesh(s.positions(), s.triangles());
    std::vector<double> extra(m.area.size());
    for (std::size_t i = 0; i < extra.size(); ++i) extra[i] = 0.01 * m.area[i] + 1e-9;
    const auto a = npr::detail::field_energy(m, 2, extra);
    Eigen::VectorXcd b(a.rows());
    for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = std::polar(m.area[std::size_t(k)], 0.3 * double(k % 11));
    npr::ConnectionSolver direct(a);
    npr::ConnectionSolverOptions tight = forced_multigrid();
    tight.tolerance = 1e-9;
    npr::ConnectionSolver mg(a, tight);
    REQUIRE_FALSE(direct.multigrid());
    REQUIRE(mg.multigrid());
    CHECK(mg.levels() >= 2);  // 2930 unknowns to at most 300
    const Eigen::VectorXcd x = direct.solve(b), y = mg.solve(b);
    MESSAGE("levels " << mg.levels() << ", CG iterations " << mg.last_iterations());
    // CG stops at a relative residual of 1e-9; the error is at most the condition number times that, and this
    // screening (0.01 of the mass) keeps the condition number well under 1e5.
    CHECK((x - y).norm() <= 1e-4 * x.norm());
    CHECK(mg.last_iterations() < 100);  // a V-cycle preconditioner: tens of iterations, not the hundreds of plain CG
}

TEST_CASE("connection solver: the multigrid field on Spot and a torus has the direct field's singularities") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface torus(test::jittered_torus(48, 20, 1.0, 0.4, 0.3, 3));
    for (const StaticSurface* s : {&loaded.surface, &torus}) {
        for (const float alignment : {0.1f, 0.0f}) {
            npr::DirectionFieldOptions o;
            o.alignment = alignment;
            const auto field = [&](const npr::DirectionFieldOptions& opt) {
                return npr::direction_field(s->positions(), s->normals(), s->triangles(), s->curvature(),
                                            s->bounding_sphere().radius, opt);
            };
            const auto direct = field(o);
            o.solver = forced_multigrid();
            const auto mg = field(o);
            int sum_direct = 0, sum_mg = 0;
            const std::size_t n_direct = singularities(*s, direct, sum_direct), n_mg = singularities(*s, mg, sum_mg);
            // The aligned field is solved to the default 1e-5: nearly every direction agrees (near a singularity the
            // direction turns fast, so a few may not). The smoothest is an eigenvector, unique up to a global
            // phase (a rotation of every direction by one angle): compared by |<u, v>| / (|u| |v|) instead.
            std::size_t apart = 0;  // line directions more than 5 degrees apart
            for (std::size_t i = 0; i < direct.direction.size(); ++i)
                apart += std::abs(glm::dot(direct.direction[i], mg.direction[i])) < 0.996f;
            std::complex<double> inner = 0.0;
            double nd = 0.0, nm = 0.0;
            for (std::size_t i = 0; i < direct.value.size(); ++i) {
                inner += std::conj(direct.value[i]) * mg.value[i];
                nd += std::norm(direct.value[i]), nm += std::norm(mg.value[i]);
            }
            const double cosine = std::abs(inner) / std::sqrt(nd * nm);
            std::printf(
                "%s %s: direct %zu singularities (sum %d), multigrid %zu (sum %d), %zu of %zu directions "
                "apart, |cos| %.5f\n",
                s == &torus ? "torus" : "spot", alignment > 0.0f ? "aligned" : "smoothest", n_direct, sum_direct, n_mg,
                sum_mg, apart, direct.direction.size(), cosine);
            CHECK(sum_mg == sum_direct);
            CHECK(n_mg <= n_direct + 2);
            if (alignment > 0.0f) CHECK(apart <= direct.direction.size() / 50);
            // (Not on the torus: fields parallel but for a little curl span more than one direction of near-zero
            // energy there, and either is the smoothest up to the solver's precision; both have no singularity.)
            else if (s != &torus) CHECK(cosine >= 0.99);
        }
    }
}

TEST_CASE("connection solver: multigrid stripe coordinates on Spot follow the field as the direct ones do") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    npr::HatchFieldOptions o;
    o.tile = 0.1f * s.bounding_sphere().radius;
    const auto own_charts = [&](const npr::HatchFieldOptions& opt) {
        const auto f =
            npr::hatch_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius, opt);
        return npr::hatch_coordinates(f, s.positions(), s.normals(), s.triangles()).own_charts;
    };
    const std::size_t direct = own_charts(o);
    o.field.solver = forced_multigrid();
    const std::size_t mg = own_charts(o);
    MESSAGE("faces on their own chart: direct " << direct << ", multigrid " << mg << " of " << s.num_faces());
    // Faces whose stripe phases do not fit the field: the direct eigenvector's count, up to 2% of the faces more.
    CHECK(mg <= direct + s.num_faces() / 50);
}

TEST_CASE("connection solver: matrices and Galerkin products filled in place equal the triplet-built ones") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    const auto m = npr::detail::field_mesh(s.positions(), s.triangles());
    std::vector<double> extra(m.area.size());
    for (std::size_t i = 0; i < extra.size(); ++i) extra[i] = 0.01 * m.area[i];
    const auto a = npr::detail::field_energy(m, 2, extra);
    // The same matrix from triplets (the way it was built before): entry for entry, and compressed.
    std::vector<Eigen::Triplet<std::complex<double>>> t;
    std::vector<double> diag(extra);
    for (const auto& e : m.edges) {
        diag[e.i] += e.weight, diag[e.j] += e.weight;
        const std::complex<double> r = std::polar(1.0, 2.0 * e.rho);
        t.emplace_back(Eigen::Index(e.j), Eigen::Index(e.i), -e.weight * r);
        t.emplace_back(Eigen::Index(e.i), Eigen::Index(e.j), -e.weight * std::conj(r));
    }
    for (std::size_t k = 0; k < diag.size(); ++k) t.emplace_back(Eigen::Index(k), Eigen::Index(k), diag[k]);
    npr::detail::ComplexMatrix b(a.rows(), a.cols());
    b.setFromTriplets(t.begin(), t.end());
    REQUIRE(a.isCompressed());
    CHECK(a.nonZeros() == b.nonZeros());
    CHECK((a - b).norm() <= 1e-12 * b.norm());
    // Galerkin: P^H A P with P explicit (one entry a row), against the accumulator's.
    npr::detail::ConnectionLevel level{a, {}, {}, {}, 0};
    npr::detail::aggregate_level(level);
    const auto coarse = npr::detail::galerkin(level);
    std::vector<Eigen::Triplet<std::complex<double>>> pt;
    for (std::size_t v = 0; v < level.aggregate.size(); ++v)
        pt.emplace_back(Eigen::Index(v), Eigen::Index(level.aggregate[v]), level.phase[v]);
    npr::detail::ComplexMatrix p(a.rows(), Eigen::Index(level.coarse));
    p.setFromTriplets(pt.begin(), pt.end());
    const npr::detail::ComplexMatrix want = npr::detail::ComplexMatrix(p.adjoint()) * a * p;
    MESSAGE(a.rows() << " unknowns to " << level.coarse << " aggregates");
    CHECK(coarse.rows() == Eigen::Index(level.coarse));
    CHECK((coarse - want).norm() <= 1e-12 * want.norm());
}

TEST_CASE("connection solver: the hatch field is the same on one thread as on two") {
    // The stripes' two eigenproblems run on two threads and the field mesh in blocks of vertices (Spot's 2930
    // vertices make two blocks): the result must not depend on it, bit for bit. The multigrid path, the one
    // large meshes take (the direct path shares the rest).
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    npr::HatchFieldOptions o;
    o.field.solver = forced_multigrid();
    const auto field = [&](unsigned threads) {
        set_default_threads(threads);
        auto f =
            npr::hatch_field(s.positions(), s.normals(), s.triangles(), s.curvature(), s.bounding_sphere().radius, o);
        set_default_threads(0);
        return f;
    };
    const auto one = field(1), two = field(2);
    REQUIRE(one.uv.size() == two.uv.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < one.uv.size(); ++i)
        differ += one.uv[i] != two.uv[i] || one.direction[i] != two.direction[i];
    CHECK(differ == 0);
}
