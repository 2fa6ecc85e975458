// "ilu0" pressure preconditioner: incomplete LU with zero fill, ILU(0) (Saad, Iterative Methods for Sparse
// Linear Systems, 2nd ed., 2003, Algorithm 10.4), on the PPE matrix in the order the solver assembles it (cell
// order; see sph/solver/PressurePreconditioner.hpp).
//
//   for i = 1..n, for k < i with a_ik != 0:  a_ik /= a_kk;  a_ij -= a_ik a_kj  for j > k with a_ij != 0
//   L = unit lower part, U = upper part; apply: z = U^-1 L^-1 r
//
// The factors keep A's sparsity pattern, so the factorisation costs about one pass over the rows' neighbour
// pairs (a few ms at 10^4 particles, against about 100 ms for ILUT) and is redone at every step: the
// preconditioner never goes stale while the particles move. Measured on a dumped Re = 1000 cavity PPE
// (11,236 rows, 234k entries): 32 BiCGSTAB iterations against ILUT's 14, but 0.26 ms per application against
// 0.68 ms. A pivot smaller than 1e-12 of its row's original diagonal is replaced by that diagonal (a guard;
// not seen on the shipped cases).
#include "sph/solver/PressurePreconditioner.hpp"

#include <cmath>

namespace sph {

namespace {
class IluZeroPreconditioner final : public PressurePreconditioner {
public:
  void compute(const PpeMatrix& A) override {
    n_ = A.rows();
    row_.assign(A.outerIndexPtr(), A.outerIndexPtr() + n_ + 1);
    col_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    value_.assign(A.valuePtr(), A.valuePtr() + A.nonZeros());
    diag_.assign(size_t(n_), -1);
    for (Index i = 0; i < n_; ++i)
      for (int q = row_[size_t(i)]; q < row_[size_t(i) + 1]; ++q)
        if (col_[size_t(q)] == i) diag_[size_t(i)] = q;
    std::vector<int> slot(size_t(n_), -1); // slot[j]: position of a_ij in row i, -1 outside its pattern
    for (Index i = 0; i < n_; ++i) {
      const int b = row_[size_t(i)], e = row_[size_t(i) + 1];
      for (int q = b; q < e; ++q) slot[size_t(col_[size_t(q)])] = q;
      const double original = diag_[size_t(i)] >= 0 ? value_[size_t(diag_[size_t(i)])] : 1.0;
      for (int q = b; q < e && col_[size_t(q)] < i; ++q) {
        const int k = col_[size_t(q)];
        const double lik = value_[size_t(q)] /= value_[size_t(diag_[size_t(k)])];
        for (int r = diag_[size_t(k)] + 1; r < row_[size_t(k) + 1]; ++r) {
          const int s = slot[size_t(col_[size_t(r)])];
          if (s >= 0) value_[size_t(s)] -= lik * value_[size_t(r)];
        }
      }
      for (int q = b; q < e; ++q) slot[size_t(col_[size_t(q)])] = -1;
      if (diag_[size_t(i)] < 0) { missingDiagonal_ = true; continue; }
      double& pivot = value_[size_t(diag_[size_t(i)])];
      if (!(std::abs(pivot) > 1e-12 * std::abs(original))) pivot = original != 0 ? original : 1.0;
    }
  }
  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override {
    Eigen::VectorXd x = r;
    if (missingDiagonal_) return x; // not a PPE matrix (every PPE row has its diagonal): identity
    for (Index i = 0; i < n_; ++i) { // L y = r, unit diagonal
      double s = x[i];
      for (int q = row_[size_t(i)]; q < diag_[size_t(i)]; ++q) s -= value_[size_t(q)] * x[col_[size_t(q)]];
      x[i] = s;
    }
    for (Index i = n_ - 1; i >= 0; --i) { // U z = y
      double s = x[i];
      for (int q = diag_[size_t(i)] + 1; q < row_[size_t(i) + 1]; ++q) s -= value_[size_t(q)] * x[col_[size_t(q)]];
      x[i] = s / value_[size_t(diag_[size_t(i)])];
    }
    return x;
  }
  bool refreshEveryStep() const override { return true; }
  std::string name() const override { return "ilu0"; }

private:
  Index n_ = 0;
  std::vector<int> row_, col_, diag_;
  std::vector<double> value_;
  bool missingDiagonal_ = false;
};
} // namespace

std::unique_ptr<PressurePreconditioner> makeIluZeroPreconditioner() { return std::make_unique<IluZeroPreconditioner>(); }

} // namespace sph
