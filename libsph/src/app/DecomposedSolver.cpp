// DecomposedSolver<D> (see sph/app/DecomposedSolver.hpp).
#include "sph/app/DecomposedSolver.hpp"
#include "sph/core/Names.hpp"
#include "sph/kernels/Kernels.hpp"
#include "sph/parallel/CloudTransfer.hpp"
#include "sph/parallel/Halo.hpp"

#include <algorithm>
#include <numeric>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("decomposition", "runs on several ranks (mpirun -np N sphRun)", 1100)
                   .number("imbalance", 1.1,
                           "cut the regions anew when the largest rank holds more than this times the mean number "
                           "of particles",
                           ParameterRange().greaterThan(1)));

namespace {
constexpr const char* kGlobalIndex = "globalIndex";
constexpr const char* kGuess = "pressureGuess";
constexpr const char* kLast = "lastPressure";
bool internalField(const std::string& name) { return name == kGlobalIndex || name == kGuess || name == kLast; }
} // namespace

template <int D>
DecomposedSolver<D>::DecomposedSolver(const Registry& reg, IsphSettings<D> s, ParticleCloud<D>& global,
                                      BoundaryFactory boundaries, const Communicator& comm)
    : registry_(reg), s_(std::move(s)), boundaries_(std::move(boundaries)), comm_(comm), partition_(comm) {
  imbalance_ = s_.parameters.number("decomposition.imbalance");
  probeCloud_ = global;
  probe_ = std::make_unique<IsphSolver<D>>(reg, s_, probeCloud_, boundaries_(probeCloud_));
  isFluid_ = probe_->isFluid();
  for (const auto& [name, f] : probeCloud_.scalars) global.scalar(name) = f;
  for (const auto& [name, f] : probeCloud_.vectors) global.vector(name) = f;
  modules_ = probe_->activeModules();
  for (auto& m : modules_)
    if (m.rfind("ppe(", 0) == 0) m = "ppe(hypre GMRES(" + std::to_string(s_.parameters.integer("ppe.restart")) + ")+BoomerAMG, " +
                                     std::to_string(comm.size()) + " ranks), projection";
  // the halo depth (see the header)
  const double h = s_.hOverDx * s_.dx;
  const double R = withKernel(s_.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(h).radius(); });
  double mirror = 0;
  if (global.hasVector("boundaryPoint")) {
    const auto& b = global.vector("boundaryPoint");
    for (Index i = 0; i < global.size(); ++i)
      if (!isFluid_[size_t(i)]) mirror = std::max(mirror, 2 * (global.x(i) - b.row(i).transpose()).norm());
  }
  depth_ = std::max(R, mirror + R) + 0.5 * h;
  // a first share by index, then the regions by RCB
  const Index n = global.size(), P = comm.size(), r = comm.rank();
  std::vector<Index> mine;
  for (Index i = n * r / P; i < n * (r + 1) / P; ++i) mine.push_back(i);
  own_ = selectParticles(global, mine);
  auto& gi = own_.scalar(kGlobalIndex);
  for (size_t k = 0; k < mine.size(); ++k) gi[Index(k)] = double(mine[k]);
  own_.scalar(kGuess);
  own_.scalar(kLast);
  own_.vector("velocity");
  own_.scalar("pressure");
  partition_.balance(own_);
  time_ = probe_->time();
}

template <int D> DecomposedSolver<D>::~DecomposedSolver() = default;

template <int D> StepInfo DecomposedSolver<D>::step() {
  ParticleCloud<D> local;
  const Halo<D> halo(comm_, own_, s_.domain, depth_, local);
  lastCopies_ = halo.copies();
  IsphSolver<D> solver(registry_, s_, local, boundaries_(local), &halo);
  solver.setTime(time_, step_);
  {
    CarriedState carried;
    carried.time = time_;
    carried.step = step_;
    carried.pressureGuess = local.scalar(kGuess);
    carried.lastPressure = local.scalar(kLast);
    carried.lastDt = lastDt_;
    solver.setCarriedState(carried);
  }
  StepInfo info = solver.step();
  bytes_ += halo.bytesSent(), messages_ += halo.messagesSent(), ++steps_;
  const CarriedState after = solver.carriedState();
  time_ = after.time, step_ = after.step, lastDt_ = after.lastDt;
  local.scalar(kGuess) = after.pressureGuess;
  local.scalar(kLast) = after.lastPressure;
  // the health check's per-particle data, in the case's order on the root
  std::vector<Index> mine(size_t(halo.owned()));
  std::iota(mine.begin(), mine.end(), Index(0));
  ParticleCloud<D> kept = selectParticles(local, mine);
  {
    auto& nb = kept.scalar("neighbourCount");
    auto& ts = kept.scalar("truncatedSupport");
    for (Index i = 0; i < kept.size(); ++i) {
      nb[i] = info.neighbourCount.empty() ? 0.0 : double(info.neighbourCount[size_t(i)]);
      ts[i] = info.truncatedSupport.empty() ? 0.0 : double(info.truncatedSupport[size_t(i)]);
    }
    ParticleCloud<D> all = gatherParticles(comm_, kept);
    info.neighbourCount.assign(comm_.root() ? size_t(all.size()) : 0, 0);
    info.truncatedSupport.assign(comm_.root() && !info.truncatedSupport.empty() ? size_t(all.size()) : 0, 0);
    for (Index k = 0; k < (comm_.root() ? all.size() : 0); ++k) {
      const auto i = size_t(all.scalar(kGlobalIndex)[k]);
      info.neighbourCount[i] = int(all.scalar("neighbourCount")[k]);
      if (!info.truncatedSupport.empty()) info.truncatedSupport[i] = char(all.scalar("truncatedSupport")[k]);
    }
    kept.scalars.erase("neighbourCount");
    kept.scalars.erase("truncatedSupport");
  }
  own_ = std::move(kept);
  if (partition_.imbalance(own_.size()) > imbalance_) partition_.balance(own_);
  else partition_.migrate(own_);
  return info;
}

template <int D> std::vector<std::string> DecomposedSolver<D>::trafficSummary() const {
  const auto own = comm_.allGather((long long)own_.size()), copies = comm_.allGather((long long)lastCopies_);
  const auto bytes = comm_.allGather(bytes_), messages = comm_.allGather(messages_);
  std::vector<std::string> lines;
  const double steps = double(std::max<long long>(steps_, 1));
  for (int r = 0; r < comm_.size(); ++r)
    lines.push_back("rank " + std::to_string(r) + ": " + std::to_string(own[size_t(r)]) + " particles, " +
                    std::to_string(copies[size_t(r)]) + " copies; per step " + formatNumber(double(bytes[size_t(r)]) / steps) +
                    " bytes in " + formatNumber(double(messages[size_t(r)]) / steps) + " messages (halo and exchanges)");
  lines.push_back(std::to_string(partition_.balances()) + " cuts of the regions (decomposition.imbalance " + formatNumber(imbalance_) + ")");
  return lines;
}

template <int D> void DecomposedSolver<D>::gather(ParticleCloud<D>& global) const {
  const ParticleCloud<D> all = gatherParticles(comm_, own_);
  if (!comm_.root()) return;
  SPH_CHECK(all.size() == global.size(), "gathered " << all.size() << " of " << global.size() << " particles");
  const auto& gi = all.scalar(kGlobalIndex);
  for (Index k = 0; k < all.size(); ++k) {
    const Index i = Index(gi[k]);
    global.position.row(i) = all.position.row(k);
    global.volume[i] = all.volume[k];
    global.marker[size_t(i)] = all.marker[size_t(k)];
  }
  for (const auto& [name, f] : all.scalars) {
    if (internalField(name)) continue;
    auto& g = global.scalar(name);
    for (Index k = 0; k < all.size(); ++k) g[Index(gi[k])] = f[k];
  }
  for (const auto& [name, f] : all.vectors) {
    auto& g = global.vector(name);
    for (Index k = 0; k < all.size(); ++k) g.row(Index(gi[k])) = f.row(k);
  }
}

template <int D> double DecomposedSolver<D>::kineticEnergy() const {
  const auto& u = own_.vector("velocity");
  const auto& gi = own_.scalar(kGlobalIndex);
  double ke = 0;
  for (Index i = 0; i < own_.size(); ++i)
    if (isFluid_[size_t(gi[i])]) ke += 0.5 * s_.density * own_.volume[i] * u.row(i).squaredNorm();
  return comm_.sum(ke);
}

template <int D> typename DecomposedSolver<D>::CarriedState DecomposedSolver<D>::carriedState() const {
  CarriedState c;
  c.time = time_, c.step = step_, c.lastDt = lastDt_;
  const ParticleCloud<D> all = gatherParticles(comm_, own_);
  if (comm_.root()) {
    const Index n = Index(isFluid_.size());
    c.pressureGuess = Eigen::VectorXd::Zero(n);
    c.lastPressure = Eigen::VectorXd::Zero(n);
    for (Index k = 0; k < all.size(); ++k) {
      const Index i = Index(all.scalar(kGlobalIndex)[k]);
      c.pressureGuess[i] = all.scalar(kGuess)[k];
      c.lastPressure[i] = all.scalar(kLast)[k];
    }
  }
  return c;
}

template <int D> void DecomposedSolver<D>::setCarriedState(const CarriedState& c) {
  time_ = c.time, step_ = c.step, lastDt_ = c.lastDt;
  const auto& gi = own_.scalar(kGlobalIndex);
  auto& guess = own_.scalar(kGuess);
  auto& last = own_.scalar(kLast);
  for (Index k = 0; k < own_.size(); ++k) {
    const Index i = Index(gi[k]);
    guess[k] = i < c.pressureGuess.size() ? c.pressureGuess[i] : 0.0;
    last[k] = i < c.lastPressure.size() ? c.lastPressure[i] : 0.0;
  }
}

template class DecomposedSolver<2>;
template class DecomposedSolver<3>;

} // namespace sph
