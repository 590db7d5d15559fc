// MPI domain decomposition of the hydro grid (decomposition.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <viscogas/hydro/decomposition.hpp>

namespace viscogas::hydro {
namespace {

// Times a communication call into a counter.
class Timed {
 public:
  explicit Timed(double& into) : into_(into), start_(std::chrono::steady_clock::now()) {}
  ~Timed() {
    into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

void sum_fixed_point(std::span<FixedPointSum> sums, MPI_Comm comm) {
  if (comm == MPI_COMM_NULL) return;
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1) return;
  const std::size_t n = sums.size();
  std::vector<std::uint64_t> mine(2 * n), all(2 * n * static_cast<std::size_t>(size));
  for (std::size_t q = 0; q < n; ++q) {
    mine[2 * q] = static_cast<std::uint64_t>(sums[q] >> 64);
    mine[2 * q + 1] = static_cast<std::uint64_t>(sums[q]);
  }
  MPI_Allgather(mine.data(), static_cast<int>(2 * n), MPI_UINT64_T, all.data(),
                static_cast<int>(2 * n), MPI_UINT64_T, comm);
  for (std::size_t q = 0; q < n; ++q) {
    sums[q] = 0;
    for (int r = 0; r < size; ++r) {
      const std::uint64_t* w = all.data() + 2 * (static_cast<std::size_t>(r) * n + q);
      sums[q] += (static_cast<FixedPointSum>(w[0]) << 64) | w[1];
    }
  }
}

Decomposition::Range Decomposition::split(int n, int parts, int part) {
  const int base = n / parts, extra = n % parts;  // the first `extra` blocks get one more
  return {part * base + std::min(part, extra), base + (part < extra ? 1 : 0)};
}

std::pair<int, int> Decomposition::choose(int ranks, int nx, int ny, int halo) {
  std::pair<int, int> best{0, 0};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    const int py = ranks / px;
    if ((px > 1 && nx / px < halo) || (py > 1 && ny / py < halo)) continue;
    // Halo cells a rank receives per exchange (the largest block's).
    const double ni = (nx + px - 1) / px, nj = (ny + py - 1) / py;
    const double cost = (px > 1 ? 2.0 * halo * nj : 0.0) +
                        (py > 1 ? 2.0 * halo * (ni + (px > 1 ? 2.0 * halo : 0.0)) : 0.0);
    if (cost < best_cost) {  // ties: the fewer x splits (a y halo is contiguous in memory)
      best_cost = cost;
      best = {px, py};
    }
  }
  return best;
}

Decomposition::Decomposition(MPI_Comm comm, const Grid& global, int px, int py, int halo)
    : comm_(comm), halo_(halo), global_(global) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (px == 0 && py == 0) {
    std::tie(px, py) = choose(size_, global.nx, global.ny, halo);
    if (px == 0)
      throw std::invalid_argument(fmt::format(
          "a {} x {} grid cannot be split over {} ranks: every block must be at least {} cells "
          "wide in a split direction (the halo); use fewer ranks or a finer grid",
          global.nx, global.ny, size_, halo));
  }
  if (px < 1 || py < 1 || px * py != size_)
    throw std::invalid_argument(fmt::format(
        "hydro.mpi.px x hydro.mpi.py = {} x {} does not match the {} ranks of the run", px, py,
        size_));
  if ((px > 1 && global.nx / px < halo) || (py > 1 && global.ny / py < halo))
    throw std::invalid_argument(fmt::format(
        "a {} x {} grid cannot be split into {} x {} blocks: each must be at least {} cells "
        "wide in a split direction (the halo)",
        global.nx, global.ny, px, py, halo));
  px_ = px, py_ = py;
  cx_ = rank_ % px_, cy_ = rank_ / px_;
  const Range rx = split(global.nx, px_, cx_), ry = split(global.ny, py_, cy_);
  i0_ = rx.start, ni_ = rx.count, j0_ = ry.start, nj_ = ry.count;
  hx_ = px_ > 1 ? halo_ : 0;
  hy_ = py_ > 1 ? halo_ : 0;
  block_ = Grid::of_cells(ni_ + 2 * hx_, nj_ + 2 * hy_, global.hx, global.hy);
  owned_ = {hx_, hx_ + ni_, hy_, hy_ + nj_};
}

int Decomposition::neighbour(int dx, int dy) const {
  const int x = ((cx_ + dx) % px_ + px_) % px_, y = ((cy_ + dy) % py_ + py_) % py_;
  return y * px_ + x;
}

void Decomposition::to_block(const double* compact, double* padded) const {
  for (int j = 0; j < nj_; ++j)
    std::copy(compact + static_cast<std::size_t>(j) * ni_,
              compact + static_cast<std::size_t>(j + 1) * ni_,
              padded + block_.index(hx_, j + hy_));
}

void Decomposition::from_block(const double* padded, double* compact) const {
  for (int j = 0; j < nj_; ++j) {
    const double* row = padded + block_.index(hx_, j + hy_);
    std::copy(row, row + ni_, compact + static_cast<std::size_t>(j) * ni_);
  }
}

void Decomposition::exchange(std::span<double* const> fields) const {
  if (hx_ == 0 && hy_ == 0) return;  // no split direction: nothing to exchange
  Timed t(comm_seconds_);
  const int h = halo_, nxb = block_.nx;
  const auto nf = static_cast<int>(fields.size());
  // One direction: the strip of `width` x `height` cells at (is, js) goes to rank `to` and
  // the same strip of rank `from` arrives at (ir, jr); both ways at once.
  auto swap_strips = [&](int width, int height, int is_lo, int is_hi, int ir_lo, int ir_hi,
                         int js_lo, int js_hi, int jr_lo, int jr_hi, int to_lo, int to_hi) {
    const std::size_t strip = static_cast<std::size_t>(width) * height * nf;
    send_.resize(2 * strip);
    recv_.resize(2 * strip);
    auto pack = [&](double* buf, int i0, int j0) {
      for (double* f : fields)
        for (int j = j0; j < j0 + height; ++j)
          for (int i = i0; i < i0 + width; ++i) *buf++ = f[block_.index(i, j)];
    };
    auto unpack = [&](const double* buf, int i0, int j0) {
      for (double* f : fields)
        for (int j = j0; j < j0 + height; ++j)
          for (int i = i0; i < i0 + width; ++i) f[block_.index(i, j)] = *buf++;
    };
    pack(send_.data(), is_lo, js_lo);           // towards the low side
    pack(send_.data() + strip, is_hi, js_hi);   // towards the high side
    MPI_Request req[4];
    const int n = static_cast<int>(strip);
    // Tag 0: travelling to the low side; 1: to the high side.
    MPI_Irecv(recv_.data(), n, MPI_DOUBLE, to_hi, 0, comm_, &req[0]);  // from the high side
    MPI_Irecv(recv_.data() + strip, n, MPI_DOUBLE, to_lo, 1, comm_, &req[1]);
    MPI_Isend(send_.data(), n, MPI_DOUBLE, to_lo, 0, comm_, &req[2]);
    MPI_Isend(send_.data() + strip, n, MPI_DOUBLE, to_hi, 1, comm_, &req[3]);
    MPI_Waitall(4, req, MPI_STATUSES_IGNORE);
    messages_sent_ += 2;
    bytes_sent_ += 2.0 * sizeof(double) * static_cast<double>(strip);
    unpack(recv_.data(), ir_hi, jr_hi);          // the high side's cells: the high halo
    unpack(recv_.data() + strip, ir_lo, jr_lo);  // the low side's: the low halo
  };
  if (hx_ > 0)  // columns, over the owned rows
    swap_strips(h, nj_, hx_, hx_ + ni_ - h, 0, hx_ + ni_, hy_, hy_, hy_, hy_, neighbour(-1, 0),
                neighbour(1, 0));
  if (hy_ > 0)  // rows, over the padded width (the corners come with them)
    swap_strips(nxb, h, 0, 0, 0, 0, hy_, hy_ + nj_ - h, 0, hy_ + nj_, neighbour(0, -1),
                neighbour(0, 1));
}

void Decomposition::reduce(std::span<double> v, MPI_Op op) const {
  Timed t(comm_seconds_);
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, op, comm_);
  ++collectives_;
}
void Decomposition::sum(std::span<double> v) const { reduce(v, MPI_SUM); }
void Decomposition::max(std::span<double> v) const { reduce(v, MPI_MAX); }
void Decomposition::min(std::span<double> v) const { reduce(v, MPI_MIN); }

void Decomposition::sum_fixed(std::span<FixedPointSum> v) const {
  Timed t(comm_seconds_);
  sum_fixed_point(v, comm_);
  ++collectives_;
}

std::vector<double> Decomposition::gather(const double* compact) const {
  Timed t(comm_seconds_);
  std::vector<int> counts(size_), displs(size_);
  for (int r = 0; r < size_; ++r) {
    counts[r] = split(global_.nx, px_, r % px_).count * split(global_.ny, py_, r / px_).count;
    displs[r] = r ? displs[r - 1] + counts[r - 1] : 0;
  }
  std::vector<double> all(rank_ == 0 ? global_.cells() : 0), out;
  ++collectives_;
  MPI_Gatherv(compact, static_cast<int>(owned_cells()), MPI_DOUBLE, all.data(), counts.data(),
              displs.data(), MPI_DOUBLE, 0, comm_);
  if (rank_ != 0) return out;
  out.resize(global_.cells());
  for (int r = 0; r < size_; ++r) {
    const Range rx = split(global_.nx, px_, r % px_), ry = split(global_.ny, py_, r / px_);
    const double* from = all.data() + displs[r];
    for (int j = 0; j < ry.count; ++j)
      std::copy(from + static_cast<std::size_t>(j) * rx.count,
                from + static_cast<std::size_t>(j + 1) * rx.count,
                out.data() + global_.index(rx.start, ry.start + j));
  }
  return out;
}

void Decomposition::extract(const double* global_field, double* compact) const {
  for (int j = 0; j < nj_; ++j) {
    const double* row = global_field + global_.index(i0_, j0_ + j);
    std::copy(row, row + ni_, compact + static_cast<std::size_t>(j) * ni_);
  }
}

std::vector<double> Decomposition::gather_state(const std::vector<double>& local) const {
  const std::size_t n = owned_cells(), N = global_.cells();
  std::vector<double> global(rank_ == 0 ? 4 * N + 1 : 0);
  for (std::size_t f = 0; f < 4; ++f) {
    auto field = gather(local.data() + f * n);
    if (rank_ == 0) std::copy(field.begin(), field.end(), global.begin() + f * N);
  }
  if (rank_ == 0) global[4 * N] = local[4 * n];
  return global;
}

std::vector<double> Decomposition::extract_state(const std::vector<double>& global) const {
  const std::size_t n = owned_cells(), N = global_.cells();
  std::vector<double> local(4 * n + 1);
  for (std::size_t f = 0; f < 4; ++f) extract(global.data() + f * N, local.data() + f * n);
  local[4 * n] = global[4 * N];
  return local;
}

std::string Decomposition::describe() const {
  auto sizes = [](int n, int p) {
    const int lo = n / p, hi = (n + p - 1) / p;
    return lo == hi ? fmt::format("{}", lo) : fmt::format("{}-{}", lo, hi);
  };
  return fmt::format("{} x {} ranks, blocks of {} x {} cells, halo {}", px_, py_,
                     sizes(global_.nx, px_), sizes(global_.ny, py_), halo_);
}

}  // namespace viscogas::hydro
