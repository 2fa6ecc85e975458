// Step modules of Fickian particle shifting (Lind et al. 2012; Skillen et al. 2013), in scenes with shifting on:
//  "shiftingGradient" at 250: the concentration gradient while the neighbour list still holds the pair geometry,
//      grad C_i = sum_j V_j [1 + R (w_ij / W(dx))^n] grad w_ij   (fluid rows);
//  "shifting" at 600: the shift dr_i = -A h |u_i| dt grad C_i, limited to maxShift dx, and the Taylor correction of
//      the moved particle's values, u_i += dr_i . grad u_i, p_i += dr_i . grad p_i. At a free surface the shift of
//      the surface and the layer below has its normal component removed, dr -= (dr . n) n (Lind et al. 2012), so
//      the surface stays sharp and shifting does not push particles out of it; isolated particles are not shifted.
#include "sph/solver/StepModule.hpp"

#include <cmath>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("shifting", "particle shifting", 600)
                   .flag("enabled", true, "Fickian particle shifting on/off")
                   .number("A", 2.0, "diffusion coefficient D = A h |u| dt", ParameterRange().greaterThan(0))
                   .number("R", 0.2, "tensile-instability term R (w/W(dx))^n", ParameterRange().atLeast(0))
                   .number("n", 4.0, "exponent of the tensile-instability term", ParameterRange().greaterThan(0))
                   .number("maxShift", 0.1, "largest shift per step, in units of dx", ParameterRange().greaterThan(0)));

template <int D> class ShiftingConcentration : public StepModule<D> {
public:
  ShiftingConcentration(double R, double n) : R_(R), n_(n) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    return p.flag("shifting.enabled") ? std::make_unique<ShiftingConcentration>(p.number("shifting.R"), p.number("shifting.n"))
                                      : nullptr;
  }
  std::string describe() const override { return "shifting(concentration gradient)"; }
  void run(StepState<D>& st) override {
    const auto& s = st.settings;
    const auto& nl = st.neighbours;
    const auto& fluid = st.solver.fluid;
    const double Wdx = withKernel(s.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(nl.h).W(s.dx); });
    auto& g = st.concentrationGradient;
    g = Eigen::Matrix<double, D, Eigen::Dynamic>::Zero(D, nl.size());
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < nl.size(); ++i) {
      if (!fluid[size_t(i)]) continue;
      Vec<D> gC = Vec<D>::Zero();
      for (Index q = nl.begin(i); q < nl.end(i); ++q) {
        const double ratio = nl.w[q] / Wdx;
        const double rn = n_ == 4.0 ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, n_);
        gC += st.cloud.volume[nl.neighbour[size_t(q)]] * (1.0 + R_ * rn) * nl.gradW(q);
      }
      g.col(i) = gC;
    }
  }

private:
  double R_, n_;
};

template <int D> class ShiftingMove : public StepModule<D> {
public:
  ShiftingMove(double A, double maxShift) : A_(A), maxShift_(maxShift) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    return p.flag("shifting.enabled") ? std::make_unique<ShiftingMove>(p.number("shifting.A"), p.number("shifting.maxShift"))
                                      : nullptr;
  }
  std::string describe() const override { return "shifting(Fickian, A=" + std::to_string(A_) + ")"; }
  void run(StepState<D>& st) override {
    const auto& s = st.settings;
    auto& X = st.cloud;
    const Index n = st.n;
    const auto& fluid = st.solver.fluid;
    auto& u = X.vector("velocity");
    auto& p = X.scalar("pressure");
    auto& shift = X.vector("shift");
    shift.setZero(n, D);
    std::vector<Eigen::VectorXd> gu(size_t(D * D));
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c) gu[size_t(a * D + c)] = st.gradient.apply(c, u.col(a)); // d u_a / d x_c
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      Vec<D> dr = -A_ * st.h * u.row(i).norm() * st.dt * st.concentrationGradient.col(i);
      if (st.surface.nearSurface(i)) { // along the free surface only (Lind et al. 2012); spray not at all
        const Vec<D> nrm = st.surface.normal.col(i);
        dr = st.surface.layer[size_t(i)] == SurfaceLayer::Isolated ? Vec<D>::Zero() : Vec<D>(dr - dr.dot(nrm) * nrm);
      }
      const double lim = maxShift_ * s.dx, len = dr.norm();
      if (len > lim) dr *= lim / len;
      shift.row(i) = dr.transpose();
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      const Vec<D> dr = shift.row(i).transpose();
      for (int a = 0; a < D; ++a)
        for (int c = 0; c < D; ++c) u(i, a) += dr[c] * gu[size_t(a * D + c)][i];
      for (int c = 0; c < D; ++c) p[i] += dr[c] * st.pressureGradient[size_t(c)][i];
      X.position.row(i) += dr.transpose();
    }
  }

private:
  double A_, maxShift_;
};

SPH_STEP_MODULE(ShiftingConcentration, "shiftingGradient", 250,
                "the concentration gradient of particle shifting, from the pair geometry of the neighbour list");
SPH_STEP_MODULE(ShiftingMove, "shifting", 600, "Fickian particle shifting and the Taylor correction of the moved values");

} // namespace sph
