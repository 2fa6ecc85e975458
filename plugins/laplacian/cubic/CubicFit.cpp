// CUBIC_LAPLACIAN, CUBIC_HESSIAN: second derivatives exact for every cubic, from the weighted least-squares fit of
// the third-order Taylor expansion (sph/operators/TaylorFit.hpp, Order 3: 9 unknowns in 2D, 19 in 3D).
//   Laplacian_i = sum_j a_ij (phi_j - phi_i),  a_ij = W_j (sum_a (M_i^-1)_{aa,.}) . P_j / h^2;  each Hessian entry
//   likewise from its own row of M_i^-1. One fit gives every entry.
// A second-order stencil's error is O(h^2) only where its cubic error cancels, on a full, point-symmetric support.
// Where the support is cut (the edge of a cloud) or the particles are disordered it is O(h) phi'''; the cubic fit's
// is O(h^2) phi'''' on any support with enough neighbours.
//
// Each row is built one of three ways (Stencil::rowModel; sphVerify --points and the VTK output show which):
//   CUBIC_WIDE     the support is cut: support fullness lambda_min(sum_j V_j grad w_ij (x) r_ij) below
//                  edgeThreshold (sph/operators/SupportShape.hpp). A lattice edge row has neighbours on only three
//                  lines parallel to the edge, on which a cubic is not determined, so the fit spans the row's
//                  neighbours and theirs within fitRadius support radii (sph/neighbours/SecondRing.hpp), weighted by
//                  W_j = V_j (1 - q)^4 (1 + 4 q), q = |r_ij| / that radius;
//   CUBIC          the support is full but not point-symmetric: support asymmetry h |sum_j V_j grad w_ij| at least
//                  asymmetryThreshold. The fit spans the list's row, W_j = V_j w_ij;
//   FULL_INVERSE2  a full, symmetric support: the seed's stencil (sph/operators/FullInverse2Model.hpp, with its
//                  parameters), whose cubic error cancels there and which spreads over a flatter neighbourhood.
// CUBIC_LAPLACIAN / CUBIC_HESSIAN fit every row (asymmetry threshold 0). EDGE_CUBIC / EDGE_CUBIC_HESSIAN take the
// threshold as a parameter: the composite that uses the cheap stencil where it is as good.
// In the PPE of the walled Re = 1000 cavity the CUBIC rows need ppe.preconditioner ilut: with ilu0 the PPE stops
// converging near t = 6.5, with ilut the run reaches t = 50 at FULL_INVERSE2's deviation
// (docs/results/cavityEdgeCubic.md).
//
// Ill-conditioned rows: fewer than 9 (19) neighbours, or neighbours on a cubic curve, make M_i singular. A cubic row
// whose condition estimate (max_j L_jj / min_j L_jj)^2 from the Cholesky factor M_i = L L^T (TaylorFit::solve)
// exceeds cubicConditionLimit is built by FULL_INVERSE2 instead (on the list's pairs, with its own fallbacks) and
// counted as a fallback row. The estimate is 290 in the median and at most 1.4e3 over the interior rows of an
// eps = 0.2 lattice at h = 1.2 dx (the 1-norm condition number at most 3.5 times the estimate); the default limit
// 1e6 leaves no fallback row on the sphVerify lattices (2D up to eps = 0.45, 3D at eps = 0 and 0.2).
#include "sph/operators/FullInverse2Model.hpp"
#include "sph/operators/SupportShape.hpp"
#include "sph/operators/TaylorFit.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

// The second-order row's pairs (the list's) as a view into the wider row that holds them.
class ListPairsOfWideRow {
public:
  ListPairsOfWideRow(sph::StencilRow& wide, const std::vector<sph::Index>& at) : wide_(wide), at_(at) {}
  double& operator()(int c, sph::Index k) { return wide_(c, at_[size_t(k)]); }
  sph::Index size() const { return sph::Index(at_.size()); }

private:
  sph::StencilRow& wide_;
  const std::vector<sph::Index>& at_;
};

template <int D, sph::OperatorKind Kind, bool Composite>
class CubicFit final : public sph::LocalStencilModel<D, CubicFit<D, Kind, Composite>> {
  using Fit = sph::TaylorFit<D, 3>;
  using SecondOrder = sph::FullInverse2Model<D, Kind>;
  static constexpr int Outputs = Kind == sph::OperatorKind::Laplacian ? 1 : Fit::secondCount;

public:
  static constexpr sph::OperatorKind kind = Kind;
  static constexpr bool addsIdentity = false;
  static constexpr bool widensRows = true;
  enum RowModel { kSecondOrder = 0, kCubic = 1, kCubicWide = 2 };
  static std::vector<std::string> rowModels() { return {"FULL_INVERSE2", "CUBIC", "CUBIC_WIDE"}; }
  struct Workspace {
    typename SecondOrder::Workspace secondOrder;
    Fit fit;
    std::vector<sph::Index> listPairAt;
  };

  explicit CubicFit(const sph::ParameterSet& p)
      : secondOrder_(p), minRcond_(1.0 / p.at("cubicConditionLimit")), fitRadius_(p.at("fitRadius")),
        edgeThreshold_(p.at("edgeThreshold")), asymmetryThreshold_(Composite ? p.at("asymmetryThreshold") : 0.0) {}

  bool widens(sph::Index i, const sph::ParticleCloud<D>& cloud, const sph::NeighbourList<D>& nl) const {
    return sph::supportFullness<D>(i, cloud, nl) < edgeThreshold_;
  }
  double wideRadius(const sph::NeighbourList<D>& nl) const { return fitRadius_ * nl.radius; }

  // A row on the list's pairs: the cubic fit where the support is not symmetric, else the second-order stencil.
  void row(sph::Index i, const sph::ParticleCloud<D>& cloud, const sph::NeighbourList<D>& nl, Workspace& ws,
           sph::StencilRow& out, sph::RowReport& rep) const {
    if (sph::supportAsymmetry<D>(i, cloud, nl) >= asymmetryThreshold_) {
      ws.fit.fit(i, cloud, nl);
      if (writeFit(nl, ws, out, rep)) {
        rep.rowModel = kCubic;
        return;
      }
      rep.fallback = true; // the cubic fit is singular here
    }
    rep.rowModel = kSecondOrder;
    secondOrder_.row(i, cloud, nl, ws.secondOrder, out, rep);
  }

  // A widened row (the support is cut): the cubic fit over the wider neighbourhood.
  void wideRow(sph::Index i, const sph::ParticleCloud<D>& cloud, const sph::NeighbourList<D>& nl,
               const std::vector<sph::PairCandidate<D>>& wide, Workspace& ws, sph::StencilRow& out, sph::RowReport& rep) const {
    const double invRadius = 1.0 / wideRadius(nl);
    ws.fit.fit(sph::Index(wide.size()), 1.0 / nl.h, [&](sph::Index k, sph::Vec<D>& r, double& W) {
      r = wide[size_t(k)].rij;
      const double t = 1.0 - r.norm() * invRadius, t2 = t * t;
      W = cloud.volume[wide[size_t(k)].j] * t2 * t2 * (5.0 - 4.0 * t);
    });
    if (writeFit(nl, ws, out, rep)) {
      rep.rowModel = kCubicWide;
      return;
    }
    // the cubic fit is singular here: the second-order stencil builds the row on the list's pairs (a subset of
    // the wider row, both sorted by index), the others keep weight zero
    rep.fallback = true;
    rep.rowModel = kSecondOrder;
    ws.listPairAt.clear();
    size_t at = 0;
    for (sph::Index p = nl.begin(i); p < nl.end(i); ++p) {
      while (wide[at].j != nl.neighbour[size_t(p)]) ++at;
      ws.listPairAt.push_back(sph::Index(at));
    }
    ListPairsOfWideRow listPairs(out, ws.listPairAt);
    secondOrder_.row(i, cloud, nl, ws.secondOrder, listPairs, rep);
  }

  static std::vector<sph::ParameterInfo> parameters() {
    std::vector<sph::ParameterInfo> p = SecondOrder::parameters();
    p.push_back({"cubicConditionLimit", "condition estimate of the cubic fit (Cholesky pivot ratio squared) above which FULL_INVERSE2 builds the row",
                 1e6, 1.0, 1e300});
    p.push_back({"edgeThreshold", "support fullness lambda_min(sum V grad w (x) r) below which the fit is widened",
                 sph::kEdgeFullness, 0.0, 1e300});
    p.push_back({"fitRadius", "radius of a widened fit, in kernel support radii", 1.5, 1.0, 2.0});
    if (Composite)
      p.push_back({"asymmetryThreshold", "support asymmetry h |sum V grad w| from which a full row uses the cubic fit",
                   0.02, 0.0, 1e300});
    return p;
  }

private:
  // Write the fitted second derivatives if the fit is well conditioned.
  bool writeFit(const sph::NeighbourList<D>& nl, Workspace& ws, sph::StencilRow& out, sph::RowReport& rep) const {
    static const Eigen::Matrix<double, Fit::size, Outputs> E = selectors();
    Eigen::Matrix<double, Outputs, Fit::size> G;
    const double rcond = ws.fit.solve(E, G);
    if (!(rcond >= minRcond_)) return false;
    rep.condition = 1.0 / rcond;
    ws.fit.write(G, 1.0 / (nl.h * nl.h), out);
    return true;
  }
  // The fit coefficients each output is: the sum of the pure second derivatives, or each second derivative.
  static Eigen::Matrix<double, Fit::size, Outputs> selectors() {
    Eigen::Matrix<double, Fit::size, Outputs> E = Eigen::Matrix<double, Fit::size, Outputs>::Zero();
    for (int c = 0; c < Fit::secondCount; ++c) {
      if constexpr (Kind == sph::OperatorKind::Laplacian) {
        if (c < D) E(Fit::firstSecond + c, 0) = 1.0;
      } else {
        E(Fit::firstSecond + c, c) = 1.0;
      }
    }
    return E;
  }

  SecondOrder secondOrder_;
  double minRcond_, fitRadius_, edgeThreshold_, asymmetryThreshold_;
};

template <int D> using CubicLaplacian = CubicFit<D, sph::OperatorKind::Laplacian, false>;
template <int D> using CubicHessian = CubicFit<D, sph::OperatorKind::Hessian, false>;
template <int D> using EdgeCubicLaplacian = CubicFit<D, sph::OperatorKind::Laplacian, true>;
template <int D> using EdgeCubicHessian = CubicFit<D, sph::OperatorKind::Hessian, true>;

} // namespace

SPH_PLUGIN(CubicFit)
void sph_register_CubicFit(sph::Registry& r) {
  using sph::OperatorKind;
  const std::vector<std::string> quadratics{"1", "x", "y", "z", "x2", "y2", "z2", "xy", "yz", "zx", "r2"};
  std::vector<std::string> cubics = quadratics;
  for (const char* t : {"x3", "y3", "z3", "x2y", "x2z", "y2x", "y2z", "z2x", "z2y", "xyz"}) cubics.push_back(t);
  r.add(sph::makeEntry<CubicLaplacian>({"CUBIC_LAPLACIAN", "least-squares fit of the 3rd-order Taylor expansion, cubic-exact",
                                        OperatorKind::Laplacian, cubics, sph::Regime::Disordered, 1.9,
                                        CubicLaplacian<2>::parameters()}));
  r.add(sph::makeEntry<CubicHessian>({"CUBIC_HESSIAN", "every second derivative from the cubic-exact fit",
                                      OperatorKind::Hessian, cubics, sph::Regime::Disordered, 1.8, CubicHessian<2>::parameters()}));
  r.add(sph::makeEntry<EdgeCubicLaplacian>({"EDGE_CUBIC", "FULL_INVERSE2 on full symmetric supports, the cubic fit elsewhere",
                                            OperatorKind::Laplacian, quadratics, sph::Regime::Disordered, 1.9,
                                            EdgeCubicLaplacian<2>::parameters()}));
  r.add(sph::makeEntry<EdgeCubicHessian>({"EDGE_CUBIC_HESSIAN", "every second derivative, FULL_INVERSE2 or the cubic fit per row",
                                          OperatorKind::Hessian, quadratics, sph::Regime::Disordered, 1.5,
                                          EdgeCubicHessian<2>::parameters()}));
}
