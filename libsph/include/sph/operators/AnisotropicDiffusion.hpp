// The anisotropic diffusion operator div(K grad phi) as a sparse matrix over stencils, in two forms:
//
//   hessian       K : grad grad phi + (div K) . grad phi, with a Hessian stencil (FULL_INVERSE2_HESSIAN, ...) and a
//                 gradient stencil: one local second-derivative solve per particle, the use the seed's full Hessian
//                 opens (Asai et al., CMAME 415:116203, 2023). Row i: A_ij = sum_c m_c K_c(i) h_c(i,j) +
//                 sum_d (div K)_d(i) g_d(i,j), m_c = 1 on the diagonal entries and 2 on the mixed ones.
//   twoGradients  div(K grad phi) as two first derivatives: the flux F = K G phi at every particle, then its
//                 divergence, A = sum_d sum_e G_d diag(K_de) G_e, with the corrected gradient G (the form of
//                 Biriukov & Price, MNRAS 483:4901, 2019, for anisotropic conduction). Its stencil spans two rings
//                 of neighbours, and on a disordered cloud each factor carries an O(h) error.
// Both are A_ii = -sum_j A_ij: constants are in the null space.
//
// K is symmetric, given per particle by its D(D+1)/2 components in the order of the Hessian components
// (componentNames(Hessian, D): xx, yy, xy in 2D; xx, yy, zz, xy, yz, zx in 3D).
#pragma once
#include "sph/core/Selection.hpp"
#include "sph/operators/Stencil.hpp"

#include <Eigen/Sparse>

namespace sph {

enum class DiffusionForm { Hessian, TwoGradients };
const SelectionTable<DiffusionForm>& diffusionFormTable(); // "hessian", "twoGradients"

using DiffusionMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Number of independent components of a symmetric D x D tensor, and whether component c is a mixed one.
constexpr int tensorComponents(int D) { return D * (D + 1) / 2; }
inline bool isMixedComponent(int c, int D) { return c >= D; }
// The component index of K_de (d, e < D) in the Hessian order.
int tensorComponent(int d, int e, int D);

// The name of K : grad grad phi as a quantity (sphVerify --diffusivity) and an output (<output>_anisotropic of an
// operators task with a diffusivity).
inline constexpr const char* kAnisotropicQuantity = "anisotropic";

// K : H = sum_c m_c K_c H_c of one point (m components each, Hessian order).
inline double doubleContraction(const double* K, const double* H, int dim) {
  double s = 0;
  for (int c = 0; c < tensorComponents(dim); ++c) s += (isMixedComponent(c, dim) ? 2.0 : 1.0) * K[c] * H[c];
  return s;
}
// K : H per particle for a constant K (m numbers) from the Hessian's components (the first m entries of hessian, each
// a value per particle, in the Hessian order).
Eigen::VectorXd doubleContraction(const std::vector<double>& K, const std::vector<Eigen::VectorXd>& hessian, int dim);

// Rows of div(K grad phi) (rows with rowMask[i] != 0; the other rows are empty). hessian: the Hessian stencil (hessian
// form only); gradient: the gradient stencil, with every row built (twoGradients applies it at the neighbours too);
// K: N x m; divK: N x D, the divergence of K (hessian form only).
DiffusionMatrix diffusionMatrix(DiffusionForm form, const Stencil* hessian, const Stencil& gradient, const Eigen::MatrixXd& K,
                                const Eigen::MatrixXd& divK, int dim, const std::vector<char>& rowMask);

} // namespace sph
