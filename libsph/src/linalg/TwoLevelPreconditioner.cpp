// "twoLevel" pressure preconditioner: ilu0 plus an additive coarse-grid correction on plain aggregates
// (unsmoothed aggregation; Vanek, Mandel & Brezina, Computing 56:179, 1996, and Notay, ETNA 37:123, 2010, for
// aggregation as a two-level method):
//
//   z = ILU(0)^-1 r + P A_c^-1 P^T r,    A_c = P^T A P,
//
// P the piecewise-constant prolongation of the aggregates: row i of P is e_agg(i). ILU(0) damps the error's
// high frequencies, the coarse solve its smooth part, which ILU(0) reduces only slowly (on the Re = 1000 cavity
// GMRES + ilu0 reduced the residual by about 0.87 per product).
//
// Aggregates. Greedy over the rows in order (the solver's cell order): an unassigned row opens an aggregate with
// its unassigned neighbours in A's pattern; rows left over (all their neighbours taken) join the aggregate of
// their largest-magnitude neighbour. Serial and order-only, so the same for any thread count.
//
// For the PPE the coarse matrix is singular like A (rows sum to zero: constants are its null space); its first
// equation is then replaced by z_0 = 0, which picks one solution, and the constant is left to the Krylov solver
// (the zero-mean constraint, IsphSolver step 5). A_c is factorised by Eigen's SparseLU at each set-up; on the
// Re = 1000 cavity (11,236 rows) there are 446 aggregates of about 25 rows.
//
// Measured on the Re = 1000 cavity, 0.5 L/U from the t = 50 state, GMRES at 1e-2, 1 thread: 11.9 products per step
// against ilu0's 16.7, 0.61-0.68 of its PPE time (two alternating pairs). Smaller aggregates (only neighbours with
// |a_ij| >= 0.3 or 0.6 of the row's largest: 1,353 or 1,808 aggregates) took 14.2 and 14.0 products; aggregating
// the aggregates once more (55) took 12.3; the multiplicative form (the coarse solve on r - A z) took 8.0 products
// but more time, for its extra product with A.
#include "sph/linalg/PressurePreconditioner.hpp"

#include "sph/core/Error.hpp"

#include <Eigen/SparseLU>

#include <cmath>
#include <vector>

namespace sph {

namespace {
class TwoLevelPreconditioner final : public PressurePreconditioner {
public:
  TwoLevelPreconditioner() : smoother_(makeIluZeroPreconditioner()) {}

  void compute(const PpeMatrix& A) override {
    smoother_->compute(A);
    aggregate(A);
    // Singular like the PPE (every row sums to zero)? Then the coarse matrix is too, and its first equation is
    // replaced by z_0 = 0.
    pinned_ = true;
    for (Index i = 0; i < A.rows() && pinned_; ++i) {
      double sum = 0, scale = 0;
      for (PpeMatrix::InnerIterator it(A, i); it; ++it) { sum += it.value(); scale += std::abs(it.value()); }
      pinned_ = std::abs(sum) <= 1e-10 * scale;
    }
    const int nc = coarse_;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(size_t(A.nonZeros()));
    for (Index i = 0; i < A.rows(); ++i) {
      const int I = agg_[size_t(i)];
      if (pinned_ && I == 0) continue; // row 0 of A_c is replaced below
      for (PpeMatrix::InnerIterator it(A, i); it; ++it) t.emplace_back(I, agg_[size_t(it.col())], it.value());
    }
    if (pinned_) t.emplace_back(0, 0, 1.0);
    Eigen::SparseMatrix<double> Ac(nc, nc);
    Ac.setFromTriplets(t.begin(), t.end());
    Ac.makeCompressed();
    lu_.compute(Ac);
    SPH_CHECK(lu_.info() == Eigen::Success, "twoLevel: coarse factorisation failed (" << nc << " aggregates)");
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override {
    Eigen::VectorXd z = smoother_->apply(r);
    Eigen::VectorXd rc = Eigen::VectorXd::Zero(coarse_);
    for (Index i = 0; i < r.size(); ++i) rc[agg_[size_t(i)]] += r[i];
    if (pinned_) rc[0] = 0.0;
    const Eigen::VectorXd zc = lu_.solve(rc);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < r.size(); ++i) z[i] += zc[agg_[size_t(i)]];
    return z;
  }

  std::string name() const override { return "twoLevel"; }

private:
  void aggregate(const PpeMatrix& A) {
    const Index n = A.rows();
    agg_.assign(size_t(n), -1);
    int next = 0;
    for (Index i = 0; i < n; ++i) {
      if (agg_[size_t(i)] >= 0) continue;
      bool free = true; // open an aggregate only where all neighbours are still free (well-shaped aggregates)
      for (PpeMatrix::InnerIterator it(A, i); it && free; ++it) free = agg_[size_t(it.col())] < 0;
      if (!free) continue;
      for (PpeMatrix::InnerIterator it(A, i); it; ++it) agg_[size_t(it.col())] = next;
      agg_[size_t(i)] = next++;
    }
    for (Index i = 0; i < n; ++i) { // leftovers join their strongest aggregated neighbour
      if (agg_[size_t(i)] >= 0) continue;
      double best = -1;
      int to = -1;
      for (PpeMatrix::InnerIterator it(A, i); it; ++it) {
        const int a = agg_[size_t(it.col())];
        if (it.col() != i && a >= 0 && std::abs(it.value()) > best) { best = std::abs(it.value()); to = a; }
      }
      agg_[size_t(i)] = to >= 0 ? to : next++;
    }
    coarse_ = next;
  }

  std::unique_ptr<PressurePreconditioner> smoother_;
  std::vector<int> agg_;
  int coarse_ = 0;
  bool pinned_ = false;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
};
} // namespace

std::unique_ptr<PressurePreconditioner> makeTwoLevelPreconditioner() { return std::make_unique<TwoLevelPreconditioner>(); }

} // namespace sph
