// Communicator: the ranks of a distributed run (MPI, OpenMPI on Debian), and the reductions the step needs.
//
// A process started by mpirun (or srun, or any launcher that sets the PMI/PMIx environment) runs as one rank of
// a decomposed run (sph/parallel/Halo.hpp, Partition.hpp); a process started alone is a single rank and never
// initialises MPI for itself (hypre's BoomerAMG initialises it on MPI_COMM_SELF when it is used).
#pragma once
#include <mpi.h>

#include <string>
#include <vector>

namespace sph {

class Communicator {
public:
  // Whether this process was started by an MPI launcher (mpirun -np N, srun): its environment names a rank.
  static bool launchedByMpi();
  // Initialise MPI (threads funnelled through the main thread) when it is not yet, and finalise it at exit.
  static void initialise();
  // MPI_COMM_WORLD (MPI initialised) or a single rank of its own (not initialised).
  static Communicator world();
  // A single rank (MPI_COMM_SELF): its reductions return their argument.
  static const Communicator& single();
  explicit Communicator(MPI_Comm comm);

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  double sum(double v) const;
  long long sum(long long v) const;
  double max(double v) const;
  double min(double v) const;
  bool any(bool v) const;
  // One value from every rank, by rank.
  std::vector<double> allGather(double v) const;
  std::vector<long long> allGather(long long v) const;
  // The root's string on every rank.
  std::string broadcast(const std::string& s) const;

private:
  MPI_Comm comm_ = MPI_COMM_SELF;
  int rank_ = 0, size_ = 1;
};

} // namespace sph
