// findCoincidentParticles: duplicates found once each (at the later index, naming the lowest earlier one),
// near neighbours not flagged, periodic faces wrapped, non-finite positions skipped, a lattice has none.
#include "sph/neighbours/CoincidentParticles.hpp"

#include <gtest/gtest.h>

using namespace sph;

TEST(CoincidentParticles, LatticeHasNone) {
  std::vector<Vec<2>> x;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) x.push_back(Vec<2>((i + 0.5) * 0.02, (j + 0.5) * 0.02));
  EXPECT_TRUE(findCoincidentParticles<2>(x, Box<2>{}, 1e-6 * 0.02).empty());
}

TEST(CoincidentParticles, DuplicatesReportedOnceAtTheLaterParticle) {
  std::vector<Vec<3>> x{{0.1, 0.1, 0.1}, {0.5, 0.5, 0.5}, {0.1, 0.1, 0.1}, {0.5, 0.5, 0.5 + 1e-9}, {0.1, 0.1, 0.1}};
  const auto pairs = findCoincidentParticles<3>(x, Box<3>{}, 1e-6);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].earlier, 0);
  EXPECT_EQ(pairs[0].later, 2);
  EXPECT_EQ(pairs[1].earlier, 1);
  EXPECT_EQ(pairs[1].later, 3);
  EXPECT_NEAR(pairs[1].distance, 1e-9, 1e-15);
  EXPECT_EQ(pairs[2].earlier, 0); // the lowest of the earlier copies
  EXPECT_EQ(pairs[2].later, 4);
  EXPECT_EQ(findCoincidentParticles<3>(x, Box<3>{}, 1e-6, 1).size(), 1u); // maxPairs
}

TEST(CoincidentParticles, JustAboveTheToleranceIsNotCoincident) {
  std::vector<Vec<2>> x{{0.3, 0.3}, {0.3 + 2e-6, 0.3}};
  EXPECT_TRUE(findCoincidentParticles<2>(x, Box<2>{}, 1e-6).empty());
  EXPECT_EQ(findCoincidentParticles<2>(x, Box<2>{}, 3e-6).size(), 1u);
}

TEST(CoincidentParticles, PeriodicFacesAreWrapped) {
  Box<2> box; // [0, 1]^2
  std::vector<Vec<2>> x{{0.0, 0.5}, {1.0, 0.5}, {0.0, 0.0}, {1.0 - 1e-9, 1.0 - 1e-9}};
  EXPECT_TRUE(findCoincidentParticles<2>(x, box, 1e-6).empty());
  box.periodic = {true, true};
  const auto pairs = findCoincidentParticles<2>(x, box, 1e-6);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].later, 1);
  EXPECT_EQ(pairs[1].earlier, 2); // through the corner image
  EXPECT_EQ(pairs[1].later, 3);
}

TEST(CoincidentParticles, NonFinitePositionsAreSkipped) {
  std::vector<Vec<2>> x{{NAN, 0.0}, {NAN, 0.0}, {INFINITY, 1.0}, {0.5, 0.5}};
  EXPECT_TRUE(findCoincidentParticles<2>(x, Box<2>{}, 1e-6).empty());
}
