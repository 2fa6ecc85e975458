// Step module "domain", always: keep fluid particles in the fluid. Periodic directions wrap; a particle that
// crossed a wall face of the box (the mirror ties give no repulsion, so this can happen near the lid corners) is
// reflected back inside, its normal velocity set to the wall's, and the event counted. A particle that crossed
// any other wall surface (a circle, a polygon, a file's walls) is found from its nearest wall neighbour w: it lies
// beyond the surface when (x - b_w) . n_w > 0, n_w = (x_w - b_w) / |x_w - b_w| the outward normal of the fluid at
// w's boundary point b_w; it is reflected through the tangent plane there, its normal velocity set to the wall
// particle's, and counted too. Then the wall particles take their boundary-condition values of the final
// velocity (for output and probes).
// With wallClearance c > 0 the same holds for a particle closer than c dx to a wall: it is reflected through the
// plane at c dx from the wall. A free-surface flow needs it where a film one or two particles thick runs along a
// wall: every particle of the film is on the surface, with a Dirichlet pressure row, so nothing in the pressure
// solve keeps the film off the wall, and a particle that reaches the wall's surface sits between the wall
// particles and their mirror points, where the ties and the PPE become singular (the dam break's front blew up
// so at a / dx = 25 with c = 0).
#include "sph/solver/StepModule.hpp"

#include <cmath>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "fluid kept off the walls", 700)
                   .number("wallClearance", 0.0,
                           "fluid particles closer than this to a wall (in units of dx) are reflected back to it, "
                           "their normal velocity set to the wall's (0: only particles that crossed a wall)",
                           ParameterRange().atLeast(0).atMost(0.5)));

template <int D> class DomainKeeping : public StepModule<D> {
public:
  explicit DomainKeeping(double clearance) : clearance_(clearance) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    return std::make_unique<DomainKeeping>(scene.settings.parameters.number("wallClearance"));
  }
  std::string describe() const override { return clearance_ > 0 ? "domain(wall clearance " + formatNumber(clearance_) + " dx)" : "domain"; }

  // r with each periodic component taken to its nearest image.
  static Vec<D> minimumImage(const Box<D>& box, Vec<D> r) {
    for (int d = 0; d < D; ++d)
      if (box.periodic[size_t(d)]) {
        const double L = box.hi[d] - box.lo[d];
        r[d] -= L * std::nearbyint(r[d] / L);
      }
    return r;
  }

  // Fluid particles beyond the surface of their nearest wall neighbour, put back (see the file's comment).
  static Index throughCurvedWalls(StepState<D>& st, double gap) {
    auto& X = st.cloud;
    const auto& fluid = st.solver.fluid;
    const auto& nl = st.neighbours;
    const auto& b = X.vector("boundaryPoint");
    auto& u = X.vector("velocity");
    Index count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
    for (Index i = 0; i < st.n; ++i) {
      if (!fluid[size_t(i)]) continue;
      Index nearest = -1;
      double best = 1e300;
      for (Index q = nl.begin(i); q < nl.end(i); ++q) {
        const Index j = nl.neighbour[size_t(q)];
        if (fluid[size_t(j)]) continue;
        const double d2 = minimumImage(st.settings.domain, Vec<D>(X.x(j) - X.x(i))).squaredNorm();
        if (d2 < best) best = d2, nearest = j;
      }
      if (nearest < 0) continue;
      const Vec<D> bw = b.row(nearest).transpose(), offset = X.x(nearest) - bw;
      if (!(offset.squaredNorm() > 0)) continue;
      const Vec<D> n = offset.normalized();
      // x_i - b_w through the wall particle, so that a pair across a periodic boundary is measured as its image
      const Vec<D> fromSurface = minimumImage(st.settings.domain, Vec<D>(X.x(i) - X.x(nearest))) + offset;
      const double beyond = fromSurface.dot(n) + gap; // past the plane at `gap` from the surface
      if (!(beyond > 0)) continue;
      X.position.row(i) -= (2 * beyond) * n.transpose();
      const double un = u.row(i).dot(n.transpose()), uw = u.row(nearest).dot(n.transpose());
      u.row(i) -= (un - uw) * n.transpose();
      count += st.solver.owns(i);
    }
    return count;
  }
  void run(StepState<D>& st) override {
    const auto& s_ = st.settings;
    auto& X = st.cloud;
    const Index n = st.n;
    const auto& fluid = st.solver.fluid;
    auto& u = X.vector("velocity");
    Index reflections = 0;
    const double gap = clearance_ * s_.dx;
    for (int d = 0; d < D; ++d) {
      const double L = s_.domain.hi[d] - s_.domain.lo[d], lo = s_.domain.lo[d] + gap, hi = s_.domain.hi[d] - gap;
#pragma omp parallel for schedule(static) reduction(+ : reflections)
      for (Index i = 0; i < n; ++i) {
        if (!fluid[size_t(i)]) continue;
        double& x = X.position(i, d);
        if (s_.domain.periodic[d]) {
          if (x < s_.domain.lo[d]) x += L;
          else if (x >= s_.domain.hi[d]) x -= L;
        } else if (x < lo || x > hi) {
          x = x < lo ? std::min(2 * lo - x, lo + 0.5 * s_.dx) : std::max(2 * hi - x, hi - 0.5 * s_.dx);
          u(i, d) = 0.0;
          reflections += st.solver.owns(i); // (a copy is its owner's to count)
        }
      }
    }
    if (!st.solver.walls.empty()) reflections += throughCurvedWalls(st, gap);
    st.info.wallReflections = Index(st.sumOverRanks(double(reflections)));
    st.exchange(u); // a decomposed run: the copies' final fluid velocity, which the wall extension reads
    st.extendToWalls(u);
  }

private:
  double clearance_;
};

SPH_STEP_MODULE(DomainKeeping, "domain", 700, "periodic wrap, and fluid that crossed a wall put back inside");

} // namespace sph
