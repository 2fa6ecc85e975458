// The `isph` application (see sph/solver/IsphCase.hpp).
#include "sph/solver/IsphCase.hpp"
#include "sph/io/Geometry.hpp"
#include "sph/io/VtkWriter.hpp"
#include "sph/solver/IsphSolver.hpp"
#include "sph/solver/LineSampler.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <omp.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sph {

namespace {

std::string hms(double s) {
  char b[32];
  const long t = long(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

template <int D> void run(const Case& c, const Registry& reg, const RunOptions& o) {
  std::ostream& log = *o.log;
  const auto wallStart = std::chrono::steady_clock::now();
  writeResolvedConfig(c);
  ParticleCloud<D> cloud = buildParticles<D>(c);
  evaluateFields<D>(c, cloud, c.control.startTime);
  cloud.vector("velocity"); // zero unless physics.fields gives an initial velocity

  // fluid / wall roles from the marker types
  std::vector<char> isFluid(size_t(cloud.size()));
  std::vector<Vec<D>> wallVelocity(size_t(cloud.size()), Vec<D>::Zero());
  double wallSpeed = 0;
  for (Index i = 0; i < cloud.size(); ++i) {
    const Marker* m = markerById(c, cloud.marker[size_t(i)]);
    const bool fluid = !m || m->type == MarkerType::Fluid;
    isFluid[size_t(i)] = fluid;
    if (!fluid && m->value.size() == size_t(D)) {
      for (int d = 0; d < D; ++d) wallVelocity[size_t(i)][d] = m->value[size_t(d)];
      wallSpeed = std::max(wallSpeed, wallVelocity[size_t(i)].norm());
    } else if (!fluid && !m->value.empty()) {
      throw UserError(m->where, "marker '" + m->name + "' value must have " + std::to_string(D) + " components (a wall velocity)");
    }
  }
  const Index nFluid = std::count(isFluid.begin(), isFluid.end(), 1);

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
  s.gradient = c.schemes.gradient.value;
  s.cfl = c.control.cfl;
  if (c.control.deltaT) s.dtFixed = *c.control.deltaT;
  s.ppeTolerance = c.solver.ppeTolerance;
  s.ppeMaxIterations = c.solver.ppeMaxIterations;
  s.ppePreconditioner = c.solver.ppePreconditioner;
  s.shifting = c.solver.shifting.enabled;
  s.shiftA = c.solver.shifting.A;
  s.shiftR = c.solver.shifting.R;
  s.shiftN = c.solver.shifting.n;
  s.maxShift = c.solver.shifting.maxShift;
  s.viscousNumber = c.solver.viscousNumber;
  s.referenceVelocity = c.solver.referenceVelocity > 0 ? c.solver.referenceVelocity : wallSpeed;
  s.domain = domainBox<D>(c);
  const double Uref = s.referenceVelocity;

  IsphSolver<D> solver(reg, s, cloud, isFluid, wallVelocity);
  solver.setTime(c.control.startTime, 0);
  log << "isph: " << D << "D, " << cloud.size() << " particles (" << nFluid << " fluid, " << cloud.size() - nFluid
      << " wall), dx " << s.dx << ", h " << s.hOverDx * s.dx << ", kernel " << c.schemes.kernelName << ", "
      << omp_get_max_threads() << " threads\n";
  log << "isph: active modules:";
  for (const auto& m : solver.activeModules()) log << " " << m << ";";
  log << "\n";
  for (const auto* name : {&s.ppeLaplacian, &s.viscousLaplacian, &s.gradient})
    log << "isph: model " << *name << " from " << reg.find(*name).library << "\n";

  const std::string caseName = fs::path(c.dir).lexically_normal().filename().string().empty()
                                   ? fs::path(c.dir).lexically_normal().parent_path().filename().string()
                                   : fs::path(c.dir).lexically_normal().filename().string();
  VtkSeriesWriter<D> vtk(c.path("VTK"), caseName);
  std::vector<std::string> fields = c.control.writeFields;
  if (fields.empty()) fields = s.shifting ? std::vector<std::string>{"velocity", "pressure", "shift"}
                                          : std::vector<std::string>{"velocity", "pressure"};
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
    if (!bad.empty()) throw UserErrors(std::move(bad));
  }
  LineSampler<D> sampler(c, s.hOverDx * s.dx);
  fs::create_directories(c.path("postProcessing"));
  std::ofstream steplog(c.path("postProcessing/log.csv"));
  steplog << "step,time,dt,kinetic_energy,max_speed,ppe_iterations,ppe_residual,ill_conditioned_rows,wall_reflections,seconds\n";

  const double t0 = c.control.startTime, tEnd = c.control.endTime;
  const double writeEvery = c.control.writeInterval ? *c.control.writeInterval : (tEnd - t0);
  double nextWrite = t0 + writeEvery;
  auto output = [&](double t) {
    vtk.write(t, cloud, fields);
    sampler.write(t, cloud);
  };
  output(t0);

  const bool tty = o.progress && isatty(fileno(stdout));
  StepTimings total;
  double keAtLastWrite = solver.kineticEnergy(), lastRel = -1;
  bool steady = false;
  long lastPrint = 0;
  auto lastPrintTime = std::chrono::steady_clock::now();
  while (solver.time() < tEnd - 1e-12 * std::max(1.0, std::abs(tEnd))) {
    const auto ts = std::chrono::steady_clock::now();
    StepInfo info = solver.step();
    total += info.timings;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    steplog << info.step << ',' << info.time << ',' << info.dt << ',' << info.kineticEnergy << ',' << info.maxSpeed << ','
            << info.ppeIterations << ',' << info.ppeResidual << ',' << info.illConditionedRows << ','
            << info.wallReflections << ',' << secs << '\n';

    // health guard
    std::string bad;
    std::vector<Index> offenders;
    const auto& vel = cloud.vector("velocity");
    for (Index i = 0; i < cloud.size(); ++i) {
      if (!isFluid[size_t(i)]) continue;
      const double sp = vel.row(i).norm();
      if (!std::isfinite(sp) || !std::isfinite(cloud.scalar("pressure")[i]) || !cloud.x(i).allFinite() ||
          (Uref > 0 && sp > c.solver.maxSpeedFactor * Uref))
        offenders.push_back(i);
    }
    if (!offenders.empty()) bad = "velocity";
    else if (!std::isfinite(info.kineticEnergy)) bad = "kinetic energy";
    else if (!info.ppeConverged && info.ppeResidual > 1e-3) bad = "pressure (PPE did not converge)";
    if (!bad.empty()) {
      auto& flag = cloud.scalar("offending");
      flag.setZero();
      for (auto i : offenders) flag[i] = 1;
      std::vector<std::string> f = fields;
      f.push_back("offending");
      writeVtp<D>(c.path("VTK/crash.vtp"), cloud, f);
      std::ostringstream m;
      m << "step " << info.step << " (t = " << info.time << "): " << bad << " is not healthy";
      if (!offenders.empty())
        m << " at particle " << offenders.front() << " (x = " << cloud.x(offenders.front()).transpose() << ", |u| = "
          << vel.row(offenders.front()).norm() << ")" << " and " << offenders.size() - 1 << " more";
      else m << " (PPE residual " << info.ppeResidual << " after " << info.ppeIterations << " iterations)";
      throw UserError(m.str(), "crash snapshot written to VTK/crash.vtp; try a smaller cfl or deltaT");
    }

    if (info.time >= nextWrite - 1e-9 * writeEvery) {
      output(info.time);
      nextWrite += writeEvery;
      const double ke = info.kineticEnergy;
      lastRel = ke > 0 ? std::abs(ke - keAtLastWrite) / ke : 0.0;
      keAtLastWrite = ke;
      if (c.solver.steadyStateTolerance > 0 && lastRel < c.solver.steadyStateTolerance && info.time > t0 + writeEvery) {
        log << (tty ? "\n" : "") << "isph: steady state at t = " << info.time << " (relative kinetic-energy change "
            << lastRel << " over one write interval)\n";
        steady = true;
        break;
      }
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    const double eta = (info.time > t0) ? elapsed * (tEnd - info.time) / (info.time - t0) : 0.0;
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
  if (vtk.collection().entries().empty() || vtk.collection().entries().back().first < solver.time() - 1e-12)
    output(solver.time());

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  {
    std::ofstream t(c.path("postProcessing/timings.csv"));
    t << "module,seconds\nneighbours," << total.neighbours << "\nstencils," << total.stencils << "\nwalls," << total.walls
      << "\nppe_assembly," << total.ppeAssembly << "\nppe_solve," << total.ppeSolve << "\nshifting," << total.shifting
      << "\nother_step," << total.other << "\noutput_and_setup," << wall - total.total() << "\ntotal," << wall << "\n";
  }
  log << "isph: " << solver.stepCount() << " steps to t = " << solver.time() << (steady ? " (steady)" : "") << " in "
      << std::setprecision(4) << wall << " s: neighbours " << total.neighbours << ", stencils " << total.stencils
      << ", walls " << total.walls << ", PPE assembly " << total.ppeAssembly << ", PPE solve " << total.ppeSolve
      << ", shifting " << total.shifting << ", other " << total.other << ", output/setup " << wall - total.total() << "\n";

  const auto dev = sampler.compare(cloud, Uref > 0 ? Uref : 1.0);
  if (!dev.empty()) {
    std::ofstream md(c.path("postProcessing/deviation.md"));
    md << "# Deviation from the reference data\n\nt = " << solver.time() << ", " << solver.stepCount() << " steps, wall time "
       << wall << " s; deviations divided by U = " << Uref << ".\n\n| line | points | RMS / U | max / U |\n|---|---|---|---|\n";
    for (const auto& d : dev) {
      md << "| " << d.name << " | " << d.points << " | " << d.rms << " | " << d.max << " |\n";
      log << "isph: " << d.name << " vs reference: RMS " << d.rms << " U, max " << d.max << " U (" << d.points << " points)\n";
    }
    // plot (optional: needs python3 + matplotlib)
    const fs::path script = fs::path(SPH_SOURCE_DIR) / "scripts" / "plot_cavity.py";
    if (fs::exists(script)) {
      const std::string cmd = "python3 '" + script.string() + "' '" + c.dir + "' > /dev/null 2>&1";
      if (std::system(cmd.c_str()) != 0) log << "isph: plotting skipped (" << script.string() << " failed)\n";
    }
  }
}

} // namespace

void runIsphCase(const Case& c, const Registry& reg, const RunOptions& o) {
  if (c.dimension() == 2) run<2>(c, reg, o);
  else run<3>(c, reg, o);
}

} // namespace sph
