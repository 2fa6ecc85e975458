// FullInverse2Targets<D, WithLaplacian>: several targets from one local solve of FULL_INVERSE2's Taylor system
// (Compadre's idea: an operator is a declared target, and one local solve can serve several).
//
// Per particle one gather of the system (TaylorSystem.hpp) and one solve K^T Gamma = [e_lap | e_1 .. e_M] give
//   the Laplacian   FULL_INVERSE2's stencil (e_lap = (1, .., 1, 0, ..)): the same weights as its own build;
//   the gradient    exact for every quadratic, from the leakage c of the corrected gradient: the corrected gradient of a
//                   quadratic is grad phi + c h / 2 (h = [phi_xx, phi_yy, 2 phi_xy]), so
//                      grad phi_i = g_c,i - c h_i / 2,   a_d(i,k) = V_k g~w_ik,d - 1/2 sum_m c_dm a_h,m(i,k),
//                   a_h,m the weights of h_m (e_m). This is FULL_INVERSE2_GRADIENT.
// WithLaplacian = false is FULL_INVERSE2_GRADIENT alone (components x, y[, z]); true is the joint build (x, y[, z],
// laplacian) that FULL_INVERSE2's buildWith splits into the two stencils. Ill-conditioned rows are FULL_INVERSE2's
// (FullInverse2Model.hpp); a row whose system is singular gets its isotropic fallback for the Laplacian and the
// corrected gradient (linear-exact), and is counted as a fallback row.
#pragma once
#include "sph/operators/FullInverse2Model.hpp"

namespace sph {

template <int D, bool WithLaplacian>
class FullInverse2Targets final : public LocalStencilModel<D, FullInverse2Targets<D, WithLaplacian>> {
  using Laplacian = FullInverse2Model<D, OperatorKind::Laplacian>;

public:
  using System = TaylorSystem<D>;
  static constexpr int M = System::M;
  struct Workspace : System { // per thread: the system and the weights of h
    Eigen::Matrix<double, M, Eigen::Dynamic> h;
  };
  static constexpr OperatorKind kind = WithLaplacian ? OperatorKind::Laplacian : OperatorKind::Gradient;
  static constexpr bool addsIdentity = false;
  static std::vector<std::string> components() {
    std::vector<std::string> c = componentNames(OperatorKind::Gradient, D);
    if (WithLaplacian) c.push_back("laplacian"); // last: the gradient keeps the joint stencil's storage
    return c;
  }

  explicit FullInverse2Targets(const ParameterSet& p) : laplacian_(p) {}
  const ParameterSet& parameterValues() const { return laplacian_.parameterValues(); }

  template <class Row>
  void row(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl, Workspace& s, Row& out, RowReport& rep) const {
    if (nl.count(i) == 0) {
      rep.fallback = true;
      return; // all weights stay zero
    }
    if (!s.gather(i, cloud, nl)) rep.illConditioned = true;
    using EM = Eigen::Matrix<double, M, M + 1>;
    EM E = EM::Zero(), G;
    E.col(0) = System::laplacianSelector();
    for (int m = 0; m < M; ++m) E(m, 1 + m) = 1.0;
    TaylorForm form = TaylorForm::SeedPetrovGalerkin;
    constexpr int lap = D; // the Laplacian's component (WithLaplacian)
    if (!(s.Wseed.allFinite() && laplacian_.coefficients(s, E, G, form, rep))) {
      rep.fallback = true;
      if constexpr (WithLaplacian) {
        const typename Laplacian::EMat gamma = Laplacian::isotropicFallback(s, typename Laplacian::EMat(E.col(0)));
        s.writeStencil(s.p, s.Wsymmetric, typename System::VecM(gamma.col(0)), out, lap);
      }
      for (Index k = 0; k < s.n; ++k)
        for (int d = 0; d < D; ++d) out(d, k) = s.V[k] * s.gt(d, k); // the corrected gradient
      return;
    }
    const auto& T = form == TaylorForm::Symmetric ? s.p : s.q;
    const auto& W = form == TaylorForm::Symmetric ? s.Wsymmetric : s.Wseed;
    if constexpr (WithLaplacian) s.writeStencil(T, W, typename System::VecM(G.col(0)), out, lap);
    s.h.resize(M, s.n);
    HRow h{s.h};
    for (int m = 0; m < M; ++m) s.writeStencil(T, W, typename System::VecM(G.col(1 + m)), h, m);
    for (Index k = 0; k < s.n; ++k) {
      const Vec<D> g = s.V[k] * s.gt.col(k) - 0.5 * s.c * s.h.col(k);
      for (int d = 0; d < D; ++d) out(d, k) = g[d];
    }
  }

private:
  struct HRow { // writeStencil's view of the h weights (component m, neighbour k)
    Eigen::Matrix<double, M, Eigen::Dynamic>& w;
    double& operator()(int m, Index k) { return w(m, k); }
  };
  Laplacian laplacian_;
};

// FULL_INVERSE2 built with FULL_INVERSE2_GRADIENT of the same parameters: one joint build, split into the two.
template <int D, OperatorKind Kind>
std::optional<std::pair<Stencil, Stencil>> FullInverse2Model<D, Kind>::buildWith(const Operator<D>& other, const ParticleCloud<D>& cloud,
                                                                                const NeighbourList<D>& nl) const {
  if constexpr (Kind != OperatorKind::Laplacian) {
    return std::nullopt;
  } else {
    const auto* gradient = dynamic_cast<const FullInverse2Targets<D, false>*>(&other);
    if (!gradient || gradient->parameterValues() != params_) return std::nullopt;
    Stencil joint = FullInverse2Targets<D, true>(params_).build(cloud, nl);
    Stencil laplacian = joint.slice(D, {"laplacian"});
    joint.dropComponentsFrom(D); // the gradient: the joint stencil without its last component, no copy
    return std::pair{std::move(laplacian), std::move(joint)};
  }
}

} // namespace sph
