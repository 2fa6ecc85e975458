// Partition<D> (see sph/parallel/Partition.hpp).
#include "sph/parallel/Partition.hpp"
#include "sph/parallel/CloudTransfer.hpp"

#include <zoltan.h>

#include <algorithm>

namespace sph {

template <int D> struct Partition<D>::Zoltan {
  Zoltan_Struct* zz = nullptr;
  const ParticleCloud<D>* cloud = nullptr; // the cloud the query functions describe (during balance())
};

namespace {
template <int D> int countObjects(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return int(static_cast<const ParticleCloud<D>*>(data)->size());
}
template <int D> void listObjects(void* data, int, int, ZOLTAN_ID_PTR gid, ZOLTAN_ID_PTR lid, int, float*, int* ierr) {
  const auto& c = *static_cast<const ParticleCloud<D>*>(data);
  for (Index i = 0; i < c.size(); ++i) gid[i] = ZOLTAN_ID_TYPE(i), lid[i] = ZOLTAN_ID_TYPE(i); // only local ids are read
  *ierr = ZOLTAN_OK;
}
template <int D> int dimensions(void*, int* ierr) {
  *ierr = ZOLTAN_OK;
  return D;
}
template <int D> void coordinates(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lid, int dim, double* x, int* ierr) {
  const auto& c = *static_cast<const ParticleCloud<D>*>(data);
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < dim; ++d) x[size_t(k) * size_t(dim) + size_t(d)] = c.position(Index(lid[k]), d);
  *ierr = ZOLTAN_OK;
}

// own keeps the particles not listed in `away`; away[q] goes to rank q, and what the others send is appended.
template <int D> Index sendAway(const Communicator& comm, ParticleCloud<D>& own, const std::vector<std::vector<Index>>& away) {
  std::vector<char> leaving(size_t(own.size()), 0);
  Index sent = 0;
  for (const auto& list : away)
    for (Index i : list) leaving[size_t(i)] = 1, ++sent;
  std::vector<Index> stay;
  for (Index i = 0; i < own.size(); ++i)
    if (!leaving[size_t(i)]) stay.push_back(i);
  ParticleCloud<D> arriving = exchangeParticles(comm, own, away);
  ParticleCloud<D> kept = selectParticles(own, stay);
  kept.append(arriving);
  own = std::move(kept);
  return sent;
}
} // namespace

template <int D> Partition<D>::Partition(const Communicator& comm) : comm_(comm), zoltan_(std::make_unique<Zoltan>()) {
  float version = 0;
  SPH_CHECK(Zoltan_Initialize(0, nullptr, &version) == ZOLTAN_OK, "Zoltan_Initialize failed");
  zoltan_->zz = Zoltan_Create(comm.comm());
  SPH_CHECK(zoltan_->zz, "Zoltan_Create failed");
  for (const auto& [key, value] : {std::pair{"DEBUG_LEVEL", "0"}, {"LB_METHOD", "RCB"}, {"NUM_GID_ENTRIES", "1"}, {"NUM_LID_ENTRIES", "1"},
                                   {"RETURN_LISTS", "EXPORT"}, {"KEEP_CUTS", "1"}, {"OBJ_WEIGHT_DIM", "0"},
                                   {"IMBALANCE_TOL", "1.02"}})
    Zoltan_Set_Param(zoltan_->zz, key, value);
}

template <int D> Partition<D>::~Partition() {
  if (zoltan_->zz) Zoltan_Destroy(&zoltan_->zz);
}

template <int D> Index Partition<D>::balance(ParticleCloud<D>& own) {
  auto* zz = zoltan_->zz;
  void* data = const_cast<ParticleCloud<D>*>(&own);
  Zoltan_Set_Num_Obj_Fn(zz, countObjects<D>, data);
  Zoltan_Set_Obj_List_Fn(zz, listObjects<D>, data);
  Zoltan_Set_Num_Geom_Fn(zz, dimensions<D>, data);
  Zoltan_Set_Geom_Multi_Fn(zz, coordinates<D>, data);
  int changes = 0, gidEntries = 0, lidEntries = 0, nImport = 0, nExport = 0;
  ZOLTAN_ID_PTR importGid = nullptr, importLid = nullptr, exportGid = nullptr, exportLid = nullptr;
  int *importProc = nullptr, *importPart = nullptr, *exportProc = nullptr, *exportPart = nullptr;
  const int rc = Zoltan_LB_Partition(zz, &changes, &gidEntries, &lidEntries, &nImport, &importGid, &importLid, &importProc,
                                     &importPart, &nExport, &exportGid, &exportLid, &exportProc, &exportPart);
  SPH_CHECK(rc == ZOLTAN_OK, "Zoltan_LB_Partition (RCB) failed with code " << rc);
  std::vector<std::vector<Index>> away(size_t(comm_.size()));
  for (int k = 0; k < nExport; ++k) away[size_t(exportProc[k])].push_back(Index(exportLid[k]));
  Zoltan_LB_Free_Part(&importGid, &importLid, &importProc, &importPart);
  Zoltan_LB_Free_Part(&exportGid, &exportLid, &exportProc, &exportPart);
  ++balances_;
  return sendAway(comm_, own, away);
}

template <int D> Index Partition<D>::migrate(ParticleCloud<D>& own) {
  SPH_CHECK(hasCuts(), "Partition::migrate before the first balance");
  std::vector<std::vector<Index>> away(size_t(comm_.size()));
  for (Index i = 0; i < own.size(); ++i) {
    double x[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) x[d] = own.position(i, d);
    int rank = comm_.rank();
    SPH_CHECK(Zoltan_LB_Point_Assign(zoltan_->zz, x, &rank) == ZOLTAN_OK, "Zoltan_LB_Point_Assign failed");
    if (rank != comm_.rank()) away[size_t(rank)].push_back(i);
  }
  return sendAway(comm_, own, away);
}

template <int D> double Partition<D>::imbalance(Index own) const {
  const auto counts = comm_.allGather((long long)own);
  long long total = 0, largest = 0;
  for (auto c : counts) total += c, largest = std::max(largest, c);
  return total > 0 ? double(largest) * double(counts.size()) / double(total) : 1.0;
}

template class Partition<2>;
template class Partition<3>;

} // namespace sph
