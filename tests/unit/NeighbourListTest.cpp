// Neighbour lists: both backends (cell list, KD-tree) against an O(N^2) brute-force search with minimum
// image, on random 2D and 3D clouds, non-periodic and (partly or fully) periodic, with every kernel. Checks
// pair sets, r_ij, row order, bit-identity between backends and thread counts, w and grad w against the
// kernel, and the errors for too-small periodic boxes.
#include "sph/neighbours/NeighbourList.hpp"
#include "sph/neighbours/VerletList.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

using namespace sph;

namespace {

const KernelType kAllKernels[] = {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2,
                                  KernelType::WendlandC4};

template <int D> Box<D> makeBox(std::array<bool, D> periodic) {
  Box<D> b;
  for (int k = 0; k < D; ++k) {
    b.lo[k] = -0.3 + 0.45 * k;     // off-origin, different per direction
    b.hi[k] = b.lo[k] + 1.0 + 0.15 * k; // non-cubic
  }
  b.periodic = periodic;
  return b;
}

// Uniform random particles in the box, plus a few on the faces and corners and one coincident pair.
template <int D> ParticleCloud<D> randomCloud(const Box<D>& box, Index n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleCloud<D> c(n + 4);
  for (Index i = 0; i < n; ++i) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = box.lo[k] + u(rng) * (box.hi[k] - box.lo[k]);
    c.setX(i, x);
  }
  c.setX(n, box.lo);
  Vec<D> nearHi = box.hi - Vec<D>::Constant(1e-12);
  c.setX(n + 1, nearHi);
  Vec<D> mixed = box.lo;
  mixed[0] = box.hi[0] - 1e-9;
  c.setX(n + 2, mixed);
  c.setX(n + 3, c.x(n / 2)); // coincident with another particle: r = 0, grad w = 0
  c.volume.setConstant(1.0);
  return c;
}

struct BrutePair {
  int j;
  std::vector<double> rij;
};

template <int D> std::vector<std::vector<BrutePair>> bruteForce(const ParticleCloud<D>& c, const Box<D>& box, double R) {
  std::vector<std::vector<BrutePair>> rows(size_t(c.size()));
  for (Index i = 0; i < c.size(); ++i)
    for (Index j = 0; j < c.size(); ++j) {
      if (i == j) continue;
      const Vec<D> d = minimumImage<D>(c.x(i), c.x(j), box);
      if (d.squaredNorm() < R * R) rows[size_t(i)].push_back({int(j), std::vector<double>(d.data(), d.data() + D)});
    }
  return rows;
}

template <int D> void expectIdentical(const NeighbourList<D>& a, const NeighbourList<D>& b, const std::string& what) {
  ASSERT_EQ(a.offset, b.offset) << what;
  ASSERT_EQ(a.neighbour, b.neighbour) << what;
  EXPECT_TRUE(a.rij == b.rij) << what << ": r_ij differ by " << (a.rij - b.rij).cwiseAbs().maxCoeff();
  EXPECT_TRUE(a.w == b.w) << what;
  EXPECT_TRUE(a.gradWFactor == b.gradWFactor) << what;
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.selfW, b.selfW);
}

template <int D>
void checkAgainstBruteForce(const ParticleCloud<D>& c, const Box<D>& box, KernelType kt, double h,
                            const std::string& what) {
  const double R = kernelSupport(kt) * h;
  const auto ref = bruteForce<D>(c, box, R);
  NeighbourList<D> lists[2];
  const NeighbourBackend backends[2] = {NeighbourBackend::CellList, NeighbourBackend::KdTree};
  for (int b = 0; b < 2; ++b) {
    const std::string tag = what + " backend=" + neighbourBackendNames()[size_t(b)];
    const auto& nl = lists[b] = buildNeighbourList<D>(c, box, NeighbourSettings{kt, h, backends[b]});
    ASSERT_EQ(nl.size(), c.size()) << tag;
    EXPECT_EQ(nl.kernel, kt);
    EXPECT_EQ(nl.h, h);
    EXPECT_DOUBLE_EQ(nl.radius, R);
    Index total = 0;
    withKernel(kt, [&](auto tag_) {
      using K = decltype(tag_);
      const KernelEval<K, D> ker(h);
      EXPECT_EQ(nl.selfW, ker.W(0.0)) << tag;
      for (Index i = 0; i < c.size(); ++i) {
        const auto& row = ref[size_t(i)];
        ASSERT_EQ(nl.count(i), Index(row.size())) << tag << " i=" << i;
        total += nl.count(i);
        for (Index k = 0; k < nl.count(i); ++k) {
          const Index p = nl.begin(i) + k;
          ASSERT_EQ(nl.neighbour[size_t(p)], row[size_t(k)].j) << tag << " i=" << i; // same set, sorted by j
          if (k > 0) { EXPECT_LT(nl.neighbour[size_t(p) - 1], nl.neighbour[size_t(p)]); }
          for (int d = 0; d < D; ++d) EXPECT_NEAR(nl.rij(d, p), row[size_t(k)].rij[size_t(d)], 1e-14) << tag;
          const double r = nl.r(p);
          EXPECT_NEAR(r, nl.rij.col(p).norm(), 1e-15) << tag;
          EXPECT_LT(r, R);
          EXPECT_NEAR(nl.w[p], ker.W(r), 1e-12 * ker.W(0.0)) << tag;
          EXPECT_GE(nl.w[p], 0.0);
          const Vec<D> g = nl.gradW(p);
          const Vec<D> gRef = r > 0 ? Vec<D>(-ker.dWdr(r) / r * nl.rij.col(p)) : Vec<D>::Zero();
          EXPECT_LE((g - gRef).norm(), 1e-12 * (1.0 + gRef.norm())) << tag;
          EXPECT_GE(nl.rij.col(p).dot(g), 0.0) << tag; // grad w points from j to i
        }
      }
    });
    EXPECT_EQ(nl.pairCount(), total);
    // Symmetry: j in row i <=> i in row j, with r_ji = -r_ij.
    for (Index i = 0; i < c.size(); ++i)
      for (Index p = nl.begin(i); p < nl.end(i); ++p) {
        const int j = nl.neighbour[size_t(p)];
        auto first = nl.neighbour.begin() + nl.begin(j), last = nl.neighbour.begin() + nl.end(j);
        auto it = std::lower_bound(first, last, int(i));
        ASSERT_TRUE(it != last && *it == int(i)) << tag;
        const Index q = Index(it - nl.neighbour.begin());
        EXPECT_LE((nl.rij.col(q) + nl.rij.col(p)).cwiseAbs().maxCoeff(), 1e-14) << tag;
      }
  }
  expectIdentical<D>(lists[0], lists[1], what + " cellList vs kdTree");
}

template <int D> std::string describe(const std::array<bool, D>& per, KernelType kt) {
  std::string s = std::to_string(D) + "D periodic=";
  for (bool p : per) s += p ? '1' : '0';
  return s + " kernel=" + kernelNames()[size_t(kt)];
}

} // namespace

TEST(NeighbourList, MatchesBruteForce2D) {
  const std::vector<std::array<bool, 2>> cases{{false, false}, {true, false}, {false, true}, {true, true}};
  unsigned seed = 1;
  for (const auto& per : cases)
    for (KernelType kt : kAllKernels) {
      const auto box = makeBox<2>(per);
      const auto c = randomCloud<2>(box, 600, seed++);
      checkAgainstBruteForce<2>(c, box, kt, kt == KernelType::QuinticSpline ? 0.05 : 0.07, describe<2>(per, kt));
    }
}

TEST(NeighbourList, MatchesBruteForce3D) {
  const std::vector<std::array<bool, 3>> cases{
      {false, false, false}, {true, false, false}, {false, true, true}, {true, false, true}, {true, true, true}};
  unsigned seed = 100;
  for (const auto& per : cases)
    for (KernelType kt : kAllKernels) {
      const auto box = makeBox<3>(per);
      const auto c = randomCloud<3>(box, 900, seed++);
      checkAgainstBruteForce<3>(c, box, kt, kt == KernelType::QuinticSpline ? 0.07 : 0.1, describe<3>(per, kt));
    }
}

// Smoothing length comparable to the box: the cell grid has only 2-3 cells per periodic direction and
// the neighbour cells wrap onto each other (de-duplication), images overlap in the KD-tree.
TEST(NeighbourList, FewCellsPerPeriodicDirection) {
  for (KernelType kt : kAllKernels) {
    const auto box2 = makeBox<2>({true, true});
    const double h2 = 0.999 * 1.0 / (2.0 * kernelSupport(kt)); // L_x = 1 just above 2 R
    checkAgainstBruteForce<2>(randomCloud<2>(box2, 300, 7), box2, kt, h2, describe<2>({true, true}, kt) + " big h");
    const auto box3 = makeBox<3>({true, true, true});
    checkAgainstBruteForce<3>(randomCloud<3>(box3, 300, 8), box3, kt, h2, describe<3>({true, true, true}, kt) + " big h");
  }
}

// Degenerate clouds: everything on a line / a plane, and a cloud extending outside a non-periodic box.
TEST(NeighbourList, DegenerateClouds) {
  Box<2> box2 = makeBox<2>({false, false});
  ParticleCloud<2> line(50);
  for (Index i = 0; i < 50; ++i) line.setX(i, Vec<2>(0.013 * double(i), 0.25));
  checkAgainstBruteForce<2>(line, box2, KernelType::WendlandC2, 0.02, "2D line");

  Box<3> box3 = makeBox<3>({true, false, false}); // periodic in x, the plane is z = const
  auto plane = randomCloud<3>(box3, 400, 9);
  plane.position.col(2).setConstant(0.5);
  checkAgainstBruteForce<3>(plane, box3, KernelType::CubicSpline, 0.05, "3D plane");

  auto outside = randomCloud<2>(box2, 300, 10);
  outside.position *= 3.0; // non-periodic directions do not use the box extent
  checkAgainstBruteForce<2>(outside, box2, KernelType::WendlandC4, 0.1, "2D outside box");
}

TEST(NeighbourList, EmptyAndSingleParticle) {
  const auto box = makeBox<3>({true, true, true});
  for (auto b : {NeighbourBackend::CellList, NeighbourBackend::KdTree}) {
    ParticleCloud<3> empty;
    const auto nl0 = buildNeighbourList<3>(empty, box, NeighbourSettings{KernelType::WendlandC2, 0.1, b});
    EXPECT_EQ(nl0.size(), 0);
    EXPECT_EQ(nl0.pairCount(), 0);
    ParticleCloud<3> one(1);
    one.setX(0, box.lo);
    const auto nl1 = buildNeighbourList<3>(one, box, NeighbourSettings{KernelType::WendlandC2, 0.1, b});
    EXPECT_EQ(nl1.size(), 1);
    EXPECT_EQ(nl1.pairCount(), 0); // no self pair, not even through a periodic image
  }
}

TEST(NeighbourList, IndependentOfThreadCount) {
  const auto box = makeBox<3>({true, false, true});
  const auto c = randomCloud<3>(box, 2000, 11);
  for (auto b : {NeighbourBackend::CellList, NeighbourBackend::KdTree}) {
    const NeighbourSettings s{KernelType::WendlandC4, 0.08, b};
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = buildNeighbourList<3>(c, box, s);
    omp_set_num_threads(5);
    const auto five = buildNeighbourList<3>(c, box, s);
    omp_set_num_threads(saved);
    expectIdentical<3>(one, five, "threads 1 vs 5");
  }
}

// A row mask leaves the other rows empty and not searched, and the searched rows are those of the full list.
TEST(NeighbourList, RowMaskSearchesOnlyTheMaskedRows) {
  const auto box = makeBox<2>({true, false});
  const auto c = randomCloud<2>(box, 800, 17);
  std::vector<char> rows(size_t(c.size()));
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = i % 3 != 0;
  for (auto b : {NeighbourBackend::CellList, NeighbourBackend::KdTree}) {
    const auto all = buildNeighbourList<2>(c, box, {KernelType::WendlandC2, 0.06, b});
    const auto some = buildNeighbourList<2>(c, box, {KernelType::WendlandC2, 0.06, b, &rows});
    ASSERT_EQ(some.size(), all.size());
    Index searched = 0;
    for (Index i = 0; i < all.size(); ++i) {
      EXPECT_TRUE(all.searched(i));
      ASSERT_EQ(some.searched(i), rows[size_t(i)] != 0);
      if (!some.searched(i)) { EXPECT_EQ(some.count(i), 0); continue; }
      ++searched;
      ASSERT_EQ(some.count(i), all.count(i)) << "row " << i;
      for (Index k = 0; k < all.count(i); ++k) {
        EXPECT_EQ(some.neighbour[size_t(some.begin(i) + k)], all.neighbour[size_t(all.begin(i) + k)]);
        EXPECT_EQ(some.w[some.begin(i) + k], all.w[all.begin(i) + k]);
      }
    }
    EXPECT_GT(searched, 0);
    EXPECT_LT(some.pairCount(), all.pairCount());
    std::vector<char> wrong(10, 1);
    EXPECT_ANY_THROW(buildNeighbourList<2>(c, box, {KernelType::WendlandC2, 0.06, b, &wrong}));
  }
}

// Releasing the pair geometry keeps the CSR pattern (what stencils built on the list refer to) and frees the rest.
TEST(NeighbourList, ReleasingThePairGeometryKeepsThePattern) {
  const auto box = makeBox<2>({true, false});
  const auto c = randomCloud<2>(box, 500, 13);
  auto nl = buildNeighbourList<2>(c, box, {KernelType::WendlandC2, 0.06, NeighbourBackend::CellList});
  const auto offset = nl.offset;
  const auto neighbour = nl.neighbour;
  ASSERT_GT(nl.pairCount(), 0);
  nl.releasePairGeometry();
  EXPECT_EQ(nl.offset, offset);
  EXPECT_EQ(nl.neighbour, neighbour);
  EXPECT_EQ(nl.rij.cols(), 0);
  EXPECT_EQ(nl.w.size(), 0);
  EXPECT_EQ(nl.gradWFactor.size(), 0);
}

TEST(NeighbourList, TooSmallPeriodicBoxIsUserError) {
  for (auto b : {NeighbourBackend::CellList, NeighbourBackend::KdTree}) {
    // Support radius 2h = 0.5: a periodic length must exceed 1.0.
    Box<2> box;
    box.lo = Vec<2>(0, 0);
    box.hi = Vec<2>(1.0, 5.0); // x: exactly 2 R (rejected)
    box.periodic = {true, false};
    const auto c = randomCloud<2>(box, 20, 12);
    const NeighbourSettings s{KernelType::WendlandC2, 0.25, b};
    try {
      buildNeighbourList<2>(c, box, s);
      ADD_FAILURE() << "no error for a periodic length of exactly twice the support";
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find("periodic length in direction 0"), std::string::npos) << e.what();
    }
    box.hi = Vec<2>(5.0, 0.7); // only y periodic, and too short
    box.periodic = {false, true};
    EXPECT_THROW(buildNeighbourList<2>(c, box, s), UserError);
    box.periodic = {false, false}; // the same small box is fine when not periodic
    EXPECT_NO_THROW(buildNeighbourList<2>(c, box, s));

    Box<3> box3;
    box3.hi = Vec<3>(2.0, 2.0, 2.0);
    box3.periodic = {true, true, true};
    const auto c3 = randomCloud<3>(box3, 30, 13);
    EXPECT_NO_THROW(buildNeighbourList<3>(c3, box3, NeighbourSettings{KernelType::QuinticSpline, 0.33, b}));
    EXPECT_THROW(buildNeighbourList<3>(c3, box3, NeighbourSettings{KernelType::QuinticSpline, 0.34, b}), UserError);
    EXPECT_THROW(buildNeighbourList<3>(c3, box3, NeighbourSettings{KernelType::WendlandC2, 0.0, b}), UserError);
    EXPECT_THROW(buildNeighbourList<3>(c3, box3, NeighbourSettings{KernelType::WendlandC2, -1.0, b}), UserError);
  }
}

// The Verlet list gives the list a new search gives, bit for bit, while the particles drift (periodic and walled,
// with a row mask, both backends), and searches again exactly when a particle has moved half the skin.
template <int D> void checkVerletList(const std::array<bool, D>& periodic, NeighbourBackend backend) {
  const auto box = makeBox<D>(periodic);
  auto c = randomCloud<D>(box, D == 2 ? 900 : 1500, 23);
  const double h = D == 2 ? 0.03 : 0.06, skin = 0.5; // skin 0.5 h: a search when a particle has moved 0.25 h
  std::vector<char> rows(size_t(c.size()));
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = i % 5 != 0;
  const NeighbourSettings s{KernelType::WendlandC2, h, backend, &rows};
  VerletList<D> verlet(skin);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, Eigen::Dynamic, D> x0 = c.position;
  long expectedSearches = 0;
  for (int step = 0; step < 12; ++step) {
    // the first update searches; afterwards a search is due iff some particle is 0.25 h or more from x0
    double moved = 0;
    for (Index i = 0; i < c.size(); ++i) moved = std::max(moved, minimumImage<D>(Vec<D>(x0.row(i).transpose()), c.x(i), box).norm());
    const bool due = step == 0 || moved >= 0.5 * skin * h;
    if (due) { ++expectedSearches; x0 = c.position; }
    const auto kept = verlet.update(c, box, s);
    EXPECT_EQ(verlet.searches(), expectedSearches) << "step " << step << ", largest move " << moved / h << " h";
    expectIdentical<D>(kept, buildNeighbourList<D>(c, box, s), "Verlet list at step " + std::to_string(step));
    for (Index i = 0; i < c.size(); ++i) ASSERT_EQ(kept.searched(i), rows[size_t(i)] != 0);
    // drift: every particle by 0.06 h in a random direction, wrapped into periodic directions
    for (Index i = 0; i < c.size(); ++i) {
      Vec<D> d;
      for (int k = 0; k < D; ++k) d[k] = g(rng);
      Vec<D> x = c.x(i) + 0.06 * h * d.normalized();
      for (int k = 0; k < D; ++k)
        if (periodic[k]) x[k] = box.lo[k] + std::fmod(x[k] - box.lo[k] + (box.hi[k] - box.lo[k]), box.hi[k] - box.lo[k]);
      c.setX(i, x);
    }
  }
  EXPECT_GT(verlet.reuses(), 6); // the drift of 0.06 h per step allows four steps per search
  EXPECT_GT(verlet.searches(), 2);
  verlet.invalidate();
  verlet.update(c, box, s);
  EXPECT_EQ(verlet.searches(), expectedSearches + 1);
}

TEST(VerletList, SameListAsANewSearch2D) {
  for (auto b : {NeighbourBackend::CellList, NeighbourBackend::KdTree}) {
    checkVerletList<2>({false, false}, b);
    checkVerletList<2>({true, true}, b);
  }
}

TEST(VerletList, SameListAsANewSearch3D) { checkVerletList<3>({true, false, true}, NeighbourBackend::CellList); }

// Negative control: candidates kept past half the skin miss pairs. A particle moved by more than the skin onto
// another is not in the old candidates, and the filter alone does not find it.
TEST(VerletList, StaleCandidatesMissPairs) {
  Box<2> box;
  box.lo = Vec<2>(0, 0);
  box.hi = Vec<2>(10, 10);
  ParticleCloud<2> c(2);
  c.setX(0, Vec<2>(2, 5));
  c.setX(1, Vec<2>(8, 5));
  c.volume.setConstant(1.0);
  const NeighbourSettings s{KernelType::WendlandC2, 1.0, NeighbourBackend::CellList};
  const PairPattern stale = searchPairs<2>(c, box, 2.0 + 0.5, s.backend);
  c.setX(1, Vec<2>(3, 5)); // 5 h: far more than half the skin
  EXPECT_EQ(filterNeighbourList<2>(stale, c, box, s).pairCount(), 0);
  EXPECT_EQ(buildNeighbourList<2>(c, box, s).pairCount(), 2);
  VerletList<2> verlet(0.5);
  c.setX(1, Vec<2>(8, 5));
  EXPECT_EQ(verlet.update(c, box, s).pairCount(), 0);
  c.setX(1, Vec<2>(3, 5));
  EXPECT_EQ(verlet.update(c, box, s).pairCount(), 2); // the list saw the move and searched
  EXPECT_EQ(verlet.searches(), 2);
}

// A periodic length too short for the support plus the skin shrinks the skin: the list is still right.
TEST(VerletList, ShortPeriodicLengthShrinksTheSkin) {
  Box<2> box;
  box.lo = Vec<2>(0, 0);
  box.hi = Vec<2>(1.05, 3.0); // x: just over twice the support radius 0.5
  box.periodic = {true, false};
  auto c = randomCloud<2>(box, 300, 31);
  const NeighbourSettings s{KernelType::WendlandC2, 0.25, NeighbourBackend::CellList};
  VerletList<2> verlet(1.0);
  expectIdentical<2>(verlet.update(c, box, s), buildNeighbourList<2>(c, box, s), "short periodic box");
  expectIdentical<2>(verlet.update(c, box, s), buildNeighbourList<2>(c, box, s), "short periodic box, kept");
  EXPECT_EQ(verlet.reuses(), 1);
}
