// RunIdentity: the canonical configuration ignores comments, formatting and the restart-neutral keys (endTime,
// threads, progress, checkpoint) and keeps everything else; a mismatch names the first differing key or plugin.
#include "sph/case/RunIdentity.hpp"

#include <gtest/gtest.h>

using namespace sph;

TEST(RunIdentity, CanonicalFormIgnoresCommentsFormattingAndNeutralKeys) {
  const std::string a = "# comment\ncontrolDict: {cfl: 0.2, endTime: 30, threads: 2}\nschemes:\n  kernel: wendlandC2\n";
  const std::string b = "controlDict:\n  cfl: 0.2   # same\n  endTime: 99\n  progress: false\n  checkpoint: {keep: 5}\n"
                        "schemes: {kernel: wendlandC2}\n";
  EXPECT_EQ(canonicalConfiguration(a), canonicalConfiguration(b));
  EXPECT_EQ(canonicalConfiguration(a), "controlDict.cfl: 0.2\nschemes.kernel: wendlandC2\n");
  EXPECT_EQ(canonicalConfiguration("g: {min: [0, 1], regions: []}\n"), "g.min[0]: 0\ng.min[1]: 1\ng.regions: []\n");
}

TEST(RunIdentity, MismatchNamesTheKeyOrPlugin) {
  const RunIdentity a{canonicalConfiguration("controlDict: {cfl: 0.2}\nphysics: {viscosity: 0.01}\n"), {"L=a.so"}};
  RunIdentity b = a;
  EXPECT_EQ(identityMismatch(a, b), "");
  b.configuration = canonicalConfiguration("controlDict: {cfl: 0.2}\nphysics: {viscosity: 0.001}\n");
  EXPECT_EQ(identityMismatch(a, b), "the configuration changed: physics.viscosity was 0.01, is now 0.001");
  EXPECT_NE(a.configurationHash(), b.configurationHash());
  b.configuration = canonicalConfiguration("controlDict: {cfl: 0.2}\n");
  EXPECT_EQ(identityMismatch(a, b), "the configuration changed: physics.viscosity was 0.01, is now absent");
  b.configuration = canonicalConfiguration("controlDict: {cfl: 0.2, deltaT: 0.05}\nphysics: {viscosity: 0.01}\n");
  EXPECT_EQ(identityMismatch(a, b), "the configuration changed: controlDict.deltaT was absent, is now 0.05");
  // A block's keys in another order are the same configuration; a key added before an old one is named, not the
  // old key whose line moved (a restart once reported "ppe.tolerance was 1.0e-2, is now 1.0e-2").
  const RunIdentity c{canonicalConfiguration("ppe: {tolerance: 1.0e-2, solver: gmres}\n"), {}};
  RunIdentity d = c;
  d.configuration = canonicalConfiguration("ppe: {solver: gmres, tolerance: 1.0e-2}\n");
  EXPECT_NE(c.configuration, d.configuration);
  EXPECT_EQ(identityMismatch(c, d), "");
  d.configuration = canonicalConfiguration("ppe: {preconditioner: amg, tolerance: 1.0e-2, solver: gmres}\n");
  EXPECT_EQ(identityMismatch(c, d), "the configuration changed: ppe.preconditioner was absent, is now amg");
  b = a;
  b.plugins = {"L=b.so"};
  EXPECT_EQ(identityMismatch(a, b), "the plugin set changed: was L=a.so, is now L=b.so");
}
