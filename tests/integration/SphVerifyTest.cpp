// sphVerify --points end to end: a user's cloud (a disk cut from a lattice), a field given as an expression, the
// summary per model and region, and a bad expression refused with a one-line error.
#include "../support/SphRunProcess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace sph::test;

namespace {

const fs::path kSphVerify = kBin / "bin" / "sphVerify";

// stdout and stderr in a folder of the running test's own: ctest -j runs the tests of this file side by side
RunResult sphVerify(const std::string& args) {
  const fs::path dir = kBin / "test-tmp" / "SphVerifyTest" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  const std::string cmd = "'" + kSphVerify.string() + "' " + args + " >'" + (dir / "out").string() + "' 2>'" +
                          (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(dir / "out");
  r.err = readText(dir / "err");
  return r;
}

// (model, quantity, region) -> (particles, rmse, max) of points_summary.csv
std::map<std::string, std::vector<double>> readSummary(const fs::path& p) {
  std::map<std::string, std::vector<double>> m;
  std::istringstream in(readText(p));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    if (f.size() == 6) m[f[0] + "/" + f[1] + "/" + f[2]] = {std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
  }
  return m;
}

} // namespace

// On a disk of a regular lattice EDGE_CUBIC is exact for a cubic field at every particle (its edge rows are cubic
// fits, its inside rows FULL_INVERSE2 on symmetric supports); FULL_INVERSE2 is not at the edge.
TEST(SphVerify, PointsSummaryPerModelAndRegionForAnExpressionField) {
  const fs::path dir = freshDir("SphVerifyTest", "disk");
  std::ostringstream csv;
  csv << "x,y\n";
  const double dx = 0.05;
  for (int i = -20; i < 20; ++i)
    for (int j = -20; j < 20; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (x * x + y * y < 1.0) csv << x << "," << y << "\n";
    }
  writeText(dir / "disk.csv", csv.str());
  const RunResult r = sphVerify("--points '" + (dir / "disk.csv").string() + "' --models FULL_INVERSE2,EDGE_CUBIC --field 'x^3 - 2*y^3 + x^2*y + x*y' --out '" +
                                (dir / "out").string() + "' --threads 1");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "field x^3 - 2*y^3 + x^2*y + x*y")) << r.out;
  const auto s = readSummary(dir / "out" / "points_summary.csv");
  for (const char* key : {"EDGE_CUBIC/laplacian/all", "EDGE_CUBIC/laplacian/interior", "EDGE_CUBIC/laplacian/edge",
                          "EDGE_CUBIC/laplacian/rows CUBIC_WIDE", "FULL_INVERSE2/laplacian/all"})
    ASSERT_TRUE(s.count(key)) << key << "\n" << r.out;
  const auto& all = s.at("EDGE_CUBIC/laplacian/all");
  EXPECT_EQ(all[0], s.at("EDGE_CUBIC/laplacian/interior")[0] + s.at("EDGE_CUBIC/laplacian/edge")[0]);
  EXPECT_GT(s.at("EDGE_CUBIC/laplacian/interior")[0], 0);
  EXPECT_LT(all[2], 1e-6) << r.out;                                // exact up to the field's difference derivatives
  EXPECT_GT(s.at("FULL_INVERSE2/laplacian/edge")[2], 1e-2) << r.out; // the negative control
  EXPECT_LT(s.at("FULL_INVERSE2/laplacian/interior")[2], 1e-6) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "points.csv"));
}

TEST(SphVerify, BadFieldExpressionIsOneLineError) {
  const RunResult r = sphVerify("--field 'sin(x' --n 8 --out '" + (kBin / "test-tmp" / "SphVerifyTest" / "bad").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "--field 'sin(x'")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// --field in the lattice study: a cubic is reproduced at every particle of a regular lattice by EDGE_CUBIC (and the
// rows per way are counted in conditioning.csv).
TEST(SphVerify, LatticeStudyOfAnExpressionField) {
  const fs::path out = freshDir("SphVerifyTest", "lattice");
  const RunResult r = sphVerify("--models EDGE_CUBIC --field 'x^3 - x*y^2 + 2*y^3' --n 16,24 --eps 0 --threads 1 --no-plots --out '" +
                                out.string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  std::istringstream csv(readText(out / "convergence.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    ASSERT_GE(f.size(), 10u) << line;
    EXPECT_LT(std::stod(f[9]), 1e-6) << line; // max |error|, every particle
    ++rows;
  }
  EXPECT_EQ(rows, 4); // two sizes x (all, interior)
  EXPECT_TRUE(contains(readText(out / "conditioning.csv"), "CUBIC_WIDE=")) << readText(out / "conditioning.csv");
}

// --diffusivity adds K : grad grad phi of the Hessian models: exact for a quadratic field on a disordered cloud's
// interior, with its own rows in points_summary.csv (the components are reported as before); refused for a wrong
// component count or without a Hessian model.
TEST(SphVerify, AnisotropicQuantityOfHessianModels) {
  const fs::path dir = freshDir("SphVerifyTest", "anisotropic");
  std::ostringstream csv;
  csv << "x,y\n";
  unsigned s = 7;
  auto jitter = [&s] { s = s * 1103515245u + 12345u; return 0.2 * (double((s >> 8) % 1000) / 500.0 - 1.0); };
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) csv << (i + 0.5 + jitter()) / 30.0 << "," << (j + 0.5 + jitter()) / 30.0 << "\n";
  writeText(dir / "cloud.csv", csv.str());
  const RunResult r = sphVerify("--points '" + (dir / "cloud.csv").string() + "' --models FULL_INVERSE2_HESSIAN --diffusivity 0.6,0.6,-0.4 "
                                "--field '1.1*x^2 - 0.6*y^2 + 0.9*x*y + x' --out '" + (dir / "out").string() + "' --threads 1");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto m = readSummary(dir / "out" / "points_summary.csv");
  ASSERT_TRUE(m.count("FULL_INVERSE2_HESSIAN/anisotropic/interior")) << r.out;
  ASSERT_TRUE(m.count("FULL_INVERSE2_HESSIAN/dxy/all")) << r.out;
  EXPECT_GT(m.at("FULL_INVERSE2_HESSIAN/anisotropic/interior")[0], 0);
  EXPECT_LT(m.at("FULL_INVERSE2_HESSIAN/anisotropic/interior")[2], 1e-6) << r.out; // 0.6 2.2 + 0.6 (-1.2) + 2 (-0.4) 0.9, exactly
  const RunResult wrong = sphVerify("--points '" + (dir / "cloud.csv").string() + "' --models FULL_INVERSE2_HESSIAN --diffusivity 1,1 --out '" +
                                    (dir / "bad").string() + "'");
  EXPECT_EQ(wrong.exitCode, 1);
  EXPECT_TRUE(contains(wrong.err, "--diffusivity needs 3 numbers in 2D")) << wrong.err;
  const RunResult noHessian = sphVerify("--models FULL_INVERSE2 --diffusivity 1,1,0 --n 8 --out '" + (dir / "bad").string() + "'");
  EXPECT_EQ(noHessian.exitCode, 1);
  EXPECT_TRUE(contains(noHessian.err, "applies to Hessian models")) << noHessian.err;
}
