// Step module "surfaceCollision" at 170, in free-surface scenes that set surfaceCollision.enabled: the collision
// model of the MPS method (Lee, Park, Kim, Kwon & Hong 2011, Comput. Methods Appl. Mech. Engrg. 200:1113, sec.
// 3.3) for the pairs that nothing else keeps apart.
//
// A surface or isolated particle has a Dirichlet pressure, p = p_s, and the surface layers' repulsion acts only
// where p > p_s (FreeSurface.cpp), while shifting drops the normal part of a surface particle's shift (Lind et al.
// 2012). So two particles of a thin sheet or of falling spray that close in on each other along their line of
// centres meet no resistance: in the dam break with densityRelaxation 0.1, two surface particles of a sheet came
// to 0.2 dx apart at T = 16.25, their local fits became ill-conditioned, and one left at 160 m/s
// (docs/results/damBreak2D.md). Here, for every fluid pair (i, j) with |r_ij| < d dx of which at least one is a
// Surface or Isolated particle, and which approaches, v_n = (u_j - u_i) . e_ij < 0 with e_ij = r_ij / |r_ij|, the
// velocities at the start of the step are changed as in an inelastic collision of restitution e,
//     u_i += (1 + e) m_j / (m_i + m_j) v_n e_ij,
// the impulses of all of i's close pairs summed (each pair is seen from both sides; momentum is conserved, and
// with e = 0 the pair's approach along e_ij stops). The velocities the changes read are those before any change,
// so the result does not depend on the order of the particles or the thread count. log.csv counts the particles
// that collided (colliding_particles).
#include "sph/solver/StepModule.hpp"

#include <cmath>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("surfaceCollision", "collisions of surface particles", 170)
                   .flag("enabled", false,
                         "inelastic collisions of approaching fluid pairs closer than `distance` of which one is a "
                         "surface or spray particle (free-surface scenes)")
                   .number("distance", 0.5, "the pair distance below which an approaching pair collides, in units of dx",
                           ParameterRange().greaterThan(0).atMost(1))
                   .number("restitution", 0.0, "the restitution coefficient e of the collision (0: the approach stops)",
                           ParameterRange().atLeast(0).atMost(1)));

template <int D> class SurfaceCollision : public StepModule<D> {
public:
  SurfaceCollision(double distance, double restitution) : distance_(distance), restitution_(restitution) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const auto& p = scene.settings.parameters;
    if (!p.flag("surfaceCollision.enabled")) return nullptr;
    if (!p.flag("freeSurface.enabled"))
      throw UserError(p.location("surfaceCollision.enabled"),
                      "surfaceCollision acts on surface and spray particles, and this scene has no free surface",
                      "set freeSurface.enabled: true, or surfaceCollision.enabled: false");
    return std::make_unique<SurfaceCollision>(p.number("surfaceCollision.distance"), p.number("surfaceCollision.restitution"));
  }
  std::string describe() const override {
    return "surfaceCollision(distance " + formatNumber(distance_) + " dx, restitution " + formatNumber(restitution_) + ")";
  }
  void run(StepState<D>& st) override {
    const auto& nl = st.neighbours;
    const auto& fs = st.surface;
    const auto& fluid = st.solver.fluid;
    const auto& rows = st.solver.searchedRows();
    const auto& V = st.cloud.volume;
    auto& u = st.cloud.vector("velocity");
    const double d2 = (distance_ * st.settings.dx) * (distance_ * st.settings.dx);
    const Index n = st.n;
    Eigen::Matrix<double, D, Eigen::Dynamic> du = Eigen::Matrix<double, D, Eigen::Dynamic>::Zero(D, n);
    Index particles = 0;
#pragma omp parallel for schedule(static) reduction(+ : particles)
    for (Index i = 0; i < n; ++i) {
      // an Interior particle has no Surface or Isolated neighbour (else it would be Near): no pair of it collides
      if (!rows[size_t(i)] || !fs.nearSurface(i)) continue;
      bool hit = false;
      for (Index q = nl.begin(i); q < nl.end(i); ++q) {
        const Index j = nl.neighbour[size_t(q)];
        if (!fluid[size_t(j)] || !(fs.dirichlet(i) || fs.dirichlet(j))) continue; // one of them Surface or Isolated
        const Vec<D> r = nl.rij.col(q);
        const double r2 = r.squaredNorm();
        if (!(r2 < d2) || r2 == 0) continue;
        const Vec<D> e = r / std::sqrt(r2);
        const double vn = (u.row(j) - u.row(i)).dot(e.transpose());
        if (!(vn < 0)) continue;
        du.col(i) += (1 + restitution_) * V[j] / (V[i] + V[j]) * vn * e; // equal densities: m_j / (m_i + m_j)
        hit = true;
      }
      if (hit && st.solver.owns(i)) ++particles;
    }
    for (Index i = 0; i < n; ++i)
      if (rows[size_t(i)]) u.row(i) += du.col(i).transpose();
    st.exchange(u); // a decomposed run: the copies' changed velocities from their owners
    st.info.collidingParticles = Index(st.sumOverRanks(double(particles)));
  }

private:
  double distance_, restitution_;
};

SPH_STEP_MODULE(SurfaceCollision, "surfaceCollision", 170,
                "inelastic collisions of close, approaching pairs of surface or spray particles (Lee et al. 2011)");

} // namespace sph
