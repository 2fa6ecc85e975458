// Line probes and reference comparison (see sph/app/LineSampler.hpp).
#include "sph/app/LineSampler.hpp"
#include "sph/case/Geometry.hpp"
#include "sph/operators/PointInterpolation.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace fs = std::filesystem;

namespace sph {

namespace {
std::vector<std::pair<double, double>> readReference(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UserError(ErrorLocation{file, 0, 0, ""}, "cannot read reference data");
  std::vector<std::pair<double, double>> v;
  std::string line;
  std::getline(in, line); // header
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double a, b;
    if (!(s >> a >> b)) throw UserError(ErrorLocation{file, ln, 1, ""}, "expected two numbers");
    v.emplace_back(a, b);
  }
  return v;
}
std::string timeName(double t) {
  std::ostringstream s;
  s << std::setprecision(6) << t;
  return s.str();
}
} // namespace

template <int D> LineSampler<D>::LineSampler(const Case& c, double h) : case_(c), lines_(c.sample.lines), h_(h) {}

template <int D>
Eigen::VectorXd LineSampler<D>::sample(const ParticleCloud<D>& cloud, const SampleLine& l, const std::vector<Vec<D>>& pts) const {
  std::vector<char> all(size_t(cloud.size()), 1);
  Box<D> box = domainBox<D>(case_);
  const auto pi = buildPointInterpolation<D>(cloud, box, all, pts, case_.schemes.kernel, h_, case_.sample.interpolationOrder);
  if (cloud.hasVector(l.field)) {
    const int c = std::min(l.component, D - 1);
    return pi.apply(Eigen::VectorXd(cloud.vector(l.field).col(c)));
  }
  if (cloud.hasScalar(l.field)) return pi.apply(cloud.scalar(l.field));
  throw UserError("sample line '" + l.name + "': no field '" + l.field + "'");
}

template <int D> std::string LineSampler<D>::write(double time, const ParticleCloud<D>& cloud) const {
  const fs::path dir = fs::path(case_.path("postProcessing")) / "sample" / timeName(time);
  fs::create_directories(dir);
  for (const auto& l : lines_) {
    std::vector<Vec<D>> pts;
    Vec<D> a, b;
    for (int d = 0; d < D; ++d) { a[d] = l.start[size_t(d)]; b[d] = l.end[size_t(d)]; }
    for (int k = 0; k < l.points; ++k) pts.push_back(a + (b - a) * (double(k) / double(l.points - 1)));
    const Eigen::VectorXd v = sample(cloud, l, pts);
    const fs::path f = dir / (l.name + ".csv");
    std::ofstream out(f.string() + ".tmp");
    out << std::setprecision(10) << "s," << (D == 2 ? "x,y" : "x,y,z") << "," << l.field << "\n";
    for (int k = 0; k < l.points; ++k) {
      out << (pts[size_t(k)] - a).norm();
      for (int d = 0; d < D; ++d) out << ',' << pts[size_t(k)][d];
      out << ',' << v[k] << '\n';
    }
    out.close();
    fs::rename(f.string() + ".tmp", f);
  }
  return dir.string();
}

template <int D> std::vector<LineDeviation> LineSampler<D>::compare(const ParticleCloud<D>& cloud, double scale) const {
  std::vector<LineDeviation> res;
  for (const auto& l : lines_) {
    if (l.referenceFile.empty()) continue;
    const auto ref = readReference(l.referenceFile);
    std::vector<Vec<D>> pts;
    for (const auto& [coord, value] : ref) {
      Vec<D> x;
      for (int d = 0; d < D; ++d) x[d] = l.start[size_t(d)];
      x[l.referenceAxis] = coord * l.coordinateScale;
      pts.push_back(x);
    }
    const Eigen::VectorXd v = sample(cloud, l, pts);
    LineDeviation dev{l.name};
    std::ofstream out(case_.path("postProcessing/" + l.name + "_vs_reference.csv"));
    const std::string source = fs::path(l.referenceFile).stem().string(); // which data set, e.g. for plot labels
    out << std::setprecision(8) << "source,coordinate,value,reference,deviation_over_scale\n";
    double s2 = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      const double r = ref[k].second * l.valueScale, e = (v[Index(k)] - r) / scale;
      out << source << ',' << ref[k].first * l.coordinateScale << ',' << v[Index(k)] << ',' << r << ',' << e << '\n';
      s2 += e * e;
      dev.max = std::max(dev.max, std::abs(e));
    }
    dev.points = int(ref.size());
    dev.rms = ref.empty() ? 0.0 : std::sqrt(s2 / double(ref.size()));
    res.push_back(dev);
  }
  return res;
}

template class LineSampler<2>;
template class LineSampler<3>;

} // namespace sph
