// ParticleFile: read particles from a CSV (or, by dispatch, VTP) file for geometry file regions.
//
// Format: a header line naming the columns, then one particle per line, comma separated. Columns (any
// order, exact names): x, y, z (z only and always in 3D), optional volume (> 0; default = options value),
// optional marker (an integer id or a marker name; default = options value), and for wall particles optionally
// nx, ny[, nz] and distance together: the outward normal of the fluid at the closest boundary point and the
// distance to it, stored as the vector field "boundaryPoint" = x - distance n / |n|. Blank lines and lines starting
// with '#' after the header are skipped. Every problem (unknown/missing/duplicate column, wrong field count,
// non-number, NaN/inf, particle outside the bounds, unknown marker) is a UserError at `file:line:col`.
#pragma once
#include "sph/core/Error.hpp"
#include "sph/core/ParticleCloud.hpp"

#include <map>
#include <string>
#include <vector>

namespace sph {

struct ParticleFileOptions {
  double defaultVolume = 1.0;
  int defaultMarker = 0;
  std::map<std::string, int> markers; // valid marker names -> ids (empty: any integer id accepted)
  std::vector<double> lo, hi;         // if non-empty: every particle must lie in [lo, hi]
  std::string key;                    // key path to mention in errors (e.g. "geometry.regions[1].file")
  size_t maxErrors = 20;              // stop collecting after this many errors in one file
};

// Read a CSV particle file; errors are appended to `errors` (the returned cloud is then partial). If `lines`
// is given, it receives the 1-based file line of each particle (for later located messages).
template <int D>
ParticleCloud<D> readCsvParticles(const std::string& path, const ParticleFileOptions& options,
                                  std::vector<UserError>& errors, std::vector<int>* lines = nullptr);
// Same, throwing sph::UserErrors.
template <int D> ParticleCloud<D> readCsvParticles(const std::string& path, const ParticleFileOptions& options = {});

// Dispatch on the extension: .csv -> readCsvParticles, .vtp -> readVtpParticles (sph/formats/VtkWriter.hpp) with
// the same defaults and checks (a VTP file without volume/marker arrays gets the option defaults; its point arrays
// "normal" (3 components) and "distance" stand for the CSV wall columns nx, ny[, nz] and distance). `lines`
// (optional) receives each particle's CSV line, or 0 for VTP points (which have no line).
template <int D>
ParticleCloud<D> readParticleFile(const std::string& path, const ParticleFileOptions& options,
                                  std::vector<UserError>& errors, std::vector<int>* lines = nullptr);

} // namespace sph
