// AccuracyStudy: the seed's operator accuracy test as a library function (used by sphVerify and the tests).
//
// Field phi = sin(pi x) sin(pi y) [sin(pi z)] on [0,2]^D (lap phi = -D pi^2 phi, second derivatives analytic), or
// any StudyField (sph/verify/StudyField.hpp).
// Cloud: cell-centred n^D lattice, dx = 2/n, optional uniform disorder +-eps dx (seeded). Modes:
//   truncated — particles only inside [0,2]^D (edge particles have a truncated support);
//   padded    — the lattice extends one support radius beyond [0,2]^D; errors are measured inside only.
// Regions: "all" (every measured particle) and "interior" (farther than three support radii from the edge).
#pragma once
#include "sph/plugin/Registry.hpp"
#include "sph/verify/StudyField.hpp"

#include <string>
#include <vector>

namespace sph {

struct StudyCase {
  int dim = 2;
  Index n = 40;
  double eps = 0.0;
  std::uint64_t seed = 1;
  KernelType kernel = KernelType::WendlandC2;
  double hOverDx = 1.3;
  bool padded = false;
  NeighbourBackend backend = NeighbourBackend::CellList;
  ParameterSet parameters; // model parameters; names the model does not have are ignored
  const StudyField* field = nullptr; // null: the sine field
  // Hessian models: K (constant, D(D+1)/2 components in the Hessian order) for the quantity kAnisotropicQuantity
  // (sph/operators/AnisotropicDiffusion.hpp), K : grad grad phi, besides the components (empty: none)
  std::vector<double> diffusivity;
};

struct QuantityError {
  std::string quantity; // laplacian, dxx, dyy, dzz, dxy, dyz, dzx, x, y, z
  double rmseAll = 0, maxAll = 0, rmseInterior = 0, maxInterior = 0;
};

struct StudyResult {
  std::vector<QuantityError> errors;
  double secondsNeighbours = 0, secondsBuild = 0, secondsApply = 0, meanNeighbours = 0;
  Index particles = 0, measured = 0, interior = 0, illConditioned = 0, fallbackRows = 0;
  // Composite models: measured rows per way of building them (Stencil::rowModelNames), in that order.
  std::vector<std::pair<std::string, Index>> rowModels;
};

// The given parameters the model declares (a study's --param list may name parameters of other models).
ParameterSet parametersFor(const ModelEntry& model, const ParameterSet& given);

// "NAME=count;NAME=count" of a result's rowModels ("" for a model with one way).
std::string describeRowModels(const std::vector<std::pair<std::string, Index>>& rowModels);

StudyResult runStudy(const Registry& registry, const ModelEntry& model, const StudyCase& c);

// Exact value of the study field's derivative `quantity` (as above, or "value") at x (D = x.size()).
double studyFieldExact(const std::string& quantity, const Eigen::VectorXd& x);

// Output quantity names of a model's stencil components in the study ("laplacian" for a Laplacian).
std::vector<std::string> studyQuantities(OperatorKind kind, int dim);

} // namespace sph
