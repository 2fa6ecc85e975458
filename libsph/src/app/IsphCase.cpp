// The `isph` application (see sph/app/IsphCase.hpp).
#include "sph/app/IsphCase.hpp"
#include "sph/app/DecomposedSolver.hpp"
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/core/Version.hpp"
#include "sph/formats/Checkpoint.hpp"
#include "sph/case/Geometry.hpp"
#include "sph/case/RunIdentity.hpp"
#include "sph/case/StopRequest.hpp"
#include "sph/formats/VtkWriter.hpp"
#include "sph/app/AnalyticComparison.hpp"
#include "sph/solver/HealthGuard.hpp"
#include "sph/solver/IsphSolver.hpp"
#include "sph/app/LineSampler.hpp"
#include "sph/app/Probes.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <omp.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sph {

// The run driver's own control: when a run stops as steady.
SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "run driver", 1000)
                   .number("steadyStateTolerance", 0.0,
                           "stop when the relative kinetic-energy change over one writeInterval is below this (0 = off)",
                           ParameterRange().atLeast(0)));

namespace {

std::string hms(double s) {
  char b[32];
  const long t = long(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

// What the driver carries from step to step besides the solver (part of every checkpoint, block "run").
struct DriverState {
  double nextWrite = 0, nextCheckpoint = 0; // next scheduled output and checkpoint times
  double keAtLastWrite = 0, lastRel = -1;   // steady-state test
  bool checkpointPending = false;           // scheduled, waiting for a preconditioner rebuild boundary
  long vtkFiles = 0;
  std::vector<std::pair<double, std::string>> pvdEntries;
  std::uint64_t logBytes = 0; // length of postProcessing/log.csv
  StepTimings total;
  double wallBefore = 0; // wall seconds of the runs before a restart

  std::string encode() const {
    ByteWriter w;
    w.f64(nextWrite).f64(nextCheckpoint).f64(keAtLastWrite).f64(lastRel).u32(checkpointPending).i64(vtkFiles);
    w.u64(pvdEntries.size());
    for (const auto& [t, f] : pvdEntries) w.f64(t).str(f);
    w.u64(logBytes);
    w.u64(total.parts.size());
    for (const auto& [name, seconds] : total.parts) w.str(name).f64(seconds);
    w.f64(wallBefore);
    return w.take();
  }
  static DriverState decode(std::string_view bytes, const std::string& source) {
    ByteReader r(bytes, source + ": block 'run'");
    DriverState d;
    d.nextWrite = r.f64(), d.nextCheckpoint = r.f64(), d.keAtLastWrite = r.f64(), d.lastRel = r.f64();
    d.checkpointPending = r.u32() != 0;
    d.vtkFiles = r.i64();
    const std::uint64_t n = r.u64();
    if (n > r.remaining() / 12) r.fail("corrupt .pvd entry count");
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = r.f64();
      d.pvdEntries.emplace_back(t, r.str());
    }
    d.logBytes = r.u64();
    const std::uint64_t parts = r.u64();
    if (parts > r.remaining() / 12) r.fail("corrupt timing count");
    for (std::uint64_t k = 0; k < parts; ++k) {
      const std::string name = r.str();
      d.total.add(name, r.f64());
    }
    d.wallBefore = r.f64();
    r.expectEnd();
    return d;
  }
};

template <int D> std::string encodeCarried(const typename IsphSolver<D>::CarriedState& s) {
  ByteWriter w;
  w.f64(s.time).i64(s.step).vec(s.pressureGuess).vec(s.lastPressure).f64(s.lastDt).i64(s.preconditionerAge);
  w.u32(std::uint32_t(s.preconditionerIterations));
  return w.take();
}
template <int D> typename IsphSolver<D>::CarriedState decodeCarried(std::string_view bytes, const std::string& source) {
  ByteReader r(bytes, source + ": block 'solver'");
  typename IsphSolver<D>::CarriedState s;
  s.time = r.f64();
  s.step = r.i64();
  s.pressureGuess = r.vec();
  s.lastPressure = r.vec();
  s.lastDt = r.f64();
  s.preconditionerAge = r.i64();
  s.preconditionerIterations = int(r.u32());
  r.expectEnd();
  return s;
}

// The log of a rank other than the root.
std::ostream& silent() {
  static std::ostream none(nullptr);
  return none;
}

template <int D> void run(const Case& c, const Registry& reg, const RunOptions& o) {
  // A decomposed run (mpirun -np N, sph/app/DecomposedSolver.hpp): every rank reads the case and builds the whole
  // cloud; the root alone writes files and the log.
  const Communicator comm = Communicator::world();
  const bool root = comm.root();
  std::ostream& log = root ? *o.log : silent();
  const auto wallStart = std::chrono::steady_clock::now();
  if (root) writeResolvedConfig(c);
  ParticleCloud<D> cloud = buildParticles<D>(c);
  evaluateFields<D>(c, cloud, c.control.startTime);
  cloud.vector("velocity"); // zero unless physics.fields gives an initial velocity

  // Restart: the newest intact checkpoint, refused when the configuration or plugin set changed.
  const RunIdentity identity = runIdentity(
      c, reg, {c.schemes.laplacian.value, c.schemes.viscousLaplacian.value.empty() ? c.schemes.laplacian.value
                                                                                    : c.schemes.viscousLaplacian.value,
               c.schemes.gradient.value});
  CheckpointDirectory checkpoints(c.path("checkpoints"), c.control.checkpoint.keep);
  std::optional<Checkpoint> resumed;
  std::string resumedPath;
  Eigen::VectorXd resumedGuess, resumedLast; // the warm start of a decomposed run's checkpoint (from its pieces)
  if (o.restart) {
    auto [path, ck] = checkpoints.newestValid(log);
    const std::string source = "checkpoint '" + path + "'";
    const RunIdentity then{ck.block("configuration", source), ck.header.plugins};
    if (then.configurationHash() != ck.header.configurationHash)
      throw UserError(source + ": configuration block does not match the header hash (corrupt)");
    const std::string why = identityMismatch(then, identity);
    if (!why.empty() && !o.forceRestart)
      throw UserError("cannot restart from " + source + ": " + why,
                      "restore the old settings, run without --restart to start afresh, or add --force-restart");
    if (!why.empty()) log << "restart: forced (--force-restart) although " << why << "\n";
    ParticleCloud<D> saved = checkpointParticles<D>(checkpoints, path, ck);
    if (saved.size() != cloud.size())
      throw UserError(source + ": " + std::to_string(saved.size()) + " particles, the case builds " +
                      std::to_string(cloud.size()), "the geometry changed; run without --restart");
    if (ck.has("pieces")) { // a decomposed run's: every rank's own particles, in the case's order again
      ParticleCloud<D> placed = cloud;
      placeInCaseOrder<D>(saved, placed, &resumedGuess, &resumedLast);
      saved = std::move(placed);
    }
    if (cloud.hasVector("boundaryPoint") && !saved.hasVector("boundaryPoint")) // walls do not move
      saved.vector("boundaryPoint") = cloud.vector("boundaryPoint");
    cloud = std::move(saved);
    log << "restart: from " << path << " (libsph " << ck.header.libsphVersion << ")\n";
    resumed = std::move(ck);
    resumedPath = path;
  } else if (root) {
    const auto old = checkpoints.list();
    for (const auto& f : old) checkpoints.remove(f);
    if (!old.empty()) log << "isph: removed " << old.size() << " checkpoints of an earlier run (use --restart to continue one)\n";
  }

  Boundaries<D> boundaries = caseBoundaries<D>(c, cloud);
  const Index nFluid = std::count(boundaries.modelOf.begin(), boundaries.modelOf.end(), -1);

  IsphSettings<D> s;
  s.density = c.physics.density;
  s.viscosity = c.physics.viscosity;
  for (int d = 0; d < D && size_t(d) < c.physics.bodyForce.size(); ++d) s.bodyForce[d] = c.physics.bodyForce[size_t(d)];
  s.kernel = c.schemes.kernel;
  s.dx = c.spacing();
  s.hOverDx = c.schemes.hOverDx;
  s.backend = c.schemes.neighbourSearch;
  s.ppeLaplacian = c.schemes.laplacian.value;
  s.viscousLaplacian = c.schemes.viscousLaplacian.value.empty() ? s.ppeLaplacian : c.schemes.viscousLaplacian.value;
  s.ppeParameters = c.schemes.laplacianParameters;
  s.viscousParameters = c.schemes.viscousLaplacian.value.empty() ? c.schemes.laplacianParameters
                                                                 : c.schemes.viscousLaplacianParameters;
  s.gradient = c.schemes.gradient.value;
  s.cfl = c.control.cfl;
  if (c.control.deltaT) s.dtFixed = *c.control.deltaT;
  s.parameters = c.solver; // system/solver.yaml, as declared by the parts that read it
  s.domain = domainBox<D>(c);

  auto drive = [&](auto& solver) {
  constexpr bool decomposed = std::is_same_v<std::decay_t<decltype(solver)>, DecomposedSolver<D>>;
  // A decomposed run: the root's cloud takes every rank's particles when probes, output, a checkpoint or the
  // deviations read it (collective: every rank calls it at the same points of the run).
  bool stale = false;
  auto current = [&] {
    if constexpr (decomposed)
      if (stale) solver.gather(cloud), stale = false;
  };
  const double Uref = solver.referenceVelocity();
  const std::vector<char>& isFluid = solver.isFluid();
  solver.setTime(c.control.startTime, 0);
  const double t0 = c.control.startTime, tEnd = c.control.endTime;
  const double writeEvery = c.control.writeInterval ? *c.control.writeInterval : (tEnd - t0);
  const auto& cpc = c.control.checkpoint;
  DriverState st;
  st.nextWrite = t0 + writeEvery;
  st.nextCheckpoint = cpc.interval ? t0 + *cpc.interval : 0.0;
  st.keAtLastWrite = solver.kineticEnergy();
  if (resumed) {
    const std::string source = "checkpoint '" + resumedPath + "'";
    auto carried = decodeCarried<D>(resumed->block("solver", source), source);
    if (resumed->has("pieces")) carried.pressureGuess = resumedGuess, carried.lastPressure = resumedLast;
    solver.setCarriedState(carried);
    st = DriverState::decode(resumed->block("run", source), source);
    // a restart forced with a shorter writeInterval writes at the new interval from here on (unchanged, this is
    // the checkpoint's own next write)
    st.nextWrite = std::min(st.nextWrite, solver.time() + writeEvery);
  }
  const double tResume = solver.time(), wallBefore = st.wallBefore;
  auto wallSeconds = [&] { // of this run and the ones it continues
    return wallBefore + std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  };
  log << "isph: " << D << "D, " << cloud.size() << " particles (" << nFluid << " fluid, " << cloud.size() - nFluid
      << " wall), dx " << s.dx << ", h " << s.hOverDx * s.dx << ", kernel " << c.schemes.kernelName << ", "
      << omp_get_max_threads() << " threads\n";
  if constexpr (decomposed)
    log << "isph: decomposed over " << comm.size() << " ranks (Zoltan RCB, halo depth " << solver.haloDepth()
        << "; VTK and checkpoints in pieces per rank, sample lines and probes gathered on rank 0)\n";
  log << "isph: active modules:";
  for (const auto& m : solver.activeModules()) log << " " << m << ";";
  log << "\n";
  for (const auto* name : {&s.ppeLaplacian, &s.viscousLaplacian, &s.gradient})
    log << "isph: model " << *name << " from " << reg.find(*name).library << "\n";
  if (const auto ways = solver.ppeLaplacianRowModels(); !ways.empty()) {
    log << "isph: field " << kLaplacianModelField << " (which way built a particle's PPE Laplacian row): -1 none (wall)";
    for (size_t k = 0; k < ways.size(); ++k) log << ", " << k << " " << ways[k];
    log << "\n";
  }
  if (resumed) log << "isph: continuing at step " << solver.stepCount() << ", t = " << tResume << "\n";

  VtkSeriesWriter<D> vtk(c.path("VTK"), c.name());
  std::vector<std::string> fields = c.control.writeFields;
  const bool freeSurface = solver.runs("freeSurface"), densityRelaxation = solver.runs("densityRelaxation"),
             positiveLaplacian = solver.runs("positiveLaplacian"), collisions = solver.runs("surfaceCollision"),
             limitedTies = solver.runs("walls") && c.solver.number("wallInterpolationLimit") < 1e300;
  Probes<D> probes(c, s.hOverDx * s.dx);
  if (fields.empty()) {
    fields = {"velocity", "pressure"};
    if (s.parameters.flag("shifting.enabled")) fields.push_back("shift");
    if (freeSurface) fields.push_back(kFreeSurfaceField);
  }
  {
    // Every requested output field must be one this case produces (e.g. "shift" only exists with shifting on).
    std::vector<UserError> bad;
    for (size_t k = 0; k < fields.size(); ++k) {
      const auto& f = fields[k];
      if (cloud.hasScalar(f) || cloud.hasVector(f) || f == "marker" || f == "volume") continue;
      std::string avail = "marker, volume";
      for (const auto& [n, v] : cloud.scalars) avail += ", " + n;
      for (const auto& [n, v] : cloud.vectors) avail += ", " + n;
      const ErrorLocation where = k < c.control.writeFieldsWhere.size() ? c.control.writeFieldsWhere[k] : ErrorLocation{};
      bad.emplace_back(where, "field '" + f + "' is not produced by this case" +
                                  (f == "shift" ? std::string(" (particle shifting is off)") : std::string()),
                       "available: " + avail);
    }
    for (const auto& cmp : c.sample.analytic) // checked now, not after the run
      if (auto problem = comparisonFieldProblem<D>(cmp, cloud)) bad.push_back(std::move(*problem));
    for (auto& problem : probes.fieldProblems(cloud)) bad.push_back(std::move(problem));
    if (!bad.empty()) throw UserErrors(std::move(bad));
  }
  LineSampler<D> sampler(c, s.hOverDx * s.dx);
  fs::create_directories(c.path("postProcessing"));
  if (root) probes.open(resumed ? std::optional<double>(tResume) : std::nullopt);
  if (root && !resumed) probes.sample(t0, cloud, isFluid);
  const std::string logPath = c.path("postProcessing/log.csv");
  std::ofstream steplog; // (only the root writes it; on the other ranks it stays closed)
  std::ofstream monitorLog; // postProcessing/projectionMonitor.csv (ppe.monitorInterval), opened at its first row
  if (root) {
    std::error_code ec;
    const auto size = fs::file_size(logPath, ec);
    if (resumed && !ec && size >= st.logBytes) { // drop the rows of steps after the checkpoint
      fs::resize_file(logPath, st.logBytes);
      steplog.open(logPath, std::ios::app);
    } else {
      if (resumed) log << "restart: " << logPath << " is missing or shorter than at the checkpoint; it restarts here\n";
      steplog.open(logPath, std::ios::trunc);
      steplog << "step,time,dt,kinetic_energy,max_speed,ppe_iterations,ppe_residual,ill_conditioned_rows,wall_reflections,seconds"
              << (freeSurface ? ",fluid_volume" : "") << (densityRelaxation ? ",density_error" : "")
              << (positiveLaplacian ? ",positive_laplacian_rows" : "") << (limitedTies ? ",limited_wall_ties" : "")
              << (collisions ? ",colliding_particles" : "");
      if (solver.energyBudget()) {
        for (const auto& name : solver.moduleNames()) steplog << ",energy_" << name;
        steplog << ",viscous_dissipation";
      }
      steplog << "\n";
    }
  }

  // A decomposed run writes pieces (one per rank, its own particles with their globalIndex, the index in the
  // case) and a .pvtp listing them; the sample lines read the whole cloud.
  auto output = [&](double t) {
    if constexpr (decomposed) {
      std::vector<std::string> pieceFields = fields;
      pieceFields.push_back("globalIndex");
      vtk.writePieces(t, solver.ownParticles(), pieceFields, comm.rank(), comm.size(), [&](bool ok) { return !comm.any(!ok); });
      if (!sampler.empty()) current();
    } else if (root) {
      vtk.write(t, cloud, fields);
    }
    if (root) sampler.write(t, cloud);
  };
  if (resumed) { // the .pvd lists what the checkpoint's run had written
    if (root) vtk.resume(st.vtkFiles, st.pvdEntries);
    else vtk.resumeNumbering(st.vtkFiles);
  }
  else output(t0);

  // Checkpoints. One is due by schedule (controlDict.checkpoint.interval / steps), on a stop request and at the
  // end. A scheduled or stop checkpoint is taken at the first step boundary where the solver rebuilds its PPE
  // preconditioner anyway (at most ppePreconditionerInterval steps later), so that a restart from it, which
  // must rebuild the preconditioner, takes exactly the steps of the uninterrupted run.
  std::string lastCheckpoint = resumed ? resumedPath : std::string();
  long lastCheckpointStep = resumed ? solver.stepCount() : -1;
  // A decomposed run's checkpoint: every rank writes its own particles (with the warm start) as a piece, then
  // rank 0 the rest, which names the number of pieces; a restart on any number of ranks reads them all.
  auto writeCheckpointNow = [&](const std::string& why) {
    CheckpointHeader header;
    header.libsphVersion = SPH_VERSION_STRING;
    header.configurationHash = identity.configurationHash();
    header.plugins = identity.plugins;
    if constexpr (decomposed) {
      Checkpoint piece;
      piece.header = header;
      piece.add("particles", encodeParticles<D>(solver.ownParticles()));
      std::string failed;
      try {
        checkpoints.writePiece(solver.stepCount(), comm.rank(), piece);
      } catch (const std::exception& e) {
        failed = e.what();
      }
      if (comm.any(!failed.empty()))
        throw UserError("cannot write the checkpoint pieces of step " + std::to_string(solver.stepCount()) +
                        (failed.empty() ? std::string(" (on another rank)") : ": " + failed));
    }
    const auto carried = [&] { // (collective in a decomposed run; its warm start is in the pieces)
      if constexpr (decomposed) return solver.carriedState(false);
      else return solver.carriedState();
    }();
    if (!root) return;
    const auto start = std::chrono::steady_clock::now();
    steplog.flush();
    st.vtkFiles = vtk.filesWritten();
    st.pvdEntries = vtk.collection().entries();
    st.logBytes = std::uint64_t(steplog.tellp());
    st.wallBefore = wallSeconds();
    Checkpoint ck;
    ck.header = header;
    ck.add("configuration", identity.configuration);
    if constexpr (decomposed) ck.add("pieces", ByteWriter().u32(std::uint32_t(comm.size())).take());
    else ck.add("particles", encodeParticles<D>(cloud));
    ck.add("solver", encodeCarried<D>(carried));
    ck.add("run", st.encode());
    lastCheckpoint = checkpoints.write(solver.stepCount(), ck);
    lastCheckpointStep = solver.stepCount();
    std::error_code ec;
    const auto bytes = fs::file_size(lastCheckpoint, ec);
    log << (o.progress && isatty(fileno(stdout)) ? "\n" : "") << "isph: checkpoint " << lastCheckpoint << " (" << why
        << ", step " << solver.stepCount() << ", t = " << solver.time() << ", " << bytes << " bytes"
        << (decomposed ? " and " + std::to_string(comm.size()) + " pieces" : std::string()) << ", "
        << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s)\n";
  };

  const auto [minNb, maxNb] = defaultNeighbourBounds<D>(
      withKernel(s.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(s.hOverDx * s.dx).radius(); }), s.dx);
  HealthLimits limits;
  limits.maxSpeed = Uref > 0 ? c.solver.number("maxSpeedFactor") * Uref : 0.0;
  limits.minNeighbours = minNb;
  limits.maxNeighbours = maxNb;
  limits.spacing = s.dx;

  const bool tty = o.progress && isatty(fileno(stdout));
  bool steady = false;
  std::string stopWhy;
  long stopWaited = 0;
  const double steadyTolerance = c.solver.number("steadyStateTolerance");
  long lastPrint = solver.stepCount();
  auto lastPrintTime = std::chrono::steady_clock::now();
  long stepsRun = 0, neighbourSearches = 0; // in this process (for the summary: how often the Verlet list searched)
  while (solver.time() < tEnd - 1e-12 * std::max(1.0, std::abs(tEnd))) {
    const auto ts = std::chrono::steady_clock::now();
    StepInfo info = solver.step();
    stale = decomposed;
    st.total += info.timings;
    ++stepsRun;
    neighbourSearches += info.neighbourSearch;
    if (!probes.empty()) current();
    if (root) probes.sample(info.time, cloud, isFluid);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    steplog << info.step << ',' << info.time << ',' << info.dt << ',' << info.kineticEnergy << ',' << info.maxSpeed << ','
            << info.ppeIterations << ',' << info.ppeResidual << ',' << info.illConditionedRows << ','
            << info.wallReflections << ',' << secs;
    if (freeSurface) steplog << ',' << std::setprecision(10) << info.fluidVolume << std::setprecision(6);
    if (densityRelaxation) steplog << ',' << info.densityError;
    if (positiveLaplacian) steplog << ',' << info.positiveLaplacianRows;
    if (limitedTies) steplog << ',' << info.limitedWallTies;
    if (collisions) steplog << ',' << info.collidingParticles;
    for (const double e : info.energyChange) steplog << ',' << e;
    if (info.viscousDissipation >= 0) steplog << ',' << info.viscousDissipation;
    steplog << '\n';
    if (const auto& pm = info.projectionMonitor; pm.measured && root) {
      if (!monitorLog.is_open()) {
        const std::string path = c.path("postProcessing/projectionMonitor.csv");
        const bool append = resumed && fs::exists(path);
        monitorLog.open(path, append ? std::ios::app : std::ios::trunc);
        if (!append) monitorLog << "step,time,multiplier,mu,x,y,z\n";
      }
      monitorLog << info.step << ',' << info.time << ',' << pm.multiplier << ',' << pm.mu << ',' << pm.peak[0] << ','
                 << pm.peak[1] << ',' << pm.peak[2] << '\n';
      monitorLog.flush();
      if (std::abs(pm.multiplier) > 1)
        log << (tty ? "\n" : "") << "isph: step " << info.step << ": the projection amplifies a divergence mode by "
            << pm.multiplier << " per step (an eigenvalue " << pm.mu << " of D G L^-1, outside [0, 2 projectionTheta]) at ("
            << pm.peak[0] << ", " << pm.peak[1] << (D == 3 ? ", " + std::to_string(pm.peak[2]) : std::string()) << ")\n";
    }

    HealthVerdict health; // (a decomposed run: each rank's own particles, the whole cloud's on the root when any fails)
    if constexpr (decomposed) health = solver.checkHealth(cloud, s.domain, info, limits);
    else health = checkHealth<D>(cloud, isFluid, s.domain, info, limits);
    if (!health.healthy()) {
      if (!root) throw UserError("stopped: the health check on rank 0 failed");
      steplog.flush();
      auto& flag = cloud.scalar("offending");
      flag.setZero();
      for (auto i : health.offenders) flag[i] = 1;
      std::vector<std::string> f = fields;
      f.push_back("offending");
      writeVtp<D>(c.path("VTK/crash.vtp"), cloud, f);
      throw UserError(health.message, "crash snapshot VTK/crash.vtp; " +
                                          (lastCheckpoint.empty() ? std::string("no checkpoint was written yet")
                                                                  : "last good checkpoint " + lastCheckpoint + " kept") +
                                          "; " + health.hint);
    }

    if (info.time >= st.nextWrite - 1e-9 * writeEvery) {
      output(info.time);
      st.nextWrite += writeEvery;
      const double ke = info.kineticEnergy;
      st.lastRel = ke > 0 ? std::abs(ke - st.keAtLastWrite) / ke : 0.0;
      st.keAtLastWrite = ke;
      if (steadyTolerance > 0 && st.lastRel < steadyTolerance && info.time > t0 + writeEvery) {
        log << (tty ? "\n" : "") << "isph: steady state at t = " << info.time << " (relative kinetic-energy change "
            << st.lastRel << " over one write interval)\n";
        steady = true;
        break;
      }
    }

    if (cpc.interval && info.time >= st.nextCheckpoint - 1e-9 * *cpc.interval) {
      st.checkpointPending = true;
      while (st.nextCheckpoint <= info.time + 1e-9 * *cpc.interval) st.nextCheckpoint += *cpc.interval;
    }
    if (cpc.steps && info.step % *cpc.steps == 0) st.checkpointPending = true;
    const bool boundary = solver.preconditionerRebuildDue();
    if (stopWhy.empty()) stopWhy = comm.broadcast(root ? stopReason(c.dir) : std::string());
    if (!stopWhy.empty() && (boundary || ++stopWaited > s.ppePreconditionerInterval)) {
      if (boundary) st.checkpointPending = false; // the stop checkpoint stands for a scheduled one here
      break;
    }
    if (st.checkpointPending && boundary) {
      st.checkpointPending = false;
      writeCheckpointNow("scheduled");
    }

    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    const double eta = (info.time > tResume) ? elapsed * (tEnd - info.time) / (info.time - tResume) : 0.0;
    const bool printNow = tty ? std::chrono::duration<double>(std::chrono::steady_clock::now() - lastPrintTime).count() > 0.2
                              : (o.progress && (info.step - lastPrint >= 500 || info.time >= tEnd - 1e-12));
    if (printNow) {
      lastPrintTime = std::chrono::steady_clock::now();
      lastPrint = info.step;
      std::ostringstream line;
      line << "step " << info.step << "  t " << std::setprecision(5) << info.time << "  dt " << std::setprecision(3)
           << info.dt << "  PPE " << info.ppeIterations << " it, res " << info.ppeResidual << "  KE "
           << std::setprecision(5) << info.kineticEnergy << "  ETA " << hms(eta);
      if (tty) log << "\r" << line.str() << "    " << std::flush;
      else log << line.str() << "\n";
    }
  }
  if (tty) log << "\n";
  const bool stopped = !stopWhy.empty();
  if (lastCheckpointStep != solver.stepCount())
    writeCheckpointNow(stopped ? "stop: " + stopWhy : std::string(steady ? "steady state" : "end of run"));
  if (root && stopped && stopWhy == "stop file") {
    std::error_code ec;
    fs::remove(stopFilePath(c.dir), ec);
  }
  current(); // (the deviations read the whole cloud)
  // A final output that is not on the write schedule comes after the checkpoint: a continued run does not have it.
  // (Only the root keeps the .pvd: it decides for every rank.)
  if (comm.any(root && (vtk.collection().entries().empty() || vtk.collection().entries().back().first < solver.time() - 1e-12)))
    output(solver.time());
  steplog.flush();

  const StepTimings& total = st.total;
  const double wall = wallSeconds();
  std::vector<std::string> traffic; // (collective)
  if constexpr (decomposed) traffic = solver.trafficSummary();
  if (!root) return;
  {
    std::ofstream t(c.path("postProcessing/timings.csv")); // one row per step module, as the log lists them
    t << "module,seconds\n";
    for (const auto& [name, seconds] : total.parts) t << name << ',' << seconds << '\n';
    t << "output_and_setup," << wall - total.total() << "\ntotal," << wall << "\n";
  }
  log << "isph: " << solver.stepCount() << " steps to t = " << solver.time() << (steady ? " (steady)" : "") << " in "
      << std::setprecision(4) << wall << " s:";
  for (const auto& [name, seconds] : total.parts) log << " " << name << " " << seconds << ",";
  log << " output/setup " << wall - total.total() << "\n";
  log << "isph: neighbour searches: " << neighbourSearches << " in " << stepsRun << " steps\n";
  for (const auto& line : traffic) log << "isph: " << line << "\n";

  auto dev = sampler.compare(cloud, Uref > 0 ? Uref : 1.0);
  for (const auto& cmp : c.sample.analytic) dev.push_back(compareWithExact<D>(cmp, cloud, isFluid, solver.time(), Uref > 0 ? Uref : 1.0));
  if (!dev.empty()) {
    std::ofstream md(c.path("postProcessing/deviation.md"));
    md << "# Deviation from the reference data\n\nt = " << solver.time() << ", " << solver.stepCount() << " steps, wall time "
       << wall << " s; deviations divided by U = " << Uref << ".\n\n| line | points | RMS / U | max / U |\n|---|---|---|---|\n";
    for (const auto& d : dev) {
      md << "| " << d.name << " | " << d.points << " | " << d.rms << " | " << d.max << " |\n";
      log << "isph: " << d.name << " vs reference: RMS " << d.rms << " U, max " << d.max << " U (" << d.points << " points)\n";
    }
  }
  if (stopped)
    log << "isph: stopped (" << stopWhy << ") at step " << solver.stepCount() << ", t = " << solver.time()
        << "; continue with: sphRun -case " << c.dir << " --restart\n";
  };
  if (comm.distributed()) {
    DecomposedSolver<D> solver(reg, s, cloud, [&](const ParticleCloud<D>& x) { return caseBoundaries<D>(c, x); }, comm);
    drive(solver);
  } else {
    IsphSolver<D> solver(reg, s, cloud, std::move(boundaries));
    drive(solver);
  }
}
} // namespace

template <int D> Boundaries<D> caseBoundaries(const Case& c, const ParticleCloud<D>& cloud) {
  Boundaries<D> boundaries;
  boundaries.modelOf.assign(size_t(cloud.size()), -1);
  std::map<int, int> modelOfMarker;
  for (const auto& m : c.geometry.markers) {
    if (m.isFluid()) continue;
    modelOfMarker[m.id] = int(boundaries.models.size());
    boundaries.models.push_back(makeBoundaryCondition<D>(m.type, m.parameters));
    boundaries.names.push_back(m.name + " (" + m.type + ")");
  }
  for (Index i = 0; i < cloud.size(); ++i)
    if (auto it = modelOfMarker.find(cloud.marker[size_t(i)]); it != modelOfMarker.end()) boundaries.modelOf[size_t(i)] = it->second;
  return boundaries;
}
template Boundaries<2> caseBoundaries<2>(const Case&, const ParticleCloud<2>&);
template Boundaries<3> caseBoundaries<3>(const Case&, const ParticleCloud<3>&);

void runIsphCase(const Case& c, const Registry& reg, const RunOptions& o) {
  if (c.dimension() == 2) run<2>(c, reg, o);
  else run<3>(c, reg, o);
}

} // namespace sph
