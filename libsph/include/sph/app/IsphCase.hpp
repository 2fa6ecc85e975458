// runIsphCase: the `isph` application (controlDict.application: isph).
//
// Builds the particles of the case, gives every wall marker the boundary-condition model its type names
// (caseBoundaries; sph/boundary/BoundaryConditionTable.hpp), runs IsphSolver to endTime (or to
// steady state), and writes: VTK/<case>.pvd + .vtp series (velocity, pressure, marker, shift),
// postProcessing/sample/<t>/<line>.csv line probes, postProcessing/<line>_vs_reference.csv and
// postProcessing/deviation.md when reference data is given, postProcessing/timings.csv (time per module) and
// postProcessing/log.csv (one row per step).
//
// Checkpoints (sph/formats/Checkpoint.hpp) go to <case>/checkpoints/<step>.ckpt, the newest controlDict.checkpoint.keep
// kept: by schedule (checkpoint.interval in simulation time, checkpoint.steps in steps), at the end of the run
// and on a stop request (SIGTERM, SIGINT or a `stop` file, sph/case/StopRequest.hpp), after which the run writes
// its final output and returns normally. Blocks: "configuration" (canonical text, sph/case/RunIdentity.hpp),
// "particles" (the whole cloud), "solver" (IsphSolver::CarriedState), "run" (output and checkpoint schedule,
// steady-state memory, .pvd entries, log.csv length, timings). A scheduled or stop checkpoint waits for the
// next step boundary at which the solver rebuilds its preconditioner anyway, so a run restarted from it
// (options.restart) is bit for bit the uninterrupted run; the end-of-run checkpoint (and a stop that found no
// such boundary within ppePreconditionerInterval steps) continues with a rebuilt preconditioner, equal to the
// PPE tolerance. A restart rewrites the .pvd with the checkpoint's entries and cuts log.csv back to its length,
// so the files read as if the run had not been interrupted. A fresh run removes the checkpoints of an earlier one.
//
// Health is checked every step (sph/solver/HealthGuard.hpp): on failure a crash snapshot VTK/crash.vtp is written
// with the offending particles marked (field "offending") and a UserError names the step, field and particle;
// no checkpoint is written from the bad state, so the last good one stays.
#pragma once
#include "sph/case/Case.hpp"
#include "sph/case/RunOptions.hpp"
#include "sph/plugin/Registry.hpp"
#include "sph/solver/IsphSolver.hpp"

namespace sph {
void runIsphCase(const Case& c, const Registry& registry, const RunOptions& options);
// The wall particles of a built cloud and their models: one model per wall marker, named by the marker's type.
template <int D> Boundaries<D> caseBoundaries(const Case& c, const ParticleCloud<D>& cloud);
}
