// ParticleFile: CSV particle reader with located errors; extension dispatch (.csv here, .vtp via VtkWriter).
#include "sph/core/Names.hpp"
#include "sph/formats/ParticleFile.hpp"

#include "sph/formats/VtkWriter.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sph {

namespace {

struct Field {
  std::string text;
  int column; // 1-based
};

std::vector<Field> splitCsv(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    size_t b = start, e = end;
    while (b < e && std::isspace(static_cast<unsigned char>(line[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(line[e - 1]))) --e;
    out.push_back({line.substr(b, e - b), int(b) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool isBlankOrComment(const std::string& line) {
  const auto p = line.find_first_not_of(" \t");
  return p == std::string::npos || line[p] == '#';
}

// 0: ok, 1: not a number, 2: not finite.
int toDouble(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != e || b == e) return 1;
  return std::isfinite(v) ? 0 : 2;
}

bool toInt(const std::string& s, long long& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

} // namespace

template <int D>
ParticleCloud<D> readCsvParticles(const std::string& path, const ParticleFileOptions& opt, std::vector<UserError>& errors,
                                  std::vector<int>* lines) {
  ParticleCloud<D> cloud;
  if (lines) lines->clear();
  const size_t before = errors.size();
  auto fail = [&](int line, int col, const std::string& msg, const std::string& hint = {}) {
    if (errors.size() - before == opt.maxErrors) {
      errors.emplace_back(ErrorLocation{path, line, col, opt.key}, "too many errors, stopping");
      return;
    }
    if (errors.size() - before > opt.maxErrors) return;
    errors.emplace_back(ErrorLocation{path, line, col, opt.key}, msg, hint);
  };
  auto full = [&] { return errors.size() - before > opt.maxErrors; };

  std::ifstream in(path);
  if (!in) {
    errors.emplace_back(ErrorLocation{path, 0, 0, opt.key}, "cannot read particle file");
    return cloud;
  }
  std::string line;
  if (!std::getline(in, line)) {
    fail(1, 1, "empty file, expected a header line such as 'x,y" + std::string(D == 3 ? ",z" : "") + "'");
    return cloud;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();

  // Header.
  const char* axes[3] = {"x", "y", "z"};
  std::vector<std::string> valid{"x", "y"};
  if (D == 3) valid.push_back("z");
  valid.push_back("volume");
  valid.push_back("marker");
  const char* normals[3] = {"nx", "ny", "nz"};
  int axisCol[3] = {-1, -1, -1}, volumeCol = -1, markerCol = -1, normalCol[3] = {-1, -1, -1}, distanceCol = -1;
  const std::vector<Field> header = splitCsv(line);
  bool headerOk = true;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c].text;
    int* slot = nullptr;
    for (int k = 0; k < D; ++k)
      if (h == axes[k]) slot = &axisCol[k];
    if (h == "volume") slot = &volumeCol;
    if (h == "marker") slot = &markerCol;
    for (int k = 0; k < D; ++k)
      if (h == normals[k]) slot = &normalCol[k];
    if (h == "distance") slot = &distanceCol;
    if (!slot) {
      headerOk = false;
      if (D == 2 && h == "z")
        fail(1, header[c].column, "dimension mismatch: the file has a column 'z' but the case is 2-dimensional");
      else fail(1, header[c].column, "unknown column '" + h + "'",
                "valid: x, y" + std::string(D == 3 ? ", z" : "") + ", volume, marker, nx, ny" + std::string(D == 3 ? ", nz" : "") +
                    ", distance");
      continue;
    }
    if (*slot >= 0) {
      headerOk = false;
      fail(1, header[c].column, "duplicate column '" + h + "'");
      continue;
    }
    *slot = int(c);
  }
  for (int k = 0; k < D; ++k)
    if (axisCol[k] < 0) {
      headerOk = false;
      fail(1, 1, std::string("missing column '") + axes[k] + "'" +
                     (k == 2 ? " (dimension mismatch: the case is 3-dimensional)" : ""));
    }
  // Wall geometry: the outward normal of the fluid (from the boundary into the wall) and the distance to the
  // boundary, all or none: the particle's closest boundary point is x - distance n / |n|.
  const bool anyWallColumn = distanceCol >= 0 || std::any_of(normalCol, normalCol + D, [](int c) { return c >= 0; });
  const bool wallColumns = distanceCol >= 0 && std::all_of(normalCol, normalCol + D, [](int c) { return c >= 0; });
  if (anyWallColumn && !wallColumns) {
    headerOk = false;
    fail(1, 1, std::string("wall columns need all of nx, ny") + (D == 3 ? ", nz" : "") + " and distance",
         "the outward normal of the fluid and the distance to the boundary surface");
  }
  if (!headerOk) return cloud;

  std::vector<Vec<D>> pos, boundary;
  std::vector<double> vol;
  std::vector<int> mark;
  int lineNo = 1;
  while (!full() && std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (isBlankOrComment(line)) continue;
    const std::vector<Field> f = splitCsv(line);
    if (f.size() != header.size()) {
      fail(lineNo, 1, "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
      continue;
    }
    bool ok = true;
    auto number = [&](int col, const char* name, double& v) {
      const int r = toDouble(f[size_t(col)].text, v);
      if (r == 0) return true;
      ok = false;
      if (r == 2)
        fail(lineNo, f[size_t(col)].column, "non-finite value '" + f[size_t(col)].text + "' in column '" + name + "'");
      else fail(lineNo, f[size_t(col)].column, "expected a number in column '" + std::string(name) + "', got '" +
                                                    f[size_t(col)].text + "'");
      return false;
    };
    Vec<D> p = Vec<D>::Zero();
    for (int k = 0; k < D; ++k) number(axisCol[k], axes[k], p[k]);
    double v = opt.defaultVolume;
    if (volumeCol >= 0 && number(volumeCol, "volume", v) && !(v > 0)) {
      ok = false;
      fail(lineNo, f[size_t(volumeCol)].column, "volume must be > 0, got " + f[size_t(volumeCol)].text);
    }
    int m = opt.defaultMarker;
    if (markerCol >= 0) {
      const Field& mf = f[size_t(markerCol)];
      long long id;
      if (toInt(mf.text, id)) {
        m = int(id);
        const bool known = opt.markers.empty() ||
                           std::any_of(opt.markers.begin(), opt.markers.end(), [&](auto& kv) { return kv.second == m; });
        if (!known) {
          ok = false;
          fail(lineNo, mf.column, "marker id " + mf.text + " is not defined");
        }
      } else if (auto it = opt.markers.find(mf.text); it != opt.markers.end()) {
        m = it->second;
      } else {
        ok = false;
        std::string names;
        for (auto& kv : opt.markers) names += (names.empty() ? "" : ", ") + kv.first;
        fail(lineNo, mf.column, "marker '" + mf.text + "' is not defined", names.empty() ? "" : "valid: " + names);
      }
    }
    Vec<D> b = p;
    if (wallColumns) {
      Vec<D> n;
      double dist = 0;
      for (int k = 0; k < D; ++k) number(normalCol[k], normals[k], n[k]);
      if (number(distanceCol, "distance", dist) && !(dist >= 0)) {
        ok = false;
        fail(lineNo, f[size_t(distanceCol)].column, "distance must be >= 0, got " + f[size_t(distanceCol)].text);
      }
      if (ok && !(n.norm() > 0)) {
        ok = false;
        fail(lineNo, f[size_t(normalCol[0])].column, "the normal (nx, ny" + std::string(D == 3 ? ", nz" : "") + ") is zero");
      }
      if (ok) b = p - dist * n.normalized();
    }
    if (ok && !opt.lo.empty()) {
      for (int k = 0; k < D; ++k)
        if (p[k] < opt.lo[size_t(k)] || p[k] > opt.hi[size_t(k)]) {
          ok = false;
          fail(lineNo, f[size_t(axisCol[k])].column,
               std::string("particle outside the domain: ") + axes[k] + " = " + f[size_t(axisCol[k])].text +
                   " not in [" + formatNumber(opt.lo[size_t(k)]) + ", " + formatNumber(opt.hi[size_t(k)]) + "]");
          break;
        }
    }
    if (!ok) continue;
    pos.push_back(p);
    boundary.push_back(b);
    vol.push_back(v);
    mark.push_back(m);
    if (lines) lines->push_back(lineNo);
  }
  cloud.resize(Index(pos.size()));
  for (size_t i = 0; i < pos.size(); ++i) {
    cloud.setX(Index(i), pos[i]);
    cloud.volume[Index(i)] = vol[i];
    cloud.marker[i] = mark[i];
  }
  if (wallColumns) {
    auto& bp = cloud.vector("boundaryPoint");
    for (size_t i = 0; i < pos.size(); ++i) bp.row(Index(i)) = boundary[i].transpose();
  }
  return cloud;
}

template <int D> ParticleCloud<D> readCsvParticles(const std::string& path, const ParticleFileOptions& options) {
  std::vector<UserError> errors;
  ParticleCloud<D> c = readCsvParticles<D>(path, options, errors, nullptr);
  if (!errors.empty()) throw UserErrors(std::move(errors));
  return c;
}

// VTP via the VTK reader (sph/formats/VtkWriter.hpp); then the same defaults and checks as for CSV. The reader
// reports volume/marker 0 when the arrays are absent: zero volumes get the default volume, and a file
// whose markers are all 0 gets the default marker.
template <int D>
ParticleCloud<D> readVtpWithOptions(const std::string& path, const ParticleFileOptions& opt, std::vector<UserError>& errors) {
  ParticleCloud<D> c;
  try {
    c = readVtpParticles<D>(path);
  } catch (const UserError& e) {
    errors.emplace_back(ErrorLocation{path, 0, 0, opt.key}, e.message(), e.hint());
    return {};
  }
  if (std::all_of(c.marker.begin(), c.marker.end(), [](int m) { return m == 0; }))
    std::fill(c.marker.begin(), c.marker.end(), opt.defaultMarker);
  const size_t before = errors.size();
  auto fail = [&](Index i, const std::string& msg) {
    if (errors.size() - before < opt.maxErrors)
      errors.emplace_back(ErrorLocation{path, 0, 0, opt.key}, "point " + std::to_string(i) + ": " + msg);
  };
  // Wall geometry as in a CSV file: point arrays "normal" (the outward normal of the fluid) and "distance" (to the
  // boundary surface), both or neither, give the field boundaryPoint = x - distance n / |n|.
  if (c.hasVector("normal") != c.hasScalar("distance")) {
    errors.emplace_back(ErrorLocation{path, 0, 0, opt.key},
                        std::string("point array '") + (c.hasVector("normal") ? "normal" : "distance") + "' without '" +
                            (c.hasVector("normal") ? "distance" : "normal") + "'",
                        "wall particles need both: the outward normal of the fluid and the distance to the boundary");
    return {};
  }
  if (c.hasVector("normal")) {
    const auto n = c.vector("normal");
    const auto dist = c.scalar("distance");
    auto& bp = c.vector("boundaryPoint");
    for (Index i = 0; i < c.size(); ++i) {
      const double len = n.row(i).norm();
      if (!(dist[i] >= 0) || !std::isfinite(dist[i])) fail(i, "distance must be >= 0, got " + formatNumber(dist[i]));
      else if (!(len > 0) || !std::isfinite(len)) fail(i, "the normal is zero or not finite");
      else bp.row(i) = c.position.row(i) - dist[i] / len * n.row(i);
    }
    c.vectors.erase("normal");
    c.scalars.erase("distance");
  }
  for (Index i = 0; i < c.size(); ++i) {
    if (c.volume[i] == 0.0) c.volume[i] = opt.defaultVolume;
    if (!(c.volume[i] > 0) || !std::isfinite(c.volume[i])) fail(i, "volume must be > 0, got " + formatNumber(c.volume[i]));
    const int m = c.marker[size_t(i)];
    if (!opt.markers.empty() &&
        std::none_of(opt.markers.begin(), opt.markers.end(), [&](auto& kv) { return kv.second == m; }))
      fail(i, "marker id " + std::to_string(m) + " is not defined");
    for (int k = 0; k < D; ++k) {
      const double x = c.position(i, k);
      if (!std::isfinite(x)) fail(i, "non-finite coordinate");
      else if (!opt.lo.empty() && (x < opt.lo[size_t(k)] || x > opt.hi[size_t(k)]))
        fail(i, std::string("particle outside the domain: ") + "xyz"[k] + " = " + formatNumber(x) + " not in [" +
                    formatNumber(opt.lo[size_t(k)]) + ", " + formatNumber(opt.hi[size_t(k)]) + "]");
    }
  }
  return c;
}

template <int D>
ParticleCloud<D> readParticleFile(const std::string& path, const ParticleFileOptions& options,
                                  std::vector<UserError>& errors, std::vector<int>* lines) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  if (lines) lines->clear();
  if (ext == ".csv") return readCsvParticles<D>(path, options, errors, lines);
  if (ext == ".vtp") {
    ParticleCloud<D> c = readVtpWithOptions<D>(path, options, errors);
    if (lines) lines->assign(size_t(c.size()), 0);
    return c;
  }
  errors.emplace_back(ErrorLocation{path, 0, 0, options.key}, "unsupported particle file type '" + ext + "'",
                      "valid: .csv, .vtp");
  return {};
}

#define SPH_INSTANTIATE_PARTICLE_FILE(D)                                                                      \
  template ParticleCloud<D> readCsvParticles<D>(const std::string&, const ParticleFileOptions&,                \
                                                std::vector<UserError>&, std::vector<int>*);                 \
  template ParticleCloud<D> readCsvParticles<D>(const std::string&, const ParticleFileOptions&);               \
  template ParticleCloud<D> readParticleFile<D>(const std::string&, const ParticleFileOptions&,                \
                                                std::vector<UserError>&, std::vector<int>*);
SPH_INSTANTIATE_PARTICLE_FILE(2)
SPH_INSTANTIATE_PARTICLE_FILE(3)
#undef SPH_INSTANTIATE_PARTICLE_FILE

} // namespace sph
