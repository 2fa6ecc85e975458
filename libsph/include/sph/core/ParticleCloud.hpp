// ParticleCloud<D>: structure-of-arrays particle storage.
//
// Positions are an N x D column-major array (all x, then all y, ...), volumes and integer markers are
// length-N arrays, and any number of named scalar (N) and vector (N x D) fields ride along. Marker 0 is
// "fluid/interior"; other ids are named boundary sets (see io/Geometry).
#pragma once
#include "sph/core/Error.hpp"
#include "sph/core/Types.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

template <int D> struct Box {
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Ones();
  std::array<bool, D> periodic{};
  Vec<D> length() const { return hi - lo; }
  bool anyPeriodic() const {
    for (bool p : periodic)
      if (p) return true;
    return false;
  }
};

template <int D> class ParticleCloud {
public:
  using PositionArray = Eigen::Matrix<double, Eigen::Dynamic, D>;
  using VectorField = Eigen::Matrix<double, Eigen::Dynamic, D>;

  ParticleCloud() = default;
  explicit ParticleCloud(Index n) { resize(n); }

  Index size() const { return static_cast<Index>(volume.size()); }
  void resize(Index n) {
    position.setZero(n, D);
    volume.setZero(n);
    marker.assign(static_cast<size_t>(n), 0);
    for (auto& [k, v] : scalars) v.conservativeResize(n);
    for (auto& [k, v] : vectors) v.conservativeResize(n, D);
  }

  Vec<D> x(Index i) const { return position.row(i).transpose(); }
  void setX(Index i, const Vec<D>& p) { position.row(i) = p.transpose(); }

  Eigen::VectorXd& scalar(const std::string& name) {
    auto it = scalars.find(name);
    if (it == scalars.end()) it = scalars.emplace(name, Eigen::VectorXd::Zero(size())).first;
    return it->second;
  }
  const Eigen::VectorXd& scalar(const std::string& name) const {
    auto it = scalars.find(name);
    SPH_CHECK(it != scalars.end(), "no scalar field '" << name << "'");
    return it->second;
  }
  VectorField& vector(const std::string& name) {
    auto it = vectors.find(name);
    if (it == vectors.end()) it = vectors.emplace(name, VectorField::Zero(size(), D)).first;
    return it->second;
  }
  const VectorField& vector(const std::string& name) const {
    auto it = vectors.find(name);
    SPH_CHECK(it != vectors.end(), "no vector field '" << name << "'");
    return it->second;
  }
  bool hasScalar(const std::string& n) const { return scalars.count(n) != 0; }
  bool hasVector(const std::string& n) const { return vectors.count(n) != 0; }

  // Append all particles of another cloud (fields present in both are concatenated; others zero-filled).
  void append(const ParticleCloud& o) {
    const Index n0 = size(), n1 = o.size();
    PositionArray p(n0 + n1, D);
    p << position, o.position;
    position = std::move(p);
    Eigen::VectorXd v(n0 + n1);
    v << volume, o.volume;
    volume = std::move(v);
    marker.insert(marker.end(), o.marker.begin(), o.marker.end());
    for (auto& [k, f] : scalars) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n0 + n1);
      g.head(n0) = f;
      if (o.hasScalar(k)) g.tail(n1) = o.scalar(k);
      f = std::move(g);
    }
    for (auto& [k, f] : vectors) {
      VectorField g = VectorField::Zero(n0 + n1, D);
      g.topRows(n0) = f;
      if (o.hasVector(k)) g.bottomRows(n1) = o.vector(k);
      f = std::move(g);
    }
  }

  // Reorder the particles: particle k becomes the old particle order[k] (every field follows). order must be a
  // permutation of 0..size()-1.
  // Every field keeps its own storage: the rows are gathered into one scratch array and copied back. A fresh
  // array per field would put these long-lived arrays at new heap addresses twice per ISPH step (into cell order
  // and back), between the step's large short-lived arrays, and the heap would grow around them
  // (docs/results/performance.md).
  void permute(const std::vector<Index>& order) {
    SPH_CHECK(Index(order.size()) == size(), "permutation of " << order.size() << " for " << size() << " particles");
    const Index n = size();
    std::vector<double> scratch(size_t(n) * size_t(D)); // the widest field has D columns
    auto reorder = [&](auto& a) {
      const Index c = a.cols();
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>> b(scratch.data(), n, c);
#pragma omp parallel for schedule(static)
      for (Index k = 0; k < n; ++k) b.row(k) = a.row(order[size_t(k)]);
#pragma omp parallel for schedule(static)
      for (Index k = 0; k < n; ++k) a.row(k) = b.row(k);
    };
    reorder(position);
    reorder(volume);
    for (auto& [k, f] : scalars) reorder(f);
    for (auto& [k, f] : vectors) reorder(f);
    std::vector<int> m(static_cast<size_t>(n));
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) m[size_t(k)] = marker[size_t(order[size_t(k)])];
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) marker[size_t(k)] = m[size_t(k)];
  }

  PositionArray position;
  Eigen::VectorXd volume;
  std::vector<int> marker;
  std::map<std::string, Eigen::VectorXd> scalars;
  std::map<std::string, VectorField> vectors;
};

} // namespace sph
