// "ilu0" pressure preconditioner: incomplete LU with zero fill, ILU(0) (Saad, Iterative Methods for Sparse
// Linear Systems, 2nd ed., 2003, Algorithm 10.4), in a two-domain order that lets two threads share its
// factorisation and its triangular solves (see sph/linalg/PressurePreconditioner.hpp).
//
//   for i = 1..n, for k < i with a_ik != 0:  a_ik /= a_kk;  a_ij -= a_ik a_kj  for j > k with a_ij != 0
//   L = unit lower part, U = upper part; apply: z = U^-1 L^-1 r
//
// Order. The solver assembles the rows in cell order (row-major cells), so the first and the second half of the
// rows are two slabs of the domain. The separator S is the set of second-half rows coupled (either way) to a
// first-half row; the rest of each half (D0, D1) is coupled only to itself and to S. In the order D0, D1, S the
// rows of D0 and of D1 are factorised and solved independently, one thread each, and only S (a band about one
// support radius wide, a few per cent of the rows) is serial. The order depends on the matrix only, never on
// the thread count, so results are the same for any number of threads.
//
// The factors keep A's sparsity pattern, so a factorisation costs about one pass over the rows' neighbour pairs
// (a few ms at 10^4 particles, against about 100 ms for ILUT). Between two set-ups the solver applies the factors
// of an earlier step's matrix: the unknowns keep their numbering (the cell order is renewed only with the
// preconditioner), and the particles move by a fraction of dx per step. Measured on a dumped Re = 1000 cavity PPE (11,236 rows, 234k
// entries): 32 BiCGSTAB iterations in natural order and 36 in this order, against ILUT's 14, at 0.26 ms per
// application against ILUT's 0.68 ms. A pivot smaller than 1e-12 of its row's original diagonal is replaced by
// that diagonal (a guard; not seen on the shipped cases).
//
// Precision. The factorisation runs in double; the solves then read L and U in single precision (4 B instead of 8
// per entry, a third less traffic per solve) and multiply by the inverse pivots instead of dividing. The rows are
// summed in four interleaved partial sums (sph/core/InterleavedSum.hpp); the vectors stay in double. A preconditioner
// only has to be close to A^-1, and BiCGSTAB still converges on the double-precision system: on the Re = 1000
// cavity to t = 1, 26.2 iterations per step against 26.1, and the PPE solve of the 10^4 Taylor-Green bench took
// 0.82-0.95 of its time (three alternating runs, 1 thread).
#include "sph/linalg/PressurePreconditioner.hpp"
#include "sph/core/InterleavedSum.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sph {

namespace {
class IluZeroPreconditioner final : public PressurePreconditioner {
public:
  void compute(const PpeMatrix& A) override {
    n_ = A.rows();
    permute(A);
    std::array<std::vector<int>, 2> slot{std::vector<int>(size_t(n_), -1), std::vector<int>(size_t(n_), -1)};
#pragma omp parallel for schedule(static, 1)
    for (int k = 0; k < 2; ++k) factorRows(start_[size_t(k)], start_[size_t(k) + 1], slot[size_t(k)]);
    factorRows(start_[2], n_, slot[0]); // the separator, after both domains
    if (missingDiagonal_) return;
    // The solves read the factors in single precision and multiply by the inverse pivots (see the header).
    factor_.resize(value_.size());
    inversePivot_.resize(size_t(n_));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n_; ++i) {
      for (int q = row_[size_t(i)]; q < row_[size_t(i) + 1]; ++q) factor_[size_t(q)] = float(value_[size_t(q)]);
      inversePivot_[size_t(i)] = 1.0 / value_[size_t(diag_[size_t(i)])];
    }
    std::vector<double>().swap(value_);
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override {
    if (missingDiagonal_) return r; // not a PPE matrix (every PPE row has its diagonal): identity
    // x: the solution in the factor's order; r is read and z written in the original order as the rows go.
    Eigen::VectorXd x(n_), z(n_);
#pragma omp parallel for schedule(static, 1)
    for (int k = 0; k < 2; ++k) forward(r, x, start_[size_t(k)], start_[size_t(k) + 1]);
    forward(r, x, start_[2], n_);
    backward(x, z, start_[2], n_);
#pragma omp parallel for schedule(static, 1)
    for (int k = 0; k < 2; ++k) backward(x, z, start_[size_t(k)], start_[size_t(k) + 1]);
    return z;
  }
  std::string name() const override { return "ilu0"; }

private:
  // old_[k]: the original row of row k in the order D0, D1, S; start_ = {0, start of D1, start of S}.
  void permute(const PpeMatrix& A) {
    const Index half = n_ / 2;
    std::vector<char> separator(size_t(n_), 0);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n_; ++i)
      for (PpeMatrix::InnerIterator it(A, i); it; ++it) {
        const Index j = it.col();
        // a second-half row coupled to the first half, seen from either side (rows i and j may be marked by
        // two threads at once, hence the atomic writes)
        const Index marked = i >= half && j < half ? i : i < half && j >= half ? j : -1;
        if (marked < 0) continue;
        char& mark = separator[size_t(marked)];
#pragma omp atomic write
        mark = 1;
      }
    old_.clear();
    for (Index i = 0; i < half; ++i) old_.push_back(i);
    start_[1] = Index(old_.size());
    for (Index i = half; i < n_; ++i)
      if (!separator[size_t(i)]) old_.push_back(i);
    start_[2] = Index(old_.size());
    for (Index i = half; i < n_; ++i)
      if (separator[size_t(i)]) old_.push_back(i);
    std::vector<Index> fresh(static_cast<size_t>(n_));
    for (Index k = 0; k < n_; ++k) fresh[size_t(old_[size_t(k)])] = k;
    row_.assign(size_t(n_) + 1, 0);
    for (Index k = 0; k < n_; ++k) row_[size_t(k) + 1] = row_[size_t(k)] + int(A.outerIndexPtr()[old_[size_t(k)] + 1] - A.outerIndexPtr()[old_[size_t(k)]]);
    col_.resize(size_t(row_.back()));
    value_.resize(size_t(row_.back()));
    diag_.assign(size_t(n_), -1);
    bool missing = false;
#pragma omp parallel reduction(|| : missing)
    {
      std::vector<std::pair<int, double>> entries;
#pragma omp for schedule(static)
      for (Index k = 0; k < n_; ++k) {
        entries.clear();
        for (PpeMatrix::InnerIterator it(A, old_[size_t(k)]); it; ++it) entries.emplace_back(int(fresh[size_t(it.col())]), it.value());
        std::sort(entries.begin(), entries.end());
        int q = row_[size_t(k)];
        for (const auto& [c, v] : entries) {
          if (c == k) diag_[size_t(k)] = q;
          col_[size_t(q)] = c;
          value_[size_t(q++)] = v;
        }
        if (diag_[size_t(k)] < 0) missing = true;
      }
    }
    missingDiagonal_ = missing;
  }

  // ILU(0) of rows [b, e), whose earlier couplings are all factorised already. slot: scratch, all -1.
  void factorRows(Index b, Index e, std::vector<int>& slot) {
    if (missingDiagonal_) return;
    for (Index i = b; i < e; ++i) {
      const int rb = row_[size_t(i)], re = row_[size_t(i) + 1];
      for (int q = rb; q < re; ++q) slot[size_t(col_[size_t(q)])] = q;
      const double original = value_[size_t(diag_[size_t(i)])];
      for (int q = rb; q < re && col_[size_t(q)] < i; ++q) {
        const int k = col_[size_t(q)];
        const double lik = value_[size_t(q)] /= value_[size_t(diag_[size_t(k)])];
        for (int r = diag_[size_t(k)] + 1; r < row_[size_t(k) + 1]; ++r) {
          const int s = slot[size_t(col_[size_t(r)])];
          if (s >= 0) value_[size_t(s)] -= lik * value_[size_t(r)];
        }
      }
      for (int q = rb; q < re; ++q) slot[size_t(col_[size_t(q)])] = -1;
      double& pivot = value_[size_t(diag_[size_t(i)])];
      if (!(std::abs(pivot) > 1e-12 * std::abs(original))) pivot = original != 0 ? original : 1.0;
    }
  }
  void forward(const Eigen::VectorXd& r, Eigen::VectorXd& x, Index b, Index e) const { // L y = r, unit diagonal
    for (Index i = b; i < e; ++i) {
      x[i] = r[old_[size_t(i)]];
      x[i] -= interleavedSum(row_[size_t(i)], diag_[size_t(i)], [&](int q) { return double(factor_[size_t(q)]) * x[col_[size_t(q)]]; });
    }
  }
  void backward(Eigen::VectorXd& x, Eigen::VectorXd& z, Index b, Index e) const { // U x = y; z = x in the original order
    for (Index i = e - 1; i >= b; --i) {
      const double s = interleavedSum(diag_[size_t(i)] + 1, row_[size_t(i) + 1], [&](int q) { return double(factor_[size_t(q)]) * x[col_[size_t(q)]]; });
      x[i] = (x[i] - s) * inversePivot_[size_t(i)];
      z[old_[size_t(i)]] = x[i];
    }
  }

  Index n_ = 0;
  std::array<Index, 3> start_{};
  std::vector<Index> old_;
  std::vector<int> row_, col_, diag_;
  std::vector<double> value_, inversePivot_; // value_: the factorisation's working copy, freed after compute()
  std::vector<float> factor_;                 // L and U off the diagonal, as the solves read them
  bool missingDiagonal_ = false;
};
} // namespace

std::unique_ptr<PressurePreconditioner> makeIluZeroPreconditioner() { return std::make_unique<IluZeroPreconditioner>(); }

} // namespace sph
