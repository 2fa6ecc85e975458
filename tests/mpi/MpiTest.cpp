// Tests of the parts of a decomposed run (sph/parallel), run by ctest under `mpirun -np 2` (label mpi). Every rank
// runs every test; a failure on any rank fails the run.
#include "sph/neighbours/NeighbourList.hpp"
#include "sph/parallel/CloudTransfer.hpp"
#include "sph/linalg/DistributedPressureSolver.hpp"
#include "sph/parallel/Halo.hpp"
#include "sph/parallel/Partition.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseLU>

#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace sph;

namespace {

// The same jittered n x n lattice on [0, 1)^2 on every rank, with a field f = globalIndex and a vector field.
ParticleCloud<2> lattice(int n, double jitter, unsigned seed = 7) {
  ParticleCloud<2> c(Index(n) * n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double dx = 1.0 / n;
  auto& gi = c.scalar("globalIndex");
  auto& v = c.vector("velocity");
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index k = Index(j) * n + i;
      c.setX(k, Vec<2>((i + 0.5 + u(rng)) * dx, (j + 0.5 + u(rng)) * dx));
      c.volume[k] = dx * dx;
      gi[k] = double(k);
      v.row(k) << std::sin(double(k)), std::cos(double(k));
    }
  return c;
}

// This rank's share: the particles [r N / P, (r + 1) N / P), then balanced by RCB.
ParticleCloud<2> share(const Communicator& comm, const ParticleCloud<2>& all) {
  std::vector<Index> mine;
  for (Index i = all.size() * comm.rank() / comm.size(); i < all.size() * (comm.rank() + 1) / comm.size(); ++i) mine.push_back(i);
  return selectParticles(all, mine);
}

// ... and its region's particles after a first RCB cut.
ParticleCloud<2> balancedShare(const Communicator& comm, const ParticleCloud<2>& all, Partition<2>& partition) {
  ParticleCloud<2> own = share(comm, all);
  partition.balance(own);
  return own;
}

Box<2> periodicBox() {
  Box<2> b;
  b.periodic = {true, true};
  return b;
}

// Every particle is on exactly one rank, with the fields it started with.
void expectEveryParticleOnceWithItsFields(const Communicator& comm, const ParticleCloud<2>& own, const ParticleCloud<2>& all) {
  const ParticleCloud<2> gathered = gatherParticles(comm, own);
  if (!comm.root()) return;
  ASSERT_EQ(gathered.size(), all.size());
  std::set<Index> seen;
  for (Index k = 0; k < gathered.size(); ++k) {
    const Index i = Index(gathered.scalar("globalIndex")[k]);
    EXPECT_TRUE(seen.insert(i).second) << "particle " << i << " twice";
    EXPECT_EQ(gathered.vector("velocity").row(k), all.vector("velocity").row(i)) << "particle " << i;
    EXPECT_EQ(gathered.volume[k], all.volume[i]);
  }
}

} // namespace

TEST(Partition, BalanceAndRebalancePreserveEveryParticleAndField) {
  const Communicator comm = Communicator::world();
  ASSERT_EQ(comm.size(), 2) << "run under mpirun -np 2";
  const ParticleCloud<2> all = lattice(40, 0.2);
  ParticleCloud<2> own = share(comm, all);
  // a lopsided start: rank 0 holds everything
  if (comm.rank() == 1) own = selectParticles(own, {});
  else own = all;
  EXPECT_GT(Partition<2>(comm).imbalance(own.size()), 1.9);
  Partition<2> partition(comm);
  partition.balance(own);
  EXPECT_LT(partition.imbalance(own.size()), 1.03); // RCB by count, IMBALANCE_TOL 1.02
  expectEveryParticleOnceWithItsFields(comm, own, all);
  partition.balance(own); // again: nothing lost, nothing doubled
  expectEveryParticleOnceWithItsFields(comm, own, all);
}

TEST(Partition, MigrationAcrossARankBoundaryInAPeriodicFlow) {
  const Communicator comm = Communicator::world();
  const ParticleCloud<2> all = lattice(30, 0.2);
  Partition<2> partition(comm);
  ParticleCloud<2> own = balancedShare(comm, all, partition);
  const ParticleCloud<2> before = gatherParticles(comm, own);
  // a uniform flow along x, wrapped: half a box over 10 steps, so about half the particles change rank
  Index moved = 0;
  for (int step = 0; step < 10; ++step) {
    for (Index i = 0; i < own.size(); ++i) {
      double& x = own.position(i, 0);
      x += 0.05;
      if (x >= 1) x -= 1;
    }
    moved += Index(comm.sum((long long)partition.migrate(own)));
  }
  EXPECT_GT(moved, 300);
  // every particle is where Zoltan's cuts put it: a second migration moves nothing
  EXPECT_EQ(comm.sum((long long)partition.migrate(own)), 0);
  const ParticleCloud<2> after = gatherParticles(comm, own);
  if (comm.root()) {
    ASSERT_EQ(after.size(), all.size());
    std::vector<double> x(static_cast<size_t>(all.size()), -1.0);
    for (Index k = 0; k < after.size(); ++k) x[size_t(after.scalar("globalIndex")[k])] = after.position(k, 0);
    for (Index k = 0; k < before.size(); ++k) {
      const Index i = Index(before.scalar("globalIndex")[k]);
      const double expected = std::fmod(before.position(k, 0) + 0.5, 1.0);
      EXPECT_NEAR(std::min(std::abs(x[size_t(i)] - expected), 1 - std::abs(x[size_t(i)] - expected)), 0.0, 1e-12) << i;
    }
  }
}

// The own particles of a rank's working cloud (`local`, with its halo) whose neighbourhood there is not the one
// in the whole cloud (`global`), summed over the ranks.
long long incompleteNeighbourhoods(const Communicator& comm, const ParticleCloud<2>& local, const Halo<2>& halo,
                                   const NeighbourList<2>& global, const Box<2>& box, const NeighbourSettings& ns) {
  const NeighbourList<2> nl = buildNeighbourList(local, box, ns);
  const auto& gi = local.scalar("globalIndex");
  long long bad = 0;
  for (Index i = 0; i < halo.owned(); ++i) {
    std::set<Index> mine, whole;
    for (Index q = nl.begin(i); q < nl.end(i); ++q) mine.insert(Index(gi[nl.neighbour[size_t(q)]]));
    const Index g = Index(gi[i]);
    for (Index q = global.begin(g); q < global.end(g); ++q) whole.insert(global.neighbour[size_t(q)]);
    bad += mine != whole;
  }
  return comm.sum(bad);
}

// Every own particle's neighbourhood on its rank is its neighbourhood in the whole cloud (periodic), when the halo
// is one support radius deep; a shallower halo (the negative control) leaves some incomplete.
TEST(Halo, CopiesCompleteEveryOwnNeighbourhood) {
  const Communicator comm = Communicator::world();
  const ParticleCloud<2> all = lattice(40, 0.3);
  Partition<2> partition(comm);
  ParticleCloud<2> own = balancedShare(comm, all, partition);
  const Box<2> box = periodicBox();
  NeighbourSettings ns;
  ns.h = 1.3 / 40;
  const double radius = 2 * ns.h; // Wendland C2
  const NeighbourList<2> global = buildNeighbourList(all, box, ns);
  auto incomplete = [&](double depth) {
    ParticleCloud<2> local;
    const Halo<2> halo(comm, own, box, depth, local);
    return incompleteNeighbourhoods(comm, local, halo, global, box, ns);
  };
  EXPECT_EQ(incomplete(radius), 0);
  EXPECT_GT(incomplete(0.5 * radius), 0); // negative control
}

// Particles that crossed a periodic face keep their rank (between re-partitions): the halo stays complete, and
// as small as for the regions (a rank's box is the shortest periodic interval around its particles, not their
// plain extremes, which would span the whole box and copy every particle).
TEST(Halo, StaysCompleteAndSmallWhenParticlesCrossedAPeriodicFace) {
  const Communicator comm = Communicator::world();
  const ParticleCloud<2> all = lattice(40, 0.3);
  Partition<2> partition(comm);
  const ParticleCloud<2> own = balancedShare(comm, all, partition);
  ParticleCloud<2> shifted = own; // the whole flow moved by 0.3 along x and y, no migration
  for (Index i = 0; i < shifted.size(); ++i)
    for (int d = 0; d < 2; ++d) shifted.position(i, d) = std::fmod(shifted.position(i, d) + 0.3, 1.0);
  ParticleCloud<2> all2 = all;
  for (Index i = 0; i < all2.size(); ++i)
    for (int d = 0; d < 2; ++d) all2.position(i, d) = std::fmod(all2.position(i, d) + 0.3, 1.0);
  const Box<2> box = periodicBox();
  NeighbourSettings ns;
  ns.h = 1.3 / 40;
  const double radius = 2 * ns.h;
  const NeighbourList<2> global = buildNeighbourList(all2, box, ns);
  ParticleCloud<2> before, local;
  const Halo<2> unshifted(comm, own, box, radius, before);
  const Halo<2> halo(comm, shifted, box, radius, local);
  EXPECT_EQ(incompleteNeighbourhoods(comm, local, halo, global, box, ns), 0);
  EXPECT_EQ(comm.sum((long long)halo.copies()), comm.sum((long long)unshifted.copies()));
  EXPECT_LT(comm.sum((long long)halo.copies()), all.size() / 2);
}

TEST(Halo, ExchangeGivesTheCopiesTheirOwnersValues) {
  const Communicator comm = Communicator::world();
  const ParticleCloud<2> all = lattice(30, 0.2);
  Partition<2> partition(comm);
  ParticleCloud<2> own = balancedShare(comm, all, partition);
  ParticleCloud<2> local;
  const Halo<2> halo(comm, own, periodicBox(), 0.1, local);
  ASSERT_GT(comm.sum((long long)halo.copies()), 0);
  // a field the owners set and the copies do not have yet, in a permuted order (as a step in cell order holds it)
  const Index n = local.size();
  std::vector<Index> where(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) where[size_t(i)] = n - 1 - i;
  Eigen::VectorXd f = Eigen::VectorXd::Constant(n, -1.0);
  ParticleCloud<2>::VectorField v = ParticleCloud<2>::VectorField::Constant(n, 2, -1.0);
  const auto& gi = local.scalar("globalIndex");
  for (Index i = 0; i < halo.owned(); ++i) f[where[size_t(i)]] = 3 * gi[i], v.row(where[size_t(i)]) << gi[i], -gi[i];
  halo.exchange(f, where);
  halo.exchange(v, where);
  for (Index i = 0; i < n; ++i) {
    EXPECT_EQ(f[where[size_t(i)]], 3 * gi[i]) << i;
    EXPECT_EQ(v(where[size_t(i)], 1), -gi[i]) << i;
  }
}

// The 5-point Laplacian of an m x m periodic grid (rows sum to zero: singular) with the zero-mean rank-one term,
// solved by hypre over the ranks, against Eigen's LU of the whole system on one rank.
struct PeriodicGridSystem {
  int m = 40;
  long long N = 1600;
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;
  Eigen::VectorXd b, w, s, exact;
  // skew: a non-symmetric row, as the PPE's are (an upwind-like skew added to the Laplacian)
  // side: grid points per side (the exact solution is computed, by dense LU, up to 40)
  explicit PeriodicGridSystem(double skew, int side = 40) : m(side), N((long long)side * side) {
    auto id = [&](int i, int j) { return (long long)((j + m) % m) * m + (i + m) % m; };
    b.resize(N), w = Eigen::VectorXd::Constant(N, 1.0 / double(N)), s = Eigen::VectorXd::Constant(N, 4.0);
    for (long long k = 0; k < N; ++k) b[k] = std::sin(0.3 * double(k)) + 0.1;
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        t.emplace_back(id(i, j), id(i, j), 4.0);
        t.emplace_back(id(i, j), id(i + 1, j), -1.0 - skew);
        t.emplace_back(id(i, j), id(i - 1, j), -1.0 + skew);
        t.emplace_back(id(i, j), id(i, j + 1), -1.0);
        t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      }
    A.resize(N, N);
    A.setFromTriplets(t.begin(), t.end());
    if (m <= 40) exact = (Eigen::MatrixXd(A) + s * w.transpose()).partialPivLu().solve(b);
  }
  long long first(const Communicator& comm) const { return N * comm.rank() / comm.size(); }
  long long last(const Communicator& comm) const { return N * (comm.rank() + 1) / comm.size(); }
  // This rank's rows (a contiguous block of numbers) for a set-up, handed over in reverse order: the rows' order
  // is free.
  DistributedRows rows(const Communicator& comm) const {
    DistributedRows r;
    r.total = N;
    r.first = first(comm);
    r.outer.assign(1, 0);
    for (long long k = last(comm) - 1; k >= r.first; --k) {
      r.row.push_back(k);
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, Index(k)); it; ++it)
        r.column.push_back(it.col()), r.value.push_back(it.value());
      r.outer.push_back(int(r.column.size()));
    }
    return r;
  }
  // y = (A + c s w^T) x on this rank's rows, x gathered from every rank
  DistributedPressureSolver::Product product(const Communicator& comm, double c) const {
    return [this, &comm, c](const double* x, double* y) {
      std::vector<int> counts(size_t(comm.size())), displs(size_t(comm.size()));
      for (int q = 0; q < comm.size(); ++q)
        displs[size_t(q)] = int(N * q / comm.size()), counts[size_t(q)] = int(N * (q + 1) / comm.size()) - displs[size_t(q)];
      Eigen::VectorXd all(N);
      const long long f = first(comm), n = last(comm) - f;
      MPI_Allgatherv(x, int(n), MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm.comm());
      const double wx = w.dot(all);
      for (long long k = 0; k < n; ++k) y[k] = A.row(Index(f + k)).dot(all) + c * s[Index(f + k)] * wx;
    };
  }
  Eigen::VectorXd ownB(const Communicator& comm) const { return b.segment(first(comm), last(comm) - first(comm)); }
  // The largest difference from the exact solution over the ranks, relative to its largest value.
  double error(const Communicator& comm, const Eigen::VectorXd& x) const {
    const double e = (x - exact.segment(first(comm), last(comm) - first(comm))).cwiseAbs().maxCoeff();
    return comm.max(e) / exact.cwiseAbs().maxCoeff();
  }
};

TEST(DistributedPressureSolver, EveryPreconditionerAndKrylovSolverMatchesTheWholeSystemSolvedOnOneRank) {
  const Communicator comm = Communicator::world();
  const PeriodicGridSystem sys(0.2);
  const DistributedRows rows = sys.rows(comm);
  const auto product = sys.product(comm, 1.0);
  for (const std::string pc : {"amg", "amgStandard", "ilu0", "ilut", "twoLevel"})
    for (const bool gmres : {true, false}) {
      DistributedPressureSolver solver(comm, pc, gmres, 30);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(rows.outer.size() - 1);
      const DistributedSolveResult r = solver.solve(product, rows.first, rows.total, sys.ownB(comm), x, 1e-10, 2000, &rows, true);
      EXPECT_TRUE(r.converged) << solver.describe();
      EXPECT_LE(r.residual, 1e-10) << solver.describe();
      EXPECT_LT(sys.error(comm, x), 1e-7) << solver.describe() << ", iterations " << r.iterations;
      EXPECT_TRUE(solver.ready());
    }
}

// BoomerAMG's iteration count does not grow with the grid (what it is for), on any number of ranks: GMRES to
// 1e-8 on the 5-point test system at 40^2 .. 320^2 (measured 19-20 with amg, 10-11 with amgStandard, on 1 and 2
// ranks). Negative control: block-Jacobi ilu0 at 40^2 and 160^2, whose count grows with the grid (86 to 1147
// on 1 rank, 107 to 1262 on 2).
TEST(DistributedPressureSolver, BoomerAmgIterationsStayFlatWithTheGrid) {
  const Communicator comm = Communicator::world();
  std::map<std::string, std::vector<int>> iterations;
  for (const int side : {40, 80, 160, 320}) {
    const PeriodicGridSystem sys(0.2, side);
    const DistributedRows rows = sys.rows(comm);
    for (const std::string pc : {"amg", "amgStandard", "ilu0"}) {
      if (pc == "ilu0" && (side == 80 || side == 320)) continue;
      DistributedPressureSolver solver(comm, pc, true, 30);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(rows.outer.size() - 1);
      const DistributedSolveResult r =
          solver.solve(sys.product(comm, 1.0), rows.first, rows.total, sys.ownB(comm), x, 1e-8, 2000, &rows, true);
      EXPECT_TRUE(r.converged) << pc << " at " << side << "^2";
      iterations[pc].push_back(r.iterations);
    }
  }
  for (const auto& [pc, its] : iterations) {
    if (comm.root()) {
      std::cout << pc << " iterations at 40^2 .. 320^2:";
      for (int k : its) std::cout << " " << k;
      std::cout << "\n";
    }
    if (pc == "ilu0") EXPECT_GT(its.back(), 5 * its.front());
    else EXPECT_LE(*std::max_element(its.begin(), its.end()), pc == "amg" ? 25 : 15) << pc;
  }
}

// A set-up kept for a later system on the same rows (values changed) still solves that system exactly; a solve
// without a set-up is refused, and invalidate() drops the set-up.
TEST(DistributedPressureSolver, ReusesItsSetUpForALaterMatrixOnTheSameRows) {
  const Communicator comm = Communicator::world();
  const PeriodicGridSystem first(0.2), later(0.3);
  const DistributedRows rows = first.rows(comm);
  for (const std::string pc : {"amg", "ilu0"}) {
    DistributedPressureSolver solver(comm, pc, true, 30);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(rows.outer.size() - 1);
    EXPECT_THROW(solver.solve(first.product(comm, 1.0), rows.first, rows.total, first.ownB(comm), x, 1e-10, 500, &rows, false),
                 std::exception);
    solver.solve(first.product(comm, 1.0), rows.first, rows.total, first.ownB(comm), x, 1e-10, 500, &rows, true);
    x.setZero();
    const DistributedRows laterRows = later.rows(comm);
    const DistributedSolveResult r = solver.solve(later.product(comm, 1.0), rows.first, rows.total, later.ownB(comm), x, 1e-10,
                                                  500, solver.needsRows() ? &laterRows : nullptr, false);
    EXPECT_TRUE(r.converged) << pc;
    EXPECT_LT(later.error(comm, x), 1e-7) << pc;
    // negative control: the earlier system's solution is not this one's
    EXPECT_GT(first.error(comm, x), 1e-3) << pc;
    solver.invalidate();
    EXPECT_FALSE(solver.ready());
  }
}

// Without the rank-one term the singular system has no unique solution: a different x (negative control).
TEST(DistributedPressureSolver, WithoutTheConstraintTheSolutionDiffers) {
  const Communicator comm = Communicator::world();
  const PeriodicGridSystem sys(0.2);
  const DistributedRows rows = sys.rows(comm);
  DistributedPressureSolver solver(comm, "amg", true, 30);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(rows.outer.size() - 1);
  solver.solve(sys.product(comm, 0.0), rows.first, rows.total, sys.ownB(comm), y, 1e-10, 500, &rows, true);
  EXPECT_GT(sys.error(comm, y), 1e-6);
}

int main(int argc, char** argv) {
  Communicator::initialise();
  ::testing::InitGoogleTest(&argc, argv);
  const Communicator comm = Communicator::world();
  auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
  if (!comm.root()) delete listeners.Release(listeners.default_result_printer()); // (only rank 0 prints)
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_LOR, comm.comm());
  return any ? 1 : 0;
}
