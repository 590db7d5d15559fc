#include <mpi.h>

#include <cstdlib>
#include <viscogas/app/mpi_session.hpp>

namespace viscogas::app {
namespace {
bool g_active = false;
int g_rank = 0, g_size = 1;

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  MPI_Init(&argc, &argv);
  g_active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
}

MpiSession::~MpiSession() {
  if (g_active) MPI_Finalize();
}

int MpiSession::rank() { return g_rank; }
int MpiSession::size() { return g_size; }

void MpiSession::barrier() {
  if (g_active) MPI_Barrier(MPI_COMM_WORLD);
}

void MpiSession::abort(int status) {
  if (g_active && g_size > 1) MPI_Abort(MPI_COMM_WORLD, status);
}

}  // namespace viscogas::app
