// NeighbourList<D>: every particle's neighbours within the kernel support, in one CSR structure.
//
// Row i holds the pairs (i, j), j != i, sorted by j, with r_ij = r_j - r_i (minimum image in periodic
// directions), w_ij = W(|r_ij|, h) and grad w_ij = dW(|r_i - r_j|)/dr_i = -W'(r) r_ij / r, so that
// r_ij . grad w_ij >= 0 and sum_j V_j grad w_ij (x) r_ij -> +I (shared/OPERATORS.md conventions).
// Two interchangeable search backends fill it: a cell-linked list and nanoflann's KD-tree; rows are sorted
// by j so both give bit-identical lists.
#pragma once
#include "sph/core/ParticleCloud.hpp"
#include "sph/kernels/Kernels.hpp"

#include <string>
#include <vector>

namespace sph {

enum class NeighbourBackend { CellList, KdTree };

// The backends by name (src/neighbours/NeighbourBackendTable.cpp), in the order of NeighbourBackend.
const SelectionTable<NeighbourBackend>& neighbourBackendTable();
std::vector<std::string> neighbourBackendNames();
bool parseNeighbourBackend(const std::string& s, NeighbourBackend& b); // false for an unknown name

struct NeighbourSettings {
  KernelType kernel = KernelType::WendlandC2;
  double h = 1.0;                  // smoothing length
  NeighbourBackend backend = NeighbourBackend::CellList;
  // Rows to search (non-zero entries; null: all). The other rows are left empty and marked as not searched, so
  // that stencils skip them: IsphSolver needs no row of a wall particle (its PPE row is a mirror tie, and no
  // operator is applied there), 11 % of the rows of the 100 x 100 cavity. Columns are never masked.
  const std::vector<char>* rows = nullptr;
  // Expected number of pairs, e.g. the previous step's (0: estimated from a sample of rows). The search buffers
  // are allocated for it by the calling thread, instead of growing by doubling in each thread: at 1e6 particles
  // the worker thread's buffer outgrew its malloc arena and came back as 20,000 fresh pages per ISPH step, and a
  // worker's arena keeps what it held apart from the rest of the heap (0.1-0.3 kB per particle at 1e5).
  Index expectedPairs = 0;
};

// One candidate pair found by a search backend: neighbour j and r_ij (minimum image).
template <int D> struct PairCandidate {
  int j;
  Vec<D> rij;
};

template <int D> class NeighbourList {
public:
  Index size() const { return static_cast<Index>(offset.size()) - 1; }
  Index pairCount() const { return offset.empty() ? 0 : offset.back(); }
  Index begin(Index i) const { return offset[static_cast<size_t>(i)]; }
  Index end(Index i) const { return offset[static_cast<size_t>(i) + 1]; }
  Index count(Index i) const { return end(i) - begin(i); }
  double meanNeighbours() const { return size() > 0 ? double(pairCount()) / double(size()) : 0.0; }
  // false for a row left out of the search (NeighbourSettings::rows): it has no pairs, and is no isolated particle
  bool searched(Index i) const { return searchedRows.empty() || searchedRows[static_cast<size_t>(i)] != 0; }

  // |r_ij| and grad_i W are derived from r_ij, not stored (36 instead of 52 bytes per pair in 2D, 44 instead of
  // 76 in 3D), and they give the bits that storing them gave.
  double r(Index p) const { return rij.col(p).norm(); }
  Vec<D> gradW(Index p) const { return gradWFactor[p] * rij.col(p); }

  // Removes every pair (i, j) with drop[j] != 0 from every row (keeping the order of the others).
  void dropNeighbours(const std::vector<char>& drop);

  // Frees r_ij, w and grad w, keeping the CSR pattern (offset, neighbour) that stencils built on this list refer
  // to: for a caller that has built everything it needs from the pair geometry (IsphSolver, before the PPE).
  void releasePairGeometry() {
    rij.resize(D, 0);
    w.resize(0);
    gradWFactor.resize(0);
  }

  std::vector<Index> offset;             // N + 1
  std::vector<int> neighbour;            // j per pair
  std::vector<char> searchedRows;        // empty: every row was searched (see searched())
  Eigen::Matrix<double, D, Eigen::Dynamic> rij;   // r_j - r_i per pair (column)
  Eigen::VectorXd w;                     // W(|r_ij|)
  Eigen::VectorXd gradWFactor;           // -W'(r)/r per pair (0 at r = 0): grad_i W = gradWFactor r_ij
  double h = 0, radius = 0, selfW = 0;   // smoothing length, support radius, W(0)
  KernelType kernel = KernelType::WendlandC2;
};

// The CSR pattern of the pairs within a radius, rows sorted by j, without their geometry.
struct PairPattern {
  std::vector<Index> offset;      // N + 1
  std::vector<int> neighbour;     // j per pair
  std::vector<char> searchedRows; // empty: every row was searched
  Index pairCount() const { return offset.empty() ? 0 : offset.back(); }
};

// The pairs of the searched rows (rows: as NeighbourSettings::rows) with |r_ij| < radius, by either backend.
template <int D>
PairPattern searchPairs(const ParticleCloud<D>& cloud, const Box<D>& box, double radius, NeighbourBackend backend,
                        const std::vector<char>* rows = nullptr, Index expectedPairs = 0);

// The list of the cloud from candidate pairs that include every pair within the support radius (a search with a
// wider radius, at positions close enough: sph/neighbours/VerletList.hpp): the candidates within the radius, with
// their geometry. The same list, bit for bit, as buildNeighbourList with the candidates' row mask.
template <int D>
NeighbourList<D> filterNeighbourList(const PairPattern& candidates, const ParticleCloud<D>& cloud, const Box<D>& box,
                                     const NeighbourSettings& s);

// Build the list for all particles of the cloud. Periodic directions of `box` are wrapped (minimum image);
// a periodic length must exceed twice the support radius.
template <int D>
NeighbourList<D> buildNeighbourList(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s);

// Minimum-image difference b - a: d_k -= L_k nearbyint(d_k / L_k) in periodic directions. Pairs within half a
// period (all but those across the boundary) skip the rounding, which without SSE4.1 is a libm call and made the
// search of a periodic cloud 3x slower than that of a walled one; the result has the same bits.
template <int D> inline Vec<D> minimumImage(const Vec<D>& a, const Vec<D>& b, const Box<D>& box) {
  Vec<D> d = b - a;
  for (int k = 0; k < D; ++k)
    if (box.periodic[k]) {
      const double L = box.hi[k] - box.lo[k], t = d[k] / L;
      if (std::abs(t) > 0.5) d[k] -= L * std::nearbyint(t);
    }
  return d;
}

} // namespace sph
