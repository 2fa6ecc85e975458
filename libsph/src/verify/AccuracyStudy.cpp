// AccuracyStudy implementation (see sph/verify/AccuracyStudy.hpp).
#include "sph/verify/AccuracyStudy.hpp"
#include "sph/core/Lattice.hpp"
#include "sph/operators/AnisotropicDiffusion.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

namespace sph {

namespace {
using clk = std::chrono::steady_clock;
double since(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }

template <int D> StudyResult run(const Registry& reg, const ModelEntry& model, const StudyCase& c) {
  const double L = 2.0, dx = L / double(c.n), h = c.hOverDx * dx;
  const double R = kernelSupport(c.kernel) * h;
  const Index pad = c.padded ? Index(std::ceil(R / dx)) : 0;
  auto cloud = makeCubeLattice<D>(-double(pad) * dx, c.n + 2 * pad, dx, c.eps, c.seed);
  Box<D> box;
  box.lo.setConstant(-double(pad) * dx);
  box.hi.setConstant(L + double(pad) * dx);
  StudyResult res;
  res.particles = cloud.size();

  auto t0 = clk::now();
  auto nl = buildNeighbourList<D>(cloud, box, {c.kernel, h, c.backend});
  res.secondsNeighbours = since(t0);
  res.meanNeighbours = nl.meanNeighbours();

  auto op = reg.make<D>(model.info.name, model.info.kind, parametersFor(model, c.parameters));
  t0 = clk::now();
  Stencil s = op->build(cloud, nl);
  res.secondsBuild = since(t0);
  res.illConditioned = s.stats.illConditioned;
  res.fallbackRows = s.stats.fallbackRows;

  const auto sine = sineField();
  const StudyField& field = c.field ? *c.field : *sine;
  Eigen::VectorXd phi(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) phi[i] = field.value(cloud.x(i));
  std::vector<Eigen::VectorXd> out(size_t(s.componentCount()));
  t0 = clk::now();
  for (int k = 0; k < s.componentCount(); ++k) s.apply(k, phi, out[size_t(k)]);
  res.secondsApply = since(t0);

  const auto names = studyQuantities(model.info.kind, D);
  // errors of one quantity's values against exact(x), over every measured particle and the interior
  auto measure = [&](const std::string& quantity, const Eigen::VectorXd& values, auto exact) {
    QuantityError e{quantity};
    double sa = 0, si = 0;
    Index na = 0, ni = 0;
    for (Index i = 0; i < cloud.size(); ++i) {
      const Vec<D> x = cloud.x(i);
      if ((x.array() < 0.0).any() || (x.array() > L).any()) continue; // padding: not measured
      const double err = values[i] - exact(x);
      sa += err * err;
      e.maxAll = std::max(e.maxAll, std::abs(err));
      ++na;
      const double edge = std::min(x.minCoeff(), L - x.maxCoeff());
      if (edge > 3.0 * R) {
        si += err * err;
        e.maxInterior = std::max(e.maxInterior, std::abs(err));
        ++ni;
      }
    }
    e.rmseAll = na ? std::sqrt(sa / double(na)) : 0.0;
    e.rmseInterior = ni ? std::sqrt(si / double(ni)) : std::nan("");
    res.measured = na;
    res.interior = ni;
    res.errors.push_back(e);
  };
  for (int k = 0; k < s.componentCount(); ++k)
    measure(names[size_t(k)], out[size_t(k)], [&](const Vec<D>& x) { return field.exact(names[size_t(k)], x); });
  if (model.info.kind == OperatorKind::Hessian && !c.diffusivity.empty()) {
    SPH_CHECK(int(c.diffusivity.size()) == tensorComponents(D), "diffusivity with " << c.diffusivity.size() << " components in " << D << "D");
    measure(kAnisotropicQuantity, doubleContraction(c.diffusivity, out, D), [&](const Vec<D>& x) {
      Eigen::VectorXd h(tensorComponents(D));
      for (int q = 0; q < tensorComponents(D); ++q) h[q] = field.exact(names[size_t(q)], x);
      return doubleContraction(c.diffusivity.data(), h.data(), D);
    });
  }
  for (size_t m = 0; m < s.rowModelNames.size(); ++m) res.rowModels.emplace_back(s.rowModelNames[m], 0);
  for (Index i = 0; i < cloud.size() && !s.rowModel.empty(); ++i) {
    const Vec<D> x = cloud.x(i);
    if ((x.array() >= 0.0).all() && (x.array() <= L).all()) ++res.rowModels[s.rowModel[size_t(i)]].second;
  }
  return res;
}
} // namespace

std::vector<std::string> studyQuantities(OperatorKind kind, int dim) {
  if (kind == OperatorKind::Laplacian) return {"laplacian"};
  if (kind == OperatorKind::Interpolation) return {"value"};
  return componentNames(kind, dim);
}

double studyFieldExact(const std::string& q, const Eigen::VectorXd& x) {
  const double pi = std::numbers::pi;
  const int D = int(x.size());
  auto s = [&](int d) { return std::sin(pi * x[d]); };
  auto co = [&](int d) { return std::cos(pi * x[d]); };
  double prod = 1;
  for (int d = 0; d < D; ++d) prod *= s(d);
  if (q == "value") return prod;
  if (q == "laplacian") return -double(D) * pi * pi * prod;
  auto axis = [](char a) { return a - 'x'; };
  if (q.size() == 1) { // gradient component
    const int a = axis(q[0]);
    double v = pi * co(a);
    for (int d = 0; d < D; ++d)
      if (d != a) v *= s(d);
    return v;
  }
  const int a = axis(q[1]), b = axis(q[2]); // "dxy"
  if (a == b) return -pi * pi * prod;
  double v = pi * pi * co(a) * co(b);
  for (int d = 0; d < D; ++d)
    if (d != a && d != b) v *= s(d);
  return v;
}

ParameterSet parametersFor(const ModelEntry& model, const ParameterSet& given) {
  ParameterSet params;
  for (const auto& [k, v] : given)
    for (const auto& d : model.info.parameters)
      if (d.name == k) params[k] = v;
  return params;
}

std::string describeRowModels(const std::vector<std::pair<std::string, Index>>& rowModels) {
  std::string s;
  for (const auto& [name, count] : rowModels) s += (s.empty() ? "" : ";") + name + "=" + std::to_string(count);
  return s;
}

StudyResult runStudy(const Registry& reg, const ModelEntry& model, const StudyCase& c) {
  if (c.dim == 2) return run<2>(reg, model, c);
  if (c.dim == 3) return run<3>(reg, model, c);
  throw UserError("dimension must be 2 or 3, got " + std::to_string(c.dim));
}

} // namespace sph
