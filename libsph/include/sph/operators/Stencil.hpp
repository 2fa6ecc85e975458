// Stencil: an operator built once into per-pair weights, then applied many times (Compadre's "alphas").
//
//   explicit use:  out_c(i) = [phi_i if addsIdentity] + sum_{j in N(i)} a_c(i,j) (phi_j - phi_i)
//   implicit use:  toMatrix(c) gives the same rows as a sparse matrix: A_ij = a_c(i,j), A_ii = -sum_j a_c(i,j)
//                  (+1 with addsIdentity), so an implicit solve uses exactly the explicit discretisation.
//
// Weights are stored component-major (a[c * nPairs + p]) over the CSR pattern of the NeighbourList the stencil
// was built on, which must outlive the stencil, or over a pattern of its own (StencilPattern: a model that widens
// some rows beyond the list, LocalStencilModel::widensRows). Rows are sorted by neighbour index either way.
#pragma once
#include "sph/neighbours/NeighbourList.hpp"

#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

namespace sph {

// A CSR pattern a stencil owns (shared between its copies): offset per row (N + 1), neighbour per pair.
struct StencilPattern {
  std::vector<Index> offset;
  std::vector<int> neighbour;
};

struct StencilStats {
  double secondsBuild = 0;
  Index illConditioned = 0;  // particles whose local system needed the robust fallback
  double maxCondition = 0;   // largest condition estimate seen (before fallback)
  Index fallbackRows = 0;    // rows finally built by the lower-order fallback (see each model)
};

class Stencil {
public:
  Stencil() = default;
  template <int D>
  Stencil(const NeighbourList<D>& nl, std::vector<std::string> components, bool addsIdentity = false)
      : components(std::move(components)), addsIdentity(addsIdentity), offset_(&nl.offset), neighbour_(&nl.neighbour),
        nPairs_(nl.pairCount()), a(size_t(nl.pairCount()) * this->components.size(), 0.0) {}
  Stencil(std::shared_ptr<const StencilPattern> pattern, std::vector<std::string> components, bool addsIdentity = false)
      : components(std::move(components)), addsIdentity(addsIdentity), pattern_(std::move(pattern)),
        offset_(&pattern_->offset), neighbour_(&pattern_->neighbour), nPairs_(pattern_->offset.back()),
        a(size_t(nPairs_) * this->components.size(), 0.0) {}

  Index rows() const { return offset_ ? Index(offset_->size()) - 1 : 0; }
  Index pairs() const { return nPairs_; }
  int componentCount() const { return int(components.size()); }
  int component(const std::string& name) const; // index of a named component, or throws InternalError

  double& weight(int c, Index p) { return a[size_t(c) * size_t(nPairs_) + size_t(p)]; }
  double weight(int c, Index p) const { return a[size_t(c) * size_t(nPairs_) + size_t(p)]; }
  Index begin(Index i) const { return (*offset_)[size_t(i)]; }
  Index end(Index i) const { return (*offset_)[size_t(i) + 1]; }
  int neighbour(Index p) const { return (*neighbour_)[size_t(p)]; }

  // out_c = stencil applied to phi (one component), OpenMP over rows with a fixed per-row order.
  void apply(int c, const Eigen::VectorXd& phi, Eigen::VectorXd& out) const;
  Eigen::VectorXd apply(int c, const Eigen::VectorXd& phi) const {
    Eigen::VectorXd out;
    apply(c, phi, out);
    return out;
  }
  // Components [first, first + names.size()) of this stencil as a stencil of their own, on the same pattern (the
  // targets of a joint build apart; the statistics are copied).
  Stencil slice(int first, std::vector<std::string> names) const;
  // Keep components [0, count) only (their storage stays where it is).
  void dropComponentsFrom(int count);
  // Sparse rows of component c (row-major), identical to apply().
  Eigen::SparseMatrix<double, Eigen::RowMajor> toMatrix(int c) const;
  // The same rows as triplets, for the rows with rowMask[i] != 0 (all rows if rowMask is empty): for
  // assembling a system whose other rows come from elsewhere (the PPE's wall ties).
  void appendTriplets(int c, std::vector<Eigen::Triplet<double>>& out, const std::vector<char>& rowMask = {}) const;

  std::vector<std::string> components;
  bool addsIdentity = false;
  StencilStats stats;
  // Composite models (LocalStencilModel::rowModelNames): the name of each way a row can be built, and per row the
  // index of the one that built it. Both empty for a model with one way.
  std::vector<std::string> rowModelNames;
  std::vector<unsigned char> rowModel;

private:
  std::shared_ptr<const StencilPattern> pattern_; // null when the pattern is the neighbour list's
  const std::vector<Index>* offset_ = nullptr;
  const std::vector<int>* neighbour_ = nullptr;
  Index nPairs_ = 0;

public:
  std::vector<double> a;
};

// Divergence of a vector field (N x D, one column per component) with a gradient stencil (components x, y[, z]):
//   div u_i = sum_d sum_j a_d(i,j) (u_d,j - u_d,i)   — with CORRECTED_GRADIENT, exact for every linear field.
Eigen::VectorXd divergence(const Stencil& gradient, const Eigen::MatrixXd& field);

} // namespace sph
