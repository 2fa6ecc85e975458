// Geometry: lattice filling of box regions, file regions, painting order, disorder, domain checks.
#include "sph/core/Names.hpp"
#include "sph/case/Geometry.hpp"

#include "sph/formats/ParticleFile.hpp"
#include "sph/neighbours/CoincidentParticles.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <sstream>

namespace sph {

namespace {

template <int D> Vec<D> toVec(const std::vector<double>& v) {
  Vec<D> out = Vec<D>::Zero();
  for (int k = 0; k < D && size_t(k) < v.size(); ++k) out[k] = v[size_t(k)];
  return out;
}

// Lattice index (x fastest) of linear cell number `cell`.
template <int D> Eigen::Matrix<Index, D, 1> cellIndex(Index cell, const Eigen::Matrix<Index, D, 1>& n) {
  Eigen::Matrix<Index, D, 1> idx;
  for (int k = 0; k < D; ++k) {
    idx[k] = cell % n[k];
    cell /= n[k];
  }
  return idx;
}

// Where a box region puts particles: inside [lo, hi] and, for a shell, outside the hole.
template <int D> struct Footprint {
  Vec<D> lo, hi, holeLo, holeHi;
  bool shell = false;
  bool contains(const Vec<D>& p, double tol) const {
    for (int k = 0; k < D; ++k)
      if (p[k] < lo[k] - tol || p[k] > hi[k] + tol) return false;
    if (!shell) return true;
    for (int k = 0; k < D; ++k)
      if (p[k] <= holeLo[k] + tol || p[k] >= holeHi[k] - tol) return true;
    return false;
  }
};

std::atomic<Index> gParticleLimit{100'000'000};

// ---- shapes: rings (2D), shells (3D) and stacked rings (cylinder) of spacing dx ------------------------------
//
// A ring of radius r carries N = round(2 pi r / dx) particles (at least 1), each of volume 2 pi r dx / N (its
// share of the annulus r +- dx/2); odd rings are turned by half a step so that rings do not line up radially.
// A shell of radius r carries N = round(4 pi r^2 / dx^2) particles on a Fibonacci lattice, each of volume
// 4 pi r^2 dx / N. Filled shapes are rings at R - (k + 1/2) dx; wall layers at R + (k + 1/2) dx (container) or
// R - (k + 1/2) dx (obstacle).

// Radii of the layers of a shape region, innermost first or outermost first (order does not matter).
std::vector<double> layerRadii(const Region& reg, double dx) {
  std::vector<double> r;
  const double R = reg.radius;
  if (reg.type == RegionType::Annulus) {
    const auto n = latticeCells(reg.outer - reg.inner, dx);
    for (Index k = 0; n && k < *n; ++k) r.push_back(reg.inner + (double(k) + 0.5) * dx);
  } else if (reg.layers > 0) { // a wall shape
    for (int k = 0; k < reg.layers; ++k) {
      const double rk = reg.fluidInside ? R + (k + 0.5) * dx : R - (k + 0.5) * dx;
      if (rk > 0) r.push_back(rk);
    }
  } else { // filled
    const auto n = latticeCells(R, dx);
    for (Index k = 0; n && k < *n; ++k) r.push_back(R - (double(k) + 0.5) * dx);
  }
  return r;
}

// Positions and volumes of generated particles.
template <int D> struct ShapePoints {
  std::vector<Vec<D>> x;
  std::vector<double> volume;
};

template <int D> void appendRing(ShapePoints<D>& out, const Vec<D>& centre, double r, double z, double dx, bool turn) {
  const Index n = std::max<Index>(1, Index(std::llround(2 * M_PI * r / dx)));
  const double v = 2 * M_PI * r * dx / double(n) * (D == 3 ? dx : 1.0);
  for (Index j = 0; j < n; ++j) {
    const double a = 2 * M_PI * (double(j) + (turn ? 0.5 : 0.0)) / double(n);
    Vec<D> p = centre;
    p[0] += r * std::cos(a);
    p[1] += r * std::sin(a);
    if constexpr (D == 3) p[2] = z;
    out.x.push_back(p);
    out.volume.push_back(v);
  }
}

template <int D> void appendShell(ShapePoints<D>& out, const Vec<D>& centre, double r, double dx) {
  const Index n = std::max<Index>(1, Index(std::llround(4 * M_PI * r * r / (dx * dx))));
  const double v = 4 * M_PI * r * r * dx / double(n), golden = M_PI * (3 - std::sqrt(5.0));
  for (Index j = 0; j < n; ++j) {
    const double z = 1 - (2 * double(j) + 1) / double(n), rho = std::sqrt(std::max(0.0, 1 - z * z)), a = golden * double(j);
    Vec<D> p = centre;
    p[0] += r * rho * std::cos(a);
    p[1] += r * rho * std::sin(a);
    if constexpr (D == 3) p[2] += r * z;
    out.x.push_back(p);
    out.volume.push_back(v);
  }
}

// ---- polygons (2D): the domain's lattice, clipped ------------------------------------------------------------
//
// A fluid polygon keeps the lattice sites x = domain.min + (i + 1/2) dx inside it; a wall polygon the sites on
// its wall side (outside a container, inside an obstacle) closer to its boundary than `layers` dx. Volume dx^2.

bool insidePolygon(const std::vector<std::vector<double>>& v, double x, double y) { // even-odd rule
  bool in = false;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
    if ((v[i][1] > y) != (v[j][1] > y) && x < (v[j][0] - v[i][0]) * (y - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0]) in = !in;
  return in;
}

// Closest point of the polygon's boundary to (x, y): on an edge, or a corner (behind a convex corner).
Eigen::Vector2d closestOnPolygon(const std::vector<std::vector<double>>& v, const Eigen::Vector2d& p) {
  Eigen::Vector2d best = p;
  double bestD = 1e300;
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d a(v[i][0], v[i][1]), b(v[(i + 1) % v.size()][0], v[(i + 1) % v.size()][1]);
    const Eigen::Vector2d e = b - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d q = a + t * e;
    if ((p - q).squaredNorm() < bestD) { bestD = (p - q).squaredNorm(); best = q; }
  }
  return best;
}

template <int D> ParticleCloud<D> polygonParticles(const Region& reg, const Box<D>& domain, double dx) {
  ParticleCloud<D> out;
  if constexpr (D == 2) {
    const auto& v = reg.vertices;
    const bool wall = reg.layers > 0;
    const double reach = wall ? reg.layers * dx : 0.0;
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const auto& c : v)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], c[size_t(k)]), hi[k] = std::max(hi[k], c[size_t(k)]);
    std::vector<Vec<D>> keep;
    const Index i0 = Index(std::floor((lo[0] - reach - domain.lo[0]) / dx)) - 1, i1 = Index(std::ceil((hi[0] + reach - domain.lo[0]) / dx)) + 1;
    const Index j0 = Index(std::floor((lo[1] - reach - domain.lo[1]) / dx)) - 1, j1 = Index(std::ceil((hi[1] + reach - domain.lo[1]) / dx)) + 1;
    for (Index j = j0; j <= j1; ++j)
      for (Index i = i0; i <= i1; ++i) {
        const Vec<D> p(domain.lo[0] + (double(i) + 0.5) * dx, domain.lo[1] + (double(j) + 0.5) * dx);
        const bool in = insidePolygon(v, p[0], p[1]);
        if (!wall ? in : (in != reg.fluidInside && (closestOnPolygon(v, p) - p).norm() < reach)) keep.push_back(p);
      }
    out.resize(Index(keep.size()));
    for (size_t k = 0; k < keep.size(); ++k) {
      out.setX(Index(k), keep[k]);
      out.volume[Index(k)] = dx * dx;
      out.marker[k] = reg.markerId;
    }
  }
  return out;
}

// The particles of a shape region (rings, shells or stacked rings, or the clipped lattice of a polygon), or an
// error.
template <int D>
ParticleCloud<D> shapeParticles(const Region& reg, const Box<D>& domain, double dx, std::vector<UserError>& errors) {
  if (reg.type == RegionType::Polygon) return polygonParticles<D>(reg, domain, dx);
  ParticleCloud<D> out;
  ShapePoints<D> pts;
  const Vec<D> centre = toVec<D>(reg.centre);
  const bool filled = reg.layers <= 0;
  if (filled && reg.type != RegionType::Annulus && !latticeCells(reg.radius, dx)) {
    errors.emplace_back(reg.whereShape, "radius " + formatNumber(reg.radius) + " is not a multiple of spacing " + formatNumber(dx),
                        "a filled shape is made of rings dx apart");
    return out;
  }
  if (reg.type == RegionType::Annulus && !latticeCells(reg.outer - reg.inner, dx)) {
    errors.emplace_back(reg.whereShape, "annulus width " + formatNumber(reg.outer - reg.inner) + " is not a multiple of spacing " +
                                            formatNumber(dx), "the annulus is made of rings dx apart");
    return out;
  }
  const std::vector<double> radii = layerRadii(reg, dx);
  if (reg.type == RegionType::Sphere) {
    for (double r : radii) appendShell<D>(pts, centre, r, dx);
  } else if (reg.type == RegionType::Cylinder) {
    const auto nz = latticeCells(reg.max[0] - reg.min[0], dx);
    if (!nz) {
      errors.emplace_back(reg.where, "cylinder length " + formatNumber(reg.max[0] - reg.min[0]) + " is not a multiple of spacing " +
                                         formatNumber(dx));
      return out;
    }
    for (Index j = 0; j < *nz; ++j)
      for (size_t k = 0; k < radii.size(); ++k)
        appendRing<D>(pts, centre, radii[k], reg.min[0] + (double(j) + 0.5) * dx, dx, (k + size_t(j)) % 2 == 1);
  } else {
    for (size_t k = 0; k < radii.size(); ++k) appendRing<D>(pts, centre, radii[k], 0.0, dx, k % 2 == 1);
  }
  out.resize(Index(pts.x.size()));
  for (size_t i = 0; i < pts.x.size(); ++i) {
    out.setX(Index(i), pts.x[i]);
    out.volume[Index(i)] = pts.volume[i];
    out.marker[i] = reg.markerId;
  }
  return out;
}

// Closest point of a shape region's surface to x (a circle or cylinder: radial in the plane of the axis).
template <int D> Vec<D> shapeSurfacePoint(const Region& reg, const Vec<D>& x) {
  if constexpr (D == 2)
    if (reg.type == RegionType::Polygon) return closestOnPolygon(reg.vertices, x);
  const Vec<D> c = toVec<D>(reg.centre);
  Vec<D> r = x - c;
  if (reg.type == RegionType::Cylinder) r[D - 1] = 0;
  const double len = r.norm();
  if (!(len > 0)) return x; // on the axis: no direction (not generated: wall layers lie at r >= dx/2)
  Vec<D> b = c + (reg.radius / len) * r;
  if (reg.type == RegionType::Cylinder) b[D - 1] = x[D - 1];
  return b;
}

// "(0.05, 0.15)"
template <int D> std::string formatPoint(const Vec<D>& p) {
  std::string s = "(";
  for (int k = 0; k < D; ++k) s += (k ? ", " : "") + formatNumber(p[k]);
  return s + ")";
}

} // namespace

Index particleLimit() { return gParticleLimit.load(); }
void setParticleLimit(Index limit) { gParticleLimit.store(limit); }

std::optional<Index> latticeCells(double length, double dx) {
  if (!(dx > 0) || !std::isfinite(length)) return std::nullopt;
  const double q = length / dx;
  const double n = std::nearbyint(q);
  if (n < 1 || std::abs(q - n) > 1e-6) return std::nullopt;
  return Index(n);
}

template <int D>
ParticleCloud<D> latticeBox(const Vec<D>& lo, const Eigen::Matrix<Index, D, 1>& n, double dx, int marker) {
  const Index total = n.prod();
  ParticleCloud<D> c(total);
  const double v = std::pow(dx, D);
  for (Index cell = 0; cell < total; ++cell) {
    const auto idx = cellIndex<D>(cell, n);
    Vec<D> p;
    for (int k = 0; k < D; ++k) p[k] = lo[k] + (double(idx[k]) + 0.5) * dx;
    c.setX(cell, p);
    c.volume[cell] = v;
    c.marker[size_t(cell)] = marker;
  }
  return c;
}

template <int D> Box<D> domainBox(const Case& c) {
  Box<D> b;
  b.lo = toVec<D>(c.geometry.domainMin);
  b.hi = toVec<D>(c.geometry.domainMax);
  for (int k = 0; k < D && size_t(k) < c.geometry.periodic.size(); ++k) b.periodic[size_t(k)] = c.geometry.periodic[size_t(k)];
  return b;
}

std::map<std::string, Marker> markerTable(const Case& c) {
  std::map<std::string, Marker> t;
  for (const auto& m : c.geometry.markers) t.emplace(m.name, m);
  return t;
}

const Marker* markerById(const Case& c, int id) {
  for (const auto& m : c.geometry.markers)
    if (m.id == id) return &m;
  return nullptr;
}

template <int D> ParticleCloud<D> buildParticles(const Case& c, std::vector<UserError>& errors) {
  SPH_CHECK(c.dimension() == D, "buildParticles<" << D << "> called for a " << c.dimension() << "-dimensional case");
  const GeometrySettings& g = c.geometry;
  const double dx = g.spacing;
  const double tol = 1e-9 * dx;
  const Box<D> domain = domainBox<D>(c);
  const size_t errorsBefore = errors.size();

  std::map<std::string, int> markerIds;
  for (const auto& m : g.markers) markerIds[m.name] = m.id;

  std::vector<Vec<D>> site, pos; // undisturbed lattice site (for painting) and final position
  std::vector<double> vol;
  std::vector<int> mark;
  std::vector<int> regionOf, lineOf; // per particle: its region and (file regions) its CSV line, for messages
  std::vector<std::optional<Vec<D>>> fileBoundary; // per particle: the boundary point its file gives, if any

  for (size_t r = 0; r < g.regions.size(); ++r) {
    const Region& reg = g.regions[r];
    // The domain is the fluid region; its non-periodic faces are walls, and wall particles (non-fluid markers)
    // sit in layers outside it, so only fluid regions must lie inside.
    bool fluidRegion = true;
    for (const auto& m : g.markers)
      if (m.name == reg.marker) fluidRegion = m.isFluid();
    ParticleCloud<D> part;
    std::vector<int> partLines;
    std::optional<Footprint<D>> footprint;
    if (reg.type == RegionType::Box) {
      const Vec<D> lo = toVec<D>(reg.min), hi = toVec<D>(reg.max);
      Eigen::Matrix<Index, D, 1> n;
      bool ok = true;
      // Count first (as a double: the product may not fit an integer), so a huge lattice is refused unbuilt.
      double count = 1;
      for (int k = 0; k < D; ++k) count *= std::max(1.0, std::floor((hi[k] - lo[k]) / dx + 0.5));
      if (!(count + double(site.size()) <= double(particleLimit()))) {
        errors.emplace_back(reg.where, "region '" + reg.name + "' would make the geometry " +
                                           formatNumber(count + double(site.size())) + " particles at spacing " +
                                           formatNumber(dx) + ", more than the limit of " + std::to_string(particleLimit()),
                            "check geometry.spacing and the box size");
        break;
      }
      for (int k = 0; k < D; ++k) {
        const auto cells = latticeCells(hi[k] - lo[k], dx);
        if (!cells) {
          errors.emplace_back(reg.whereMax, "box length " + formatNumber(hi[k] - lo[k]) + " is not a multiple of spacing " +
                                                formatNumber(dx));
          ok = false;
          break;
        }
        n[k] = *cells;
      }
      for (int k = 0; k < D && ok && fluidRegion; ++k) {
        if (lo[k] < domain.lo[k] - tol) {
          errors.emplace_back(reg.whereMin, "region '" + reg.name + "' extends outside the domain: min[" + std::to_string(k) +
                                                "] = " + formatNumber(lo[k]) + " < domain.min[" + std::to_string(k) +
                                                "] = " + formatNumber(domain.lo[k]));
          ok = false;
        } else if (hi[k] > domain.hi[k] + tol) {
          errors.emplace_back(reg.whereMax, "region '" + reg.name + "' extends outside the domain: max[" + std::to_string(k) +
                                                "] = " + formatNumber(hi[k]) + " > domain.max[" + std::to_string(k) +
                                                "] = " + formatNumber(domain.hi[k]));
          ok = false;
        }
      }
      if (!ok) continue;
      ParticleCloud<D> full = latticeBox<D>(lo, n, dx, reg.markerId);
      Footprint<D> fp{lo, hi, lo, hi, reg.layers > 0};
      if (reg.layers > 0) {
        std::vector<Index> keep;
        for (Index i = 0; i < full.size(); ++i) {
          const auto idx = cellIndex<D>(i, n);
          for (int k = 0; k < D; ++k)
            if (!domain.periodic[size_t(k)] && (idx[k] < reg.layers || idx[k] >= n[k] - reg.layers)) {
              keep.push_back(i);
              break;
            }
        }
        part.resize(Index(keep.size()));
        for (size_t j = 0; j < keep.size(); ++j) {
          part.setX(Index(j), full.x(keep[j]));
          part.volume[Index(j)] = full.volume[keep[j]];
          part.marker[j] = full.marker[size_t(keep[j])];
        }
        for (int k = 0; k < D; ++k)
          if (!domain.periodic[size_t(k)]) {
            fp.holeLo[k] = lo[k] + reg.layers * dx;
            fp.holeHi[k] = hi[k] - reg.layers * dx;
          } else {
            fp.holeLo[k] = lo[k] - 2 * tol; // a periodic direction has no faces: never "outside the hole"
            fp.holeHi[k] = hi[k] + 2 * tol;
          }
      } else {
        part = std::move(full);
      }
      footprint = fp;
    } else if (reg.type != RegionType::File) {
      const size_t before = errors.size();
      part = shapeParticles<D>(reg, domain, dx, errors);
      if (errors.size() != before) continue;
      if (fluidRegion) {
        bool inside = true;
        for (Index i = 0; i < part.size() && inside; ++i)
          for (int k = 0; k < D; ++k)
            if (part.x(i)[k] < domain.lo[k] - tol || part.x(i)[k] > domain.hi[k] + tol) inside = false;
        if (!inside) {
          errors.emplace_back(reg.where, "region '" + reg.name + "' extends outside the domain box", "enlarge geometry.domain");
          continue;
        }
      }
      if (!(double(part.size()) + double(site.size()) <= double(particleLimit()))) {
        errors.emplace_back(reg.where, "region '" + reg.name + "' would make the geometry more than the limit of " +
                                           std::to_string(particleLimit()) + " particles", "check geometry.spacing");
        break;
      }
    } else {
      ParticleFileOptions opt;
      opt.defaultVolume = std::pow(dx, D);
      opt.defaultMarker = reg.markerId;
      opt.markers = markerIds;
      opt.lo = g.domainMin;
      opt.hi = g.domainMax;
      opt.key = reg.whereFile.key;
      const size_t before = errors.size();
      part = readParticleFile<D>(reg.filePath, opt, errors, &partLines);
      if (errors.size() != before) continue;
      if (!(double(part.size()) + double(site.size()) <= double(particleLimit()))) {
        errors.emplace_back(reg.whereFile, "region '" + reg.name + "' would make the geometry " +
                                               std::to_string(part.size() + Index(site.size())) +
                                               " particles, more than the limit of " + std::to_string(particleLimit()));
        break;
      }
    }

    // Paint: this box region replaces earlier particles on its footprint.
    if (footprint) {
      size_t w = 0;
      for (size_t i = 0; i < site.size(); ++i) {
        if (footprint->contains(site[i], tol)) continue;
        site[w] = site[i];
        pos[w] = pos[i];
        vol[w] = vol[i];
        mark[w] = mark[i];
        regionOf[w] = regionOf[i];
        lineOf[w] = lineOf[i];
        fileBoundary[w] = fileBoundary[i];
        ++w;
      }
      site.resize(w);
      pos.resize(w);
      vol.resize(w);
      mark.resize(w);
      regionOf.resize(w);
      lineOf.resize(w);
      fileBoundary.resize(w);
    }

    std::mt19937_64 rng(reg.disorder ? reg.disorder->seed : 0);
    const double amp = reg.disorder ? reg.disorder->epsilon * dx : 0.0;
    std::uniform_real_distribution<double> shift(-amp, amp);
    for (Index i = 0; i < part.size(); ++i) {
      const Vec<D> s = part.x(i);
      Vec<D> p = s;
      if (amp > 0)
        for (int k = 0; k < D; ++k) p[k] += shift(rng);
      site.push_back(s);
      pos.push_back(p);
      vol.push_back(part.volume[i]);
      mark.push_back(part.marker[size_t(i)]);
      regionOf.push_back(int(r));
      lineOf.push_back(size_t(i) < partLines.size() ? partLines[size_t(i)] : 0);
      fileBoundary.push_back(part.hasVector("boundaryPoint") ? std::optional<Vec<D>>(part.vector("boundaryPoint").row(i).transpose())
                                                             : std::nullopt);
    }
  }

  // Coincident particles: reported at the later one (its CSV line, or its region), naming the earlier one.
  if (errors.size() == errorsBefore) {
    const size_t maxReported = 20;
    const auto pairs = findCoincidentParticles<D>(pos, domain, coincidenceTolerance() * dx, maxReported + 1);
    for (size_t q = 0; q < pairs.size() && q < maxReported; ++q) {
      const size_t a = size_t(pairs[q].earlier), b = size_t(pairs[q].later);
      const Region& ra = g.regions[size_t(regionOf[a])];
      const Region& rb = g.regions[size_t(regionOf[b])];
      ErrorLocation where = rb.where;
      if (rb.type == RegionType::File) where = ErrorLocation{rb.filePath, lineOf[b], lineOf[b] > 0 ? 1 : 0, rb.whereFile.key};
      std::string other;
      if (ra.type == RegionType::File && lineOf[a] > 0)
        other = regionOf[a] == regionOf[b] ? "the particle on line " + std::to_string(lineOf[a])
                                           : "line " + std::to_string(lineOf[a]) + " of region '" + ra.name + "'";
      else other = "a particle of region '" + ra.name + "'";
      errors.emplace_back(where, "particle " + formatPoint<D>(pos[b]) + " coincides with " + other + ": distance " +
                                     formatNumber(pairs[q].distance) + " < " + formatNumber(coincidenceTolerance()) + " dx",
                          "remove one of the two");
    }
    if (pairs.size() > maxReported)
      errors.emplace_back(g.where, "more coincident particles, stopping after " + std::to_string(maxReported));
  }

  if (site.empty() && errors.size() == errorsBefore)
    errors.emplace_back(g.where, "empty geometry: the regions produce no particles");

  ParticleCloud<D> cloud(Index(site.size()));
  for (size_t i = 0; i < site.size(); ++i) {
    cloud.setX(Index(i), pos[i]);
    cloud.volume[Index(i)] = vol[i];
    cloud.marker[i] = mark[i];
  }
  // Wall particles carry the closest point of the boundary surface: of their shape, or (box and file regions)
  // of the domain box's non-periodic faces. Fluid particles carry their own position.
  std::map<int, bool> wallId;
  for (const auto& m : g.markers) wallId[m.id] = !m.isFluid();
  bool anyWall = false;
  for (int m : mark) anyWall = anyWall || wallId[m];
  if (anyWall) {
    auto& bp = cloud.vector("boundaryPoint");
    for (size_t i = 0; i < site.size(); ++i) {
      Vec<D> b = pos[i];
      const Region& reg = g.regions[size_t(regionOf[i])];
      if (wallId[mark[i]]) {
        if (fileBoundary[i]) b = *fileBoundary[i]; // the file's normal and distance
        else if (reg.type != RegionType::Box && reg.type != RegionType::File) b = shapeSurfacePoint<D>(reg, pos[i]);
        else
          for (int k = 0; k < D; ++k)
            if (!domain.periodic[size_t(k)]) b[k] = std::clamp(b[k], domain.lo[k], domain.hi[k]);
      }
      bp.row(Index(i)) = b.transpose();
    }
  }
  return cloud;
}

template <int D> ParticleCloud<D> buildParticles(const Case& c) {
  std::vector<UserError> errors;
  ParticleCloud<D> cloud = buildParticles<D>(c, errors);
  if (!errors.empty()) throw UserErrors(std::move(errors));
  return cloud;
}

#define SPH_INSTANTIATE_GEOMETRY(D)                                                                           \
  template ParticleCloud<D> buildParticles<D>(const Case&);                                                   \
  template ParticleCloud<D> buildParticles<D>(const Case&, std::vector<UserError>&);                          \
  template Box<D> domainBox<D>(const Case&);                                                                  \
  template ParticleCloud<D> latticeBox<D>(const Vec<D>&, const Eigen::Matrix<Index, D, 1>&, double, int);
SPH_INSTANTIATE_GEOMETRY(2)
SPH_INSTANTIATE_GEOMETRY(3)
#undef SPH_INSTANTIATE_GEOMETRY

} // namespace sph
