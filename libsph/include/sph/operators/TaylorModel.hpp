// TaylorModel<D, Model, Kind>: base of the Taylor-system Laplacian / Hessian models (see TaylorSystem.hpp).
//
// Per particle it gathers the TaylorSystem, builds the selector matrix E (one column per output component:
// the Laplacian, or every Hessian entry), asks the model for its coefficients Gamma and its choice of test
// vectors and weights, and writes a_ik = 2 [W_k (gamma . T_k) - V_k g~w_ik . s]. A model provides
//   bool coefficients(const TaylorSystem<D>&, const EMat& E, EMat& Gamma, Form& form, RowReport&) const;
// returning false when its system is singular; the base then uses the isotropic fallback (exact for |r|^2:
// Laplacian = D (1..1,0..) . b / sum(K_BB), Hessian diagonal = Laplacian / D, mixed = 0) and counts the row.
// A particle without neighbours gets an all-zero row. No NaN can leave this function.
#pragma once
#include "sph/operators/TaylorSystem.hpp"

namespace sph {

// Test vectors and weights of the system: the seed's Petrov-Galerkin form (T = q, W = W~) or the symmetric
// form (T = p, W = Ws, giving symmetric positive semi-definite K = sum Ws p p^T).
enum class TaylorForm { SeedPetrovGalerkin, Symmetric };

template <int D, class Model, OperatorKind Kind = OperatorKind::Laplacian>
class TaylorModel : public LocalStencilModel<D, Model> {
public:
  static constexpr OperatorKind kind = Kind;
  static constexpr bool addsIdentity = false;
  using System = TaylorSystem<D>;
  using Workspace = System;
  static constexpr int M = System::M;
  using VecM = typename System::VecM;
  using MatM = typename System::MatM;
  static constexpr int Outputs = Kind == OperatorKind::Laplacian ? 1 : M; // stencil components
  using EMat = Eigen::Matrix<double, M, Outputs>;

  static EMat selectors() {
    if constexpr (Kind == OperatorKind::Laplacian) {
      return System::laplacianSelector();
    } else {
      EMat E;
      for (int c = 0; c < M; ++c) E.col(c) = System::hessianSelector(c);
      return E;
    }
  }

  // Row: sph::StencilRow, or any (component, pair) view of the list row's pairs with operator()(c, k).
  template <class Row>
  void row(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl, Workspace& s, Row& out,
           RowReport& rep) const {
    if (nl.count(i) == 0) {
      rep.fallback = true;
      return; // all weights stay zero
    }
    if (!s.gather(i, cloud, nl)) rep.illConditioned = true;
    const EMat E = selectors();
    EMat Gamma;
    TaylorForm form = TaylorForm::SeedPetrovGalerkin;
    bool ok = s.Wseed.allFinite() && static_cast<const Model&>(*this).coefficients(s, E, Gamma, form, rep);
    if (!ok) {
      form = TaylorForm::Symmetric;
      Gamma = isotropicFallback(s, E);
      rep.fallback = true;
    }
    const auto& T = form == TaylorForm::Symmetric ? s.p : s.q;
    const auto& W = form == TaylorForm::Symmetric ? s.Wsymmetric : s.Wseed;
    for (int c = 0; c < int(E.cols()); ++c) s.writeStencil(T, W, VecM(Gamma.col(c)), out, c);
  }

  // Coefficients exact for |r|^2 only, on the symmetric form (well defined whenever i has a neighbour).
  static EMat isotropicFallback(const System& s, const EMat& E) {
    const MatM K = s.system(s.p, s.Wsymmetric);
    const double sumBB = K.template topLeftCorner<D, D>().sum();
    EMat G = EMat::Zero();
    if (!(std::abs(sumBB) > 0) || !std::isfinite(sumBB)) return G;
    for (int c = 0; c < int(E.cols()); ++c) {
      const double trace = E.col(c).template head<D>().sum(); // D for the Laplacian, 1 for a diagonal entry
      G.col(c).template head<D>().setConstant(trace / sumBB);
    }
    return G;
  }
};

} // namespace sph
