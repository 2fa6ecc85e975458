// ParticleCloud::permute: every array follows the permutation, and the inverse permutation restores the cloud.
#include "sph/core/ParticleCloud.hpp"

#include <gtest/gtest.h>

using namespace sph;

TEST(ParticleCloud, PermuteMovesEveryFieldAndInverts) {
  ParticleCloud<2> c(4);
  for (Index i = 0; i < 4; ++i) {
    c.position.row(i) << double(i), 10.0 + double(i);
    c.volume[i] = 100.0 + double(i);
    c.marker[size_t(i)] = int(i);
    c.scalar("pressure")[i] = 1000.0 + double(i);
    c.vector("velocity").row(i) << -double(i), -10.0 - double(i);
  }
  const ParticleCloud<2> original = c;
  const std::vector<Index> order{2, 0, 3, 1}; // new k <- old order[k]
  c.permute(order);
  for (Index k = 0; k < 4; ++k) {
    const Index i = order[size_t(k)];
    EXPECT_EQ(c.position(k, 0), double(i));
    EXPECT_EQ(c.position(k, 1), 10.0 + double(i));
    EXPECT_EQ(c.volume[k], 100.0 + double(i));
    EXPECT_EQ(c.marker[size_t(k)], int(i));
    EXPECT_EQ(c.scalar("pressure")[k], 1000.0 + double(i));
    EXPECT_EQ(c.vector("velocity")(k, 1), -10.0 - double(i));
  }
  std::vector<Index> back(4);
  for (size_t k = 0; k < 4; ++k) back[size_t(order[k])] = Index(k);
  c.permute(back);
  EXPECT_EQ(c.position, original.position);
  EXPECT_EQ(c.volume, original.volume);
  EXPECT_EQ(c.marker, original.marker);
  EXPECT_EQ(c.scalar("pressure"), original.scalar("pressure"));
  EXPECT_EQ(c.vector("velocity"), original.vector("velocity"));
}
