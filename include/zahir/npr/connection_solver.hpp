#pragma once
// Solves a connection Laplacian's systems at any size: the Hermitian positive definite matrices of the
// direction field (npr/direction_field.hpp) and of the stripe phases (npr/hatch_field.hpp), whose off-diagonal
// entries A_ji = -w_ij r_ij say "u_j = r_ij u_i" (r_ij a unit complex number: a transport, or a stripe's phase
// step) with weight w_ij.
//
// Up to `direct_limit` unknowns: one sparse LDLT factorisation (Eigen's SimplicialLDLT). Its fill-in grows
// faster than the mesh (65 s and 1.3 GB at 700k vertices), so beyond that: conjugate gradients preconditioned
// by an aggregation multigrid V-cycle. Each level groups unknowns into aggregates (a seed and its strongest-
// connected unassigned neighbours, then the rest joins the neighbour it is most connected to), and prolongs an
// aggregate's value to its members through the connection itself, u_v = z_v u_a with z_v the phase along the
// edge that joined v (so a field that is parallel on the aggregate is represented exactly, as constants are in
// scalar aggregation multigrid). Coarse matrices are Galerkin's, P^H A P, down to `coarse_limit` unknowns,
// which LDLT solves; one symmetric Gauss-Seidel sweep smooths before and after each coarse correction (forward
// then backward, so the V-cycle is Hermitian and CG may use it).
//
// The smallest eigenvector (A u = lambda M u, M diagonal) is found by inverse iteration on the coarsest level,
// prolonged, and refined by a few steps of preconditioned inverse iteration (each one V-cycle).

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace zahir::npr {

struct ConnectionSolverOptions {
    std::size_t direct_limit = 120000;  // at most this many unknowns: one LDLT factorisation
    std::size_t coarse_limit = 6000;    // the multigrid's coarsest level, solved by LDLT
    double tolerance = 1e-5;            // CG: relative residual
    int max_iterations = 500;           // CG: iterations at most (a bound, not expected to be reached)
};

namespace detail {

using ComplexMatrix = Eigen::SparseMatrix<std::complex<double>>;
using ComplexVector = Eigen::VectorXcd;

/// One multigrid level: its matrix, inverse diagonal, and the aggregate (column of P) and phase of each unknown.
struct ConnectionLevel {
    ComplexMatrix a;
    std::vector<double> inv_diag;
    std::vector<std::uint32_t> aggregate;
    std::vector<std::complex<double>> phase;
    std::size_t coarse = 0;
};

/// The aggregates of `a` (see the header comment).
inline void aggregate_level(ConnectionLevel& l) {
    const auto n = std::size_t(l.a.rows());
    constexpr std::uint32_t none = UINT32_MAX;
    l.aggregate.assign(n, none);
    l.phase.assign(n, std::complex<double>(1.0));
    // The transport from i to j is -A_ji / |A_ji|; entry (k, i) of column i is A_ki.
    const auto unit = [](std::complex<double> a) {
        const double m = std::abs(a);
        return m > 0.0 ? -a / m : std::complex<double>(1.0);
    };
    std::uint32_t count = 0;
    for (std::size_t s = 0; s < n; ++s) {
        if (l.aggregate[s] != none) continue;
        bool free = true;
        for (ComplexMatrix::InnerIterator it(l.a, Eigen::Index(s)); it && free; ++it)
            if (std::size_t(it.row()) != s && l.aggregate[std::size_t(it.row())] != none) free = false;
        if (!free) continue;
        l.aggregate[s] = count;
        for (ComplexMatrix::InnerIterator it(l.a, Eigen::Index(s)); it; ++it) {
            const auto v = std::size_t(it.row());
            if (v == s) continue;
            l.aggregate[v] = count;
            l.phase[v] = unit(it.value());  // u_v = r_sv u_s
        }
        ++count;
    }
    // The rest join the aggregate of the neighbour they are most strongly connected to (in two passes, so a
    // vertex whose neighbours all joined late still finds one); an isolated unknown is its own aggregate.
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t v = 0; v < n; ++v) {
            if (l.aggregate[v] != none) continue;
            double best = 0.0;
            std::size_t from = v;
            std::complex<double> step(1.0);
            for (ComplexMatrix::InnerIterator it(l.a, Eigen::Index(v)); it; ++it) {
                const auto m = std::size_t(it.row());
                if (m == v || l.aggregate[m] == none || std::abs(it.value()) <= best) continue;
                best = std::abs(it.value()), from = m;
                step = unit(std::conj(it.value()));  // A_mv = conj(A_vm); u_v = r_mv u_m, r_mv = -A_vm / |A_vm|
            }
            if (from == v) continue;
            l.aggregate[v] = l.aggregate[from];
            l.phase[v] = step * l.phase[from];
        }
    for (std::size_t v = 0; v < n; ++v)
        if (l.aggregate[v] == none) l.aggregate[v] = count++;
    l.coarse = count;
}

/// P^H A P for P's one entry a row (row v: phase[v] in column aggregate[v]): entry (v, w) of A adds
/// conj(phase[v]) A_vw phase[w] to entry (aggregate[v], aggregate[w]).
inline ComplexMatrix galerkin(const ConnectionLevel& l) {
    std::vector<Eigen::Triplet<std::complex<double>>> t;
    t.reserve(std::size_t(l.a.nonZeros()));
    for (Eigen::Index w = 0; w < l.a.outerSize(); ++w)
        for (ComplexMatrix::InnerIterator it(l.a, w); it; ++it) {
            const auto v = std::size_t(it.row());
            t.emplace_back(Eigen::Index(l.aggregate[v]), Eigen::Index(l.aggregate[std::size_t(w)]),
                           std::conj(l.phase[v]) * it.value() * l.phase[std::size_t(w)]);
        }
    ComplexMatrix c(Eigen::Index(l.coarse), Eigen::Index(l.coarse));
    c.setFromTriplets(t.begin(), t.end());
    return c;
}

}  // namespace detail

/// LDLT or multigrid-preconditioned CG for one Hermitian positive definite connection matrix (see above).
class ConnectionSolver {
public:
    explicit ConnectionSolver(const detail::ComplexMatrix& a, const ConnectionSolverOptions& o = {}) : o_(o) {
        if (std::size_t(a.rows()) <= o.direct_limit) {
            direct_ = std::make_unique<Eigen::SimplicialLDLT<detail::ComplexMatrix>>(a);
            if (direct_->info() != Eigen::Success) throw std::runtime_error("connection solver: factorisation failed");
            return;
        }
        levels_.push_back({a, {}, {}, {}, 0});
        while (std::size_t(levels_.back().a.rows()) > o.coarse_limit) {
            detail::ConnectionLevel& l = levels_.back();
            detail::aggregate_level(l);
            if (l.coarse * 10 > std::size_t(l.a.rows()) * 9) break;  // no longer coarsening: stop here
            detail::ComplexMatrix coarse = detail::galerkin(l);
            levels_.push_back({std::move(coarse), {}, {}, {}, 0});
        }
        for (auto& l : levels_) {
            l.inv_diag.assign(std::size_t(l.a.rows()), 0.0);
            for (Eigen::Index k = 0; k < l.a.outerSize(); ++k)
                for (detail::ComplexMatrix::InnerIterator it(l.a, k); it; ++it)
                    if (it.row() == k)
                        l.inv_diag[std::size_t(k)] = it.value().real() > 0.0 ? 1.0 / it.value().real() : 0.0;
        }
        direct_ = std::make_unique<Eigen::SimplicialLDLT<detail::ComplexMatrix>>(levels_.back().a);
        if (direct_->info() != Eigen::Success)
            throw std::runtime_error("connection solver: coarse factorisation failed");
    }

    bool multigrid() const { return !levels_.empty(); }
    std::size_t levels() const { return levels_.size(); }
    int last_iterations() const { return iterations_; }

    /// A u = b (x0: a starting guess for CG; ignored by LDLT).
    detail::ComplexVector solve(const detail::ComplexVector& b, const detail::ComplexVector* x0 = nullptr,
                                double tolerance = 0.0) {
        if (!multigrid()) return direct_->solve(b);
        return cg(b, x0, tolerance > 0.0 ? tolerance : o_.tolerance);
    }

    /// The eigenvector of A u = lambda M u with the smallest lambda (M: the diagonal `mass`), unit norm;
    /// `iterations` inverse-iteration steps (on the coarsest level when multigrid, then `refine` preconditioned
    /// steps on the finest).
    detail::ComplexVector smallest_eigenvector(const std::vector<double>& mass, int iterations, int refine = 8) {
        const auto n = Eigen::Index(mass.size());
        const auto start = [](Eigen::Index k) { return std::polar(1.0, 0.7 * double(k % 7)); };
        if (!multigrid()) {
            detail::ComplexVector u(n);
            for (Eigen::Index k = 0; k < n; ++k) u[k] = start(k);
            return inverse_iteration(u, mass, iterations,
                                     [&](const detail::ComplexVector& b) { return direct_->solve(b); });
        }
        // The coarse mass, P^H M P (diagonal: each aggregate's members' masses), level by level.
        std::vector<double> m = mass;
        for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
            std::vector<double> c(levels_[l].coarse, 0.0);
            for (std::size_t v = 0; v < m.size(); ++v) c[levels_[l].aggregate[v]] += m[v];
            m.swap(c);
        }
        detail::ComplexVector u(Eigen::Index(m.size()));
        for (Eigen::Index k = 0; k < u.size(); ++k) u[k] = start(k);
        u = inverse_iteration(u, m, iterations, [&](const detail::ComplexVector& b) { return direct_->solve(b); });
        for (std::size_t l = levels_.size() - 1; l-- > 0;) u = prolong(l, u);
        u /= u.norm();
        // Refinement: preconditioned inverse iteration (Knyazev's PINVIT), u <- u - V(A u - rho M u) with rho
        // the Rayleigh quotient: one V-cycle a step removes the aggregates' piecewise-constant error.
        for (int it = 0; it < refine; ++it) {
            const detail::ComplexVector au = levels_[0].a * u;
            detail::ComplexVector mu(n);
            for (Eigen::Index k = 0; k < n; ++k) mu[k] = mass[std::size_t(k)] * u[k];
            const double rho = u.dot(au).real() / u.dot(mu).real();
            u -= vcycle(0, au - rho * mu);
            const double norm = u.norm();
            if (!(norm > 0.0) || !std::isfinite(norm))
                throw std::runtime_error("connection solver: inverse iteration diverged");
            u /= norm;
        }
        return u;
    }

private:
    template <class Solve>
    static detail::ComplexVector inverse_iteration(detail::ComplexVector u, const std::vector<double>& mass,
                                                   int iterations, Solve&& solve) {
        for (int it = 0; it < iterations; ++it) {
            detail::ComplexVector mu(u.size());
            for (Eigen::Index k = 0; k < u.size(); ++k) mu[k] = mass[std::size_t(k)] * u[k];
            u = solve(mu);
            const double norm = u.norm();
            if (!(norm > 0.0) || !std::isfinite(norm))
                throw std::runtime_error("connection solver: inverse iteration diverged");
            u /= norm;
        }
        return u;
    }

    detail::ComplexVector prolong(std::size_t l, const detail::ComplexVector& coarse) const {
        const auto& lv = levels_[l];
        detail::ComplexVector out(Eigen::Index(lv.aggregate.size()));
        for (std::size_t v = 0; v < lv.aggregate.size(); ++v)
            out[Eigen::Index(v)] = lv.phase[v] * coarse[Eigen::Index(lv.aggregate[v])];
        return out;
    }
    detail::ComplexVector restrict_to(std::size_t l, const detail::ComplexVector& fine) const {
        const auto& lv = levels_[l];
        detail::ComplexVector out = detail::ComplexVector::Zero(Eigen::Index(lv.coarse));
        for (std::size_t v = 0; v < lv.aggregate.size(); ++v)
            out[Eigen::Index(lv.aggregate[v])] += std::conj(lv.phase[v]) * fine[Eigen::Index(v)];
        return out;
    }

    /// One Gauss-Seidel sweep on level l, forward or backward (row i of the Hermitian A is conj of column i).
    void sweep(std::size_t l, detail::ComplexVector& x, const detail::ComplexVector& b, bool forward) const {
        const auto& lv = levels_[l];
        const Eigen::Index n = lv.a.rows();
        for (Eigen::Index s = 0; s < n; ++s) {
            const Eigen::Index i = forward ? s : n - 1 - s;
            std::complex<double> sum = b[i];
            for (detail::ComplexMatrix::InnerIterator it(lv.a, i); it; ++it)
                if (it.row() != i) sum -= std::conj(it.value()) * x[it.row()];
            x[i] = sum * lv.inv_diag[std::size_t(i)];
        }
    }

    detail::ComplexVector vcycle(std::size_t l, const detail::ComplexVector& b) const {
        if (l + 1 == levels_.size()) return direct_->solve(b);
        detail::ComplexVector x = detail::ComplexVector::Zero(b.size());
        sweep(l, x, b, true);
        const detail::ComplexVector r = b - levels_[l].a * x;
        x += prolong(l, vcycle(l + 1, restrict_to(l, r)));
        sweep(l, x, b, false);
        return x;
    }

    detail::ComplexVector cg(const detail::ComplexVector& b, const detail::ComplexVector* x0, double tolerance) {
        const auto& a = levels_[0].a;
        detail::ComplexVector x = x0 ? *x0 : detail::ComplexVector::Zero(b.size());
        detail::ComplexVector r = b - a * x;
        const double goal = tolerance * b.norm();
        iterations_ = 0;
        if (r.norm() <= goal) return x;
        detail::ComplexVector z = vcycle(0, r), p = z;
        double rz = r.dot(z).real();
        for (iterations_ = 1; iterations_ <= o_.max_iterations; ++iterations_) {
            const detail::ComplexVector ap = a * p;
            const double pap = p.dot(ap).real();
            if (!(pap > 0.0)) break;
            const double alpha = rz / pap;
            x += alpha * p;
            r -= alpha * ap;
            if (r.norm() <= goal) break;
            z = vcycle(0, r);
            const double rz_next = r.dot(z).real();
            p = z + (rz_next / rz) * p;
            rz = rz_next;
        }
        if (!x.allFinite()) throw std::runtime_error("connection solver: conjugate gradients diverged");
        return x;
    }

    ConnectionSolverOptions o_;
    std::vector<detail::ConnectionLevel> levels_;
    std::unique_ptr<Eigen::SimplicialLDLT<detail::ComplexMatrix>> direct_;
    int iterations_ = 0;
};

}  // namespace zahir::npr
