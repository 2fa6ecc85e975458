// VTK output and input of particle clouds (ParaView): .vtp files (XML PolyData, one vertex cell per particle)
// and a .pvd collection listing them with their physical times. A decomposed run writes each output as pieces,
// one .vtp per rank, and a .pvtp (XML PPolyData) listing them, which ParaView opens as one dataset; the .pvd
// lists the .pvtp files.
//
// Files are VTK XML, binary appended (raw), zlib compressed, UInt64 headers. Points are always 3D (z = 0 in
// 2D); vector fields are written with 3 components (z = 0 in 2D) because ParaView expects that. Every file
// also carries the point arrays "marker" (Int32) and "volume". Each file is written to <path>.tmp and then
// renamed, so a crash never leaves a partial file under the final name, and the .pvd only ever lists files
// that were completely written. The VTK headers stay private to libsph.
#pragma once
#include "sph/core/ParticleCloud.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sph {

// Write `cloud` to `path` (.vtp) with the named fields (scalar or vector fields of the cloud; "marker" and
// "volume" are always written, naming them is allowed). An unknown name throws a UserError listing the
// available fields; a write failure throws a UserError naming the path.
template <int D>
void writeVtp(const std::string& path, const ParticleCloud<D>& cloud, const std::vector<std::string>& fields);

// Read a .vtp written by writeVtp (or any VTK XML PolyData of points). Positions from the points (for D = 2
// every z must be 0, else "dimension mismatch: 3D points in 2D case"); "volume" and "marker" from those point
// arrays when present (else 0, the caller fills them); every other point array becomes a scalar field (1
// component) or a vector field (3 components, or D components; in 2D the z component must be 0).
// A missing or unreadable file throws a UserError naming the path. A .pvtp is read as its pieces' particles, piece
// after piece (a decomposed run's globalIndex field gives each one's index in the case).
template <int D> ParticleCloud<D> readVtpParticles(const std::string& path);

// The .pvd collection <vtkDir>/<baseName>.pvd. add() appends an entry and rewrites the whole file
// atomically (tmp + rename). File names are stored relative to vtkDir (absolute paths are made relative).
class PvdCollection {
public:
  PvdCollection(std::string vtkDir, std::string baseName);

  void add(double time, const std::string& vtpFileName);
  // Replace all entries (a restart goes back to the entries of its checkpoint) and rewrite the file.
  void reset(std::vector<std::pair<double, std::string>> entries);

  std::string path() const; // <vtkDir>/<baseName>.pvd
  const std::string& directory() const { return dir_; }
  const std::string& baseName() const { return base_; }
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }

private:
  void rewrite() const;
  std::string dir_, base_;
  std::vector<std::pair<double, std::string>> entries_;
};

// The entries (time, file name as written) of a .pvd collection written by PvdCollection. A missing or
// malformed file throws a UserError naming the path.
std::vector<std::pair<double, std::string>> readPvdEntries(const std::string& path);

// A time series: write() puts <vtkDir>/<baseName>_<step, 6 digits>.vtp and then adds it to
// <vtkDir>/<baseName>.pvd. The directory is created when missing.
template <int D> class VtkSeriesWriter {
public:
  VtkSeriesWriter(std::string vtkDir, std::string baseName);

  // step < 0: use the number of files written so far (0, 1, 2, ...). Returns the path of the .vtp written.
  std::string write(double time, const ParticleCloud<D>& cloud, const std::vector<std::string>& fields,
                    long step = -1);

  // One output of a decomposed run, called by every rank with its own particles (collective): each rank writes
  // <baseName>_<step>_<rank>.vtp; when every rank's piece is written, rank 0 writes <baseName>_<step>.pvtp
  // listing the `ranks` pieces and adds it to the .pvd. allWritten(ok) is the ranks' barrier: true when every
  // rank's piece was written (else every rank throws, the .pvd unchanged). Returns the .pvtp's path.
  std::string writePieces(double time, const ParticleCloud<D>& piece, const std::vector<std::string>& fields, int rank,
                          int ranks, const std::function<bool(bool)>& allWritten);

  const PvdCollection& collection() const { return pvd_; }
  long filesWritten() const { return count_; }
  // Continue a series (restart): the .pvd gets `entries` again and the next file is number `filesWritten`.
  void resume(long filesWritten, std::vector<std::pair<double, std::string>> entries);
  // The same on a rank other than 0 of a decomposed run, which numbers its pieces but keeps no .pvd.
  void resumeNumbering(long filesWritten) { count_ = filesWritten; }

private:
  PvdCollection pvd_;
  long count_ = 0;
};

} // namespace sph
