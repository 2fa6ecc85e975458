// The `diffusion` application end to end (sph/app/DiffusionCase.hpp), on the shipped cases with changed spacing:
//  - the anisotropic Gaussian converges at second order on an eps = 0.2 cloud with FULL_INVERSE2_HESSIAN, in 2D and
//    3D, and beats the two-gradients baseline at equal particle count; negative control: backward Euler with dt ~ dx
//    is first order;
//  - the explicit scheme, within its Gershgorin time step, approaches Crank-Nicolson at first order in time;
//  - the steady ratio-1000 problem converges at second order;
//  - a Neumann face holds its normal derivative (negative control: the wrong value moves the solution);
//  - bad input is refused with a located one-line error.
#include "../support/CaseCopy.hpp"
#include "../support/SphRunProcess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace sph::test;

namespace {

// The last row's value of column `name` in postProcessing/history.csv.
double lastHistoryValue(const fs::path& dir, const std::string& name) {
  std::istringstream in(readText(dir / "postProcessing" / "history.csv"));
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<std::string> cols, vals;
  for (std::istringstream h(header); std::getline(h, line, ',');) cols.push_back(line);
  for (std::istringstream v(last); std::getline(v, line, ',');) vals.push_back(line);
  for (size_t k = 0; k < cols.size() && k < vals.size(); ++k)
    if (cols[k] == name) return std::stod(vals[k]);
  ADD_FAILURE() << "no column " << name << " in " << dir;
  return NAN;
}

std::string frameGeometry(int n, double eps) {
  const double dx = 2.0 / n, f = 1 + 3 * dx;
  std::ostringstream g;
  g.precision(17);
  g << "spacing: " << dx << "\ndomain: {min: [" << -f << ", " << -f << "], max: [" << f << ", " << f << "]}\nregions:\n"
    << "  - {name: frame, type: box, min: [" << -f << ", " << -f << "], max: [" << f << ", " << f << "], marker: edge}\n"
    << "  - {name: fluid, type: box, min: [-1, -1], max: [1, 1], marker: fluid, disorder: {epsilon: " << eps << ", seed: 1}}\n"
    << "markers:\n  edge: {type: wall}\n";
  return g.str();
}

// RMS error of the anisotropic Gaussian at t = 0.02 on n x n particles.
double gaussianError(int n, double eps, const std::string& form, const std::string& scheme, double dt, const std::string& tag) {
  std::ostringstream step;
  step.precision(17);
  step << "deltaT: " << dt;
  const fs::path dir = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/" + tag,
                                {{"system/controlDict.yaml", {{"deltaT", step.str()}, {"writeInterval", "writeInterval: 0.02"}}},
                                 {"system/diffusion.yaml", {{"form", "form: " + form}, {"timeScheme", "timeScheme: " + scheme}}}});
  writeText(dir / "constant" / "geometry.yaml", frameGeometry(n, eps));
  const RunResult r = sphRun("-case '" + dir.string() + "' -threads 2 --no-progress");
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  return lastHistoryValue(dir, "phi_error_rms");
}

double order(double coarse, double fine) { return std::log2(coarse / fine); }

} // namespace

TEST(Diffusion, AnisotropicGaussianConvergesAtSecondOrderAndBeatsTwoGradients) {
  const double e40 = gaussianError(40, 0.2, "hessian", "crankNicolson", 0.001, "fi2_40");
  const double e80 = gaussianError(80, 0.2, "hessian", "crankNicolson", 0.0005, "fi2_80");
  const double e160 = gaussianError(160, 0.2, "hessian", "crankNicolson", 0.00025, "fi2_160");
  // measured: 6.80e-4, 1.72e-4, 4.15e-5 (orders 1.98, 2.05)
  EXPECT_GE(order(e80, e160), 1.8) << e40 << " " << e80 << " " << e160;
  EXPECT_LT(e160, 6e-5);
  const double b160 = gaussianError(160, 0.2, "twoGradients", "crankNicolson", 0.00025, "two_160");
  EXPECT_GT(b160, 3 * e160) << "two gradients " << b160 << " against " << e160; // measured 3.1e-4: 7.5x
  // negative control: backward Euler is first order in dt, and with dt ~ dx the run converges at first order
  const double be80 = gaussianError(80, 0.2, "hessian", "backwardEuler", 0.002, "be_80");
  const double be160 = gaussianError(160, 0.2, "hessian", "backwardEuler", 0.001, "be_160");
  EXPECT_LT(order(be80, be160), 1.3) << be80 << " " << be160;
  EXPECT_GT(order(be80, be160), 0.7) << be80 << " " << be160;
}

// The 3D case (cases/anisotropicGaussian3D, all six components of K : grad grad phi) at 16^3 and 32^3: second order.
TEST(Diffusion, AnisotropicGaussian3DConvergesAtSecondOrder) {
  double e[2];
  for (int k = 0; k < 2; ++k) {
    const int n = k == 0 ? 16 : 32;
    const double dx = 2.0 / n, f = 1 + 3 * dx;
    std::ostringstream g, step;
    g.precision(17);
    step.precision(17);
    step << "deltaT: " << 0.04 / n;
    g << "spacing: " << dx << "\ndomain: {min: [" << -f << ", " << -f << ", " << -f << "], max: [" << f << ", " << f << ", " << f
      << "]}\nregions:\n  - {name: frame, type: box, min: [" << -f << ", " << -f << ", " << -f << "], max: [" << f << ", " << f << ", "
      << f << "], marker: edge}\n  - {name: fluid, type: box, min: [-1, -1, -1], max: [1, 1, 1], marker: fluid, disorder: {epsilon: 0.2, "
      << "seed: 1}}\nmarkers:\n  edge: {type: wall}\n";
    const fs::path dir = caseCopy("anisotropicGaussian3D", "test-tmp/DiffusionTest/gauss3d_" + std::to_string(n),
                                  {{"system/controlDict.yaml", {{"deltaT", step.str()}, {"writeInterval", "writeInterval: 0.02"}}}});
    writeText(dir / "constant" / "geometry.yaml", g.str());
    const RunResult r = sphRun("-case '" + dir.string() + "' -threads 2 --no-progress");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    e[k] = lastHistoryValue(dir, "phi_error_rms");
  }
  EXPECT_GE(order(e[0], e[1]), 1.8) << e[0] << " " << e[1]; // measured 1.98e-3 -> 4.89e-4 (2.02)
  EXPECT_LT(e[1], 6e-4);
}

// Forward Euler's time error is first order: at a tenth of the time step it is a tenth as far from Crank-Nicolson
// (whose time error is far below the spatial one here).
TEST(Diffusion, ExplicitSchemeApproachesCrankNicolsonAtFirstOrderInTime) {
  const double cn = gaussianError(40, 0.2, "hessian", "crankNicolson", 1e-4, "cn_40");
  auto explicitError = [](const std::string& number, const std::string& tag) {
    const fs::path dir = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/" + tag,
                                  {{"system/controlDict.yaml", {{"deltaT", ""}, {"writeInterval", "writeInterval: 0.02"}}}});
    writeText(dir / "system" / "diffusion.yaml", "timeScheme: explicit\ndiffusionNumber: " + number + "\n");
    writeText(dir / "constant" / "geometry.yaml", frameGeometry(40, 0.2));
    const RunResult r = sphRun("-case '" + dir.string() + "' -threads 2 --no-progress");
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "time scheme explicit, dt ")) << r.out;
    return lastHistoryValue(dir, "phi_error_rms");
  };
  const double coarse = std::abs(explicitError("0.5", "explicit_05") - cn), fine = std::abs(explicitError("0.05", "explicit_005") - cn);
  EXPECT_LT(fine, 0.15 * coarse) << "distance to Crank-Nicolson at diffusionNumber 0.5: " << coarse << ", at 0.05: " << fine;
  EXPECT_LT(fine, 0.1 * cn);
  // beyond the explicit bound the scheme can be unstable: refused before the run
  const fs::path bad = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/explicit_unstable",
                                {{"system/controlDict.yaml", {{"deltaT", ""}, {"writeInterval", "writeInterval: 0.02"}}},
                                 {"system/diffusion.yaml", {{"timeScheme", "timeScheme: explicit"}}}});
  writeText(bad / "constant" / "geometry.yaml", frameGeometry(40, 0.2));
  writeText(bad / "system" / "diffusion.yaml", "timeScheme: explicit\ndiffusionNumber: 1.5\n");
  const RunResult u = sphRun("-case '" + bad.string() + "' -threads 2 --no-progress");
  EXPECT_EQ(u.exitCode, 1) << u.out;
  EXPECT_TRUE(contains(u.err, "diffusion.yaml")) << u.err;
  EXPECT_TRUE(contains(u.err, "beyond its stability bound")) << u.err;
}

TEST(Diffusion, SteadyRatio1000ConvergesAtSecondOrder) {
  double e[2];
  for (int k = 0; k < 2; ++k) {
    const std::string dx = k == 0 ? "0.04" : "0.02";
    const fs::path dir = caseCopy("anisotropicSteady", "test-tmp/DiffusionTest/steady_" + dx,
                                  {{"constant/geometry.yaml", {{"spacing", "spacing: " + dx}}}});
    const RunResult r = sphRun("-case '" + dir.string() + "' -threads 2 --no-progress");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "steady solve: ")) << r.out;
    e[k] = lastHistoryValue(dir, "phi_error_rms");
    EXPECT_LT(lastHistoryValue(dir, "iterations"), 60);
  }
  EXPECT_GE(order(e[0], e[1]), 1.8) << e[0] << " " << e[1]; // measured 9.5e-4 -> 2.4e-4
}

// Dirichlet on three sides of [0, 1]^2 and d phi / dn given on x = 1, K = I, on an eps = 0.2 cloud: phi = x^2 + y / 2
// (s = -2) is reproduced to round-off (the Hessian is quadratic-exact and the tie's MLS interpolation quadratic);
// phi = cos(2x) + y / 2 (s = 4 cos 2x) converges at second order; negative control: a wrong normal derivative.
TEST(Diffusion, NeumannFaceHoldsItsNormalDerivative) {
  auto run = [](const std::string& exact, const std::string& source, const std::string& flux, const std::string& tag, int n) {
    const fs::path dir = freshDir("DiffusionTest", tag);
    const double dx = 1.0 / n, f = 3 * dx;
    std::ostringstream g;
    g.precision(17);
    g << "spacing: " << dx << "\ndomain: {min: [0, 0], max: [1, 1]}\nregions:\n"
      << "  - {name: frame, type: box, min: [" << -f << ", " << -f << "], max: [" << 1 + f << ", " << 1 + f << "], marker: fixed}\n"
      << "  - {name: right, type: box, min: [1, 0], max: [" << 1 + f << ", 1], marker: flux}\n"
      << "  - {name: fluid, type: box, min: [0, 0], max: [1, 1], marker: fluid, disorder: {epsilon: 0.2, seed: 3}}\n"
      << "markers:\n  fixed: {type: wall}\n  flux: {type: wall}\n";
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant");
    writeText(dir / "constant" / "geometry.yaml", g.str());
    writeText(dir / "system" / "controlDict.yaml", "application: diffusion\ndimension: 2\nendTime: 0\n");
    writeText(dir / "system" / "schemes.yaml", "hOverDx: 1.3\nhessian: FULL_INVERSE2_HESSIAN\n");
    writeText(dir / "system" / "diffusion.yaml", "timeScheme: steady\nsolve: {preconditioner: ilu0}\n");
    writeText(dir / "system" / "sample.yaml", "analytic:\n  - {name: phi_error, field: phi, expression: '" + exact + "'}\n");
    writeText(dir / "constant" / "physics.yaml",
              "diffusivity: {xx: 1, yy: 1, xy: 0}\nsource: '" + source + "'\nfields:\n  phi: {expression: '0'}\nboundaryConditions:\n"
              "  fixed: {type: dirichlet, value: '" + exact + "'}\n  flux: {type: neumann, value: '" + flux + "'}\n");
    const RunResult r = sphRun("-case '" + dir.string() + "' -threads 2 --no-progress");
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "neumann)")) << r.out;
    return lastHistoryValue(dir, "phi_error_rms");
  };
  EXPECT_LT(run("x^2 + y/2", "-2", "2", "neumannQuadratic", 20), 1e-9);
  const double e20 = run("cos(2*x) + y/2", "4*cos(2*x)", "-2*sin(2)", "neumann20", 20);
  const double e40 = run("cos(2*x) + y/2", "4*cos(2*x)", "-2*sin(2)", "neumann40", 40);
  EXPECT_GE(order(e20, e40), 1.8) << e20 << " " << e40;
  const double wrong = run("cos(2*x) + y/2", "4*cos(2*x)", "0", "neumannWrong", 40);
  EXPECT_GT(wrong, 20 * e40) << wrong << " against " << e40;
}

TEST(Diffusion, BadInputIsRefusedWithALocatedError) {
  { // K not positive semi-definite
    const fs::path dir = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/badK");
    writeText(dir / "constant" / "physics.yaml",
              "diffusivity: {xx: 1, yy: 1, xy: 2}\nfields:\n  phi: {expression: '0'}\nboundaryConditions:\n  edge: {type: dirichlet, value: '0'}\n");
    writeText(dir / "system" / "sample.yaml", "analytic: []\n");
    const RunResult r = sphRun("-case '" + dir.string() + "' --no-progress");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(contains(r.err, "physics.yaml")) << r.err;
    EXPECT_TRUE(contains(r.err, "not positive semi-definite")) << r.err;
  }
  { // a boundary marker without a condition, and a condition for a marker that does not exist
    const fs::path dir = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/badMarkers");
    writeText(dir / "constant" / "physics.yaml",
              "diffusivity: {xx: 1, yy: 1}\nfields:\n  phi: {expression: '0'}\nboundaryConditions:\n  rim: {type: dirichlet, value: '0'}\n");
    writeText(dir / "system" / "sample.yaml", "analytic: []\n");
    const RunResult r = sphRun("-case '" + dir.string() + "' --no-progress");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(contains(r.err, "geometry.yaml")) << r.err;
    EXPECT_TRUE(contains(r.err, "boundary marker 'edge' has no condition")) << r.err;
    EXPECT_TRUE(contains(r.err, "physics.yaml")) << r.err;
    EXPECT_TRUE(contains(r.err, "no boundary marker 'rim'")) << r.err;
  }
  { // an unknown time scheme
    const fs::path dir = caseCopy("anisotropicGaussian", "test-tmp/DiffusionTest/badScheme");
    writeText(dir / "system" / "diffusion.yaml", "timeScheme: leapfrog\n");
    const RunResult r = sphRun("-case '" + dir.string() + "' --no-progress");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(contains(r.err, "diffusion.yaml:1")) << r.err;
    EXPECT_TRUE(contains(r.err, "crankNicolson")) << r.err;
  }
}
