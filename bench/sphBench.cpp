// sphBench: wall-clock benchmarks of the libsph building blocks (see bench/README.md).
//
//   sphBench [--sizes 1e4,1e5,1e6] [--dims 2,3] [--threads 1,2] [--repeat 3] [--out bench-results]
//            [--only neighbours,stencils,apply,stream,isph] [--sizes-ITEM LIST] [--isph-steps 3] [--isph-warmup 3] [--stream-mib M]
//
// Items (each timed as the best, i.e. minimum, of --repeat runs with omp_set_num_threads(T) per thread count T):
//   neighbours  buildNeighbourList, cellList and kdTree, on a cell-centred lattice with +-0.2 dx disorder,
//               h = 1.3 dx, Wendland C2
//   stencils    Operator::build of NORMAL, PART_INVERSE2, FULL_INVERSE2, FULL_INVERSE2_HESSIAN, CORRECTED_GRADIENT, QUADRATIC_GRADIENT
//   stream      STREAM-like triad a = b + s c over three arrays whose total size is >= 4 x the last-level cache
//   apply       Stencil::apply of the FULL_INVERSE2 Laplacian (one component): time, bandwidth, fraction of triad
//   isph        IsphSolver<D>::step() on a periodic Taylor-Green box (3D: the same field, w = 0) (mean over --isph-steps after --isph-warmup untimed steps);
//               under mpirun -np N, the step of a run decomposed over the N ranks (sph/app/DecomposedSolver.hpp),
//               timed on rank 0 (the ranks wait for each other at every step), which alone writes the results
// Writes <out>/bench.csv and <out>/bench.md.
#include "sph/app/DecomposedSolver.hpp"
#include "sph/core/Lattice.hpp"
#include "sph/formats/YamlSchema.hpp"
#include "sph/neighbours/NeighbourList.hpp"
#include "sph/operators/Operator.hpp"
#include "sph/plugin/PluginLoader.hpp"
#include "sph/solver/IsphSolver.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <malloc.h>
#include <map>
#include <memory>
#include <numbers>
#include <omp.h>
#include <set>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph;

namespace {

using clk = std::chrono::steady_clock;
double seconds(clk::time_point a, clk::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// ---- options ---------------------------------------------------------------------------------------------------

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) v.push_back(t);
  return v;
}
std::vector<double> parseNumbers(const std::string& opt, const std::string& s) {
  std::vector<double> v;
  for (const auto& t : splitList(s)) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(t, &used);
    } catch (...) { used = 0; }
    if (used != t.size() || !(x > 0)) throw UserError("option " + opt + ": '" + t + "' is not a positive number");
    v.push_back(x);
  }
  if (v.empty()) throw UserError("option " + opt + " needs a value list");
  return v;
}

const char* kUsage =
    "usage: sphBench [options]\n"
    "  --sizes 1e4,1e5,1e6   particle counts (rounded to n^D lattices); isph defaults to 1e4,1e5\n"
    "  --sizes-ITEM LIST     sizes for one item only (ITEM: neighbours, stencils, apply, isph)\n"
    "  --dims 2,3            dimensions\n"
    "  --threads 1,2         OpenMP thread counts\n"
    "  --repeat 3            runs per measurement; the minimum is reported\n"
    "  --out bench-results   output directory (bench.csv, bench.md)\n"
    "  --only LIST           subset of neighbours,stencils,apply,stream,isph (default all)\n"
    "  --isph-steps 3        timed ISPH steps\n"
    "  --isph-warmup 3       untimed ISPH steps before them: the first steps map fresh memory (the heap grows\n"
    "                        to its high-water mark) and build the PPE's warm-start history; the first one's\n"
    "                        time is reported as warmup_step_s\n"
    "  --ppe ilu0,ilut,amg   PPE preconditioners compared by the isph item\n"
    "  --ppe-solver auto     Krylov solver of the isph item: auto (gmres with amg, bicgstab otherwise), bicgstab\n"
    "                        or gmres\n"
    "  --ppe-tolerance 1e-8  relative PPE residual of the isph item (the shipped Re = 1000 cavity: gmres, 1e-2)\n"
    "  --stream-mib M        size of each STREAM array in MiB (default: total >= 4 x LLC, >= 2^25 doubles)\n";

const std::vector<std::string> kItems{"neighbours", "stencils", "stream", "apply", "isph"};

struct Options {
  std::vector<double> sizes{1e4, 1e5, 1e6};
  bool sizesGiven = false;
  std::vector<int> dims{2, 3}, threads{1, 2};
  int repeat = 3, isphSteps = 3, isphWarmup = 3;
  std::vector<std::string> preconditioners{"ilu0", "ilut", "amg"}; // isph: PPE preconditioners to compare
  std::string ppeSolver = "auto";                                   // isph: auto, bicgstab or gmres
  double ppeTolerance = 1e-8;                                       // isph: relative PPE residual
  double streamMiB = 0;
  fs::path out = "bench-results";
  std::set<std::string> only{kItems.begin(), kItems.end()};
  std::map<std::string, std::vector<double>> itemSizes; // --sizes-<item>
  std::vector<double> sizesFor(const std::string& item) const {
    if (auto it = itemSizes.find(item); it != itemSizes.end()) return it->second;
    if (item == "isph" && !sizesGiven) return {1e4, 1e5};
    return sizes;
  }
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--help" || k == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (a + 1 >= argc) throw UserError("option " + k + " needs a value", "see --help");
    const std::string v = argv[++a];
    auto ints = [&](const std::string& s) {
      std::vector<int> r;
      for (double x : parseNumbers(k, s)) {
        if (x != std::floor(x)) throw UserError("option " + k + ": '" + s + "' must be integers");
        r.push_back(int(x));
      }
      return r;
    };
    if (k == "--sizes") { o.sizes = parseNumbers(k, v); o.sizesGiven = true; }
    else if (k.rfind("--sizes-", 0) == 0) {
      const std::string item = k.substr(8);
      if (item != "neighbours" && item != "stencils" && item != "apply" && item != "isph")
        throw UserError("unknown option '" + k + "'", "per-item sizes: --sizes-neighbours, --sizes-stencils, "
                                                      "--sizes-apply, --sizes-isph");
      o.itemSizes[item] = parseNumbers(k, v);
    }
    else if (k == "--dims") {
      o.dims = ints(v);
      for (int d : o.dims)
        if (d != 2 && d != 3) throw UserError("--dims: " + std::to_string(d) + " is not 2 or 3");
    } else if (k == "--threads") o.threads = ints(v);
    else if (k == "--repeat") o.repeat = ints(v).at(0);
    else if (k == "--isph-steps") o.isphSteps = ints(v).at(0);
    else if (k == "--isph-warmup") o.isphWarmup = ints(v).at(0);
    else if (k == "--ppe") {
      o.preconditioners.clear();
      for (const auto& pc : splitList(v)) {
        const auto& names = pressurePreconditionerNames();
        if (std::find(names.begin(), names.end(), pc) == names.end())
          throw UserError("--ppe: unknown preconditioner '" + pc + "'", "valid: " + yaml::joinNames(names));
        o.preconditioners.push_back(pc);
      }
    }
    else if (k == "--ppe-solver") {
      KrylovSolver solver = KrylovSolver::Auto;
      if (!parseKrylovSolver(v, solver))
        throw UserError("--ppe-solver: unknown solver '" + v + "'", "valid: " + yaml::joinNames(krylovSolverNames()));
      o.ppeSolver = v;
    } else if (k == "--ppe-tolerance") {
      o.ppeTolerance = parseNumbers(k, v).at(0);
      if (!(o.ppeTolerance > 0 && o.ppeTolerance < 1)) throw UserError("--ppe-tolerance must be in (0, 1)");
    }
    else if (k == "--stream-mib") o.streamMiB = parseNumbers(k, v).at(0);
    else if (k == "--out") o.out = v;
    else if (k == "--only") {
      o.only.clear();
      for (const auto& s : splitList(v)) {
        if (std::find(kItems.begin(), kItems.end(), s) == kItems.end())
          throw UserError("--only: unknown item '" + s + "'", "valid: neighbours, stencils, apply, stream, isph");
        o.only.insert(s);
      }
    } else throw UserError("unknown option '" + k + "'", "see --help");
  }
  return o;
}

// ---- memory ------------------------------------------------------------------------------------------------------
// Peak resident set during a measurement: the kernel's high-water mark (VmHWM) is reset to the current RSS by
// writing "5" to /proc/self/clear_refs (Linux >= 4.0); where that is not allowed, getrusage's ru_maxrss is used,
// whose delta is only meaningful when the measurement raises the process-wide peak (then marked "maxrss").
// Free heap memory is returned to the system first (glibc malloc_trim), otherwise allocations that reuse pages
// freed by an earlier item would not count.

double procStatusKiB(const char* key) {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::strlen(key) + 1));
  return 0;
}
double currentRssBytes() { return procStatusKiB("VmRSS") * 1024.0; }

class PeakRss {
public:
  PeakRss() {
#ifdef __GLIBC__
    malloc_trim(0); // hand freed heap pages back, so that reusing them shows up as growth
#endif
    base_ = currentRssBytes();
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    f.flush();
    reset_ = bool(f);
    if (!reset_) {
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      maxrss0_ = double(u.ru_maxrss) * 1024.0;
    }
  }
  // Bytes by which the peak exceeded the RSS at construction.
  double delta() const {
    if (reset_) return std::max(0.0, procStatusKiB("VmHWM") * 1024.0 - base_);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return std::max(0.0, double(u.ru_maxrss) * 1024.0 - std::max(maxrss0_, base_));
  }
  const char* method() const { return reset_ ? "VmHWM" : "maxrss"; }

private:
  double base_ = 0, maxrss0_ = 0;
  bool reset_ = false;
};

double memAvailableBytes() {
  std::ifstream f("/proc/meminfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("MemAvailable:", 0) == 0) return std::stod(line.substr(13)) * 1024.0;
  return std::numeric_limits<double>::infinity();
}

template <int D> double neighbourListBytes(const NeighbourList<D>& nl) {
  const double p = double(nl.pairCount());
  return double(nl.offset.size()) * sizeof(Index) + p * (sizeof(int) + sizeof(double) * (D + 2.0));
}

// Rough upper estimate of the memory an item at N particles needs (neighbour list + build buffers), so that a
// size the machine cannot hold is skipped with a message instead of being killed.
double estimateNeighbourBytes(int dim, double n) {
  const double nb = dim == 2 ? 22.0 : 75.0; // pairs per particle at h = 1.3 dx, Wendland C2 (2h support)
  const double perPair = 4 + 8 * (2.0 * dim + 2) + 8 * (dim + 1); // list + search candidates
  return 1.3 * n * nb * perPair;
}

// ---- results -------------------------------------------------------------------------------------------------------

struct Record {
  std::string item;
  int dim = 0;
  Index n = 0;
  int threads = 1;
  std::string variant; // backend or model
  double seconds = 0, usPerParticle = 0;
  std::vector<std::pair<std::string, std::string>> extra;
  std::string get(const std::string& k) const {
    for (const auto& [a, b] : extra)
      if (a == k) return b;
    return "";
  }
};

std::string fmt(double x, int sig = 4) {
  if (!std::isfinite(x)) return "nan";
  std::ostringstream s;
  s << std::setprecision(sig) << x;
  return s.str();
}

class Results {
public:
  void add(Record r) {
    std::cout << std::left << std::setw(11) << r.item << " D=" << r.dim << " N=" << std::setw(8) << r.n
              << " T=" << r.threads << " " << std::setw(22) << r.variant << " " << std::setw(10) << fmt(r.seconds)
              << " s  " << std::setw(9) << fmt(r.usPerParticle) << " us/p ";
    for (const auto& [k, v] : r.extra) std::cout << " " << k << "=" << v;
    std::cout << std::endl;
    records.push_back(std::move(r));
  }
  const Record* find(const std::string& item, int dim, Index n, const std::string& variant, int threads) const {
    for (const auto& r : records)
      if (r.item == item && r.dim == dim && r.n == n && r.variant == variant && r.threads == threads) return &r;
    return nullptr;
  }
  std::vector<Record> records;
};

// ---- timing helpers ------------------------------------------------------------------------------------------------

// Process resources used so far: CPU time (user, system) in seconds, and minor page faults (first touches of
// freshly mapped memory).
struct Usage {
  double user, sys, minorFaults;
};
Usage usage() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return {sec(u.ru_utime), sec(u.ru_stime), double(u.ru_minflt)};
}

// Best of `repeat` calls of f (which returns its own timing), with the CPU utilisation of that best call:
// (user, system) CPU seconds / wall seconds of the whole call. On an idle machine user + sys ~ threads; much
// less means the threads did not get their cores (shared machine), so the speedup column is not meaningful.
struct Best {
  double seconds = std::numeric_limits<double>::infinity(), user = 0, sys = 0;
  void addTo(std::vector<std::pair<std::string, std::string>>& extra) const {
    extra.push_back({"cpu_user_per_wall", fmt(user, 3)});
    extra.push_back({"cpu_sys_per_wall", fmt(sys, 3)});
  }
};
template <class F> Best bestOf(int repeat, F&& f) {
  Best b;
  for (int r = 0; r < repeat; ++r) {
    const auto [u0, s0, f0] = usage();
    const auto t0 = clk::now();
    const double sec = f();
    const double wall = std::max(1e-9, seconds(t0, clk::now()));
    const auto [u1, s1, f1] = usage();
    if (sec < b.seconds) b = {sec, (u1 - u0) / wall, (s1 - s0) / wall};
  }
  return b;
}

template <int D> struct Lattice {
  Index perSide = 0;
  double dx = 0;
  ParticleCloud<D> cloud;
  Box<D> box;
};

template <int D> Lattice<D> disorderedLattice(double n) {
  Lattice<D> l;
  l.perSide = std::max<Index>(4, Index(std::llround(std::pow(n, 1.0 / D))));
  l.dx = 1.0 / double(l.perSide);
  l.cloud = makeCubeLattice<D>(0.0, l.perSide, l.dx, 0.2, 1);
  l.box.lo = Vec<D>::Zero();
  l.box.hi = Vec<D>::Ones();
  return l;
}

NeighbourSettings neighbourSettings(double dx, NeighbourBackend b = NeighbourBackend::CellList) {
  NeighbourSettings s;
  s.kernel = KernelType::WendlandC2;
  s.h = 1.3 * dx;
  s.backend = b;
  return s;
}

// ---- items ---------------------------------------------------------------------------------------------------------

template <int D> void benchNeighbours(const Options& o, double size, Results& res) {
  const auto L = disorderedLattice<D>(size);
  const Index n = L.cloud.size();
  for (const auto& name : neighbourBackendNames()) {
    NeighbourBackend b{};
    parseNeighbourBackend(name, b);
    const auto s = neighbourSettings(L.dx, b);
    for (int t : o.threads) {
      omp_set_num_threads(t);
      double meanNb = 0, bytes = 0, peak = 0;
      const char* method = "";
      const Best best = bestOf(o.repeat, [&] {
        PeakRss rss;
        const auto t0 = clk::now();
        NeighbourList<D> nl = buildNeighbourList(L.cloud, L.box, s);
        const double sec = seconds(t0, clk::now());
        meanNb = nl.meanNeighbours();
        bytes = neighbourListBytes(nl);
        peak = std::max(peak, rss.delta());
        method = rss.method();
        return sec;
      });
      Record r{"neighbours", D, n, t, name, best.seconds, best.seconds / double(n) * 1e6,
               {{"mean_neighbours", fmt(meanNb)},
                {"list_bytes_per_particle", fmt(bytes / double(n))},
                {"peak_rss_delta_bytes_per_particle", fmt(peak / double(n))},
                {"rss_method", method}}};
      best.addTo(r.extra);
      res.add(std::move(r));
    }
  }
}

const std::vector<std::string> kStencilModels{"NORMAL", "PART_INVERSE2", "FULL_INVERSE2", "FULL_INVERSE2_HESSIAN",
                                              "CORRECTED_GRADIENT", "QUADRATIC_GRADIENT"};

template <int D> void benchStencils(const Options& o, const Registry& reg, double size, Results& res) {
  const auto L = disorderedLattice<D>(size);
  const Index n = L.cloud.size();
  omp_set_num_threads(*std::max_element(o.threads.begin(), o.threads.end()));
  const auto nl = buildNeighbourList(L.cloud, L.box, neighbourSettings(L.dx));
  for (const auto& model : kStencilModels) {
    if (!reg.contains(model)) {
      std::cerr << "sphBench: model " << model << " is not registered (plugin missing?); skipped\n";
      continue;
    }
    const auto& entry = reg.find(model);
    const auto op = reg.make<D>(model, entry.info.kind);
    for (int t : o.threads) {
      omp_set_num_threads(t);
      Stencil st;
      const Best best = bestOf(o.repeat, [&] {
        const auto t0 = clk::now();
        Stencil s = op->build(L.cloud, nl);
        const double sec = seconds(t0, clk::now());
        st = std::move(s);
        return sec;
      });
      Record r{"stencils", D, n, t, model, best.seconds, best.seconds / double(n) * 1e6,
               {{"kind", toString(entry.info.kind)},
                {"components", std::to_string(st.componentCount())},
                {"stencil_bytes_per_particle", fmt(double(st.a.size()) * sizeof(double) / double(n))},
                {"list_bytes_per_particle", fmt(neighbourListBytes(nl) / double(n))},
                {"ill_conditioned", std::to_string(st.stats.illConditioned)},
                {"fallback_rows", std::to_string(st.stats.fallbackRows)}}};
      best.addTo(r.extra);
      res.add(std::move(r));
    }
  }
}

// Last-level cache size in bytes (sysfs, then sysconf), or 0 when unknown.
double lastLevelCacheBytes() {
  double best = 0;
  for (int idx = 0; idx < 8; ++idx) {
    std::ifstream f("/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(idx) + "/size");
    std::string s;
    if (!(f >> s) || s.empty()) continue;
    double v = std::stod(s);
    const char u = s.back();
    if (u == 'K') v *= 1024;
    else if (u == 'M') v *= 1024 * 1024;
    best = std::max(best, v);
  }
#ifdef _SC_LEVEL3_CACHE_SIZE
  if (best == 0) best = std::max<double>(0, double(sysconf(_SC_LEVEL3_CACHE_SIZE)));
#endif
  return best;
}

std::map<int, double> benchStream(const Options& o, Results& res) {
  const double llc = lastLevelCacheBytes();
  size_t len = size_t(1) << 25;
  if (o.streamMiB > 0) len = size_t(o.streamMiB * 1024 * 1024 / sizeof(double));
  else
    while (3.0 * double(len) * sizeof(double) < 4.0 * llc) len *= 2;
  std::unique_ptr<double[]> a(new double[len]), b(new double[len]), c(new double[len]);
  omp_set_num_threads(*std::max_element(o.threads.begin(), o.threads.end()));
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < len; ++i) { a[i] = 0.0; b[i] = 1.0; c[i] = 2.0; }
  const double scalar = 3.0, bytes = 3.0 * double(len) * sizeof(double);
  std::map<int, double> gbs;
  for (int t : o.threads) {
    omp_set_num_threads(t);
    double* __restrict pa = a.get();
    const double* __restrict pb = b.get();
    const double* __restrict pc = c.get();
    auto triad = [&] {
      const auto t0 = clk::now();
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < len; ++i) pa[i] = pb[i] + scalar * pc[i];
      return seconds(t0, clk::now());
    };
    triad(); // warm-up
    const Best best = bestOf(o.repeat, triad);
    gbs[t] = bytes / best.seconds / 1e9;
    Record r{"stream", 0, Index(len), t, "triad", best.seconds, best.seconds / double(len) * 1e6,
             {{"GB_per_s", fmt(gbs[t])},
              {"array_MiB", fmt(double(len) * sizeof(double) / 1048576.0)},
              {"llc_MiB", fmt(llc / 1048576.0)},
              {"check", fmt(pa[len / 2])}}};
    best.addTo(r.extra);
    res.add(std::move(r));
  }
  return gbs;
}

template <int D>
void benchApply(const Options& o, const Registry& reg, double size, const std::map<int, double>& streamGBs,
                Results& res) {
  const auto L = disorderedLattice<D>(size);
  const Index n = L.cloud.size();
  omp_set_num_threads(*std::max_element(o.threads.begin(), o.threads.end()));
  const auto nl = buildNeighbourList(L.cloud, L.box, neighbourSettings(L.dx));
  const auto op = reg.make<D>("FULL_INVERSE2", OperatorKind::Laplacian);
  const Stencil st = op->build(L.cloud, nl);
  Eigen::VectorXd phi(n), out(n);
  for (Index i = 0; i < n; ++i) phi[i] = std::sin(3.0 * L.cloud.position(i, 0)) * std::cos(2.0 * L.cloud.position(i, 1));
  // Bytes moved per apply: per pair one weight (8), one neighbour index (4) and one gathered value phi_j (8);
  // per row the offset (8), phi_i (8) and the result (8).
  const double bytes = double(st.pairs()) * (8 + 4 + 8) + double(n) * (8 + 8 + 8);
  // The traffic that must come from memory: weights, indices, offsets, phi and the result once (the gathered
  // phi_j of a cell-ordered cloud come from cache).
  const double compulsory = double(st.pairs()) * (8 + 4) + double(n) * (8 + 8 + 8);
  for (int t : o.threads) {
    omp_set_num_threads(t);
    const auto t0 = clk::now();
    st.apply(0, phi, out); // warm-up, and calibration: each sample runs >= 50 ms worth of applies
    const double once = std::max(1e-7, seconds(t0, clk::now()));
    const int inner = std::max(1, int(std::ceil(0.05 / once)));
    const Best best = bestOf(o.repeat, [&] {
      const auto t1 = clk::now();
      for (int k = 0; k < inner; ++k) st.apply(0, phi, out);
      return seconds(t1, clk::now()) / inner;
    });
    const double gb = bytes / best.seconds / 1e9;
    std::vector<std::pair<std::string, std::string>> extra{
        {"GB_per_s", fmt(gb)}, {"bytes_per_apply", fmt(bytes)}, {"pairs", std::to_string(st.pairs())},
        {"applies_per_sample", std::to_string(inner)}};
    const double cgb = compulsory / best.seconds / 1e9;
    extra.push_back({"compulsory_GB_per_s", fmt(cgb)});
    if (auto it = streamGBs.find(t); it != streamGBs.end()) {
      extra.push_back({"fraction_of_triad", fmt(gb / it->second, 3)});
      extra.push_back({"compulsory_fraction_of_triad", fmt(cgb / it->second, 3)});
    }
    extra.push_back({"check", fmt(out[n / 2])});
    best.addTo(extra);
    res.add({"apply", D, n, t, "FULL_INVERSE2", best.seconds, best.seconds / double(n) * 1e6, extra});
  }
}

// The 2D Taylor-Green vortex; in 3D the same field, independent of z (w = 0), in a periodic cube.
template <int D> void benchIsph(const Options& o, const Registry& reg, double size, Results& res) {
  const Index m = std::max<Index>(8, Index(std::llround(std::pow(size, 1.0 / D))));
  const double dx = 1.0 / double(m), twoPi = 2.0 * std::numbers::pi;
  IsphSettings<D> s;
  s.density = 1.0;
  s.viscosity = 0.01;
  s.parameters.set("referenceVelocity", 1.0);
  s.parameters.set("shifting.enabled", true);
  s.dx = dx;
  s.hOverDx = 1.3;
  s.kernel = KernelType::WendlandC2;
  s.domain.lo = Vec<D>::Zero();
  s.domain.hi = Vec<D>::Ones();
  s.domain.periodic.fill(true);
  s.parameters.set("ppe.solver", o.ppeSolver);
  s.parameters.set("ppe.tolerance", o.ppeTolerance);
  // the variant names the solver when it is GMRES (explicitly or by auto) and the tolerance when it is not 1e-8
  const std::string toleranceTag = o.ppeTolerance != 1e-8 ? "/tol" + fmt(o.ppeTolerance, 2) : "";
  for (const auto& pc : o.preconditioners)
  for (int t : o.threads) {
    s.parameters.set("ppe.preconditioner", pc);
    omp_set_num_threads(t);
    PeakRss rss;
    auto cloud = makeCubeLattice<D>(0.0, m, dx);
    const Index n = cloud.size();
    auto& u = cloud.vector("velocity");
    for (Index i = 0; i < n; ++i) {
      const double x = cloud.position(i, 0), y = cloud.position(i, 1);
      u(i, 0) = -std::cos(twoPi * x) * std::sin(twoPi * y);
      u(i, 1) = std::sin(twoPi * x) * std::cos(twoPi * y);
    }
    const Communicator comm = Communicator::world();
    auto time = [&](auto& solver) {
    auto t0 = clk::now();
    const StepInfo warm = solver.step();
    const double warmSec = seconds(t0, clk::now());
    for (int k = 1; k < o.isphWarmup; ++k) solver.step();
    StepTimings sum;
    double total = 0, iters = 0;
    bool converged = warm.ppeConverged;
    const auto [u0, s0, faults0] = usage();
    for (int k = 0; k < o.isphSteps; ++k) {
      t0 = clk::now();
      const StepInfo info = solver.step();
      total += seconds(t0, clk::now());
      sum += info.timings;
      iters += info.ppeIterations;
      converged = converged && info.ppeConverged;
    }
    const auto [u1, s1, faults1] = usage();
    const double faults = faults1 - faults0;
    const double steps = double(o.isphSteps), mean = total / steps;
    auto ms = [&](double x) { return fmt(x / steps * 1e3); };
    std::vector<std::pair<std::string, std::string>> extra; // one column per step module
    for (const auto& [name, seconds] : sum.parts) extra.emplace_back(name + "_ms", ms(seconds));
    for (auto& kv : std::vector<std::pair<std::string, std::string>>{
             {"ppe_iterations", fmt(iters / steps, 3)},
              {"ppe_converged", converged ? "yes" : "no"},
              {"warmup_step_s", fmt(warmSec)},
              {"warmup_ppe_iterations", std::to_string(warm.ppeIterations)},
              {"dt", fmt(warm.dt)},
              {"peak_rss_delta_bytes_per_particle", fmt(rss.delta() / double(n))},
              {"rss_method", rss.method()},
              {"cpu_user_per_wall", fmt((u1 - u0) / total, 3)},
              {"cpu_sys_per_wall", fmt((s1 - s0) / total, 3)},
              {"minor_faults_per_step", fmt(faults / steps)}})
      extra.push_back(std::move(kv));
    if constexpr (std::is_same_v<std::decay_t<decltype(solver)>, DecomposedSolver<D>>) {
      // the halo of the busiest rank: copies, and bytes and messages sent per step (halo and exchanges)
      extra.emplace_back("ranks", std::to_string(comm.size()));
      extra.emplace_back("halo_copies_max", std::to_string((long long)comm.max(double(solver.copies()))));
      extra.emplace_back("halo_bytes_per_step_max", fmt(comm.max(solver.bytesPerStep())));
      extra.emplace_back("halo_messages_per_step_max", fmt(comm.max(solver.messagesPerStep())));
    }
    const std::string ranks = comm.distributed() ? "/" + std::to_string(comm.size()) + "ranks" : "";
    res.add({"isph", D, n, t, "TaylorGreen/" + pc + (solver.usesGmres() ? "/gmres" : "") + toleranceTag + ranks, mean,
             mean / double(n) * 1e6, std::move(extra)});
    };
    if (comm.distributed()) {
      DecomposedSolver<D> solver(reg, s, cloud, [](const ParticleCloud<D>& x) { return Boundaries<D>::allFluid(x.size()); }, comm);
      time(solver);
    } else {
      IsphSolver<D> solver(reg, s, cloud, Boundaries<D>::allFluid(n));
      time(solver);
    }
  }
}

// ---- output --------------------------------------------------------------------------------------------------------

void writeCsv(const fs::path& file, const Results& res) {
  std::ofstream f(file);
  f << "item,dim,n,threads,backend_or_model,seconds,us_per_particle,extra\n";
  for (const auto& r : res.records) {
    f << r.item << ',' << r.dim << ',' << r.n << ',' << r.threads << ',' << r.variant << ',' << std::setprecision(6)
      << r.seconds << ',' << r.usPerParticle << ',';
    for (size_t k = 0; k < r.extra.size(); ++k) f << (k ? ";" : "") << r.extra[k].first << '=' << r.extra[k].second;
    f << '\n';
  }
  if (!f) throw UserError("cannot write " + file.string());
}

// "t1 / tT" for the row of thread count T when the 1-thread run of the same item exists.
std::string speedup(const Results& res, const Record& r) {
  const Record* one = res.find(r.item, r.dim, r.n, r.variant, 1);
  if (!one || r.seconds <= 0) return "";
  return fmt(one->seconds / r.seconds, 3);
}

void table(std::ostream& md, const Results& res, const std::string& item, const std::string& variantHeader,
           const std::vector<std::pair<std::string, std::string>>& columns) {
  std::vector<const Record*> rows;
  for (const auto& r : res.records)
    if (r.item == item) rows.push_back(&r);
  if (rows.empty()) return;
  md << "| dim | N | " << variantHeader << " | threads | seconds | µs/particle | speedup vs 1 thread | CPU/wall (sys) |";
  for (const auto& [k, title] : columns) md << ' ' << title << " |";
  md << "\n|---|---|---|---|---|---|---|---|";
  for (size_t k = 0; k < columns.size(); ++k) md << "---|";
  md << '\n';
  for (const Record* r : rows) {
    md << "| " << (r->dim ? std::to_string(r->dim) : "-") << " | " << r->n << " | " << r->variant << " | "
       << r->threads << " | " << fmt(r->seconds) << " | " << fmt(r->usPerParticle) << " | " << speedup(res, *r) << " | ";
    const std::string cu = r->get("cpu_user_per_wall"), cs = r->get("cpu_sys_per_wall");
    if (!cu.empty() && !cs.empty()) md << fmt(std::stod(cu) + std::stod(cs), 3) << " (" << cs << ")";
    md << " |";
    for (const auto& [k, title] : columns) md << ' ' << r->get(k) << " |";
    md << '\n';
  }
  md << '\n';
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return f ? a + " " + b + " " + c : "n/a";
}

void writeMarkdown(const fs::path& file, const Results& res, const Options& o, double wallSeconds,
                   const std::string& loadBefore) {
  std::ofstream md(file);
  md << "# sphBench results\n\n";
  md << "Best (minimum) of " << o.repeat << " runs per row (isph: mean of " << o.isphSteps
     << " steps after " << o.isphWarmup << " untimed step" << (o.isphWarmup > 1 ? "s" : "") << "). Speedup = seconds(1 thread) / seconds(this row). Machine: "
     << omp_get_num_procs() << " logical CPUs; load average (1/5/15 min) " << loadBefore << " at the start, "
     << loadAverage() << " at the end; OMP_WAIT_POLICY=" << (std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "(unset)")
     << ". Total benchmark time " << fmt(wallSeconds, 3) << " s.\n\n"
     << "CPU/wall = (user + system) CPU seconds of the process / wall seconds during the best run (system part in "
        "parentheses): about T on T free cores; much less than T means the threads waited for a core (shared "
        "machine) and the speedup understates the code's scaling.\n\n";
  auto has = [&](const std::string& item) {
    return std::any_of(res.records.begin(), res.records.end(), [&](const Record& r) { return r.item == item; });
  };
  if (has("neighbours")) {
    md << "## neighbours — buildNeighbourList (±0.2 dx disorder, h = 1.3 dx, Wendland C2)\n\n"
          "Memory: `list B/p` is computed from the list's arrays (offset 8 B/row; neighbour 4, rij 8D, w 8, "
          "grad-w factor 8 B/pair; |r| and grad w are derived from rij); `peak RSS Δ B/p` is the measured growth of the resident-set high-water mark during the "
          "build (includes the search structure and the per-thread candidate buffers).\n\n";
    table(md, res, "neighbours", "backend",
          {{"mean_neighbours", "mean neighbours"},
           {"list_bytes_per_particle", "list B/p"},
           {"peak_rss_delta_bytes_per_particle", "peak RSS Δ B/p"}});
    md << "kdTree / cellList time ratio (> 1: the cell list is faster):\n\n| dim | N | threads | kdTree / cellList |\n"
          "|---|---|---|---|\n";
    for (const auto& r : res.records)
      if (r.item == "neighbours" && r.variant == "cellList")
        if (const Record* k = res.find("neighbours", r.dim, r.n, "kdTree", r.threads))
          md << "| " << r.dim << " | " << r.n << " | " << r.threads << " | " << fmt(k->seconds / r.seconds, 3) << " |\n";
    md << '\n';
  }
  if (has("stencils")) {
    md << "## stencils — Operator::build (on the cellList neighbour list of the same cloud)\n\n"
          "`stencil B/p` = components × pairs × 8 B / N (computed); the neighbour list it needs is `list B/p`.\n\n";
    table(md, res, "stencils", "model",
          {{"kind", "kind"},
           {"components", "components"},
           {"stencil_bytes_per_particle", "stencil B/p"},
           {"list_bytes_per_particle", "list B/p"},
           {"ill_conditioned", "ill-conditioned rows"}});
  }
  if (has("stream")) {
    md << "## stream — triad a[i] = b[i] + s·c[i] (3 × 8 B per element counted)\n\n"
          "Here N is the array length and µs/particle is µs per element.\n\n";
    table(md, res, "stream", "kernel", {{"GB_per_s", "GB/s"}, {"array_MiB", "MiB per array"}, {"llc_MiB", "LLC MiB"}});
  }
  if (has("apply")) {
    md << "## apply — Stencil::apply, FULL_INVERSE2 Laplacian, one component\n\n"
          "bytes = pairs × (8 weight + 4 index + 8 gathered φ_j) + rows × (8 offset + 8 φ_i + 8 result); "
          "GB/s = bytes / time; fraction = GB/s / triad GB/s at the same thread count. The compulsory columns count "
          "only what must come from memory, pairs × (8 + 4) + rows × 24 (the gathered φ_j of a cell-ordered cloud "
          "are cache hits): the stricter measure.\n\n";
    table(md, res, "apply", "model",
          {{"GB_per_s", "GB/s"}, {"fraction_of_triad", "fraction of triad"},
           {"compulsory_GB_per_s", "compulsory GB/s"}, {"compulsory_fraction_of_triad", "compulsory fraction"},
           {"pairs", "pairs"},
           {"bytes_per_apply", "bytes/apply"}});
  }
  if (has("isph")) {
    md << "## isph — IsphSolver<D>::step(), periodic Taylor-Green box (3D: the same field, w = 0), ν = 0.01, shifting on\n\n"
          "Per-step breakdown (StepTimings, ms, mean over the timed steps); the warm-up step also factorises "
          "the preconditioner, which the timed steps reuse (every preconditioner is refreshed every 10 steps, or when the "
          "iterations double). PPE: BiCGSTAB (GMRES where the case name says `/gmres`: --ppe-solver, by default auto, GMRES with amg) to a relative residual of 1e-8 unless the case name says otherwise "
          "(`/tol...`: --ppe-tolerance). `peak RSS Δ B/p` is the "
          "measured growth of the resident-set high-water mark over solver construction and all steps.\n\n";
    table(md, res, "isph", "case",
          {{"neighbours_ms", "neighbours"}, {"stencils_ms", "stencils"}, {"ppeAssembly_ms", "PPE assembly"},
           {"ppeSolve_ms", "PPE solve"}, {"shifting_ms", "shifting"}, {"other_ms", "other"},
           {"ppe_iterations", "PPE its"}, {"warmup_step_s", "warm-up step s"},
           {"peak_rss_delta_bytes_per_particle", "peak RSS Δ B/p"}});
  }
  if (!md) throw UserError("cannot write " + file.string());
}

// size: particles times the item's memory relative to a neighbour list (measured peak RSS, 3D at 1e6: the list
// alone 8.1 kB/particle against the estimate's 9.75; the list plus the largest stencil, the 3D Hessian, ~11.5 kB)
bool fits(int dim, double size, const char* item) {
  const double need = estimateNeighbourBytes(dim, size), avail = memAvailableBytes();
  if (need < 0.8 * avail) return true;
  std::cerr << "sphBench: skipping " << item << " D=" << dim << " N=" << size << ": needs about "
            << fmt(need / 1e9, 3) << " GB, " << fmt(avail / 1e9, 3) << " GB available\n";
  return false;
}

} // namespace

int main(int argc, char** argv) {
  if (Communicator::launchedByMpi()) Communicator::initialise(); // (mpirun -np N: a decomposed isph item)
  const bool root = Communicator::world().root();
  if (!root) std::cout.setstate(std::ios::failbit);
  try {
    const Options o = parseOptions(argc, argv);
    if (o.repeat < 1 || o.isphSteps < 1 || o.isphWarmup < 1)
      throw UserError("--repeat, --isph-steps and --isph-warmup must be >= 1");
    fs::create_directories(o.out);
    PluginLoader loader;
    loader.loadAll();
    const Registry& reg = Registry::global();
    const auto start = clk::now();
    const std::string loadBefore = loadAverage();
    Results res;
    auto on = [&](const char* item) { return o.only.count(item) != 0; };

    if (on("neighbours"))
      for (int d : o.dims)
        for (double size : o.sizesFor("neighbours"))
          if (fits(d, size, "neighbours")) d == 2 ? benchNeighbours<2>(o, size, res) : benchNeighbours<3>(o, size, res);
    if (on("stencils"))
      for (int d : o.dims)
        for (double size : o.sizesFor("stencils"))
          if (fits(d, size * 1.4, "stencils")) d == 2 ? benchStencils<2>(o, reg, size, res) : benchStencils<3>(o, reg, size, res);
    std::map<int, double> streamGBs;
    if (on("stream")) streamGBs = benchStream(o, res);
    if (on("apply"))
      for (int d : o.dims)
        for (double size : o.sizesFor("apply"))
          if (fits(d, size * 1.2, "apply"))
            d == 2 ? benchApply<2>(o, reg, size, streamGBs, res) : benchApply<3>(o, reg, size, streamGBs, res);
    if (on("isph"))
      for (int d : o.dims)
        for (double size : o.sizesFor("isph"))
          if (fits(d, size * 3, "isph")) d == 2 ? benchIsph<2>(o, reg, size, res) : benchIsph<3>(o, reg, size, res);
    const double wall = seconds(start, clk::now());
    if (!root) return 0;
    writeCsv(o.out / "bench.csv", res);
    writeMarkdown(o.out / "bench.md", res, o, wall, loadBefore);
    std::cout << "wrote " << (o.out / "bench.csv").string() << " and " << (o.out / "bench.md").string() << " ("
              << fmt(wall, 3) << " s)\n";
    return 0;
  } catch (const UserError& e) {
    std::cerr << "sphBench: " << e.what() << '\n';
    if (Communicator::world().distributed()) MPI_Abort(Communicator::world().comm(), 2); // (no rank waits forever)
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphBench: internal error: " << e.what() << '\n';
    if (Communicator::world().distributed()) MPI_Abort(Communicator::world().comm(), 3);
    return 3;
  }
}
