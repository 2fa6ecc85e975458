// Stencil apply and matrix conversion (see sph/operators/Stencil.hpp).
#include "sph/operators/Stencil.hpp"
#include "sph/core/InterleavedSum.hpp"

namespace sph {

int Stencil::component(const std::string& name) const {
  for (size_t c = 0; c < components.size(); ++c)
    if (components[c] == name) return int(c);
  throw InternalError("stencil has no component '" + name + "'");
}

void Stencil::apply(int c, const Eigen::VectorXd& phi, Eigen::VectorXd& out) const {
  const Index n = rows();
  SPH_CHECK(phi.size() == n, "field size " << phi.size() << " != stencil rows " << n);
  out.resize(n);
  const double* w = a.data() + size_t(c) * size_t(nPairs_);
  const Index* off = offset_->data();
  const int* nb = neighbour_->data();
  const double* f = phi.data();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const double fi = f[i];
    const double s = interleavedSum(off[i], off[i + 1], [&](Index p) { return w[p] * (f[nb[p]] - fi); });
    out[i] = addsIdentity ? fi + s : s;
  }
}

Stencil Stencil::slice(int first, std::vector<std::string> names) const {
  SPH_CHECK(first >= 0 && first + int(names.size()) <= componentCount(), "slice of components " << first << "+" << names.size());
  Stencil s;
  s.components = std::move(names);
  s.addsIdentity = addsIdentity;
  s.stats = stats;
  s.pattern_ = pattern_;
  s.offset_ = offset_;
  s.neighbour_ = neighbour_;
  s.nPairs_ = nPairs_;
  s.a.assign(a.begin() + std::ptrdiff_t(first) * nPairs_, a.begin() + std::ptrdiff_t(first + int(s.components.size())) * nPairs_);
  return s;
}

void Stencil::dropComponentsFrom(int count) {
  SPH_CHECK(count >= 0 && count <= componentCount(), "keep " << count << " of " << componentCount() << " components");
  components.resize(size_t(count));
  a.resize(size_t(count) * size_t(nPairs_));
}

void Stencil::appendTriplets(int c, std::vector<Eigen::Triplet<double>>& t, const std::vector<char>& rowMask) const {
  for (Index i = 0; i < rows(); ++i) {
    if (!rowMask.empty() && !rowMask[size_t(i)]) continue;
    double diag = addsIdentity ? 1.0 : 0.0;
    for (Index p = begin(i); p < end(i); ++p) {
      t.emplace_back(i, neighbour(p), weight(c, p));
      diag -= weight(c, p);
    }
    t.emplace_back(i, i, diag);
  }
}

Eigen::SparseMatrix<double, Eigen::RowMajor> Stencil::toMatrix(int c) const {
  const Index n = rows();
  Eigen::SparseMatrix<double, Eigen::RowMajor> m(n, n);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(nPairs_ + n));
  appendTriplets(c, t);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

Eigen::VectorXd divergence(const Stencil& gradient, const Eigen::MatrixXd& field) {
  SPH_CHECK(field.cols() == gradient.componentCount(), "field has " << field.cols() << " components, gradient stencil "
                                                                   << gradient.componentCount());
  Eigen::VectorXd div = Eigen::VectorXd::Zero(gradient.rows()), part;
  for (int d = 0; d < gradient.componentCount(); ++d) {
    gradient.apply(d, field.col(d), part);
    div += part;
  }
  return div;
}

} // namespace sph
