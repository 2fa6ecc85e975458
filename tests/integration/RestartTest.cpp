// Checkpoint, restart, stops and the health guard, end to end with the built sphRun on the Re 100 cavity
// (50 x 50, to t = 0.3, about 60 steps; checkpoints every 0.1, outputs every 0.1):
//  - a run restarted from a scheduled checkpoint, from a stop-file checkpoint and past a corrupt newest
//    checkpoint writes the same .vtp files, byte for byte, the same .pvd and the same log.csv (but for the
//    wall-time column) as the uninterrupted run;
//  - SIGTERM stops a run with exit 0, a readable checkpoint and readable .pvd entries;
//  - a changed configuration is refused (one line naming the key) unless --force-restart; a forced restart with a
//    shorter writeInterval writes at it from the restart time;
//  - a run that fails its health check exits 1 naming step, field and particle, writes VTK/crash.vtp, and
//    leaves the checkpoints as they were.
#include "sph/formats/Checkpoint.hpp"

#include "../support/SphRunProcess.hpp"

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <chrono>
#include <thread>

using namespace sph::test;
namespace fs = std::filesystem;

namespace {

const char* kControlDict = R"(application: isph
dimension: 2
startTime: 0
endTime: 0.3
cfl: 0.2
writeInterval: 0.1
writeFields: [velocity, pressure, shift]
checkpoint: {interval: 0.1, keep: 10}
)";

// <test-tmp>/RestartTest/<name>/cavity: the Re 100 cavity with kControlDict (the leaf name is the same in
// every copy, so the VTK file names are too).
fs::path cavity(const std::string& name, const std::string& controlDict = kControlDict) {
  const fs::path d = freshDir("RestartTest", name) / "cavity";
  fs::copy(kSource / "cases" / "lidDrivenCavityRe100", d, fs::copy_options::recursive);
  for (const char* out : {"VTK", "postProcessing", "checkpoints"}) fs::remove_all(d / out);
  writeText(d / "system" / "controlDict.yaml", controlDict);
  return d;
}

// A copy of a case directory with everything it has written.
fs::path copyOf(const fs::path& from, const std::string& name) {
  const fs::path d = freshDir("RestartTest", name) / "cavity";
  fs::copy(from, d, fs::copy_options::recursive);
  return d;
}

RunResult run(const fs::path& dir, const std::string& extra = "") {
  return sphRun("-case '" + dir.string() + "' -threads 1 --no-progress " + extra);
}

// log.csv without its last column (wall seconds per step).
std::string logWithoutSeconds(const fs::path& dir) {
  std::istringstream in(readText(dir / "postProcessing" / "log.csv"));
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

std::vector<fs::path> checkpointsOf(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& p : sph::CheckpointDirectory((dir / "checkpoints").string(), 1).list()) v.emplace_back(p);
  return v;
}

// Every output of `b` equals the uninterrupted run `a`: .vtp bytes, .pvd, log.csv (but seconds).
void expectSameOutput(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(readText(b / "VTK" / "cavity.pvd"), readText(a / "VTK" / "cavity.pvd"));
  int files = 0;
  for (const auto& f : fs::directory_iterator(a / "VTK")) {
    if (f.path().extension() != ".vtp") continue;
    ++files;
    EXPECT_TRUE(readText(b / "VTK" / f.path().filename()) == readText(f.path())) << f.path().filename() << " differs";
  }
  EXPECT_EQ(files, 4); // t = 0, 0.1, 0.2, 0.3
  EXPECT_EQ(logWithoutSeconds(b), logWithoutSeconds(a));
}

// The uninterrupted reference run.
fs::path uninterrupted(const std::string& name) {
  const fs::path a = cavity(name);
  const RunResult r = run(a);
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_GE(checkpointsOf(a).size(), 3u); // two scheduled, one at the end
  return a;
}

} // namespace

TEST(Restart, FromScheduledCheckpointIsBitIdentical) {
  const fs::path a = uninterrupted("scheduled_a");
  const fs::path b = copyOf(a, "scheduled_b");
  const auto cps = checkpointsOf(b);
  for (size_t k = 1; k < cps.size(); ++k) fs::remove(cps[k]); // keep the first scheduled checkpoint (t ~ 0.14)
  for (const char* f : {"cavity_000002.vtp", "cavity_000003.vtp", "cavity.pvd"}) fs::remove(b / "VTK" / f);
  { std::ofstream(b / "postProcessing" / "log.csv", std::ios::app) << "rows of a killed run\n"; }
  const RunResult r = run(b, "--restart");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "restart: from " + cps[0].string())) << r.out;
  EXPECT_TRUE(contains(r.out, "isph: continuing at step")) << r.out;
  expectSameOutput(a, b);
}

TEST(Restart, StopFileCheckpointContinuesBitIdentically) {
  const fs::path a = uninterrupted("stopfile_a");
  const fs::path c = cavity("stopfile_c");
  writeText(c / "stop", "");
  const RunResult stopped = run(c);
  ASSERT_EQ(stopped.exitCode, 0) << stopped.out << stopped.err;
  EXPECT_TRUE(contains(stopped.out, "isph: stopped (stop file) at step")) << stopped.out;
  EXPECT_TRUE(contains(stopped.out, "--restart")) << stopped.out;
  EXPECT_FALSE(fs::exists(c / "stop")); // honoured, so a restart does not stop at once
  ASSERT_EQ(checkpointsOf(c).size(), 1u);
  const RunResult r = run(c, "--restart");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  expectSameOutput(a, c);
}

TEST(Restart, ForcedWithAShorterWriteIntervalWritesAtIt) {
  const fs::path a = uninterrupted("shorterWrite_a");
  const fs::path b = copyOf(a, "shorterWrite_b");
  const auto cps = checkpointsOf(b);
  for (size_t k = 1; k < cps.size(); ++k) fs::remove(cps[k]); // keep the first scheduled checkpoint (t ~ 0.14)
  std::string dict = kControlDict;
  dict.replace(dict.find("writeInterval: 0.1"), 18, "writeInterval: 0.05");
  writeText(b / "system" / "controlDict.yaml", dict);
  const RunResult r = run(b, "--restart --force-restart");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  // the uninterrupted run wrote t = 0, 0.1, 0.2, 0.3; from its checkpoint (t ~ 0.15) the restart writes every
  // 0.05: t = 0.198, 0.250, 0.296 and the end, 0.302 (measured). Keeping the checkpoint's next write instead, its
  // first write would come at t >= 0.2.
  const std::string pvd = readText(b / "VTK" / "cavity.pvd");
  std::vector<double> times;
  for (size_t at = pvd.find("timestep=\""); at != std::string::npos; at = pvd.find("timestep=\"", at + 1))
    times.push_back(std::stod(pvd.substr(at + 10)));
  ASSERT_EQ(times.size(), 6u) << pvd;
  EXPECT_LT(times[2], 0.2 - 1e-6);
  for (size_t k = 3; k + 1 < times.size(); ++k) EXPECT_NEAR(times[k] - times[k - 1], 0.05, 0.005);
}

TEST(Restart, CorruptNewestCheckpointFallsBackToThePreviousOne) {
  const fs::path a = uninterrupted("corrupt_a");
  const fs::path b = copyOf(a, "corrupt_b");
  const auto cps = checkpointsOf(b);
  {
    std::fstream f(cps.back(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(fs::file_size(cps.back()) / 2)); // inside the particles block
    f.put('\x55');
  }
  const RunResult r = run(b, "--restart");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "restart: skipping checkpoint '" + cps.back().string() + "': block 'particles': checksum mismatch"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "restart: from " + cps[cps.size() - 2].string())) << r.out;
  expectSameOutput(a, b);
}

TEST(Restart, ChangedConfigurationIsRefusedUnlessForced) {
  const fs::path a = uninterrupted("changed_a");
  const fs::path b = copyOf(a, "changed_b");
  writeText(b / "constant" / "physics.yaml", "density: 1\nviscosity: 0.02\n");
  const RunResult refused = run(b, "--restart");
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_TRUE(contains(refused.err, "sphRun: cannot restart from checkpoint '"));
  EXPECT_TRUE(contains(refused.err, "the configuration changed: physics.viscosity was 0.01, is now 0.02")) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  // endTime is not part of the identity: a longer run continues
  const RunResult longer = run(copyOf(a, "changed_longer"), "--restart -endTime 0.35");
  EXPECT_EQ(longer.exitCode, 0) << longer.err;
  const RunResult forced = run(b, "--restart --force-restart -endTime 0.35");
  EXPECT_EQ(forced.exitCode, 0) << forced.err;
  EXPECT_TRUE(contains(forced.out, "restart: forced (--force-restart) although the configuration changed: physics.viscosity"))
      << forced.out;
  const RunResult noCheckpoint = run(cavity("changed_none"), "--restart");
  EXPECT_EQ(noCheckpoint.exitCode, 1);
  EXPECT_TRUE(contains(noCheckpoint.err, "sphRun: no checkpoint in '")) << noCheckpoint.err;
}

TEST(Restart, SigtermStopsWithACheckpointAndReadableOutput) {
  const fs::path c = cavity("sigterm");
  SphRunProcess p("-case '" + c.string() + "' -threads 1 --no-progress -endTime 30"); // far beyond the signal
  p.start();
  const fs::path log = c / "postProcessing" / "log.csv";
  for (int k = 0; k < 6000 && p.running(); ++k) { // until a few steps are done (at most 60 s)
    if (std::count(std::istreambuf_iterator<char>(std::ifstream(log).rdbuf()), {}, '\n') > 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  p.signal(SIGTERM);
  const RunResult r = p.finish();
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "(stop: SIGTERM, step")) << r.out;
  EXPECT_TRUE(contains(r.out, "isph: stopped (SIGTERM) at step")) << r.out;
  const RunResult check = run(c, "--check-output");
  EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
  EXPECT_TRUE(contains(check.out, "checkpoint OK: ")) << check.out;
  EXPECT_TRUE(contains(check.out, "collection OK: ")) << check.out;
}

TEST(Restart, HealthGuardFailureKeepsTheLastGoodCheckpoint) {
  const fs::path a = uninterrupted("health_a");
  const fs::path b = copyOf(a, "health_b");
  writeText(b / "system" / "controlDict.yaml", std::string(kControlDict) + "deltaT: 0.05\n"); // far above the stable limit
  const auto before = checkpointsOf(b);
  const RunResult r = run(b, "--restart --force-restart -endTime 2");
  EXPECT_EQ(r.exitCode, 1) << r.out;
  // one line: step, field, particle, and where the last good checkpoint is
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(contains(r.err, "sphRun: step ")) << r.err;
  EXPECT_TRUE(contains(r.err, " is not healthy")) << r.err;
  EXPECT_TRUE(contains(r.err, "at particle ")) << r.err;
  EXPECT_TRUE(contains(r.err, "last good checkpoint " + before.back().string() + " kept")) << r.err;
  EXPECT_EQ(checkpointsOf(b), before);
  for (const auto& p : before) EXPECT_EQ(readText(p), readText(a / "checkpoints" / p.filename())) << p;
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName((b / "VTK" / "crash.vtp").string().c_str());
  reader->Update();
  vtkDataArray* flag = reader->GetOutput()->GetPointData()->GetArray("offending");
  ASSERT_NE(flag, nullptr);
  EXPECT_EQ(flag->GetRange()[1], 1.0);
  const RunResult check = run(b, "--check-output");
  EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
}
