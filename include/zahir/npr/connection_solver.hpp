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
#include <utility>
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
/// conj(phase[v]) A_vw phase[w] to entry (aggregate[v], aggregate[w]). Built column by column with a dense
/// accumulator (no triplets: a fine level's would be several hundred MB), rows sorted within each column.
inline ComplexMatrix galerkin(const ConnectionLevel& l) {
    const std::size_t n = l.aggregate.size(), nc = l.coarse;
    std::vector<std::uint32_t> first(nc + 1, 0), members(n);
    for (std::size_t v = 0; v < n; ++v) ++first[l.aggregate[v] + 1];
    for (std::size_t c = 0; c < nc; ++c) first[c + 1] += first[c];
    {
        std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
        for (std::size_t v = 0; v < n; ++v) members[fill[l.aggregate[v]]++] = std::uint32_t(v);
    }
    constexpr std::uint32_t unset = UINT32_MAX;
    std::vector<std::uint32_t> slot(nc, unset), rows;
    std::vector<std::complex<double>> sum;
    std::vector<int> outer(nc + 1, 0), inner;
    std::vector<std::complex<double>> values;
    inner.reserve(n * 2), values.reserve(n * 2);
    for (std::size_t c = 0; c < nc; ++c) {
        rows.clear();
        for (auto q = first[c]; q < first[c + 1]; ++q) {
            const std::size_t w = members[q];
            for (ComplexMatrix::InnerIterator it(l.a, Eigen::Index(w)); it; ++it) {
                const auto v = std::size_t(it.row());
                const std::uint32_t r = l.aggregate[v];
                if (slot[r] == unset) {
                    slot[r] = std::uint32_t(rows.size());
                    rows.push_back(r);
                    sum.resize(rows.size());
                    sum.back() = 0.0;
                }
                sum[slot[r]] += std::conj(l.phase[v]) * it.value() * l.phase[w];
            }
        }
        std::sort(rows.begin(), rows.end());
        for (const std::uint32_t r : rows) {
            inner.push_back(int(r));
            values.push_back(sum[slot[r]]);
        }
        for (const std::uint32_t r : rows) slot[r] = unset;
        outer[c + 1] = int(inner.size());
    }
    ComplexMatrix out(static_cast<Eigen::Index>(nc), static_cast<Eigen::Index>(nc));
    out.resizeNonZeros(Eigen::Index(inner.size()));
    std::copy(outer.begin(), outer.end(), out.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), out.innerIndexPtr());
    std::copy(values.begin(), values.end(), out.valuePtr());
    return out;
}

/// The Hermitian connection matrix of `edges` (i < j, sorted by i then j, no repeats): A_ji = -weight(e) r(e),
/// A_ij = conj(A_ji), A_ii = diag[i] + the weights of i's edges. Filled in place, column by column with rows
/// sorted (no triplets): column c holds its edges to lower vertices, the diagonal, then those to higher ones.
/// `edge(k)` returns edge k's {i, j, weight, r}; an edge of zero weight is left out.
template <class Edge>
ComplexMatrix connection_matrix(std::size_t n, std::size_t edge_count, Edge&& edge, const std::vector<double>& diag) {
    std::vector<int> below(n, 0), above(n, 0);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < edge_count; ++k) {
        const auto e = edge(k);
        if (e.weight == 0.0) continue;
        ++above[e.i], ++below[e.j], ++kept;
    }
    ComplexMatrix a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    a.resizeNonZeros(Eigen::Index(n + 2 * kept));
    int* outer = a.outerIndexPtr();
    int* inner = a.innerIndexPtr();
    std::complex<double>* value = a.valuePtr();
    outer[0] = 0;
    for (std::size_t c = 0; c < n; ++c) outer[c + 1] = outer[c] + below[c] + 1 + above[c];
    std::vector<int> low(n), high(n);
    std::vector<double> d(diag);
    for (std::size_t c = 0; c < n; ++c) low[c] = outer[c], high[c] = outer[c] + below[c] + 1;
    for (std::size_t k = 0; k < edge_count; ++k) {
        const auto e = edge(k);
        if (e.weight == 0.0) continue;
        d[e.i] += e.weight, d[e.j] += e.weight;
        const std::complex<double> aji = -e.weight * e.r;
        inner[high[e.i]] = int(e.j), value[high[e.i]++] = aji;           // column i, row j > i
        inner[low[e.j]] = int(e.i), value[low[e.j]++] = std::conj(aji);  // column j, row i < j
    }
    for (std::size_t c = 0; c < n; ++c) inner[low[c]] = int(c), value[low[c]] = d[c];
    return a;
}

/// One edge of a connection matrix (connection_matrix's `edge`).
struct ConnectionEdge {
    std::size_t i = 0, j = 0;
    double weight = 0.0;
    std::complex<double> r{1.0};
};

}  // namespace detail

/// LDLT or multigrid-preconditioned CG for one Hermitian positive definite connection matrix (see above).
class ConnectionSolver {
public:
    /// `a` by value: pass it with std::move (a large level is kept, not copied).
    explicit ConnectionSolver(detail::ComplexMatrix a, const ConnectionSolverOptions& o = {}) : o_(o) {
        if (std::size_t(a.rows()) <= o.direct_limit) {
            direct_ = std::make_unique<Eigen::SimplicialLDLT<detail::ComplexMatrix>>(a);
            if (direct_->info() != Eigen::Success) throw std::runtime_error("connection solver: factorisation failed");
            return;
        }
        levels_.reserve(32);  // no reallocation: it would copy every level's matrix (a ConnectionLevel's copy)
        levels_.push_back({std::move(a), {}, {}, {}, 0});
        while (std::size_t(levels_.back().a.rows()) > o.coarse_limit && levels_.size() < levels_.capacity()) {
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
        work_.resize(levels_.size());
        for (std::size_t l = 0; l + 1 < levels_.size(); ++l) work_[l].r.resize(levels_[l].a.rows());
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
        for (std::size_t l = levels_.size() - 1; l-- > 0;) {
            detail::ComplexVector fine(Eigen::Index(levels_[l].aggregate.size()));
            for (std::size_t v = 0; v < levels_[l].aggregate.size(); ++v)
                fine[Eigen::Index(v)] = levels_[l].phase[v] * u[Eigen::Index(levels_[l].aggregate[v])];
            u.swap(fine);
        }
        u /= u.norm();
        // Refinement: preconditioned inverse iteration (Knyazev's PINVIT), u <- u - V(A u - rho M u) with rho
        // the Rayleigh quotient: one V-cycle a step removes the aggregates' piecewise-constant error.
        detail::ComplexVector au(n), mu(n), step(n);
        for (int it = 0; it < refine; ++it) {
            product(0, u, au);
            for (Eigen::Index k = 0; k < n; ++k) mu[k] = mass[std::size_t(k)] * u[k];
            const double rho = u.dot(au).real() / u.dot(mu).real();
            au -= rho * mu;
            vcycle(0, au, step);
            u -= step;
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

    /// y = A x for level l's Hermitian A: row i is the conjugate of column i, so each y_i is one gather.
    void product(std::size_t l, const detail::ComplexVector& x, detail::ComplexVector& y) const {
        const auto& a = levels_[l].a;
        const int* outer = a.outerIndexPtr();
        const int* inner = a.innerIndexPtr();
        const std::complex<double>* v = a.valuePtr();
        for (Eigen::Index i = 0; i < a.outerSize(); ++i) {
            std::complex<double> sum = 0.0;
            for (int q = outer[i]; q < outer[i + 1]; ++q) sum += std::conj(v[q]) * x[inner[q]];
            y[i] = sum;
        }
    }

    /// One Gauss-Seidel sweep on level l, forward or backward (row i of the Hermitian A is conj of column i).
    void sweep(std::size_t l, detail::ComplexVector& x, const detail::ComplexVector& b, bool forward) const {
        const auto& lv = levels_[l];
        const Eigen::Index n = lv.a.rows();
        const int* outer = lv.a.outerIndexPtr();
        const int* inner = lv.a.innerIndexPtr();
        const std::complex<double>* v = lv.a.valuePtr();
        for (Eigen::Index s = 0; s < n; ++s) {
            const Eigen::Index i = forward ? s : n - 1 - s;
            std::complex<double> sum = b[i];
            for (int q = outer[i]; q < outer[i + 1]; ++q)
                if (inner[q] != i) sum -= std::conj(v[q]) * x[inner[q]];
            x[i] = sum * lv.inv_diag[std::size_t(i)];
        }
    }

    /// x = V-cycle(b) on level l, in the level's own buffers (a large level's vectors are allocated once, not
    /// on every cycle: freeing and allocating them again made page faults a quarter of the time).
    void vcycle(std::size_t l, const detail::ComplexVector& b, detail::ComplexVector& x) {
        if (l + 1 == levels_.size()) {
            x = direct_->solve(b);
            return;
        }
        auto& w = work_[l];
        const auto& lv = levels_[l];
        x.setZero(b.size());
        sweep(l, x, b, true);
        product(l, x, w.r);
        w.r = b - w.r;
        w.bc.setZero(Eigen::Index(lv.coarse));
        for (std::size_t v = 0; v < lv.aggregate.size(); ++v)
            w.bc[Eigen::Index(lv.aggregate[v])] += std::conj(lv.phase[v]) * w.r[Eigen::Index(v)];
        vcycle(l + 1, w.bc, w.xc);
        for (std::size_t v = 0; v < lv.aggregate.size(); ++v)
            x[Eigen::Index(v)] += lv.phase[v] * w.xc[Eigen::Index(lv.aggregate[v])];
        sweep(l, x, b, false);
    }

    detail::ComplexVector cg(const detail::ComplexVector& b, const detail::ComplexVector* x0, double tolerance) {
        const Eigen::Index n = b.size();
        detail::ComplexVector x = x0 ? *x0 : detail::ComplexVector::Zero(n);
        detail::ComplexVector r(n), z(n), p(n), ap(n);
        product(0, x, r);
        r = b - r;
        const double goal = tolerance * b.norm();
        iterations_ = 0;
        if (r.norm() <= goal) return x;
        vcycle(0, r, z);
        p = z;
        double rz = r.dot(z).real();
        for (iterations_ = 1; iterations_ <= o_.max_iterations; ++iterations_) {
            product(0, p, ap);
            const double pap = p.dot(ap).real();
            if (!(pap > 0.0)) break;
            const double alpha = rz / pap;
            x += alpha * p;
            r -= alpha * ap;
            if (r.norm() <= goal) break;
            vcycle(0, r, z);
            const double rz_next = r.dot(z).real();
            p = z + (rz_next / rz) * p;
            rz = rz_next;
        }
        if (!x.allFinite()) throw std::runtime_error("connection solver: conjugate gradients diverged");
        return x;
    }

    struct Work {
        detail::ComplexVector r, bc, xc;  // level l's residual, and level l + 1's right-hand side and solution
    };

    ConnectionSolverOptions o_;
    std::vector<detail::ConnectionLevel> levels_;
    std::unique_ptr<Eigen::SimplicialLDLT<detail::ComplexMatrix>> direct_;
    std::vector<Work> work_;
    int iterations_ = 0;
};

}  // namespace zahir::npr
