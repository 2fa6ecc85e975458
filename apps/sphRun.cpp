// sphRun: run a libsph case directory.
//
//   sphRun -case DIR [--validate] [-threads N] [--no-progress] [-endTime T] [--restart [--force-restart]]
//   sphRun -case DIR --check-output
//   sphRun --list-plugins
//   sphRun --help | --help-case
//
// Loads the case (every file validated, all errors reported at once), loads the plugins named in
// controlDict.libs (by ID, from the plugin search path), makes sure every model the case names is registered
// (loading sphplugin_<name>.so or the whole search path when needed), checks each model name against the
// registry with its kind, and then runs the application: `operators` (sph/app/OperatorPipeline.hpp) or `isph`
// (sph/app/IsphCase.hpp). SIGTERM and SIGINT ask an isph run to stop cleanly (sph/case/StopRequest.hpp).
// --check-output reads the newest checkpoint and every file listed in VTK/*.pvd back (after a crash or kill -9).
// Under mpirun (mpirun -np N sphRun -case DIR -threads T) every process is one rank of a decomposed isph run
// (sph/app/DecomposedSolver.hpp); rank 0 prints and writes the output.
// Exit codes: 0 success (also after a requested stop), 1 bad input or failed health check (every problem
// printed as file:line:col: key: message), 2 internal error.
#include "sph/core/Selection.hpp"
#include "sph/core/Version.hpp"
#include "sph/case/Case.hpp"
#include "sph/formats/Checkpoint.hpp"
#include "sph/case/Geometry.hpp"
#include "sph/app/OperatorPipeline.hpp"
#include "sph/case/RunOptions.hpp"
#include "sph/case/StopRequest.hpp"
#include "sph/formats/VtkWriter.hpp"
#include "sph/plugin/PluginLoader.hpp"
#include "sph/app/DiffusionCase.hpp"
#include "sph/app/IsphCase.hpp"
#include "sph/app/CaseLibraries.hpp"
#include "sph/parallel/Communicator.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace sph;

namespace {

const char* kUsage =
    "usage: sphRun -case DIR [--validate] [-threads N] [--no-progress] [-endTime T] [--restart [--force-restart]]\n"
    "       sphRun -case DIR --check-output\n"
    "       sphRun --list-plugins\n"
    "       sphRun --help | --help-case\n"
    "\n"
    "  -case DIR        case directory (system/controlDict.yaml, system/schemes.yaml, constant/geometry.yaml, ...)\n"
    "  --validate       load and check everything (case files, plugins, model names, particles), run nothing\n"
    "  -threads N       OpenMP threads (default: controlDict.threads; 0 = all hardware threads)\n"
    "  --no-progress    no progress lines\n"
    "  -endTime T       run to time T instead of controlDict.endTime (a shorter or, with --restart, longer run)\n"
    "  --restart        continue from the newest intact checkpoint in DIR/checkpoints (a corrupt one is skipped\n"
    "                   with a message); refused when the configuration or plugin set changed since\n"
    "  --force-restart  with --restart: continue even though the configuration or plugin set changed\n"
    "  --check-output   read back the newest checkpoint and every file listed in DIR/VTK/*.pvd; exit 0 if all read\n"
    "  --list-plugins   load every plugin on the search path and describe its models\n"
    "  --help-case      reference of every case-file key (type, range, default)\n"
    "  --help           this text\n"
    "Options may be written with one or two dashes. Plugins are searched in $SPH_PLUGIN_PATH (colon separated),\n"
    "then <sphRun dir>/../lib/sph/plugins.\n"
    "Output: <case>/VTK/<caseName>.pvd (+ .vtp files), <case>/postProcessing/ (resolved configuration, probes).\n"
    "isph runs write checkpoints to <case>/checkpoints/ (controlDict.checkpoint: {interval: T | steps: N, keep: K};\n"
    "always one at the end). SIGTERM, SIGINT or a file <case>/stop make a run write a checkpoint within a few\n"
    "steps, write its final output and exit 0; continue it with --restart (bit for bit the uninterrupted run).\n";

struct Options {
  std::string caseDir;
  bool validate = false, listPlugins = false, help = false, helpCase = false, progress = true;
  bool restart = false, forceRestart = false, checkOutput = false;
  int threads = 0;
  double endTime = -1; // < 0: controlDict.endTime
};

Options parseArgs(int argc, char** argv) {
  Options o;
  auto value = [&](int& a, const std::string& opt) -> std::string {
    if (a + 1 >= argc) throw UserError("option " + opt + " needs a value", "see sphRun --help");
    return argv[++a];
  };
  for (int a = 1; a < argc; ++a) {
    std::string k = argv[a];
    if (k.starts_with("--")) k = k.substr(1); // -x and --x are the same option
    if (k == "-case") o.caseDir = value(a, argv[a]);
    else if (k == "-validate") o.validate = true;
    else if (k == "-list-plugins" || k == "-listPlugins") o.listPlugins = true;
    else if (k == "-help" || k == "-h") o.help = true;
    else if (k == "-help-case" || k == "-helpCase") o.helpCase = true;
    else if (k == "-no-progress" || k == "-noProgress") o.progress = false;
    else if (k == "-restart") o.restart = true;
    else if (k == "-force-restart" || k == "-forceRestart") o.forceRestart = true;
    else if (k == "-check-output" || k == "-checkOutput") o.checkOutput = true;
    else if (k == "-endTime") {
      const std::string v = value(a, argv[a]);
      std::size_t used = 0;
      double t = -1;
      try {
        t = std::stod(v, &used);
      } catch (...) {
        used = 0;
      }
      if (used != v.size() || !(t >= 0) || !std::isfinite(t))
        throw UserError("option -endTime: '" + v + "' is not a time", "expected a number >= 0");
      o.endTime = t;
    } else if (k == "-threads") {
      const std::string v = value(a, argv[a]);
      std::size_t used = 0;
      long n = -1;
      try {
        n = std::stol(v, &used);
      } catch (...) {
        used = 0;
      }
      if (used != v.size() || n < 0 || n > 4096)
        throw UserError("option -threads: '" + v + "' is not a thread count", "expected an integer >= 0");
      o.threads = int(n);
    } else if (!k.empty() && k[0] == '-') {
      throw UserError("unknown option '" + std::string(argv[a]) + "'", "see sphRun --help");
    } else {
      throw UserError("unexpected argument '" + std::string(argv[a]) + "'", "the case directory is given with -case DIR");
    }
  }
  if (o.forceRestart && !o.restart) throw UserError("option --force-restart needs --restart", "see sphRun --help");
  return o;
}

// --check-output: the newest checkpoint and every .pvd entry read back.
template <int D> int checkOutput(const Case& c) {
  int bad = 0;
  const CheckpointDirectory dir(c.path("checkpoints"), 1);
  if (dir.list().empty()) {
    std::cout << "checkpoints: none in " << dir.directory() << "\n";
  } else {
    try { // the newest one must be intact: a killed writer leaves only a .tmp file behind
      const std::string path = dir.list().back();
      checkpointParticles<D>(dir, path, readCheckpoint(path)); // (a decomposed run's: every piece too)
      std::cout << "checkpoint OK: " << path << "\n";
    } catch (const UserError& e) {
      std::cerr << "sphRun: " << e.what() << "\n";
      ++bad;
    }
  }
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(c.path("VTK"), ec)) {
    if (f.path().extension() != ".pvd") continue;
    try {
      const auto entries = readPvdEntries(f.path().string());
      for (const auto& [t, file] : entries) readVtpParticles<D>((f.path().parent_path() / file).string());
      std::cout << "collection OK: " << f.path().string() << " (" << entries.size() << " files read)\n";
    } catch (const UserError& e) {
      std::cerr << "sphRun: " << e.what() << "\n";
      ++bad;
    }
  }
  return bad ? 1 : 0;
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// Every model the case names, with its kind.
std::vector<std::pair<Located<std::string>, OperatorKind>> namedModels(const Case& c) {
  std::vector<std::pair<Located<std::string>, OperatorKind>> m{{c.schemes.gradient, OperatorKind::Gradient},
                                                               {c.schemes.laplacian, OperatorKind::Laplacian}};
  if (!c.schemes.viscousLaplacian.value.empty()) m.push_back({c.schemes.viscousLaplacian, OperatorKind::Laplacian});
  m.push_back({c.schemes.interpolation, OperatorKind::Interpolation});
  if (c.control.application == Application::Diffusion) m.push_back({c.schemes.hessian, OperatorKind::Hessian});
  for (const auto& t : c.schemes.operators) m.push_back({t.model, t.kind});
  return m;
}

// Whatever else the named models need; then every name checked with its kind.
void loadCasePlugins(const Case& c, PluginLoader& loader, const Registry& registry, std::vector<UserError>& errors) {
  std::set<std::string> failed;
  for (const auto& [name, kind] : namedModels(c)) {
    if (name.value.empty() || registry.contains(name.value) || failed.count(name.value)) continue;
    try {
      loader.ensureModel(name.value);
    } catch (const UserError& e) {
      // A broken library on the search path: report it (it names its path) once.
      errors.push_back(e);
      failed.insert(name.value);
    }
  }
  std::set<std::string> reported;
  for (const auto& [name, kind] : namedModels(c)) {
    if (!reported.insert(name.where.key).second) continue;
    checkModelName(registry, name, kind, errors);
  }
  // isph: the Laplacian models' parameters, refused now if a model does not declare them or they are out of range
  const auto& sc = c.schemes;
  const std::string viscous = sc.viscousLaplacian.value.empty() ? sc.laplacian.value : sc.viscousLaplacian.value;
  for (const auto& [model, params, where] :
       {std::tuple{sc.laplacian.value, sc.laplacianParameters, sc.laplacianParametersWhere},
        std::tuple{viscous, sc.viscousLaplacianParameters, sc.viscousLaplacianParametersWhere}}) {
    if (params.empty() || !registry.contains(model)) continue;
    try {
      Registry::resolve(registry.find(model, OperatorKind::Laplacian), params);
    } catch (const UserError& e) {
      errors.emplace_back(where, e.message(), e.hint());
    }
  }
}


void logModules(const Case& c, const PluginLoader& loader, const Registry& registry, std::ostream& log) {
  log << "plugins loaded:" << (loader.loaded().empty() ? " (none)" : "") << "\n";
  for (const auto& p : loader.loaded()) log << "  " << p << "\n";
  auto model = [&](const std::string& role, const std::string& name, OperatorKind kind) {
    const ModelEntry& e = registry.find(name, kind);
    log << "  " << role << ": " << name << " (" << e.library << ")\n";
  };
  log << "active modules:\n";
  if (c.control.application == Application::Isph) {
    model("pressure laplacian", c.schemes.laplacian.value, OperatorKind::Laplacian);
    model("viscous laplacian",
          c.schemes.viscousLaplacian.value.empty() ? c.schemes.laplacian.value : c.schemes.viscousLaplacian.value,
          OperatorKind::Laplacian);
    model("gradient", c.schemes.gradient.value, OperatorKind::Gradient);
    model("interpolation", c.schemes.interpolation.value, OperatorKind::Interpolation);
    log << "  shifting: " << (c.solver.flag("shifting.enabled") ? "on" : "off") << ", viscosity " << c.physics.viscosity
        << ", sample lines " << c.sample.lines.size() << "\n";
  } else if (c.control.application == Application::Diffusion) {
    const bool hessianForm = c.diffusion.choice("form") == "hessian";
    if (hessianForm) model("hessian", c.schemes.hessian.value, OperatorKind::Hessian);
    model("gradient", c.schemes.gradient.value, OperatorKind::Gradient);
    log << "  diffusion: form " << c.diffusion.choice("form") << ", time scheme " << c.diffusion.choice("timeScheme") << "\n";
  } else {
    for (size_t k = 0; k < c.schemes.operators.size(); ++k) {
      const OperatorTask& t = c.schemes.operators[k];
      model("operator " + std::to_string(k) + " " + t.output.value + " = " + toString(t.kind) + "(" + t.input.value + ")",
            t.model.value, t.kind);
    }
    if (c.schemes.operators.empty()) log << "  (no operators: schemes.operators is empty)\n";
  }
}

template <int D> Index particleCount(const Case& c) { return buildParticles<D>(c).size(); }

int listPlugins(PluginLoader& loader, const Registry& registry) {
  std::vector<std::string> failures;
  std::cout << "plugin search path:\n";
  for (const auto& d : PluginLoader::searchPath()) {
    std::cout << "  " << d << "\n";
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& f : fs::directory_iterator(d, ec)) {
      const std::string n = f.path().filename().string();
      if (n.starts_with("sphplugin_") && n.ends_with(".so")) files.push_back(f.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        loader.load(f);
      } catch (const UserError& e) {
        failures.push_back(e.what());
      }
    }
  }
  const auto entries = registry.list();
  std::cout << "\n" << entries.size() << " models from " << loader.loaded().size() << " plugin libraries:\n";
  for (const ModelEntry* e : entries) {
    const ModelInfo& i = e->info;
    std::cout << "\n" << i.name << "  [" << toString(i.kind) << "]\n"
              << "  " << i.description << "\n"
              << "  exact for: " << (i.exactFor.empty() ? "(nothing claimed)" : join(i.exactFor, " ")) << "\n"
              << "  converges: " << toString(i.regime);
    if (i.regime != Regime::None) std::cout << " particle sets, order " << i.order;
    std::cout << "\n  parameters:" << (i.parameters.empty() ? " (none)" : "") << "\n";
    for (const auto& p : i.parameters)
      std::cout << "    " << p.name << " = " << p.defaultValue << "  [" << p.min << " .. " << p.max << "]"
                << (p.description.empty() ? "" : "  -- " + p.description) << "\n";
    std::cout << "  library: " << e->library << "\n";
  }
  // every other kind of selectable part, from its selection table (sph/core/Selection.hpp)
  for (const SelectionKind& kind : selectionKinds()) {
    const auto entries = kind.entries();
    std::cout << "\n" << kind.kind << " (" << entries.size() << "):\n";
    for (const auto& e : entries) {
      std::cout << "  " << e.name << "  -- " << e.description << "\n";
      for (const auto& p : e.parameters) std::cout << "      " << p.name << ": " << p.type << "  -- " << p.description << "\n";
    }
  }
  for (const auto& f : failures) std::cerr << f << "\n";
  return failures.empty() ? 0 : 1;
}

// The sample lines against their reference data, drawn by scripts/plot_cavity.py into postProcessing/ (optional:
// needs python3 and matplotlib) when this run wrote postProcessing/deviation.md. The library runs no scripts.
void plotDeviation(const Case& c, fs::file_time_type started) {
  std::error_code ec;
  const fs::path deviation = c.path("postProcessing/deviation.md");
  if (!fs::exists(deviation, ec) || fs::last_write_time(deviation, ec) < started) return;
  const fs::path installed = fs::path(executableDirectory()) / ".." / ".." / "scripts" / "plot_cavity.py";
  const fs::path script = fs::exists(installed, ec) ? installed : fs::path(SPH_SOURCE_DIR) / "scripts" / "plot_cavity.py";
  if (!fs::exists(script, ec)) return;
  const std::string cmd = "python3 '" + script.string() + "' '" + c.dir + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) std::cout << "sphRun: plotting skipped (" << script.string() << " failed)\n";
}

int run(const Options& o) {
  if (o.help) {
    std::cout << kUsage;
    return 0;
  }
  if (o.helpCase) {
    std::cout << "Case files (keys, types, defaults):\n\n" << describeCaseFiles();
    return 0;
  }
  Registry& registry = Registry::global();
  PluginLoader loader(registry);
  if (o.listPlugins) return listPlugins(loader, registry);
  if (o.caseDir.empty()) throw UserError("no case directory given", "usage: sphRun -case DIR; see sphRun --help");

  std::cout << "sphRun " << SPH_VERSION_STRING << ": case " << o.caseDir << "\n";
  // controlDict.libs are loaded before the marker types are checked, so plugin boundary conditions count
  Case c = loadCase(o.caseDir, caseLibraryLoader(loader));
  if (o.endTime >= 0) {
    if (o.endTime < c.control.startTime)
      throw UserError("option -endTime " + std::to_string(o.endTime) + " is before startTime " + std::to_string(c.control.startTime));
    std::cout << "endTime " << o.endTime << " (from the command line; controlDict says " << c.control.endTime << ")\n";
    c.control.endTime = o.endTime;
  }
  if (o.checkOutput) return c.dimension() == 2 ? checkOutput<2>(c) : checkOutput<3>(c);
  std::vector<UserError> errors;
  loadCasePlugins(c, loader, registry, errors);
  if (errors.empty() && c.control.application == Application::Operators) checkOperatorPipeline(c, registry, errors);
  if (!errors.empty()) throw UserErrors(std::move(errors));

  std::cout << "application: " << applicationTable().nameOf(c.control.application) << ", " << c.dimension() << "D\n";
  logModules(c, loader, registry, std::cout);

  if (o.validate) {
    const Index n = c.dimension() == 2 ? particleCount<2>(c) : particleCount<3>(c);
    std::cout << "case OK: " << n << " particles (" << c.dimension() << "D, dx = " << c.spacing() << ", h = "
              << c.smoothingLength() << "), application " << applicationTable().nameOf(c.control.application);
    if (c.control.application == Application::Operators) std::cout << ", " << c.schemes.operators.size() << " operator tasks";
    else std::cout << ", endTime " << c.control.endTime << ", " << c.sample.lines.size() << " sample lines";
    std::cout << ", " << loader.loaded().size() << " plugin libraries\n";
    return 0;
  }

  const int threads = o.threads > 0 ? o.threads : c.control.threads;
  if (threads > 0) omp_set_num_threads(threads);
  std::cout << "threads: " << omp_get_max_threads() << "\n";
  RunOptions ro;
  ro.threads = threads;
  ro.progress = o.progress && c.control.progress;
  ro.log = &std::cout;
  ro.restart = o.restart;
  ro.forceRestart = o.forceRestart;
  if (o.restart && c.control.application != Application::Isph)
    throw UserError("option --restart: application " + applicationTable().nameOf(c.control.application) +
                    " has no checkpoints", "only isph runs can be restarted");
  if (c.control.application == Application::Isph) {
    installStopSignalHandlers(); // only isph polls for a stop; elsewhere SIGINT keeps its default action
    const auto started = fs::file_time_type::clock::now();
    runIsphCase(c, registry, ro);
    plotDeviation(c, started);
  } else if (c.control.application == Application::Diffusion) {
    runDiffusionCase(c, registry, ro);
  } else {
    runOperatorPipeline(c, registry, ro);
  }
  return 0;
}

void printError(const UserError& e) {
  if (e.where().file.empty()) std::cerr << "sphRun: ";
  std::cerr << e.what() << "\n";
}

} // namespace

int main(int argc, char** argv) {
  // Started by mpirun: one rank of a decomposed run (sph/app/DecomposedSolver.hpp). Every rank reads the case;
  // rank 0 alone prints (the others' log and input errors are its own).
  if (Communicator::launchedByMpi()) Communicator::initialise();
  const Communicator world = Communicator::world();
  if (!world.root()) std::cout.rdbuf(nullptr);
  auto internal = [&](const std::string& what) {
    std::cout.flush();
    std::cerr << "sphRun: internal error" << (world.distributed() ? " on rank " + std::to_string(world.rank()) : std::string())
              << ": " << what << "\n";
    if (world.distributed()) MPI_Abort(world.comm(), 2); // the other ranks would wait for this one forever
    return 2;
  };
  try {
    return run(parseArgs(argc, argv));
  } catch (const UserErrors& e) {
    std::cout.flush();
    if (world.root())
      for (const auto& x : e.errors()) printError(x);
    return 1;
  } catch (const UserError& e) {
    std::cout.flush();
    if (world.root()) printError(e);
    return 1;
  } catch (const std::exception& e) {
    return internal(e.what());
  } catch (...) {
    return internal("unknown exception");
  }
}
