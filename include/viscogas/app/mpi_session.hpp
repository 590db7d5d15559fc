#pragma once
// MPI for the hydro's domain decomposition (hydro/decomposition.hpp). It is initialised
// only when an MPI launcher started the binary (mpirun sets OMPI_COMM_WORLD_SIZE, PMIX_RANK
// or PMI_SIZE): without one the binary runs as it always has, on one rank, without MPI.
// Under mpirun only rank 0 prints, writes files and reports errors (main() sends the other
// ranks' stdout and stderr to /dev/null).

#include <stdexcept>

namespace viscogas::app {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // The world's rank and size (0 and 1 without MPI).
  static int rank();
  static int size();
  static bool root() { return rank() == 0; }
  // Waits for every rank (nothing without MPI).
  static void barrier();
  // Ends every rank of the job with this exit status (a failure that not all ranks share:
  // the others could wait for it for ever). Returns only without MPI.
  static void abort(int status);
};

// A failure that every rank of the run meets at the same point (the hydro run's status is
// decided collectively): each rank can exit with its status, none is left waiting.
class RunFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace viscogas::app
