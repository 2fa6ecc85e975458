// The anisotropic diffusion matrix (see sph/operators/AnisotropicDiffusion.hpp).
#include "sph/operators/AnisotropicDiffusion.hpp"

namespace sph {

const SelectionTable<DiffusionForm>& diffusionFormTable() {
  static const SelectionTable<DiffusionForm> t("diffusion form", {
      {{"hessian", "K : grad grad phi + (div K) . grad phi from a Hessian and a gradient stencil", {}}, DiffusionForm::Hessian},
      {{"twoGradients", "div(K G phi) with the corrected gradient G applied twice (Biriukov & Price 2019)", {}},
       DiffusionForm::TwoGradients},
  });
  return t;
}

int tensorComponent(int d, int e, int D) {
  if (d == e) return d;
  if (d > e) std::swap(d, e);
  if (D == 2) return 2;
  // 3D: xy (3), yz (4), zx (5)
  if (d == 0 && e == 1) return 3;
  if (d == 1 && e == 2) return 4;
  return 5;
}

Eigen::VectorXd doubleContraction(const std::vector<double>& K, const std::vector<Eigen::VectorXd>& H, int dim) {
  const int m = tensorComponents(dim);
  SPH_CHECK(int(K.size()) == m && int(H.size()) >= m, "K : H with " << K.size() << " and " << H.size() << " components in " << dim << "D");
  Eigen::VectorXd out(H[0].size());
  double h[6];
  for (Index i = 0; i < out.size(); ++i) {
    for (int c = 0; c < m; ++c) h[c] = H[size_t(c)][i];
    out[i] = doubleContraction(K.data(), h, dim);
  }
  return out;
}

DiffusionMatrix diffusionMatrix(DiffusionForm form, const Stencil* hessian, const Stencil& gradient, const Eigen::MatrixXd& K,
                                const Eigen::MatrixXd& divK, int dim, const std::vector<char>& rowMask) {
  const Index n = gradient.rows();
  const int m = tensorComponents(dim);
  SPH_CHECK(K.rows() == n && K.cols() == m, "diffusivity has " << K.rows() << " x " << K.cols() << " entries for " << n << " rows");
  SPH_CHECK(gradient.componentCount() == dim, "gradient stencil with " << gradient.componentCount() << " components");
  SPH_CHECK(Index(rowMask.size()) == n, "row mask size");
  DiffusionMatrix A(n, n);
  if (form == DiffusionForm::Hessian) {
    SPH_CHECK(hessian && hessian->componentCount() == m && hessian->rows() == n, "hessian form needs a Hessian stencil");
    SPH_CHECK(divK.rows() == n && divK.cols() == dim, "div K has " << divK.rows() << " x " << divK.cols() << " entries");
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(size_t(hessian->pairs() + gradient.pairs() + n));
    for (Index i = 0; i < n; ++i) {
      if (!rowMask[size_t(i)]) continue;
      double diag = 0;
      auto add = [&](const Stencil& s, int c, double factor) {
        if (factor == 0) return;
        for (Index p = s.begin(i); p < s.end(i); ++p) {
          const double a = factor * s.weight(c, p);
          t.emplace_back(i, s.neighbour(p), a);
          diag -= a;
        }
      };
      for (int c = 0; c < m; ++c) add(*hessian, c, (isMixedComponent(c, dim) ? 2.0 : 1.0) * K(i, c));
      for (int d = 0; d < dim; ++d) add(gradient, d, divK(i, d));
      t.emplace_back(i, i, diag);
    }
    A.setFromTriplets(t.begin(), t.end()); // duplicates (a neighbour in both stencils) are summed
    return A;
  }
  // twoGradients: sum_d G_d^(masked rows) diag(K_de) G_e
  Eigen::VectorXd mask(n);
  for (Index i = 0; i < n; ++i) mask[i] = rowMask[size_t(i)] ? 1.0 : 0.0;
  std::vector<DiffusionMatrix> G(static_cast<size_t>(dim));
  for (int d = 0; d < dim; ++d) G[size_t(d)] = gradient.toMatrix(d);
  for (int e = 0; e < dim; ++e) {
    DiffusionMatrix flux(n, n); // sum_d G_d diag(K_de): the divergence of the flux of component e
    for (int d = 0; d < dim; ++d) {
      const DiffusionMatrix scaled = G[size_t(d)] * K.col(tensorComponent(d, e, dim)).asDiagonal();
      flux = d == 0 ? scaled : DiffusionMatrix(flux + scaled);
    }
    const DiffusionMatrix term = mask.asDiagonal() * DiffusionMatrix(flux * G[size_t(e)]);
    A = e == 0 ? term : DiffusionMatrix(A + term);
  }
  A.prune(0.0);
  return A;
}

} // namespace sph
