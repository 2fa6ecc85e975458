// A 5-point operator on an m x m grid, row i*m + j, with constant coefficients (Dirichlet: neighbours outside
// the grid are dropped). Equal off-diagonals give the 2D Poisson matrix; unequal ones a non-symmetric,
// upwinded convection-diffusion matrix. Used by the preconditioner and Krylov tests.
#pragma once
#include "sph/linalg/PressurePreconditioner.hpp"

#include <vector>

namespace sph::test {

struct FivePoint {
  double centre = 4, south = -1, north = -1, west = -1, east = -1;
};

inline PpeMatrix gridMatrix(int m, FivePoint c = {}) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), c.centre);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), c.south);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), c.north);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), c.west);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), c.east);
    }
  PpeMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

} // namespace sph::test
