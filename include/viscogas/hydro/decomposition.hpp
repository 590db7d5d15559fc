#pragma once
// MPI domain decomposition of the periodic hydro grid (docs/hydro.md, "Running on many
// ranks"). The global nx x ny grid is split into a px x py process grid of rectangular
// blocks; rank r = cy px + cx owns the cells i in [i0, i0 + ni), j in [j0, j0 + nj), blocks
// as even as the sizes allow (they differ by one cell at most).
//
// What a rank computes on is its block padded by a halo of `halo` cells on each side of a
// split direction; a direction with one process is not padded and wraps periodically in
// the block itself, exactly as the serial grid does. The effects see only the padded block
// (its Grid and periodic Neighbours, wrapping inside the padded block): the halo must be at
// least as deep as the longest chain of stencils from the state to a tendency, so that every
// owned cell's tendency is what the serial grid gives; the cells further out are computed
// and thrown away. exchange() fills the halos from the neighbouring ranks (non-blocking
// sends and receives, x first, then y over the padded width, which fills the corners).
//
// The state vector of a rank is compact: its owned cells, field by field
// [nu | p_x | p_y | Theta], then the collision clock (the same value on every rank).
// This header is the only one of the hydro library that includes MPI.

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>
#include <viscogas/hydro/grid.hpp>

namespace viscogas::hydro {

// The halo depth of the hydro right-hand side: the longest chain of stencils from the state
// to a tendency, the momentum advection's (advection.cpp): the tendency of p_x at an x-face
// differences the fluxes at the cell centres beside it, the western one reconstructs w_x from
// two faces upwind (face_value), and each w_x divides by the nu of the cell west of its
// face: 3 cells to the west. With 2 the mpi tests (tests/cli/test_mpi.sh: every owned cell
// against the serial run's, bit for bit, with every effect and both transport models) fail.
inline constexpr int kHaloCells = 3;

// Sums of non-negative terms that do not depend on their order or on how they are split over
// ranks, so that a run on P ranks reproduces the serial run bit for bit where a sum steers
// it (the collision clock, ARKODE's error norm): with a global bound top >= every term t,
// each t x scale, scale = 2^62 / top, is truncated to an integer below 2^63; these add
// exactly in 128 bits. The parts below 2^-62 top are dropped: a relative error of at most
// N 2^-62 for N terms (2e-12 at N = 1e7).
__extension__ typedef unsigned __int128 FixedPointSum;  // GCC's 128-bit integer
inline constexpr double kFixedPointOne = 4611686018427387904.0;  // 2^62
inline double fixed_point_scale(double top) { return kFixedPointOne / top; }
inline std::uint64_t to_fixed_point(double scaled) {  // scaled = t x scale, in [0, 2^62 (1 + eps)]
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(scaled));
}
inline double from_fixed_point(FixedPointSum sum, double scale) {
  return static_cast<double>(sum) / scale;
}
// Completes the fixed-point sums over comm's ranks, in place (nothing with MPI_COMM_NULL).
void sum_fixed_point(std::span<FixedPointSum> sums, MPI_Comm comm);

class Decomposition {
 public:
  // The process grid of `ranks` ranks for an nx x ny grid that sends the fewest halo cells
  // (px divides ranks, px <= nx / halo, py <= ny / halo); {0, 0} if none fits.
  static std::pair<int, int> choose(int ranks, int nx, int ny, int halo);
  // Splits `global` over comm's ranks as px x py (px py = size; 0, 0: choose()). Throws
  // std::invalid_argument naming the sizes if it cannot (a block thinner than the halo).
  Decomposition(MPI_Comm comm, const Grid& global, int px, int py, int halo);

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  int px() const { return px_; }
  int py() const { return py_; }
  int halo() const { return halo_; }
  const Grid& global() const { return global_; }
  // This rank's block in global cell indices.
  int i0() const { return i0_; }
  int j0() const { return j0_; }
  int ni() const { return ni_; }
  int nj() const { return nj_; }
  std::size_t owned_cells() const { return static_cast<std::size_t>(ni_) * nj_; }
  // The padded block (the global hx, hy) and where the owned cells lie in it.
  const Grid& block() const { return block_; }
  OwnedCells owned() const { return owned_; }

  // Owned cells (compact, j-major) <-> a field on the padded block.
  void to_block(const double* compact, double* padded) const;
  void from_block(const double* padded, double* compact) const;
  // Fills the halos of these padded fields from the neighbouring ranks.
  void exchange(std::span<double* const> fields) const;

  // Global reductions, in place (the same result on every rank).
  void sum(std::span<double> v) const;
  void max(std::span<double> v) const;
  void min(std::span<double> v) const;
  void sum_fixed(std::span<FixedPointSum> v) const;  // sum_fixed_point over comm()
  // A field of owned cells (compact) of every rank -> the global field (j nx + i) on rank 0
  // (empty elsewhere); and the global field -> this rank's owned cells.
  std::vector<double> gather(const double* compact) const;
  void extract(const double* global_field, double* compact) const;
  // A whole state (fields and clock): compact local <-> global StateLayout (rank 0 / all).
  std::vector<double> gather_state(const std::vector<double>& local) const;
  std::vector<double> extract_state(const std::vector<double>& global) const;

  // Since construction: wall time in exchange(), the reductions and gathers; the halo bytes
  // and messages this rank sent; its collective calls (reductions and gathers).
  double communication_seconds() const { return comm_seconds_; }
  double halo_bytes_sent() const { return bytes_sent_; }
  long messages_sent() const { return messages_sent_; }
  long collectives() const { return collectives_; }
  std::string describe() const;  // "2 x 1 ranks, blocks of 25-26 x 50 cells, halo 5"

 private:
  struct Range {
    int start, count;
  };
  static Range split(int n, int parts, int part);
  int neighbour(int dx, int dy) const;
  void reduce(std::span<double> v, MPI_Op op) const;  // MPI_Allreduce in place, timed

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, px_ = 1, py_ = 1, cx_ = 0, cy_ = 0, halo_ = 0;
  Grid global_, block_;
  int i0_ = 0, j0_ = 0, ni_ = 0, nj_ = 0, hx_ = 0, hy_ = 0;  // hx_, hy_: halo in x, y (0 or halo)
  OwnedCells owned_;
  mutable double comm_seconds_ = 0.0, bytes_sent_ = 0.0;
  mutable long messages_sent_ = 0, collectives_ = 0;
  mutable std::vector<double> send_, recv_;
};

}  // namespace viscogas::hydro
