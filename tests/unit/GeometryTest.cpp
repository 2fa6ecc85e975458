// Geometry: box lattice counts and volume sums (2D, 3D), disorder bounds and seed reproducibility, wall
// shells and painting order, domain checks, the CSV reader (via a case and directly), VTP import.
#include "sph/case/Geometry.hpp"
#include "sph/formats/ParticleFile.hpp"
#include "sph/formats/VtkWriter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <numeric>
#include <tuple>

using namespace sph;
namespace fs = std::filesystem;

namespace {

Region boxRegion(const std::string& name, std::vector<double> lo, std::vector<double> hi, int markerId = 0) {
  Region r;
  r.name = name;
  r.type = RegionType::Box;
  r.min = std::move(lo);
  r.max = std::move(hi);
  r.markerId = markerId;
  r.marker = markerId == 0 ? "fluid" : "wall";
  r.whereMax = ErrorLocation{"geometry.yaml", 9, 10, "geometry.regions[0].max"};
  return r;
}

// A case built in code: domain [lo, hi], spacing dx, markers fluid (0) and wall (1).
Case makeCase(int dim, double dx, std::vector<double> lo, std::vector<double> hi) {
  Case c;
  c.control.dimension = dim;
  c.geometry.spacing = dx;
  c.geometry.domainMin = std::move(lo);
  c.geometry.domainMax = std::move(hi);
  c.geometry.periodic.assign(size_t(dim), false);
  c.geometry.markers = {Marker{"fluid", 0, "fluid", {}, {}}, Marker{"wall", 1, "wall", {}, {}}};
  c.geometry.where = ErrorLocation{"geometry.yaml", 5, 1, "geometry.regions"};
  return c;
}

template <int D> int countMarker(const ParticleCloud<D>& p, int m) {
  return int(std::count(p.marker.begin(), p.marker.end(), m));
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(SPH_BINARY_DIR) / "geometryTest" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p.string();
}

} // namespace

TEST(GeometryTest, LatticeCells) {
  EXPECT_EQ(latticeCells(1.0, 0.1), Index(10));
  EXPECT_EQ(latticeCells(0.3, 0.1), Index(3)); // 2.9999999999999996
  EXPECT_EQ(latticeCells(0.7 - 0.1, 0.02), Index(30));
  EXPECT_FALSE(latticeCells(1.05, 0.1).has_value());
  EXPECT_FALSE(latticeCells(0.0, 0.1).has_value());
}

TEST(GeometryTest, BoxCountAndVolume2D) {
  Case c = makeCase(2, 0.1, {0, 0}, {1, 1});
  c.geometry.regions.push_back(boxRegion("water", {0, 0}, {1, 0.5}));
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_EQ(p.size(), 50);
  EXPECT_NEAR(p.volume.sum(), 0.5, 1e-14);
  EXPECT_NEAR(p.volume.minCoeff(), 0.01, 1e-16);
  EXPECT_EQ(countMarker(p, 0), 50);
  // Cell-centred: x = min + (i + 1/2) dx.
  EXPECT_NEAR(p.position.col(0).minCoeff(), 0.05, 1e-14);
  EXPECT_NEAR(p.position.col(0).maxCoeff(), 0.95, 1e-14);
  EXPECT_NEAR(p.position.col(1).maxCoeff(), 0.45, 1e-14);
  EXPECT_NEAR(p.position.col(0).mean(), 0.5, 1e-14);
}

TEST(GeometryTest, BoxCountAndVolume3D) {
  Case c = makeCase(3, 0.1, {0, 0, 0}, {1, 1, 1});
  c.geometry.regions.push_back(boxRegion("water", {0.2, 0, 0}, {0.6, 0.4, 0.3}));
  const ParticleCloud<3> p = buildParticles<3>(c);
  ASSERT_EQ(p.size(), 4 * 4 * 3);
  EXPECT_NEAR(p.volume.sum(), 0.4 * 0.4 * 0.3, 1e-14);
  EXPECT_NEAR(p.position.col(0).minCoeff(), 0.25, 1e-14);
  EXPECT_NEAR(p.position.col(2).maxCoeff(), 0.25, 1e-14);
}

TEST(GeometryTest, DisorderIsBoundedAndReproducible) {
  const double dx = 0.05, eps = 0.3;
  Case c = makeCase(2, dx, {0, 0}, {1, 1});
  c.geometry.regions.push_back(boxRegion("water", {0, 0}, {1, 1}));
  const ParticleCloud<2> lattice = buildParticles<2>(c);
  c.geometry.regions[0].disorder = Disorder{eps, 42};
  const ParticleCloud<2> a = buildParticles<2>(c);
  const ParticleCloud<2> b = buildParticles<2>(c);
  c.geometry.regions[0].disorder = Disorder{eps, 43};
  const ParticleCloud<2> other = buildParticles<2>(c);
  ASSERT_EQ(a.size(), lattice.size());
  const Eigen::MatrixXd d = a.position - lattice.position;
  EXPECT_LE(d.cwiseAbs().maxCoeff(), eps * dx);
  EXPECT_GT(d.cwiseAbs().maxCoeff(), 0.9 * eps * dx); // 800 draws: the bound is nearly reached
  EXPECT_NEAR(d.mean(), 0.0, 0.05 * eps * dx);
  EXPECT_TRUE(a.position == b.position); // same seed: bit-identical
  EXPECT_FALSE(a.position == other.position);
  EXPECT_NEAR(a.volume.sum(), 1.0, 1e-12); // volumes are lattice volumes
}

TEST(GeometryTest, WallShellAroundFluid) {
  const double dx = 0.1;
  Case c = makeCase(2, dx, {-0.3, -0.3}, {1.3, 1.3});
  Region walls = boxRegion("walls", {-0.3, -0.3}, {1.3, 1.3}, 1);
  walls.layers = 3;
  c.geometry.regions = {walls, boxRegion("water", {0, 0}, {1, 1})};
  const ParticleCloud<2> p = buildParticles<2>(c);
  EXPECT_EQ(countMarker(p, 1), 16 * 16 - 10 * 10);
  EXPECT_EQ(countMarker(p, 0), 100);
  EXPECT_NEAR(p.volume.sum(), 1.6 * 1.6, 1e-12);
}

TEST(GeometryTest, LaterRegionsPaintOverEarlierOnes) {
  Case c = makeCase(2, 0.1, {-0.3, -0.3}, {1.3, 1.3});
  c.geometry.regions = {boxRegion("walls", {-0.3, -0.3}, {1.3, 1.3}, 1), boxRegion("water", {0, 0}, {1, 1})};
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_EQ(p.size(), 256); // no duplicates
  EXPECT_EQ(countMarker(p, 0), 100);
  EXPECT_EQ(countMarker(p, 1), 156);
  for (Index i = 0; i < p.size(); ++i) {
    const bool inside = p.x(i).minCoeff() > 0 && p.x(i).maxCoeff() < 1;
    EXPECT_EQ(p.marker[size_t(i)], inside ? 0 : 1);
  }
}

TEST(GeometryTest, PeriodicDirectionsGetNoShellLayers) {
  Case c = makeCase(2, 0.1, {0, -0.2}, {1, 1.2});
  c.geometry.periodic = {true, false};
  Region walls = boxRegion("walls", {0, -0.2}, {1, 1.2}, 1);
  walls.layers = 2;
  c.geometry.regions = {walls};
  const ParticleCloud<2> p = buildParticles<2>(c);
  EXPECT_EQ(p.size(), 10 * 4); // two layers at the bottom and two at the top, none at the x faces
  const Box<2> box = domainBox<2>(c);
  EXPECT_TRUE(box.periodic[0]);
  EXPECT_FALSE(box.periodic[1]);
  EXPECT_DOUBLE_EQ(box.lo[1], -0.2);
}

TEST(GeometryTest, BoxErrors) {
  Case c = makeCase(2, 0.1, {0, 0}, {1, 1});
  c.geometry.regions = {boxRegion("water", {0, 0}, {1.05, 1})};
  try {
    buildParticles<2>(c);
    FAIL() << "expected an error";
  } catch (const UserErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(std::string(e.what()),
              "geometry.yaml:9:10: geometry.regions[0].max: box length 1.05 is not a multiple of spacing 0.1");
  }
  c.geometry.regions = {boxRegion("water", {0, 0}, {1.2, 1})};
  try {
    buildParticles<2>(c);
    FAIL() << "expected an error";
  } catch (const UserErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_NE(std::string(e.what()).find("extends outside the domain"), std::string::npos) << e.what();
  }
  c.geometry.regions.clear();
  try {
    buildParticles<2>(c);
    FAIL() << "expected an error";
  } catch (const UserErrors& e) {
    EXPECT_EQ(std::string(e.what()), "geometry.yaml:5:1: geometry.regions: empty geometry: the regions produce no particles");
  }
}

TEST(GeometryTest, CsvImportThroughCase) {
  const std::string dir = std::string(SPH_SOURCE_DIR) + "/tests/data/cases/csvImport";
  const Case c = loadCase(dir);
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_EQ(p.size(), 5);
  // particles.csv: columns y,x,volume; blank and comment lines skipped; marker from the region.
  EXPECT_DOUBLE_EQ(p.position(0, 0), 0.75);
  EXPECT_DOUBLE_EQ(p.position(0, 1), 0.25);
  EXPECT_DOUBLE_EQ(p.volume[0], 0.01);
  EXPECT_DOUBLE_EQ(p.volume[2], 0.03);
  EXPECT_EQ(p.marker[0], 0);
  // walls.csv: no volume column (default dx^2), markers given by name and by id.
  EXPECT_DOUBLE_EQ(p.volume[3], 0.01);
  EXPECT_EQ(p.marker[3], 1);
  EXPECT_EQ(p.marker[4], 1);
  EXPECT_DOUBLE_EQ(p.position(4, 0), 0.95);
}

TEST(GeometryTest, CsvReaderErrors) {
  ParticleFileOptions opt;
  opt.markers = {{"fluid", 0}, {"wall", 1}};
  opt.lo = {0, 0};
  opt.hi = {1, 1};
  opt.key = "geometry.regions[0].file";
  const std::string path = writeTemp("bad.csv", "x,y,marker\n"
                                                 "0.1,0.2\n"          // line 2: field count
                                                 "0.1,abc,0\n"        // line 3: not a number
                                                 "0.1,inf,0\n"        // line 4: not finite
                                                 "0.1,0.2,lid\n"      // line 5: unknown marker name
                                                 "0.1,0.2,7\n"        // line 6: unknown marker id
                                                 "1.5,0.2,wall\n"     // line 7: outside the domain
                                                 "0.3,0.4,wall\n");   // line 8: fine
  std::vector<UserError> errors;
  const ParticleCloud<2> p = readCsvParticles<2>(path, opt, errors);
  ASSERT_EQ(errors.size(), 6u);
  const std::string expected[] = {path + ":2:1: geometry.regions[0].file: expected 3 fields, got 2",
                                  path + ":3:5: geometry.regions[0].file: expected a number in column 'y', got 'abc'",
                                  path + ":4:5: geometry.regions[0].file: non-finite value 'inf' in column 'y'",
                                  path + ":5:9: geometry.regions[0].file: marker 'lid' is not defined (valid: fluid, wall)",
                                  path + ":6:9: geometry.regions[0].file: marker id 7 is not defined",
                                  path + ":7:1: geometry.regions[0].file: particle outside the domain: x = 1.5 not in [0, 1]"};
  for (size_t i = 0; i < errors.size(); ++i) EXPECT_EQ(std::string(errors[i].what()), expected[i]);
  ASSERT_EQ(p.size(), 1);
  EXPECT_EQ(p.marker[0], 1);

  // 3D reader on a 2D file: the missing z is a dimension mismatch.
  const std::string flat = writeTemp("flat.csv", "x,y\n0.5,0.5\n");
  try {
    readCsvParticles<3>(flat);
    FAIL() << "expected an error";
  } catch (const UserErrors& e) {
    EXPECT_EQ(std::string(e.what()), flat + ":1:1: missing column 'z' (dimension mismatch: the case is 3-dimensional)");
  }
  // A 3D file reads in 3D; volume defaults from the options.
  ParticleFileOptions o3;
  o3.defaultVolume = 0.125;
  const ParticleCloud<3> q = readCsvParticles<3>(writeTemp("ok3.csv", "z,x,y\n3,1,2\n"), o3);
  ASSERT_EQ(q.size(), 1);
  EXPECT_EQ(q.x(0), Vec<3>(1, 2, 3));
  EXPECT_DOUBLE_EQ(q.volume[0], 0.125);
}

TEST(GeometryTest, VtpImport) {
  ParticleCloud<2> c(3);
  c.position << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  c.volume << 0.01, 0.02, 0.03;
  c.marker = {1, 1, 0};
  const std::string path = writeTemp("cloud.vtp", "");
  writeVtp<2>(path, c, {});
  ParticleFileOptions opt;
  opt.markers = {{"fluid", 0}, {"wall", 1}};
  opt.defaultMarker = 1;
  std::vector<UserError> errors;
  const ParticleCloud<2> p = readParticleFile<2>(path, opt, errors);
  ASSERT_TRUE(errors.empty()) << errors[0].what();
  ASSERT_EQ(p.size(), 3);
  EXPECT_TRUE(p.position == c.position);
  EXPECT_TRUE(p.volume == c.volume);
  EXPECT_EQ(p.marker, c.marker); // markers from the file
  // Outside the domain is reported like for CSV.
  opt.lo = {0, 0};
  opt.hi = {0.4, 1}; // point 2 has x = 0.5
  readParticleFile<2>(path, opt, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(std::string(errors[0].what()).find("point 2: particle outside the domain: x = 0.5"), std::string::npos)
      << errors[0].what();
}

// ---- shapes: rings, shells, stacked rings; boundary points of wall particles ----------------------------------

namespace {
Region shapeRegion(const std::string& name, RegionType type, std::vector<double> centre, int markerId) {
  Region r;
  r.name = name;
  r.type = type;
  r.centre = std::move(centre);
  r.markerId = markerId;
  r.marker = markerId == 0 ? "fluid" : "wall";
  return r;
}
} // namespace

TEST(GeometryTest, AnnulusRingsFillItsAreaExactly) {
  Case c = makeCase(2, 0.05, {-2, -2}, {2, 2});
  Region a = shapeRegion("fluid", RegionType::Annulus, {0, 0}, 0);
  a.inner = 1;
  a.outer = 2;
  c.geometry.regions.push_back(a);
  const ParticleCloud<2> p = buildParticles<2>(c);
  // sum over rings of 2 pi r_k dx = pi (R2^2 - R1^2) (each ring is the annulus r_k +- dx/2)
  EXPECT_NEAR(p.volume.sum(), M_PI * 3, 1e-12);
  const Eigen::VectorXd r = p.position.rowwise().norm();
  EXPECT_NEAR(r.minCoeff(), 1.025, 1e-12);
  EXPECT_NEAR(r.maxCoeff(), 1.975, 1e-12);
  EXPECT_NEAR(p.volume.mean(), 0.05 * 0.05, 0.05 * 0.05 * 0.01); // about dx^2 per particle
  EXPECT_FALSE(p.hasVector("boundaryPoint")); // no wall particles
}

TEST(GeometryTest, CircleWallsCarryTheirClosestSurfacePointAndMirrorIntoTheFluid) {
  for (bool container : {true, false}) {
    Case c = makeCase(2, 0.1, {-1, -1}, {1, 1});
    Region w = shapeRegion("wall", RegionType::Circle, {0.2, -0.1}, 1);
    w.radius = 0.7;
    w.layers = 3;
    w.fluidInside = container;
    c.geometry.regions.push_back(w);
    const ParticleCloud<2> p = buildParticles<2>(c);
    ASSERT_TRUE(p.hasVector("boundaryPoint"));
    const Vec<2> centre(0.2, -0.1);
    const auto& b = p.vector("boundaryPoint");
    for (Index i = 0; i < p.size(); ++i) {
      const Vec<2> x = p.x(i), bi = b.row(i).transpose(), m = 2 * bi - x;
      const double r = (x - centre).norm();
      EXPECT_NEAR((bi - centre).norm(), 0.7, 1e-12);
      EXPECT_NEAR((m - centre).norm(), 1.4 - r, 1e-12); // the mirror lies at 2 R - r
      if (container) EXPECT_GT(r, 0.7);                 // wall outside, fluid inside
      else EXPECT_LT(r, 0.7);
      EXPECT_NEAR(std::abs(r - 0.7) / 0.1 - std::floor(std::abs(r - 0.7) / 0.1), 0.5, 1e-9); // layers (k + 1/2) dx
    }
  }
}

TEST(GeometryTest, BoxWallsAreMirroredThroughTheDomainFacesAndCorners) {
  Case c = makeCase(2, 0.1, {0, 0}, {1, 1});
  Region shell = boxRegion("walls", {-0.3, -0.3}, {1.3, 1.3}, 1);
  shell.layers = 3;
  c.geometry.regions.push_back(shell);
  c.geometry.regions.push_back(boxRegion("water", {0, 0}, {1, 1}));
  const ParticleCloud<2> p = buildParticles<2>(c);
  const auto& b = p.vector("boundaryPoint");
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<2> x = p.x(i), bi = b.row(i).transpose();
    if (p.marker[size_t(i)] == 0) {
      EXPECT_EQ(bi, x);
      continue;
    }
    for (int d = 0; d < 2; ++d) EXPECT_EQ(bi[d], std::clamp(x[d], 0.0, 1.0)); // a corner particle: the corner
  }
}

TEST(GeometryTest, SphereShellsAndCylinderRings) {
  Case c = makeCase(3, 0.1, {-1, -1, -1}, {1, 1, 1});
  Region s = shapeRegion("ball", RegionType::Sphere, {0, 0, 0}, 0);
  s.radius = 0.5;
  c.geometry.regions.push_back(s);
  const ParticleCloud<3> ball = buildParticles<3>(c);
  // shells r_k = (k + 1/2) dx, n = R/dx: sum 4 pi r_k^2 dx = 4 pi (R^3/3 - R dx^2/12) (the midpoint rule)
  EXPECT_NEAR(ball.volume.sum(), 4 * M_PI * (0.125 / 3 - 0.5 * 0.01 / 12), 1e-12);
  EXPECT_LE(ball.position.rowwise().norm().maxCoeff(), 0.45 + 1e-12);

  Case k = makeCase(3, 0.1, {-1, -1, 0}, {1, 1, 1});
  k.geometry.periodic = {false, false, true};
  Region cyl = shapeRegion("pipe", RegionType::Cylinder, {0, 0, 0}, 1);
  cyl.radius = 0.5;
  cyl.layers = 3;
  cyl.fluidInside = true;
  cyl.min = {0};
  cyl.max = {1};
  k.geometry.regions.push_back(cyl);
  const ParticleCloud<3> pipe = buildParticles<3>(k);
  const auto& b = pipe.vector("boundaryPoint");
  for (Index i = 0; i < pipe.size(); ++i) {
    EXPECT_NEAR(b.row(i).head<2>().norm(), 0.5, 1e-12);
    EXPECT_EQ(b(i, 2), pipe.position(i, 2)); // radial: the same height
  }
  std::vector<double> z(pipe.position.col(2).data(), pipe.position.col(2).data() + pipe.size());
  std::sort(z.begin(), z.end());
  z.erase(std::unique(z.begin(), z.end(), [](double a, double c) { return std::abs(a - c) < 1e-12; }), z.end());
  EXPECT_EQ(z.size(), 10u); // (k + 1/2) dx along the axis
}

TEST(GeometryTest, SquarePolygonWallsAreTheBoxWalls) {
  // A polygon container around [0, 1]^2 and its fluid give the particles and boundary points of the box walls
  // (whose boundary points are the closest points of the domain box: a corner particle's is the corner), except
  // the four lattice sites farther than three layers from the square, behind its corners, which no fluid
  // particle's support reaches.
  auto build = [](bool polygon) {
    Case c = makeCase(2, 0.1, {0, 0}, {1, 1});
    if (polygon) {
      Region w = shapeRegion("walls", RegionType::Polygon, {}, 1);
      w.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      w.layers = 3;
      w.fluidInside = true;
      Region f = shapeRegion("water", RegionType::Polygon, {}, 0);
      f.vertices = w.vertices;
      c.geometry.regions = {w, f};
    } else {
      Region shell = boxRegion("walls", {-0.3, -0.3}, {1.3, 1.3}, 1);
      shell.layers = 3;
      c.geometry.regions = {shell, boxRegion("water", {0, 0}, {1, 1})};
    }
    return buildParticles<2>(c);
  };
  const ParticleCloud<2> p = build(true), b = build(false);
  ASSERT_EQ(p.size(), b.size() - 4);
  int matched = 0;
  for (Index i = 0; i < p.size(); ++i)
    for (Index k = 0; k < b.size(); ++k)
      if ((p.x(i) - b.x(k)).norm() < 1e-12) {
        ++matched;
        EXPECT_EQ(p.marker[size_t(i)], b.marker[size_t(k)]);
        EXPECT_NEAR((p.vector("boundaryPoint").row(i) - b.vector("boundaryPoint").row(k)).norm(), 0, 1e-12);
      }
  EXPECT_EQ(matched, p.size());
}

TEST(GeometryTest, LShapedPolygonObstacle) {
  // an L-shaped obstacle (a concave corner at (0.6, 0.6)) in a box of fluid: wall particles inside it, within
  // three layers of its boundary, each with its closest boundary point on an edge
  Case c = makeCase(2, 0.1, {0, 0}, {2, 2});
  Region w = shapeRegion("step", RegionType::Polygon, {}, 1);
  w.vertices = {{0.3, 0.3}, {1.5, 0.3}, {1.5, 0.6}, {0.6, 0.6}, {0.6, 1.5}, {0.3, 1.5}};
  w.layers = 3;
  w.fluidInside = false;
  c.geometry.regions = {w};
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_GT(p.size(), 0);
  const auto& b = p.vector("boundaryPoint");
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<2> x = p.x(i), bi = b.row(i).transpose();
    EXPECT_LT((x - bi).norm(), 0.3 + 1e-12);
    const bool onEdge = std::abs(bi[0] - 0.3) < 1e-12 || std::abs(bi[0] - 1.5) < 1e-12 || std::abs(bi[0] - 0.6) < 1e-12 ||
                        std::abs(bi[1] - 0.3) < 1e-12 || std::abs(bi[1] - 1.5) < 1e-12 || std::abs(bi[1] - 0.6) < 1e-12;
    EXPECT_TRUE(onEdge) << bi.transpose();
  }
  EXPECT_EQ(p.size(), 3 * 12 + 3 * 9); // the two 0.3-thick arms of the L: 3 x 12 and 3 x 9 lattice sites
}

TEST(GeometryTest, CsvWallParticlesCarryTheBoundaryPointOfTheirNormalAndDistance) {
  // a ring of wall particles outside the circle r = 0.5 (a container), written with the outward normal of the
  // fluid (radial) and the distance to the circle: the boundary point is on the circle
  std::ostringstream csv;
  csv << std::setprecision(17) << "x,y,nx,ny,distance,marker\n";
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * k / 12, r = 0.55;
    csv << 1 + r * std::cos(a) << ',' << 1 + r * std::sin(a) << ',' << 3 * std::cos(a) << ',' << 3 * std::sin(a) << ",0.05,wall\n";
  }
  Case c = makeCase(2, 0.1, {0, 0}, {2, 2});
  Region f;
  f.name = "ring";
  f.type = RegionType::File;
  f.filePath = writeTemp("ring.csv", csv.str());
  f.marker = "wall";
  f.markerId = 1;
  c.geometry.regions = {f};
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_EQ(p.size(), 12);
  for (Index i = 0; i < p.size(); ++i)
    EXPECT_NEAR((p.vector("boundaryPoint").row(i).transpose() - Vec<2>(1, 1)).norm(), 0.5, 1e-12);

  std::vector<UserError> errors;
  readCsvParticles<2>(writeTemp("half.csv", "x,y,nx,distance\n0.5,0.5,1,0.1\n"), {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(std::string(errors[0].what()).find("wall columns need all of nx, ny and distance"), std::string::npos) << errors[0].what();
}

TEST(GeometryTest, VtpWallParticlesCarryTheBoundaryPointOfTheirNormalAndDistance) {
  // the ring of the CSV test as a VTP file with point arrays "normal" and "distance" (ParaView writes these)
  ParticleCloud<2> ring(12);
  auto& n = ring.vector("normal");
  auto& d = ring.scalar("distance");
  for (Index k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * double(k) / 12, r = 0.55;
    ring.setX(k, Vec<2>(1 + r * std::cos(a), 1 + r * std::sin(a)));
    n.row(k) = Vec<2>(3 * std::cos(a), 3 * std::sin(a)).transpose();
    d[k] = 0.05;
    ring.marker[size_t(k)] = 1;
  }
  const std::string path = (fs::temp_directory_path() / "sph_geometry_ring.vtp").string();
  writeVtp<2>(path, ring, {"normal", "distance", "marker"});
  Case c = makeCase(2, 0.1, {0, 0}, {2, 2});
  Region f;
  f.name = "ring";
  f.type = RegionType::File;
  f.filePath = path;
  f.marker = "wall";
  f.markerId = 1;
  c.geometry.regions = {f};
  const ParticleCloud<2> p = buildParticles<2>(c);
  ASSERT_EQ(p.size(), 12);
  EXPECT_FALSE(p.hasVector("normal")); // turned into the boundary point
  for (Index i = 0; i < p.size(); ++i)
    EXPECT_NEAR((p.vector("boundaryPoint").row(i).transpose() - Vec<2>(1, 1)).norm(), 0.5, 1e-12);

  // one of the two arrays alone is refused
  ring.scalars.erase("distance");
  writeVtp<2>(path, ring, {"normal", "marker"});
  std::vector<UserError> errors;
  readParticleFile<2>(path, {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(std::string(errors[0].what()).find("point array 'normal' without 'distance'"), std::string::npos) << errors[0].what();
}
