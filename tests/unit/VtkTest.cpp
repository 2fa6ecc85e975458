// VTK I/O: writeVtp files read back with VTK's own reader (points, arrays, component counts, exact values,
// appended/zlib/UInt64 header), the .pvd collection, and the readVtpParticles round trip and its errors.
#include "sph/formats/VtkWriter.hpp"

#include "../support/UserErrorOf.hpp"

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkType.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  fs::path d = fs::path(SPH_BINARY_DIR) / "test-tmp" / "VtkTest" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Values with full mantissas (1/3, 1/7, ...) so that any loss of precision shows.
template <int D> ParticleCloud<D> makeCloud(Index n) {
  ParticleCloud<D> c(n);
  for (Index i = 0; i < n; ++i) {
    for (int k = 0; k < D; ++k) c.position(i, k) = double(i) / 3.0 + k / 7.0 - 0.5;
    c.volume[i] = 1e-3 * (1.0 + double(i) / 11.0);
    c.marker[size_t(i)] = int(i % 4) - 1;
  }
  auto& p = c.scalar("p");
  auto& u = c.vector("u");
  for (Index i = 0; i < n; ++i) {
    p[i] = std::sin(double(i)) * 1e5;
    for (int k = 0; k < D; ++k) u(i, k) = std::cos(double(i + k)) / 3.0;
  }
  c.scalar("unused").setConstant(7.0); // present but not requested: must not be written
  return c;
}

vtkSmartPointer<vtkPolyData> readWithVtk(const fs::path& p) {
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(p.string().c_str());
  r->Update();
  vtkSmartPointer<vtkPolyData> out = r->GetOutput();
  return out;
}

template <int D> void checkWrittenFile(Index n) {
  const auto dir = freshDir("write" + std::to_string(D) + "D");
  const auto file = dir / "cloud.vtp";
  const auto c = makeCloud<D>(n);
  writeVtp<D>(file.string(), c, {"p", "u"});
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

  // Header: binary appended, zlib, 64-bit headers.
  const std::string text = slurp(file);
  const std::string header = text.substr(0, text.find("<AppendedData"));
  EXPECT_NE(header.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << header;
  EXPECT_NE(header.find("header_type=\"UInt64\""), std::string::npos) << header;
  EXPECT_NE(header.find("format=\"appended\""), std::string::npos) << header;
  EXPECT_EQ(header.find("format=\"ascii\""), std::string::npos);
  EXPECT_EQ(header.find("format=\"binary\""), std::string::npos);
  EXPECT_NE(text.find("<AppendedData encoding=\"raw\">"), std::string::npos);

  auto poly = readWithVtk(file);
  ASSERT_EQ(poly->GetNumberOfPoints(), n);
  EXPECT_EQ(poly->GetNumberOfVerts(), n);
  EXPECT_EQ(poly->GetNumberOfCells(), n);
  for (Index i = 0; i < n; ++i) {
    double x[3];
    poly->GetPoint(i, x);
    for (int k = 0; k < D; ++k) EXPECT_EQ(x[k], c.position(i, k));
    if (D == 2) { EXPECT_EQ(x[2], 0.0); }
  }
  vtkPointData* pd = poly->GetPointData();
  std::vector<std::string> names;
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) names.push_back(pd->GetArrayName(a));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"marker", "p", "u", "volume"}));

  vtkDataArray* marker = pd->GetArray("marker");
  vtkDataArray* volume = pd->GetArray("volume");
  vtkDataArray* p = pd->GetArray("p");
  vtkDataArray* u = pd->GetArray("u");
  ASSERT_TRUE(marker && volume && p && u);
  EXPECT_EQ(marker->GetDataType(), VTK_INT);
  EXPECT_EQ(marker->GetDataTypeSize(), 4);
  EXPECT_EQ(volume->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(p->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(u->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(marker->GetNumberOfComponents(), 1);
  EXPECT_EQ(volume->GetNumberOfComponents(), 1);
  EXPECT_EQ(p->GetNumberOfComponents(), 1);
  EXPECT_EQ(u->GetNumberOfComponents(), 3);
  for (Index i = 0; i < n; ++i) {
    EXPECT_EQ(marker->GetComponent(i, 0), c.marker[size_t(i)]);
    EXPECT_EQ(volume->GetComponent(i, 0), c.volume[i]);
    EXPECT_EQ(p->GetComponent(i, 0), c.scalar("p")[i]);
    for (int k = 0; k < D; ++k) EXPECT_EQ(u->GetComponent(i, k), c.vector("u")(i, k));
    if (D == 2) { EXPECT_EQ(u->GetComponent(i, 2), 0.0); }
  }
}

template <int D> void checkRoundTrip(Index n) {
  const auto dir = freshDir("roundTrip" + std::to_string(D) + "D");
  const auto file = (dir / "cloud.vtp").string();
  const auto c = makeCloud<D>(n);
  writeVtp<D>(file, c, {"u", "p", "marker", "volume", "p"}); // duplicates and built-ins are harmless
  const auto r = readVtpParticles<D>(file);
  ASSERT_EQ(r.size(), n);
  EXPECT_EQ(r.position, c.position);
  EXPECT_EQ(r.volume, c.volume);
  EXPECT_EQ(r.marker, c.marker);
  ASSERT_EQ(r.scalars.size(), 1u);
  ASSERT_EQ(r.vectors.size(), 1u);
  ASSERT_TRUE(r.hasScalar("p"));
  ASSERT_TRUE(r.hasVector("u"));
  EXPECT_EQ(r.scalar("p"), c.scalar("p"));
  EXPECT_EQ(r.vector("u"), c.vector("u"));
}

using sph::test::userErrorOf;

} // namespace

TEST(Vtk, Write2D) { checkWrittenFile<2>(37); }
TEST(Vtk, Write3D) { checkWrittenFile<3>(53); }
TEST(Vtk, RoundTrip2D) { checkRoundTrip<2>(41); }
TEST(Vtk, RoundTrip3D) { checkRoundTrip<3>(29); }

TEST(Vtk, EmptyCloud) {
  const auto dir = freshDir("empty");
  ParticleCloud<3> c(0);
  writeVtp<3>((dir / "e.vtp").string(), c, {});
  const auto r = readVtpParticles<3>((dir / "e.vtp").string());
  EXPECT_EQ(r.size(), 0);
}

TEST(Vtk, UnknownFieldNamesFieldAndListsAvailable) {
  const auto dir = freshDir("unknownField");
  const auto c = makeCloud<2>(5);
  const auto file = dir / "x.vtp";
  const std::string msg = userErrorOf([&] { writeVtp<2>(file.string(), c, {"p", "presure"}); });
  EXPECT_NE(msg.find("'presure'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("available: marker, p, u, unused, volume"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

TEST(Vtk, WriteIntoMissingDirectoryIsUserError) {
  const auto dir = freshDir("missingDir");
  const auto file = (dir / "nope" / "x.vtp").string();
  const std::string msg = userErrorOf([&] { writeVtp<2>(file, makeCloud<2>(3), {}); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
}

TEST(Vtk, ReadErrors) {
  const auto dir = freshDir("readErrors");
  const std::string missing = (dir / "missing.vtp").string();
  std::string msg = userErrorOf([&] { readVtpParticles<2>(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;

  const std::string junk = (dir / "junk.vtp").string();
  std::ofstream(junk) << "this is not a VTK file\n";
  msg = userErrorOf([&] { readVtpParticles<3>(junk); });
  EXPECT_NE(msg.find(junk), std::string::npos) << msg;

  // A 3D cloud read as 2D.
  const std::string f3 = (dir / "cloud3.vtp").string();
  writeVtp<3>(f3, makeCloud<3>(6), {"p"});
  msg = userErrorOf([&] { readVtpParticles<2>(f3); });
  EXPECT_NE(msg.find("dimension mismatch: 3D points in 2D case"), std::string::npos) << msg;

  // A 2D file (z = 0) read as 3D is fine: z = 0, vector z components 0.
  const std::string f2 = (dir / "cloud2.vtp").string();
  const auto c2 = makeCloud<2>(6);
  writeVtp<2>(f2, c2, {"u"});
  const auto r3 = readVtpParticles<3>(f2);
  ASSERT_EQ(r3.size(), 6);
  EXPECT_EQ(r3.position.leftCols(2), c2.position);
  EXPECT_TRUE(r3.position.col(2).isZero(0));
  EXPECT_EQ(r3.vector("u").leftCols(2), c2.vector("u"));
}

TEST(Vtk, SeriesAndPvd) {
  const auto dir = freshDir("series") / "VTK"; // created by the writer
  VtkSeriesWriter<2> w(dir.string(), "flow");
  const auto c = makeCloud<2>(8);
  const std::vector<double> times{0.0, 0.125, 0.1 + 0.2};
  std::vector<std::string> written;
  for (double t : times) written.push_back(w.write(t, c, {"p"}));
  EXPECT_EQ(written.back(), (dir / "flow_000002.vtp").string());
  w.write(1.5, c, {"u"}, 1234);
  for (const char* f : {"flow_000000.vtp", "flow_000001.vtp", "flow_000002.vtp", "flow_001234.vtp", "flow.pvd"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_FALSE(fs::exists(dir / (std::string(f) + ".tmp"))) << f;
  }
  const std::string pvd = slurp(dir / "flow.pvd");
  EXPECT_NE(pvd.find("type=\"Collection\""), std::string::npos) << pvd;
  // Real times, shortest exact representation, in write order.
  const std::vector<std::string> expect{
      "timestep=\"0\" group=\"\" part=\"0\" file=\"flow_000000.vtp\"",
      "timestep=\"0.125\" group=\"\" part=\"0\" file=\"flow_000001.vtp\"",
      "timestep=\"0.30000000000000004\" group=\"\" part=\"0\" file=\"flow_000002.vtp\"",
      "timestep=\"1.5\" group=\"\" part=\"0\" file=\"flow_001234.vtp\""};
  size_t pos = 0;
  for (const auto& e : expect) {
    const size_t q = pvd.find(e, pos);
    ASSERT_NE(q, std::string::npos) << e << "\n" << pvd;
    pos = q + e.size();
  }
  EXPECT_EQ(w.collection().entries().size(), 4u);
  // Each listed file is readable.
  for (const auto& [t, f] : w.collection().entries()) EXPECT_EQ(readVtpParticles<2>((dir / f).string()).size(), 8);
}

TEST(Vtk, PvdCollectionMakesAbsolutePathsRelative) {
  const auto dir = freshDir("pvd");
  PvdCollection pvd(dir.string(), "case");
  pvd.add(2.0, (dir / "a_000000.vtp").string());
  pvd.add(2.5, "b & c.vtp");
  const std::string s = slurp(dir / "case.pvd");
  EXPECT_NE(s.find("timestep=\"2\" group=\"\" part=\"0\" file=\"a_000000.vtp\""), std::string::npos) << s;
  EXPECT_NE(s.find("file=\"b &amp; c.vtp\""), std::string::npos) << s;
  EXPECT_EQ(pvd.path(), (dir / "case.pvd").string());
}

TEST(Vtk, PvdEntriesReadBackAndResume) {
  const auto dir = freshDir("pvdResume");
  VtkSeriesWriter<2> w(dir.string(), "flow");
  const auto c = makeCloud<2>(4);
  for (double t : {0.0, 0.1 + 0.2, 1.0}) w.write(t, c, {"p"});
  const auto entries = readPvdEntries(w.collection().path());
  EXPECT_EQ(entries, w.collection().entries()); // times bit-exact, names as written
  // a restart goes back to the first two entries; the next file is number 2 again
  w.resume(2, {entries[0], entries[1]});
  EXPECT_EQ(readPvdEntries(w.collection().path()).size(), 2u);
  EXPECT_EQ(w.write(0.5, c, {"p"}), (dir / "flow_000002.vtp").string());
  EXPECT_EQ(readPvdEntries(w.collection().path()).back(), (std::pair<double, std::string>{0.5, "flow_000002.vtp"}));
  PvdCollection odd(dir.string(), "odd");
  odd.add(2.5, "b & c.vtp");
  EXPECT_EQ(readPvdEntries(odd.path()).front().second, "b & c.vtp");
  {
    const std::string whole = slurp(odd.path());
    std::ofstream(dir / "cut.pvd") << whole.substr(0, whole.find("</Collection>")); // as if cut off mid-write
    std::ofstream(dir / "bad.pvd") << whole.substr(0, whole.find("file=")) << "\n</VTKFile>\n";
  }
  EXPECT_NE(sph::test::userErrorOf([&] { readPvdEntries((dir / "bad.pvd").string()); }).find("malformed DataSet entry"),
            std::string::npos);
  EXPECT_NE(sph::test::userErrorOf([&] { readPvdEntries((dir / "cut.pvd").string()); }).find("incomplete collection"),
            std::string::npos);
}
