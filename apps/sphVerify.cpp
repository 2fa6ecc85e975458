// sphVerify: the seed's operator accuracy study as a tool (Fig. 1-2 of Fujioka, Tsuji & Asai), plus speed vs error.
//
//   sphVerify [--models all|A,B] [--n 20,40,80,160] [--eps 0,0.2] [--seeds 1] [--kernel wendlandC2] [--hdx 1.3]
//             [--dim 2] [--mode truncated|padded] [--out DIR] [--threads N] [--no-plots]
//             [--points FILE] [--plugin LIB] [--model NAME]
// Writes DIR/convergence.csv (model,quantity,dim,n,dx,eps,seed,region,rmse,max_abs_err,seconds_build,
// seconds_apply,mean_neighbours), DIR/conditioning.csv, and, unless --no-plots, the PNG figures and
// DIR/summary.md via scripts/plot_convergence.py. With --points, evaluates on the given cloud, prints the RMSE and
// max error per model, quantity and region (all; interior and edge by the distance to the cloud's edge; the rows
// each way of a composite model built), and writes them to DIR/points_summary.csv and the per-particle values and
// errors to DIR/points.csv. --field replaces the sine field by any expression.
#include "sph/operators/AnisotropicDiffusion.hpp"
#include "sph/verify/AccuracyStudy.hpp"
#include "sph/core/Expression.hpp"
#include "sph/verify/CloudEdge.hpp"
#include "sph/plugin/PluginLoader.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <omp.h>
#include <sstream>

namespace fs = std::filesystem;
using namespace sph;

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) v.push_back(t);
  return v;
}
template <class T> std::vector<T> parseNumbers(const std::string& opt, const std::string& s) {
  std::vector<T> v;
  for (const auto& t : splitList(s)) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(t, &used);
    } catch (...) { used = 0; }
    if (used != t.size()) throw UserError("option " + opt + ": '" + t + "' is not a number");
    v.push_back(T(x));
  }
  if (v.empty()) throw UserError("option " + opt + " needs a value list");
  return v;
}

const char* kUsage =
    "usage: sphVerify [options]\n"
    "  --models all|A,B,..   Laplacian/Hessian models (default all registered); gradient models by name\n"
    "  --n 20,40,80,160      particles per direction (dx = 2/n)\n"
    "  --eps 0,0.2           disorder amplitudes (fraction of dx)\n"
    "  --seeds 1             random seeds\n"
    "  --kernel wendlandC2   cubicSpline|quinticSpline|wendlandC2|wendlandC4\n"
    "  --hdx 1.3             h / dx\n"
    "  --dim 2               2 or 3 (3D: sin(pi x) sin(pi y) sin(pi z) on [0,2]^3)\n"
    "  --mode truncated      truncated|padded (padded: cloud extends one support radius beyond [0,2]^D)\n"
    "  --out verify          output directory\n"
    "  --threads N           OpenMP threads (default: all)\n"
    "  --points FILE         evaluate on a CSV cloud (header x,y[,z][,volume]) instead of lattices\n"
    "  --field EXPR          the field to differentiate, a muparser expression in x, y, z\n"
    "  --diffusivity K,...   Hessian models: also the quantity anisotropic = K : grad grad phi, K constant, given by\n"
    "                        its D(D+1)/2 components Kxx,Kyy,Kxy (3D: Kxx,Kyy,Kzz,Kxy,Kyz,Kzx)\n"
    "                        (default sin(pi*x)*sin(pi*y)[*sin(pi*z)]; exact derivatives by 6th-order differences)\n"
    "  --edge-distance D     --points: the interior region lies at least D from the cloud's edge\n"
    "                        (default 3 support radii; the edge: particles of support fullness < 0.65)\n"
    "  --plugin LIB          load an out-of-tree plugin library (path)\n"
    "  --model NAME          shorthand for --models NAME\n"
    "  --param NAME=VALUE    model parameter (repeatable), e.g. conditionLimit=1e4\n"
    "  --no-plots            skip the PNG figures and summary\n";

int runPoints(const std::string& file, const std::vector<const ModelEntry*>& models, const StudyCase& base,
              const std::string& fieldExpression, double edgeDistance, const fs::path& out);

} // namespace

int main(int argc, char** argv) {
  try {
    std::map<std::string, std::string> opt{{"--models", "all"}, {"--n", "20,40,80,160"}, {"--eps", "0,0.2"},
                                           {"--seeds", "1"},     {"--kernel", "wendlandC2"}, {"--hdx", "1.3"},
                                           {"--dim", "2"},       {"--mode", "truncated"}, {"--out", "verify"}};
    std::vector<std::string> plugins;
    bool plots = true;
    std::string points, fieldExpression;
    std::vector<double> diffusivity;
    double edgeDistance = -1;
    ParameterSet params;
    for (int a = 1; a < argc; ++a) {
      const std::string k = argv[a];
      if (k == "--help" || k == "-h") { std::cout << kUsage; return 0; }
      if (k == "--no-plots") { plots = false; continue; }
      if (a + 1 >= argc) throw UserError("option " + k + " needs a value", "see --help");
      const std::string v = argv[++a];
      if (k == "--plugin") plugins.push_back(v);
      else if (k == "--model") opt["--models"] = v;
      else if (k == "--points") points = v;
      else if (k == "--field") fieldExpression = v;
      else if (k == "--diffusivity") diffusivity = parseNumbers<double>(k, v);
      else if (k == "--edge-distance") {
        edgeDistance = parseNumbers<double>(k, v).at(0);
        if (!(edgeDistance >= 0)) throw UserError("--edge-distance must be >= 0");
      }
      else if (k == "--param") {
        const auto eq = v.find('=');
        if (eq == std::string::npos) throw UserError("--param expects name=value, got '" + v + "'");
        params[v.substr(0, eq)] = parseNumbers<double>(k, v.substr(eq + 1)).at(0);
      }
      else if (k == "--threads") omp_set_num_threads(parseNumbers<int>(k, v).at(0));
      else if (opt.count(k)) opt[k] = v;
      else throw UserError("unknown option '" + k + "'", "see --help");
    }
    PluginLoader loader;
    for (const auto& p : plugins) loader.load(p);
    loader.loadAll();
    const Registry& reg = Registry::global();

    std::vector<const ModelEntry*> models;
    if (opt["--models"] == "all") {
      for (auto* e : reg.list(OperatorKind::Laplacian)) models.push_back(e);
      for (auto* e : reg.list(OperatorKind::Hessian)) models.push_back(e);
    } else {
      for (const auto& m : splitList(opt["--models"])) {
        const auto& e = reg.find(m);
        if (e.info.kind == OperatorKind::Interpolation)
          throw UserError("model '" + m + "' is an interpolation model",
                          "sphVerify studies gradient (by name), laplacian and hessian models: " + reg.validNames(OperatorKind::Laplacian));
        models.push_back(&e);
      }
    }
    StudyCase base;
    if (!parseKernel(opt["--kernel"], base.kernel)) throw UserError("unknown kernel '" + opt["--kernel"] + "'", "valid: cubicSpline, quinticSpline, wendlandC2, wendlandC4");
    base.hOverDx = parseNumbers<double>("--hdx", opt["--hdx"]).at(0);
    base.dim = parseNumbers<int>("--dim", opt["--dim"]).at(0);
    if (base.dim != 2 && base.dim != 3) throw UserError("--dim must be 2 or 3");
    if (!(base.hOverDx > 0)) throw UserError("--hdx must be positive");
    if (opt["--mode"] != "truncated" && opt["--mode"] != "padded") throw UserError("unknown --mode '" + opt["--mode"] + "'", "valid: truncated, padded");
    base.padded = opt["--mode"] == "padded";
    if (!fieldExpression.empty()) {
      const std::string error = Expression::error(fieldExpression);
      if (!error.empty()) throw UserError("--field '" + fieldExpression + "': " + error);
    }
    if (edgeDistance >= 0 && points.empty()) throw UserError("--edge-distance applies to --points only");
    if (!diffusivity.empty()) {
      if (int(diffusivity.size()) != base.dim * (base.dim + 1) / 2)
        throw UserError("--diffusivity needs " + std::to_string(base.dim * (base.dim + 1) / 2) + " numbers in " + std::to_string(base.dim) +
                            "D, got " + std::to_string(diffusivity.size()),
                        base.dim == 2 ? "Kxx,Kyy,Kxy" : "Kxx,Kyy,Kzz,Kxy,Kyz,Kzx");
      if (std::none_of(models.begin(), models.end(), [](const ModelEntry* e) { return e->info.kind == OperatorKind::Hessian; }))
        throw UserError("--diffusivity applies to Hessian models, and none is selected", "e.g. --models FULL_INVERSE2_HESSIAN");
      base.diffusivity = diffusivity;
    }
    const fs::path out = opt["--out"];
    fs::create_directories(out);
    if (!points.empty()) return runPoints(points, models, base, fieldExpression, edgeDistance, out);
    // the difference step of an expression field: 2e-3 of the extent of [0,2]^D
    const auto field = fieldExpression.empty() ? nullptr : expressionField(fieldExpression, 4e-3 * std::sqrt(double(base.dim)));
    base.field = field.get();

    const auto ns = parseNumbers<Index>("--n", opt["--n"]);
    const auto epss = parseNumbers<double>("--eps", opt["--eps"]);
    const auto seeds = parseNumbers<std::uint64_t>("--seeds", opt["--seeds"]);
    for (auto n : ns) if (n < 4) throw UserError("--n values must be >= 4");
    for (auto e : epss) if (!(e >= 0 && e <= 0.5)) throw UserError("--eps values must be in [0, 0.5]");

    std::ofstream csv(out / "convergence.csv"), cond(out / "conditioning.csv");
    csv << "model,quantity,dim,n,dx,eps,seed,region,rmse,max_abs_err,seconds_build,seconds_apply,mean_neighbours\n";
    cond << "model,dim,n,eps,seed,particles,ill_conditioned,fallback_rows,seconds_neighbours,row_models\n";
    csv << std::setprecision(6);
    const size_t total = models.size() * ns.size() * epss.size() * seeds.size();
    size_t done = 0;
    std::cerr << "sphVerify: " << total << " runs, " << base.dim << "D, kernel " << opt["--kernel"] << ", h/dx "
              << base.hOverDx << ", " << opt["--mode"] << ", " << omp_get_max_threads() << " threads\n";
    for (auto* m : models)
      for (auto n : ns)
        for (auto eps : epss)
          for (auto seed : seeds) {
            StudyCase c = base;
            c.n = n;
            c.eps = eps;
            c.seed = seed;
            c.parameters = params;
            const StudyResult r = runStudy(reg, *m, c);
            const double dx = 2.0 / double(n);
            for (const auto& e : r.errors) {
              for (int region = 0; region < 2; ++region) {
                csv << m->info.name << ',' << e.quantity << ',' << c.dim << ',' << n << ',' << dx << ',' << eps << ','
                    << seed << ',' << (region ? "interior" : "all") << ',' << (region ? e.rmseInterior : e.rmseAll) << ','
                    << (region ? e.maxInterior : e.maxAll) << ',' << r.secondsBuild << ',' << r.secondsApply << ','
                    << r.meanNeighbours << '\n';
              }
            }
            cond << m->info.name << ',' << c.dim << ',' << n << ',' << eps << ',' << seed << ',' << r.particles << ','
                 << r.illConditioned << ',' << r.fallbackRows << ',' << r.secondsNeighbours << ','
                 << describeRowModels(r.rowModels) << '\n';
            csv.flush();
            ++done;
            std::cerr << "\r[" << done << "/" << total << "] " << std::left << std::setw(28) << m->info.name << " n=" << n
                      << " eps=" << eps << " rmse=" << std::setprecision(3) << r.errors.front().rmseAll
                      << (r.illConditioned ? "  ill-conditioned rows: " + std::to_string(r.illConditioned) : "")
                      << "          " << std::flush;
          }
    std::cerr << "\nwrote " << (out / "convergence.csv").string() << "\n";
    if (plots) {
      const fs::path script = fs::path(executableDirectory()) / ".." / ".." / "scripts" / "plot_convergence.py";
      fs::path s = fs::exists(script) ? script : fs::path(SPH_SOURCE_DIR) / "scripts" / "plot_convergence.py";
      const std::string cmd = "python3 '" + s.string() + "' '" + out.string() + "'";
      if (std::system(cmd.c_str()) != 0) std::cerr << "sphVerify: plotting failed (" << cmd << "); the CSV is complete\n";
    }
    return 0;
  } catch (const UserErrors& e) {
    std::cerr << e.what() << "\n";
  } catch (const UserError& e) {
    std::cerr << "sphVerify: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "sphVerify: internal error: " << e.what() << "\n";
  }
  return 1;
}

namespace {

// Read x,y[,z][,volume] CSV (header required) into a cloud; volume defaults to the mean-spacing estimate.
// `extent` receives the diagonal of the cloud's bounding box.
template <int D> ParticleCloud<D> readPointsCsv(const std::string& file, double& extent) {
  std::ifstream in(file);
  if (!in) throw UserError(ErrorLocation{file}, "cannot open points file");
  std::string line;
  std::getline(in, line);
  const auto cols = splitList(line);
  std::map<std::string, int> at;
  for (size_t c = 0; c < cols.size(); ++c) at[cols[c]] = int(c);
  const char* axes[3] = {"x", "y", "z"};
  for (int d = 0; d < D; ++d)
    if (!at.count(axes[d])) throw UserError(ErrorLocation{file, 1, 1}, std::string("missing column '") + axes[d] + "'", "header x,y[,z][,volume]");
  if (D == 2 && at.count("z")) throw UserError(ErrorLocation{file, 1, 1}, "dimension mismatch: column z in a 2D study", "use --dim 3");
  std::vector<std::vector<double>> rows;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    std::vector<double> v;
    for (const auto& t : splitList(line)) {
      try { v.push_back(std::stod(t)); } catch (...) { throw UserError(ErrorLocation{file, ln, 1}, "'" + t + "' is not a number"); }
      if (!std::isfinite(v.back())) throw UserError(ErrorLocation{file, ln, 1}, "non-finite value");
    }
    if (v.size() != cols.size()) throw UserError(ErrorLocation{file, ln, 1}, "expected " + std::to_string(cols.size()) + " values");
    rows.push_back(v);
  }
  if (rows.empty()) throw UserError(ErrorLocation{file}, "no particles");
  ParticleCloud<D> c(Index(rows.size()));
  Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
  for (Index i = 0; i < c.size(); ++i) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = rows[size_t(i)][size_t(at[axes[d]])];
    c.setX(i, x);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  extent = (hi - lo).norm();
  const double vol = (hi - lo).prod() / double(c.size());
  for (Index i = 0; i < c.size(); ++i) c.volume[i] = at.count("volume") ? rows[size_t(i)][size_t(at["volume"])] : vol;
  return c;
}

// Squared-error sums of one region.
struct RegionError {
  double sum2 = 0, max = 0;
  Index count = 0;
  void add(double e) {
    sum2 += e * e;
    max = std::max(max, std::abs(e));
    ++count;
  }
  double rmse() const { return count ? std::sqrt(sum2 / double(count)) : std::nan(""); }
};

template <int D>
int pointsImpl(const std::string& file, const std::vector<const ModelEntry*>& models, const StudyCase& base,
               const std::string& fieldExpression, double edgeDistance, const fs::path& out) {
  double extent = 0;
  auto cloud = readPointsCsv<D>(file, extent);
  const double dx = std::pow(cloud.volume.mean(), 1.0 / D);
  Box<D> box;
  auto nl = buildNeighbourList<D>(cloud, box, {base.kernel, base.hOverDx * dx, NeighbourBackend::CellList});
  const auto field = fieldExpression.empty() ? sineField() : expressionField(fieldExpression, 2e-3 * extent);
  const std::vector<double> distance = edgeDistances<D>(cloud, nl);
  const double interiorFrom = edgeDistance >= 0 ? edgeDistance : 3.0 * nl.radius;
  Index interior = 0;
  for (double d : distance) interior += d >= interiorFrom;

  Eigen::VectorXd phi(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) phi[i] = field->value(cloud.x(i));
  std::ofstream csv(out / "points.csv"), summary(out / "points_summary.csv");
  csv << std::setprecision(10) << (D == 2 ? "x,y" : "x,y,z") << ",edge_distance,model,quantity,value,exact,error,row_model\n";
  summary << std::setprecision(6) << "model,quantity,region,particles,rmse,max_abs_err\n";
  std::cout << "sphVerify --points " << file << ": " << cloud.size() << " particles, " << D << "D, h = " << nl.h
            << ", field " << field->describe() << "\n  interior: at least " << interiorFrom << " from the edge ("
            << interior << " particles); edge: the other " << cloud.size() - interior << "\n"
            << std::left << std::setw(30) << "  model" << std::setw(13) << "quantity" << std::setw(22) << "region"
            << std::right << std::setw(10) << "particles" << std::setw(13) << "rmse" << std::setw(13) << "max" << "\n";
  for (auto* m : models) {
    const auto s = Registry::global().make<D>(m->info.name, m->info.kind, parametersFor(*m, base.parameters))->build(cloud, nl);
    const auto q = studyQuantities(m->info.kind, D);
    // the quantities: each component, and K : grad grad phi of a Hessian model with --diffusivity
    std::vector<std::pair<std::string, Eigen::VectorXd>> values;
    for (int k = 0; k < s.componentCount(); ++k) values.emplace_back(q[size_t(k)], s.apply(k, phi));
    const std::vector<double>& diffusivity = base.diffusivity;
    const bool anisotropic = m->info.kind == OperatorKind::Hessian && !diffusivity.empty();
    if (anisotropic) {
      std::vector<Eigen::VectorXd> hessian;
      for (const auto& [name, v] : values) hessian.push_back(v);
      values.emplace_back(kAnisotropicQuantity, doubleContraction(diffusivity, hessian, D));
    }
    auto exact = [&](const std::string& quantity, const Vec<D>& x) {
      if (quantity != kAnisotropicQuantity) return field->exact(quantity, x);
      Eigen::VectorXd h(Index(q.size()));
      for (size_t c = 0; c < q.size(); ++c) h[Index(c)] = field->exact(q[c], x);
      return doubleContraction(diffusivity.data(), h.data(), D);
    };
    for (const auto& [quantity, v] : values) {
      std::vector<std::pair<std::string, RegionError>> regions{{"all", {}}, {"interior", {}}, {"edge", {}}};
      for (const auto& name : s.rowModelNames) regions.push_back({"rows " + name, {}});
      for (Index i = 0; i < cloud.size(); ++i) {
        const double ex = exact(quantity, cloud.x(i)), e = v[i] - ex;
        const std::string rowModel = s.rowModel.empty() ? m->info.name : s.rowModelNames[s.rowModel[size_t(i)]];
        regions[0].second.add(e);
        regions[distance[size_t(i)] >= interiorFrom ? 1 : 2].second.add(e);
        if (!s.rowModel.empty()) regions[3 + s.rowModel[size_t(i)]].second.add(e);
        for (int d = 0; d < D; ++d) csv << cloud.position(i, d) << ',';
        csv << distance[size_t(i)] << ',' << m->info.name << ',' << quantity << ',' << v[i] << ',' << ex << ',' << e
            << ',' << rowModel << '\n';
      }
      for (const auto& [region, r] : regions) {
        if (r.count == 0 && region != "interior") continue;
        summary << m->info.name << ',' << quantity << ',' << region << ',' << r.count << ',' << r.rmse() << ','
                << r.max << '\n';
        std::cout << "  " << std::left << std::setw(28) << m->info.name << std::setw(13) << quantity << std::setw(22)
                  << region << std::right << std::setw(10) << r.count << std::setw(13) << std::setprecision(4) << r.rmse()
                  << std::setw(13) << r.max << "\n";
      }
    }
    if (s.stats.illConditioned || s.stats.fallbackRows)
      std::cout << "  " << m->info.name << ": " << s.stats.illConditioned << " ill-conditioned rows, " << s.stats.fallbackRows
                << " built by a fallback\n";
  }
  std::cout << "wrote " << (out / "points_summary.csv").string() << " and " << (out / "points.csv").string() << "\n";
  return 0;
}

int runPoints(const std::string& file, const std::vector<const ModelEntry*>& models, const StudyCase& base,
              const std::string& fieldExpression, double edgeDistance, const fs::path& out) {
  return base.dim == 2 ? pointsImpl<2>(file, models, base, fieldExpression, edgeDistance, out)
                       : pointsImpl<3>(file, models, base, fieldExpression, edgeDistance, out);
}

} // namespace
