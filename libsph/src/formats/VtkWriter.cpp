// VTK XML PolyData output/input and .pvd collections (see sph/formats/VtkWriter.hpp).
#include "sph/formats/VtkWriter.hpp"

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkIdTypeArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkXMLPPolyDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

namespace fs = std::filesystem;

namespace sph {

namespace {

// Collects the messages of ErrorEvents of a VTK object (instead of printing them to stderr), each reduced to
// one line: VTK's "ERROR: In <source>, line N\n<Class> (0x...): " prefix is dropped.
class ErrorCatcher : public vtkCommand {
public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    std::string m = data ? static_cast<const char*>(data) : "unknown VTK error";
    if (const size_t p = m.find("): "); p != std::string::npos && m.rfind("ERROR: In ", 0) == 0) m = m.substr(p + 3);
    std::replace(m.begin(), m.end(), '\n', ' ');
    while (!m.empty() && m.back() == ' ') m.pop_back();
    if (!message.empty()) message += "; ";
    message += m;
  }
  std::string message;
};

// While alive, VTK messages that no observer takes (e.g. the XML parser's "no element found ... at line 8")
// are collected here instead of being printed: VTK's logger echoes them to stderr, so its stderr verbosity
// is turned off meanwhile; the previous output window and verbosity are restored afterwards.
class CapturingOutputWindow : public vtkOutputWindow {
public:
  static CapturingOutputWindow* New() { return new CapturingOutputWindow; }
  void DisplayText(const char* text) override {
    if (text) catcher->Execute(nullptr, vtkCommand::ErrorEvent, const_cast<char*>(text));
  }
  vtkNew<ErrorCatcher> catcher;
};
class CaptureVtkOutput {
public:
  CaptureVtkOutput() : previous_(vtkOutputWindow::GetInstance()), verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    vtkOutputWindow::SetInstance(window_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~CaptureVtkOutput() {
    vtkLogger::SetStderrVerbosity(verbosity_);
    vtkOutputWindow::SetInstance(previous_);
  }
  CaptureVtkOutput(const CaptureVtkOutput&) = delete;
  CaptureVtkOutput& operator=(const CaptureVtkOutput&) = delete;
  const std::string& message() const { return window_->catcher->message; }

private:
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkLogger::Verbosity verbosity_;
  vtkNew<CapturingOutputWindow> window_;
};

std::string shortestDouble(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
    case '&': o += "&amp;"; break;
    case '<': o += "&lt;"; break;
    case '>': o += "&gt;"; break;
    case '"': o += "&quot;"; break;
    case '\'': o += "&apos;"; break;
    default: o += c;
    }
  }
  return o;
}

// Rename tmp -> final; on failure remove tmp and throw.
void commit(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw UserError("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

// Write a text file through <path>.tmp and a rename (a crash leaves no partial file under the final name).
void writeTextAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    if (!o) throw UserError("cannot write '" + tmp + "'");
    body(o);
    o.close();
    if (!o) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw UserError("cannot write '" + tmp + "'");
    }
  }
  commit(tmp, path);
}

template <int D> std::string availableFields(const ParticleCloud<D>& c) {
  std::set<std::string> names{"marker", "volume"};
  for (const auto& [k, v] : c.scalars) names.insert(k);
  for (const auto& [k, v] : c.vectors) names.insert(k);
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
template <int D>
void writeVtp(const std::string& path, const ParticleCloud<D>& cloud, const std::vector<std::string>& fields) {
  const Index n = cloud.size();
  SPH_CHECK(cloud.position.rows() == n && Index(cloud.marker.size()) == n, "inconsistent particle cloud");

  // Validate all names before touching the file system.
  std::vector<std::string> names;
  for (const auto& f : fields) {
    if (f == "marker" || f == "volume") continue;
    if (!cloud.hasScalar(f) && !cloud.hasVector(f))
      throw UserError("unknown output field '" + f + "'", "available: " + availableFields(cloud));
    if (std::find(names.begin(), names.end(), f) == names.end()) names.push_back(f);
  }
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw UserError("cannot write '" + path + "': directory '" + parent.string() + "' does not exist");

  vtkNew<vtkDoubleArray> coords;
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(n);
  for (Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) coords->SetTypedComponent(i, k, k < D ? cloud.position(i, k) : 0.0);
  vtkNew<vtkPoints> points;
  points->SetData(coords);

  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (Index i = 0; i <= n; ++i) offsets->SetValue(i, vtkIdType(i));
  for (Index i = 0; i < n; ++i) connectivity->SetValue(i, vtkIdType(i));
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);

  vtkNew<vtkTypeInt32Array> marker;
  marker->SetName("marker");
  marker->SetNumberOfValues(n);
  for (Index i = 0; i < n; ++i) marker->SetValue(i, cloud.marker[size_t(i)]);
  poly->GetPointData()->AddArray(marker);

  vtkNew<vtkDoubleArray> volume;
  volume->SetName("volume");
  volume->SetNumberOfValues(n);
  for (Index i = 0; i < n; ++i) volume->SetValue(i, cloud.volume[i]);
  poly->GetPointData()->AddArray(volume);

  for (const auto& f : names) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(f.c_str());
    if (cloud.hasScalar(f)) {
      const auto& s = cloud.scalar(f);
      SPH_CHECK(s.size() == n, "scalar field '" << f << "' has " << s.size() << " values for " << n << " particles");
      a->SetNumberOfComponents(1);
      a->SetNumberOfTuples(n);
      for (Index i = 0; i < n; ++i) a->SetValue(i, s[i]);
    } else {
      const auto& v = cloud.vector(f);
      SPH_CHECK(v.rows() == n, "vector field '" << f << "' has " << v.rows() << " rows for " << n << " particles");
      a->SetNumberOfComponents(3);
      a->SetNumberOfTuples(n);
      for (Index i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) a->SetTypedComponent(i, k, k < D ? v(i, k) : 0.0);
    }
    poly->GetPointData()->AddArray(a);
  }

  const std::string tmp = path + ".tmp";
  vtkNew<vtkXMLPolyDataWriter> w;
  vtkNew<ErrorCatcher> errors;
  w->AddObserver(vtkCommand::ErrorEvent, errors);
  w->SetInputData(poly);
  w->SetFileName(tmp.c_str());
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetHeaderTypeToUInt64();
  vtkNew<vtkZLibDataCompressor> zlib;
  w->SetCompressor(zlib);
  const int ok = w->Write();
  if (!ok || w->GetErrorCode() != 0 || !errors->message.empty()) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw UserError("cannot write '" + path + "'", errors->message.empty() ? std::string() : errors->message);
  }
  commit(tmp, path);
}

// ---------------------------------------------------------------------------------------------------------
template <int D> ParticleCloud<D> readVtpParticles(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw UserError("cannot read '" + path + "': no such file");
  CaptureVtkOutput captured;
  // a .pvtp (a decomposed run's pieces) is read as the one dataset its pieces make
  const bool pieces = fs::path(path).extension() == ".pvtp";
  vtkNew<vtkXMLPolyDataReader> serial;
  vtkNew<vtkXMLPPolyDataReader> parallel;
  vtkXMLReader* r = pieces ? static_cast<vtkXMLReader*>(parallel) : static_cast<vtkXMLReader*>(serial);
  vtkNew<ErrorCatcher> errors, pipelineErrors; // the executive's "returned failure" adds nothing: not shown
  r->AddObserver(vtkCommand::ErrorEvent, errors);
  r->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipelineErrors);
  if (!r->CanReadFile(path.c_str()))
    throw UserError("cannot read '" + path + "': " +
                    (pieces ? "not a VTK XML parallel PolyData (.pvtp) file" : "not a VTK XML PolyData (.vtp) file"));
  r->SetFileName(path.c_str());
  r->Update();
  vtkPolyData* poly = pieces ? parallel->GetOutput() : serial->GetOutput();
  if (r->GetErrorCode() != 0 || !errors->message.empty() || !captured.message().empty() || !poly) {
    std::string why = captured.message();
    if (!errors->message.empty()) why += (why.empty() ? "" : "; ") + errors->message;
    throw UserError("cannot read '" + path + "'", why.empty() ? "VTK reader failed" : why);
  }

  const Index n = poly->GetNumberOfPoints();
  ParticleCloud<D> c(n);
  for (Index i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    if (D == 2 && p[2] != 0.0)
      throw UserError("cannot read '" + path + "': dimension mismatch: 3D points in 2D case",
                      "point " + std::to_string(i) + " has z = " + shortestDouble(p[2]));
    for (int k = 0; k < D; ++k) c.position(i, k) = p[k];
  }

  vtkPointData* pd = poly->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = pd->GetArray(a);
    if (!arr || !arr->GetName()) continue; // non-numeric or unnamed arrays are not fields
    const std::string name = arr->GetName();
    const int nc = arr->GetNumberOfComponents();
    if (arr->GetNumberOfTuples() != n)
      throw UserError("cannot read '" + path + "': point array '" + name + "' has " +
                      std::to_string(arr->GetNumberOfTuples()) + " tuples for " + std::to_string(n) + " points");
    if (name == "volume" || name == "marker") {
      if (nc != 1)
        throw UserError("cannot read '" + path + "': point array '" + name + "' must have 1 component, has " +
                        std::to_string(nc));
      if (name == "volume")
        for (Index i = 0; i < n; ++i) c.volume[i] = arr->GetComponent(i, 0);
      else
        for (Index i = 0; i < n; ++i) c.marker[size_t(i)] = int(std::lround(arr->GetComponent(i, 0)));
    } else if (nc == 1) {
      auto& s = c.scalar(name);
      for (Index i = 0; i < n; ++i) s[i] = arr->GetComponent(i, 0);
    } else if (nc == 3 || nc == D) {
      auto& v = c.vector(name);
      for (Index i = 0; i < n; ++i) {
        for (int k = 0; k < D; ++k) v(i, k) = arr->GetComponent(i, k);
        if (D == 2 && nc == 3 && arr->GetComponent(i, 2) != 0.0)
          throw UserError("cannot read '" + path + "': dimension mismatch: vector field '" + name +
                          "' has non-zero z components in 2D case");
      }
    } else {
      throw UserError("cannot read '" + path + "': point array '" + name + "' has " + std::to_string(nc) +
                      " components", "fields must have 1 (scalar) or 3 (vector) components");
    }
  }
  return c;
}

// ---------------------------------------------------------------------------------------------------------
PvdCollection::PvdCollection(std::string vtkDir, std::string baseName)
    : dir_(std::move(vtkDir)), base_(std::move(baseName)) {
  if (base_.empty()) throw InternalError("PvdCollection without a base name");
}

std::string PvdCollection::path() const { return (fs::path(dir_) / (base_ + ".pvd")).string(); }

void PvdCollection::add(double time, const std::string& vtpFileName) {
  std::string name = vtpFileName;
  if (fs::path(name).is_absolute()) {
    std::error_code ec;
    const fs::path rel = fs::weakly_canonical(name, ec).lexically_relative(fs::weakly_canonical(fs::absolute(dir_), ec));
    if (!rel.empty()) name = rel.string();
  }
  entries_.emplace_back(time, name);
  try {
    rewrite();
  } catch (...) {
    entries_.pop_back();
    throw;
  }
}

void PvdCollection::reset(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  rewrite();
}

void PvdCollection::rewrite() const {
  writeTextAtomically(path(), [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (const auto& [t, f] : entries_)
      o << "    <DataSet timestep=\"" << shortestDouble(t) << "\" group=\"\" part=\"0\" file=\"" << xmlEscape(f)
        << "\"/>\n";
    o << "  </Collection>\n"
         "</VTKFile>\n";
  });
}

std::vector<std::pair<double, std::string>> readPvdEntries(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw UserError("cannot read '" + path + "': no such file");
  std::vector<std::pair<double, std::string>> entries;
  bool closed = false;
  auto attribute = [](const std::string& line, const std::string& name) -> std::optional<std::string> {
    const auto k = line.find(" " + name + "=\"");
    if (k == std::string::npos) return std::nullopt;
    const auto b = k + name.size() + 3, e = line.find('"', b);
    if (e == std::string::npos) return std::nullopt;
    return line.substr(b, e - b);
  };
  for (std::string line; std::getline(f, line);) {
    if (line.find("</VTKFile>") != std::string::npos) closed = true;
    if (line.find("<DataSet") == std::string::npos) continue;
    const auto t = attribute(line, "timestep"), file = attribute(line, "file");
    double time = 0;
    if (!t || !file || std::from_chars(t->data(), t->data() + t->size(), time).ec != std::errc())
      throw UserError("cannot read '" + path + "': malformed DataSet entry", line);
    std::string name;
    for (size_t i = 0; i < file->size(); ++i) { // undo xmlEscape
      static const std::pair<const char*, char> kEntities[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
      bool replaced = false;
      for (const auto& [ent, ch] : kEntities)
        if (file->compare(i, std::strlen(ent), ent) == 0) { name += ch; i += std::strlen(ent) - 1; replaced = true; break; }
      if (!replaced) name += (*file)[i];
    }
    entries.emplace_back(time, name);
  }
  if (!closed) throw UserError("cannot read '" + path + "': incomplete collection (no </VTKFile>)");
  return entries;
}

// ---------------------------------------------------------------------------------------------------------
template <int D>
VtkSeriesWriter<D>::VtkSeriesWriter(std::string vtkDir, std::string baseName)
    : pvd_(std::move(vtkDir), std::move(baseName)) {
  std::error_code ec;
  fs::create_directories(pvd_.directory(), ec);
  if (ec) throw UserError("cannot create directory '" + pvd_.directory() + "': " + ec.message());
}

template <int D>
std::string VtkSeriesWriter<D>::write(double time, const ParticleCloud<D>& cloud,
                                      const std::vector<std::string>& fields, long step) {
  if (step < 0) step = count_;
  char num[32];
  std::snprintf(num, sizeof num, "%06ld", step);
  const std::string file = pvd_.baseName() + "_" + num + ".vtp";
  const std::string path = (fs::path(pvd_.directory()) / file).string();
  writeVtp<D>(path, cloud, fields);
  pvd_.add(time, file);
  ++count_;
  return path;
}

template <int D>
std::string VtkSeriesWriter<D>::writePieces(double time, const ParticleCloud<D>& piece, const std::vector<std::string>& fields,
                                            int rank, int ranks, const std::function<bool(bool)>& allWritten) {
  char num[32];
  std::snprintf(num, sizeof num, "%06ld", count_);
  const std::string base = pvd_.baseName() + "_" + num;
  auto pieceName = [&](int r) { return base + "_" + std::to_string(r) + ".vtp"; };
  std::string why;
  try {
    writeVtp<D>((fs::path(pvd_.directory()) / pieceName(rank)).string(), piece, fields);
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (!allWritten(why.empty()))
    throw UserError("cannot write the pieces of '" + base + ".pvtp'" + (why.empty() ? std::string(" (on another rank)") : ": " + why));
  ++count_;
  const std::string file = base + ".pvtp", path = (fs::path(pvd_.directory()) / file).string();
  if (rank != 0) return path;
  // the piece's arrays as writeVtp writes them: Float64 points (3 components), marker Int32, every field Float64
  writeTextAtomically(path, [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PPolyData GhostLevel=\"0\">\n"
         "    <PPointData>\n"
         "      <PDataArray type=\"Int32\" Name=\"marker\"/>\n"
         "      <PDataArray type=\"Float64\" Name=\"volume\"/>\n";
    std::vector<std::string> written;
    for (const auto& f : fields)
      if (f != "marker" && f != "volume" && std::find(written.begin(), written.end(), f) == written.end()) {
        written.push_back(f);
        o << "      <PDataArray type=\"Float64\" Name=\"" << xmlEscape(f) << "\" NumberOfComponents=\""
          << (piece.hasVector(f) ? 3 : 1) << "\"/>\n";
      }
    o << "    </PPointData>\n"
         "    <PPoints>\n"
         "      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n"
         "    </PPoints>\n";
    for (int r = 0; r < ranks; ++r) o << "    <Piece Source=\"" << xmlEscape(pieceName(r)) << "\"/>\n";
    o << "  </PPolyData>\n"
         "</VTKFile>\n";
  });
  pvd_.add(time, file);
  return path;
}

template <int D>
void VtkSeriesWriter<D>::resume(long filesWritten, std::vector<std::pair<double, std::string>> entries) {
  pvd_.reset(std::move(entries));
  count_ = filesWritten;
}

template void writeVtp<2>(const std::string&, const ParticleCloud<2>&, const std::vector<std::string>&);
template void writeVtp<3>(const std::string&, const ParticleCloud<3>&, const std::vector<std::string>&);
template ParticleCloud<2> readVtpParticles<2>(const std::string&);
template ParticleCloud<3> readVtpParticles<3>(const std::string&);
template class VtkSeriesWriter<2>;
template class VtkSeriesWriter<3>;

} // namespace sph
