// Communicator (see sph/parallel/Communicator.hpp).
#include "sph/parallel/Communicator.hpp"

#include <cstdlib>

namespace sph {

bool Communicator::launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

void Communicator::initialise() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit([] {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  });
}

Communicator Communicator::world() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  return Communicator(initialised ? MPI_COMM_WORLD : MPI_COMM_SELF);
}

const Communicator& Communicator::single() {
  static const Communicator self(MPI_COMM_SELF);
  return self;
}

Communicator::Communicator(MPI_Comm comm) : comm_(comm) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) return; // a single rank: no MPI call may be made
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

namespace {
template <class T> T reduce(const Communicator& c, T v, MPI_Datatype type, MPI_Op op) {
  if (!c.distributed()) return v;
  T out{};
  MPI_Allreduce(&v, &out, 1, type, op, c.comm());
  return out;
}
template <class T> std::vector<T> gatherAll(const Communicator& c, T v, MPI_Datatype type) {
  std::vector<T> out(size_t(c.size()), v);
  if (c.distributed()) MPI_Allgather(&v, 1, type, out.data(), 1, type, c.comm());
  return out;
}
} // namespace

double Communicator::sum(double v) const { return reduce(*this, v, MPI_DOUBLE, MPI_SUM); }
long long Communicator::sum(long long v) const { return reduce(*this, v, MPI_LONG_LONG, MPI_SUM); }
double Communicator::max(double v) const { return reduce(*this, v, MPI_DOUBLE, MPI_MAX); }
double Communicator::min(double v) const { return reduce(*this, v, MPI_DOUBLE, MPI_MIN); }
bool Communicator::any(bool v) const { return reduce(*this, int(v), MPI_INT, MPI_LOR) != 0; }
std::vector<double> Communicator::allGather(double v) const { return gatherAll(*this, v, MPI_DOUBLE); }
std::vector<long long> Communicator::allGather(long long v) const { return gatherAll(*this, v, MPI_LONG_LONG); }

std::string Communicator::broadcast(const std::string& s) const {
  if (!distributed()) return s;
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
  std::string out = root() ? s : std::string(n, '\0');
  if (n) MPI_Bcast(out.data(), int(n), MPI_CHAR, 0, comm_);
  return out;
}

} // namespace sph
