#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <viscogas/md/engine.hpp>

namespace viscogas::md {

namespace {
// Calendar bucket width: this many times the mean time to a disk's next event, divided by N
// (about that many events per bucket); measured in `viscogas bench md`.
constexpr double kEventsPerBucket = 2.0;

// More candidates than a cell's capacity per cell: only possible with overlapping disks.
[[noreturn]] void throw_overlap() {
  throw std::logic_error("md: more disks in one cell than fit there without overlapping");
}
}  // namespace

Engine::Engine(double box_side, double sigma, double mass, const physics::CollisionModel& model,
               const std::vector<Disk>& disks)
    : L_(box_side), sigma_(sigma), mass_(mass), model_(model) {
  load(disks, std::vector<std::uint64_t>(disks.size(), 0));
  energy_ref_ = 0.5 * scaled_energy_sum() / p_.size();
  rebuild();
}

Engine::Engine(double box_side, double sigma, double mass, const physics::CollisionModel& model,
               const EngineState& st)
    : L_(box_side), sigma_(sigma), mass_(mass), model_(model) {
  if (st.counts.size() != st.disks.size())
    throw std::invalid_argument("md: engine state with inconsistent sizes");
  load(st.disks, st.counts);
  scale_ = st.scale;
  time_before_ = st.time_before;
  energy_ref_ = st.energy_ref;
  stats_ = st.stats;
  heat_ = st.heat;
  if (st.tc > 0) {
    if (st.last_collision.size() != st.disks.size())
      throw std::invalid_argument("md: engine state with inconsistent sizes (TC model)");
    tc_ = st.tc;
    last_collision_ = st.last_collision;
    tc_elastic_ = st.tc_elastic;
  }
  rebuild();
}

void Engine::enable_tc_model(double tc) {
  if (!(tc >= 0 && std::isfinite(tc))) throw std::invalid_argument("md: tc must be >= 0");
  tc_ = tc;
  last_collision_.assign(tc > 0 ? p_.size() : 0, -INFINITY);
}

// Disks (and their collision counts) in id order into p_; rebuild() then sorts them.
void Engine::load(const std::vector<Disk>& disks, const std::vector<std::uint64_t>& counts) {
  p_.resize(disks.size());
  id_.resize(disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const auto& d = disks[k];
    p_[k] = Particle{d.x, d.y, d.ux, d.uy, 0.0, INFINITY, static_cast<std::uint32_t>(counts[k]),
                     0,   0,   -1,   0};
    id_[k] = static_cast<int>(k);
  }
}

EngineState Engine::state() const {
  EngineState st{disks(),         std::vector<std::uint64_t>(p_.size()),
                 scale_,          time_before_,
                 energy_ref_,     stats_,
                 heat_,           tc_,
                 last_collision_, tc_elastic_};
  for (std::size_t k = 0; k < p_.size(); ++k) st.counts[id_[k]] = p_[k].count;
  return st;
}

std::vector<Disk> Engine::disks() const {
  std::vector<Disk> out(p_.size());
  for (std::size_t k = 0; k < p_.size(); ++k) {
    const auto& a = p_[k];
    out[id_[k]] = Disk{a.x, a.y, a.ux, a.uy, a.t};
  }
  return out;
}

void Engine::resync() {
  synchronise();
  time_before_ += now_ / scale_;
  now_ = 0.0;
  rebuild();
}

double Engine::scaled_energy_sum() const {
  double u2 = 0;
  for (const auto& a : p_) u2 += a.ux * a.ux + a.uy * a.uy;
  return u2;
}

// From disks all at epoch time now_ = 0: positions into [0, L), disks sorted by (cell, id)
// (a function of positions and ids only, so that a run restored from a checkpoint has the
// same order as the uninterrupted one), cell lists, every event predicted, a fresh queue.
void Engine::rebuild() {
  const int n = static_cast<int>(p_.size());
  const double width = min_cell_width_ > 0 ? std::max(sigma_, min_cell_width_)
                                           : cell_width_rule(sigma_, n / (L_ * L_));
  m_ = std::max(3, static_cast<int>(std::floor(L_ / width)));
  if (m_ > 32767) throw std::invalid_argument("md: more than 32767 cells per side");
  cell_ = L_ / m_;
  if (cell_ < sigma_) throw std::invalid_argument("md: box smaller than three disk diameters");
  // Points at mutual distance >= 1 in a convex polygon of area A and perimeter P number at
  // most 2 A / sqrt(3) + P / 2 + 1 (Oler's inequality, N. Oler, Acta Math. 105, 19 (1961);
  // squares 1 and 2 wide reach its floor, 4 and 9, on a unit grid). A square narrower than
  // sqrt(2) holds at most 4: each quarter's diagonal is shorter than 1.
  const double w = cell_ / sigma_;
  cell_capacity_ = w < std::numbers::sqrt2
                       ? kCellCapacity
                       : static_cast<int>(2.0 / std::sqrt(3.0) * w * w + 2.0 * w + 1.0);
  // Sorted by a counting sort over the cells (the disks are nearly in cell order already,
  // from the last rebuild, so this reads memory almost in sequence), then by id within each
  // cell: the order a sort by (cell, id) gives. The cell lists' arrays, rebuilt below, serve
  // as its counters, and the disks are permuted in place: no new 64-byte-per-disk array,
  // whose page faults cost more than the sorting (rebuild() at N = 1e5: 13-15 ms, against
  // 30-42 ms with std::sort and a new array).
  const int ncells = m_ * m_;
  std::vector<std::int32_t>&cell = next_, &start = head_;
  cell.assign(n, 0);
  start.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (int k = 0; k < n; ++k) {
    auto& a = p_[k];
    a.x -= L_ * std::floor(a.x / L_);
    a.y -= L_ * std::floor(a.y / L_);
    a.t = 0.0;
    int cx, cy;
    cell_coords(a.x, a.y, cx, cy);
    a.cx = static_cast<std::int16_t>(cx);
    a.cy = static_cast<std::int16_t>(cy);
    cell[k] = cell_index(cx, cy);
    ++start[cell[k] + 1];
  }
  for (int c = 0; c < ncells; ++c) start[c + 1] += start[c];
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[start[cell[k]]++] = k;  // start[c]: now the end of cell c
  for (int c = 0, lo = 0; c < ncells; lo = start[c++])
    for (int s = lo + 1; s < start[c]; ++s)  // insertion sort by id: a few disks at most
      for (int r = s; r > lo && id_[order[r]] < id_[order[r - 1]]; --r)
        std::swap(order[r], order[r - 1]);
  // Disks and ids into that order in place, cycle by cycle (p_[k] <- p_[order[k]]).
  for (int s = 0; s < n; ++s) {
    if (order[s] < 0 || order[s] == s) continue;
    const Particle first = p_[s];
    const int first_id = id_[s];
    int k = s;
    while (order[k] != s) {
      const int from = order[k];
      p_[k] = p_[from];
      id_[k] = id_[from];
      order[k] = -1;
      k = from;
    }
    p_[k] = first;
    id_[k] = first_id;
    order[k] = -1;
  }
  around_ = {-m_ - 1, -m_, -m_ + 1, -1, 0, 1, m_ - 1, m_, m_ + 1};
  // The union of the 3x3 cells around a cell and around its neighbour (dcx, dcy), row by row.
  for (int dcy = -1; dcy <= 1; ++dcy)
    for (int dcx = -1; dcx <= 1; ++dcx) {
      Union& u = unions_[(dcy + 1) * 3 + dcx + 1];
      u.cells = 0;
      for (int y = std::min(0, dcy) - 1; y <= std::max(0, dcy) + 1; ++y)
        for (int x = std::min(0, dcx) - 1; x <= std::max(0, dcx) + 1; ++x) {
          u.offset[u.cells] = y * m_ + x;
          u.near[u.cells++] = (std::abs(x) <= 1 && std::abs(y) <= 1) |
                              (std::abs(x - dcx) <= 1 && std::abs(y - dcy) <= 1) << 1;
        }
    }
  for (int r = 0; r < 3; ++r) inner_[r] = static_cast<unsigned>(std::max(m_ - 2 * r, 0));
  head_.assign(static_cast<std::size_t>(m_) * m_, -1);
  next_.assign(n, -1);
  for (int i = 0; i < n; ++i) cell_insert(i, cell_of(p_[i]));
  u2_ = scaled_energy_sum();
  if (heat_.interval > 0) heat_moment_current();
  // Predict everything, then size the calendar by the mean time to the next event.
  std::vector<double> first(n);
  double sum = 0;
  int finite = 0;
  for (int i = 0; i < n; ++i) {
    find_collision(i);
    first[i] = std::min(p_[i].coll_time, crossing_time(p_[i]));
    if (std::isfinite(first[i])) {
      sum += first[i];
      ++finite;
    }
  }
  const double mean = finite > 0 && sum > 0 ? sum / finite : 1.0;
  queue_.reset(n, 0.0, kEventsPerBucket * mean / std::max(1, n), std::max(1, n));
  for (int i = 0; i < n; ++i) queue_.update(i, first[i]);
}

// The periodic image of a separation closest to zero (|r| <= L/2 per component).
void Engine::minimum_image(double& rx, double& ry) const {
  const double half = 0.5 * L_;
  if (rx > half)
    rx -= L_;
  else if (rx < -half)
    rx += L_;
  if (ry > half)
    ry -= L_;
  else if (ry < -half)
    ry += L_;
}

void Engine::cell_coords(double x, double y, int& cx, int& cy) const {
  cx = std::min(m_ - 1, std::max(0, static_cast<int>(x / cell_)));
  cy = std::min(m_ - 1, std::max(0, static_cast<int>(y / cell_)));
}

// A cell is a singly linked list: head_[c] its first disk, next_[i] the one after disk i.
void Engine::cell_insert(int i, int c) {
  next_[i] = head_[c];
  head_[c] = i;
}

void Engine::cell_remove(int i, int c) {
  std::int32_t* link = &head_[c];
  while (*link != i) link = &next_[*link];
  *link = next_[i];
}

[[gnu::always_inline]] inline void Engine::advance(Particle& a) const {
  a.x += a.ux * (now_ - a.t);
  a.y += a.uy * (now_ - a.t);
  a.t = now_;
}

// Distances (at the disk's own time) from disk a to the walls of its cell it moves towards.
[[gnu::always_inline]] inline void Engine::wall_distances(const Particle& a, double& rx,
                                                          double& ry) const {
  // Without branches (the signs of the velocity components are random, a branch on them
  // mispredicts half the time): the wall is cx + 1 (moving up) or cx (moving down) cell
  // widths from 0, and multiplying by the sign of the velocity is exact.
  rx = std::copysign(1.0, a.ux) * ((a.cx + (a.ux > 0)) * cell_ - a.x);
  ry = std::copysign(1.0, a.uy) * ((a.cy + (a.uy > 0)) * cell_ - a.y);
}

// Epoch time at which disk a leaves its cell (never before now_), INFINITY at rest.
[[gnu::always_inline]] inline double Engine::crossing_time(const Particle& a) const {
  double rx, ry;
  wall_distances(a, rx, ry);
  const double tx = a.ux != 0 ? rx / std::abs(a.ux) : INFINITY;
  const double ty = a.uy != 0 ? ry / std::abs(a.uy) : INFINITY;
  return std::max(now_, a.t + std::min(tx, ty));
}

// The candidates' collisions with disk i (at xi, yi now), the earliest into best.
[[gnu::always_inline]] inline void Engine::test_candidates(int i, const int* cand, int n, double xi,
                                                           double yi, bool interior,
                                                           Particle& best) const {
  const Particle* const p = p_.data();
  const auto& a = p[i];
  const double s2 = sigma_ * sigma_, now = now_;
  for (int k = 0; k < n; ++k) {
    // Disk i itself is among the candidates of find_collision: rx = ry = vx = vy = 0 exactly
    // (the same expressions), so it is dropped as receding, without a branch of its own.
    const int j = cand[k];
    const auto& b = p[j];
    double rx = b.x + b.ux * (now - b.t) - xi, ry = b.y + b.uy * (now - b.t) - yi;
    if (!interior) minimum_image(rx, ry);
    pair_test(a, b, j, rx, ry, s2, now, best);
  }
}

// Collisions of disk i (at xi, yi now) with the disks of the given cells earlier than
// best.coll_time. At large N much of the cost is cache misses: the cells are all read
// first and the disks in them all fetched before any is used, so that the misses overlap
// (measured ~1.2x faster at N = 1e5 than reading cell by cell). Inlined everywhere: with the
// event loop in two instantiations (run_events) gcc otherwise calls an out-of-line copy from
// the crossing path, 3% more instructions in the loop.
[[gnu::always_inline]] inline void Engine::scan_cells(int i, const int* cells, int ncells,
                                                      double xi, double yi, bool interior,
                                                      Particle& best) const {
  // (Local pointers: the compiler cannot tell that the stores to `best` leave the vectors
  // alone, and would reload their addresses.)
  const std::int32_t* const head = head_.data();
  const std::int32_t* const next = next_.data();
  const Particle* const p = p_.data();
  // Gather the cells' disks from their lists (the links are in next_, 4 bytes a disk, not in
  // the disks' own lines), then ask for all of them. No more than kCellCapacity disks fit in
  // a cell narrower than sqrt(2) sigma without overlapping: more than 9 x 4 candidates mean
  // wider cells (a dilute gas) or overlapping disks, for scan_crowded_cells to tell apart.
  constexpr int kMaxCandidates = 9 * kCellCapacity;
  int cand[kMaxCandidates];
  int n = 0;
  for (int k = 0; k < ncells; ++k)
    for (int j = head[cells[k]]; j >= 0; j = next[j]) cand[std::min(n++, kMaxCandidates - 1)] = j;
  if (n > kMaxCandidates) [[unlikely]] {
    scan_crowded_cells(i, cells, ncells, xi, yi, interior, best);
    return;
  }
  for (int k = 0; k < n; ++k) __builtin_prefetch(&p[cand[k]]);
  test_candidates(i, cand, n, xi, yi, interior, best);
}

// scan_cells for more candidates than its stack array holds: in cells wider than sqrt(2)
// sigma (dilute gases), else only with overlapping disks.
[[gnu::noinline]] void Engine::scan_crowded_cells(int i, const int* cells, int ncells, double xi,
                                                  double yi, bool interior, Particle& best) const {
  crowded_.clear();
  for (int k = 0; k < ncells; ++k)
    for (int j = head_[cells[k]]; j >= 0; j = next_[j]) crowded_.push_back(j);
  if (crowded_.size() > static_cast<std::size_t>(ncells) * cell_capacity_) throw_overlap();
  test_candidates(i, crowded_.data(), static_cast<int>(crowded_.size()), xi, yi, interior, best);
}

// Whether disk a (at separation rx, ry from it now) meets disk b = p_[j] before
// best.coll_time: if so, that collision becomes a's prediction in best.
[[gnu::always_inline]] inline void Engine::pair_test(const Particle& a, const Particle& b, int j,
                                                     double rx, double ry, double s2, double now,
                                                     Particle& best) {
  const double vx = b.ux - a.ux, vy = b.uy - a.uy;
  const double bdot = rx * vx + ry * vy;
  if (bdot >= 0.0) return;  // receding
  const double r2 = rx * rx + ry * ry;
  double dt;
  if (r2 <= s2) {
    dt = 0.0;  // overlapping by round-off and approaching: collide at once
  } else {
    const double disc = bdot * bdot - (vx * vx + vy * vy) * (r2 - s2);
    if (disc < 0.0) return;
    dt = (r2 - s2) / (-bdot + std::sqrt(disc));  // the smaller root, without cancellation
  }
  if (now + dt < best.coll_time) {
    best.coll_time = now + dt;
    best.partner = j;
    best.partner_count = b.count;
  }
}

// After disks i and j collided: the predictions of both, as predict(i) then predict(j) make
// them (the same candidates in the same order, so the same results bit for bit), but with
// the cells of the two 3x3 neighbourhoods read once and their disks fetched together, and
// each candidate's position computed once.
void Engine::predict_pair(int i, int j) {
  auto& a = p_[i];
  auto& b = p_[j];
  const int dcx = b.cx - a.cx, dcy = b.cy - a.cy;
  // Away from the edges the union of the two neighbourhoods is one rectangle of 3-4 x 3-4
  // cells at fixed offsets (touching disks are in the same or adjacent cells).
  if (!away_from_edges(a, 2) || std::abs(dcx) > 1 || std::abs(dcy) > 1) {
    predict(i);
    predict(j);
    return;
  }
  const std::int32_t* const head = head_.data();
  const std::int32_t* const next = next_.data();
  const Particle* const p = p_.data();
  const Union& u = unions_[(dcy + 1) * 3 + dcx + 1];
  const int ci = cell_of(a);
  constexpr int kMaxCandidates = 16 * kCellCapacity;
  int cand[kMaxCandidates];
  unsigned char near[kMaxCandidates];
  int n = 0;
  for (int k = 0; k < u.cells; ++k) {
    const unsigned char bits = u.near[k];
    for (int c = head[ci + u.offset[k]]; c >= 0; c = next[c]) {
      const int slot = std::min(n++, kMaxCandidates - 1);
      cand[slot] = c;
      near[slot] = bits;
    }
  }
  if (n > kMaxCandidates) [[unlikely]] {
    predict_crowded_pair(i, j);
    return;
  }
  for (int k = 0; k < n; ++k) __builtin_prefetch(&p[cand[k]]);
  // Both were just advanced to now_ by collide(): their positions now are x, y.
  a.coll_time = b.coll_time = INFINITY;
  a.partner = b.partner = -1;
  const double s2 = sigma_ * sigma_, now = now_;
  for (int k = 0; k < n; ++k) {
    const int c = cand[k];
    const auto& d = p[c];
    const double x = d.x + d.ux * (now - d.t), y = d.y + d.uy * (now - d.t);
    if (near[k] & 1) pair_test(a, d, c, x - a.x, y - a.y, s2, now, a);
    if (near[k] & 2) pair_test(b, d, c, x - b.x, y - b.y, s2, now, b);
  }
  schedule(i);
  schedule(j);
}

// predict_pair for more candidates than its stack array holds: wide cells (a dilute gas),
// whose predictions scan_crowded_cells makes, or overlapping disks.
[[gnu::noinline]] void Engine::predict_crowded_pair(int i, int j) {
  if (cell_capacity_ == kCellCapacity) throw_overlap();
  predict(i);
  predict(j);
}

// The earliest collision of disk i from now_ with a disk in the 3x3 cells around it.
void Engine::find_collision(int i) {
  auto& a = p_[i];
  const double xi = a.x + a.ux * (now_ - a.t), yi = a.y + a.uy * (now_ - a.t);
  a.coll_time = INFINITY;
  a.partner = -1;
  int cells[9];
  const bool interior = away_from_edges(a, 1);
  if (interior) {
    const int c = cell_of(a);
    for (int k = 0; k < 9; ++k) cells[k] = c + around_[k];
  } else {
    const int x0 = wrap(a.cx - 1), x2 = wrap(a.cx + 1);
    int k = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      const int row = wrap(a.cy + dy);
      cells[k++] = cell_index(x0, row);
      cells[k++] = cell_index(a.cx, row);
      cells[k++] = cell_index(x2, row);
    }
  }
  scan_cells(i, cells, 9, xi, yi, interior, a);
}

// The earliest event of disk i from now_: that collision, or leaving its cell.
void Engine::predict(int i) {
  find_collision(i);
  schedule(i);
}

// After disk i moved one cell in direction (dx, dy): its predicted collision stays valid (its
// velocity did not change); only the three cells that entered its 3x3 neighbourhood can
// hold an earlier partner.
[[gnu::always_inline]] inline void Engine::predict_after_crossing(int i, int dx, int dy) {
  auto& a = p_[i];
  int cells[3];
  const bool interior = away_from_edges(a, 1);
  if (interior) {
    // One step on (the entering row or column), then across it.
    const int ahead = cell_of(a) + (dx != 0 ? dx : dy * m_), across = dx != 0 ? m_ : 1;
    cells[0] = ahead - across;
    cells[1] = ahead;
    cells[2] = ahead + across;
  } else if (dx != 0) {
    const int col = wrap(a.cx + dx);
    for (int k = -1; k <= 1; ++k) cells[k + 1] = cell_index(col, wrap(a.cy + k));
  } else {
    const int row = wrap(a.cy + dy);
    for (int k = -1; k <= 1; ++k) cells[k + 1] = cell_index(wrap(a.cx + k), row);
  }
  scan_cells(i, cells, 3, a.x, a.y, interior, a);
  schedule(i);
}

template <bool kHeatMoment>
void Engine::collide(int i, int j) {
  auto& a = p_[i];
  auto& b = p_[j];
  advance(a);
  advance(b);
  double rx = b.x - a.x, ry = b.y - a.y;
  minimum_image(rx, ry);
  const double r = std::sqrt(rx * rx + ry * ry);
  const double ex = rx / r, ey = ry / r;
  const double g = (a.ux - b.ux) * ex + (a.uy - b.uy) * ey;  // > 0: approaching
  if (g > 0.0) {
    const double before = a.ux * a.ux + a.uy * a.uy + b.ux * b.ux + b.uy * b.uy;
    double eps = model_.restitution(scale_ * g);
    if (tc_ > 0) {  // the TC model: elastic if either disk collided less than tc ago
      const double t = physical_time();
      double& la = last_collision_[id_[i]];
      double& lb = last_collision_[id_[j]];
      if (t - la < tc_ || t - lb < tc_) {
        eps = 1.0;
        ++tc_elastic_;
      }
      la = lb = t;
    }
    const double dv = 0.5 * (1.0 + eps) * g;
    a.ux -= dv * ex;
    a.uy -= dv * ey;
    b.ux += dv * ex;
    b.uy += dv * ey;
    u2_ += a.ux * a.ux + a.uy * a.uy + b.ux * b.ux + b.uy * b.uy - before;
    stats_.virial += sigma_ * mass_ * dv * scale_;  // sigma x impulse on one disk (physical)
    if constexpr (kHeatMoment) heat_moment_collision(a, b, rx, ry, dv, ex, ey);
  }
  ++a.count;
  ++b.count;
  ++stats_.collisions;
}

// --- the energy's Helfand moment (HeatMoment, engine.hpp) ---

void Engine::enable_heat_moment(double interval) {
  if (!(interval > 0)) throw std::invalid_argument("md: heat moment interval must be > 0");
  heat_ = HeatMoment{interval, physical_time(), 0.0, 0.0, physical_time()};
  heat_moment_current();
}

void Engine::heat_moment_current() {
  double kx = 0, ky = 0;
  for (const auto& a : p_) {
    const double u2 = a.ux * a.ux + a.uy * a.uy;
    kx += a.ux * u2;
    ky += a.uy * u2;
  }
  const double c = 0.5 * mass_ * scale_ * scale_ * scale_;  // v e = (m/2) S^3 u u^2
  heat_kx_ = c * kx;
  heat_ky_ = c * ky;
}

void Engine::heat_moment_advance(double t) {
  // G is linear between collisions: the samples before t from the current slope.
  while (heat_.next <= t) {
    const double dt = heat_.next - heat_.t;
    heat_samples_.push_back(heat_.gx + heat_kx_ * dt);
    heat_samples_.push_back(heat_.gy + heat_ky_ * dt);
    heat_.next += heat_.interval;
  }
  heat_.gx += heat_kx_ * (t - heat_.t);
  heat_.gy += heat_ky_ * (t - heat_.t);
  heat_.t = t;
}

void Engine::heat_moment_collision(const Particle& a, const Particle& b, double rx, double ry,
                                   double dv, double ex, double ey) {
  heat_moment_advance(physical_time());
  // The velocities before: the change was -dv e on a, +dv e on b.
  const double ax = a.ux + dv * ex, ay = a.uy + dv * ey;
  const double bx = b.ux - dv * ex, by = b.uy - dv * ey;
  const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
  const double a2n = a.ux * a.ux + a.uy * a.uy, b2n = b.ux * b.ux + b.uy * b.uy;
  const double c2 = 0.5 * mass_ * scale_ * scale_, c3 = c2 * scale_;  // e = (m/2) S^2 u^2
  heat_kx_ += c3 * (a.ux * a2n + b.ux * b2n - ax * a2 - bx * b2);
  heat_ky_ += c3 * (a.uy * a2n + b.uy * b2n - ay * a2 - by * b2);
  // The jump: r_a De_a + r_b De_b = (r_b - r_a) De_b, as De_a = -De_b.
  const double de_b = c2 * (b2n - b2);
  heat_.gx += rx * de_b;
  heat_.gy += ry * de_b;
}

std::vector<double> Engine::take_heat_moment_samples() {
  if (heat_.interval > 0) heat_moment_advance(physical_time());  // exact: no collision since
  std::vector<double> out;
  out.swap(heat_samples_);
  return out;
}

// The step (dx, dy) to the cell that disk a enters next: through the wall it reaches first,
// comparing the remaining distances over the speeds, rx / |ux| <= ry / |uy|, multiplied out
// (either choice is right at a corner). The same at any time before the crossing.
[[gnu::always_inline]] inline void Engine::crossing_direction(const Particle& a, int& dx,
                                                              int& dy) const {
  double rx, ry;
  wall_distances(a, rx, ry);
  // (Bitwise | and &: evaluated whole, without branches.)
  const bool along_x = (a.uy == 0) | ((a.ux != 0) & (rx * std::abs(a.uy) <= ry * std::abs(a.ux)));
  const int sx = a.ux > 0 ? 1 : -1, sy = a.uy > 0 ? 1 : -1;
  dx = along_x ? sx : 0;
  dy = along_x ? 0 : sy;
}

// Moves disk i (leaving its cell now) into the neighbouring cell; (dx, dy) is the step.
[[gnu::always_inline]] inline void Engine::cross_cell(int i, int& dx, int& dy) {
  auto& d = p_[i];
  advance(d);
  const int c = cell_of(d);
  int cx = d.cx, cy = d.cy;
  crossing_direction(d, dx, dy);
  cx += dx;
  cy += dy;
  if (cx == m_) {
    cx = 0;
    d.x -= L_;
  }
  if (cx < 0) {
    cx = m_ - 1;
    d.x += L_;
  }
  if (cy == m_) {
    cy = 0;
    d.y -= L_;
  }
  if (cy < 0) {
    cy = m_ - 1;
    d.y += L_;
  }
  cell_remove(i, c);
  d.cx = static_cast<std::int16_t>(cx);
  d.cy = static_cast<std::int16_t>(cy);
  cell_insert(i, cell_index(cx, cy));
  ++stats_.cell_crossings;
}

// Asks for what the next event of disk i will read, ahead of its use: for a collision the
// partner and the 3x3 cells around i, for a cell crossing the cell it leaves, the one it
// enters and the three cells that come into its neighbourhood.
void Engine::prefetch_event(int i) const {
  const auto& a = p_[i];
  const bool inside = away_from_edges(a, 2);
  if (queue_.time(i) == a.coll_time) {
    if (a.partner >= 0) __builtin_prefetch(&p_[a.partner]);
    if (inside) {
      const int c = cell_of(a);
      for (const int row : {c - m_, c, c + m_}) {
        __builtin_prefetch(&cell(row - 1));
        __builtin_prefetch(&cell(row + 1));
      }
      return;
    }
    const int x0 = wrap(a.cx - 1), x2 = wrap(a.cx + 1);
    for (int dy = -1; dy <= 1; ++dy) {
      const int row = wrap(a.cy + dy);
      __builtin_prefetch(&cell(cell_index(x0, row)));
      __builtin_prefetch(&cell(cell_index(x2, row)));
    }
    return;
  }
  int dx, dy;
  crossing_direction(a, dx, dy);
  __builtin_prefetch(&cell(cell_of(a)));
  if (inside) {
    const int step = dx != 0 ? dx : dy * m_, across = dx != 0 ? m_ : 1;
    const int ahead = cell_of(a) + 2 * step;
    __builtin_prefetch(&cell(cell_of(a) + step));
    __builtin_prefetch(&cell(ahead - across));
    __builtin_prefetch(&cell(ahead));
    __builtin_prefetch(&cell(ahead + across));
    return;
  }
  __builtin_prefetch(&cell(cell_index(wrap(a.cx + dx), wrap(a.cy + dy))));
  if (dx != 0) {
    const int col = wrap(a.cx + 2 * dx);
    for (int k = -1; k <= 1; ++k) __builtin_prefetch(&cell(cell_index(col, wrap(a.cy + k))));
  } else {
    const int row = wrap(a.cy + 2 * dy);
    for (int k = -1; k <= 1; ++k) __builtin_prefetch(&cell(cell_index(wrap(a.cx + k), row)));
  }
}

void Engine::synchronise() {
  for (auto& a : p_) advance(a);
}

void Engine::rescale() {
  synchronise();
  time_before_ += now_ / scale_;
  now_ = 0.0;
  // Double u (exact in binary) until the scaled energy is back above 1/4 of its reference.
  const double u2 = scaled_energy_sum();
  double factor = 1.0;
  while (0.5 * u2 * factor * factor / p_.size() < 0.25 * energy_ref_) factor *= 2.0;
  for (auto& a : p_) {
    a.ux *= factor;
    a.uy *= factor;
  }
  scale_ /= factor;
  rebuild();
  ++stats_.rescalings;
}

RunStop Engine::run(std::uint64_t collisions, double t_max) {
  // (saturated: "no collision limit", the largest count, must not wrap around)
  const std::uint64_t target =
      collisions > UINT64_MAX - stats_.collisions ? UINT64_MAX : stats_.collisions + collisions;
  return heat_.interval > 0 ? run_events<true>(target, t_max) : run_events<false>(target, t_max);
}

template <bool kHeatMoment>
RunStop Engine::run_events(std::uint64_t target, double t_max) {
  const double threshold = 0.5 * energy_ref_ * p_.size();  // u2_ below it: rescale
  const bool timed = t_max < INFINITY;                     // (spares a division per event when not)
  std::uint32_t events = 0;
  while (stats_.collisions < target) {
    if ((++events & 0xFFFFu) == 0 && stop_check_ && stop_check_()) return RunStop::kInterrupted;
    const int i = queue_.top();
    if (i < 0) return RunStop::kNoEvents;  // no disk will move into another or out of its cell
    const double t = queue_.time(i);
    if (timed && time_before_ + t / scale_ >= t_max) {
      now_ = std::clamp((t_max - time_before_) * scale_, now_, t);
      return RunStop::kTime;
    }
    queue_.pop();
    // Software pipeline: the disk of the likely next event is fetched while this one is
    // processed, and its cells once it has arrived (at N = 1e5 an event is mostly waiting for
    // memory, each step needing the one before): after this event's disks have moved, before
    // their predictions (measured +1-2% in the vortex phase over asking for them at the
    // end of the event; before this event's own moves measured the same as after them).
    const int next = queue_.next_hint();
    if (next >= 0) __builtin_prefetch(&p_[next]);
    now_ = t;
    auto& a = p_[i];
    if (a.partner >= 0 && t == a.coll_time) {
      const int j = a.partner;
      if (p_[j].count != a.partner_count) {
        ++stats_.invalid_events;
        predict(i);
        continue;
      }
      collide<kHeatMoment>(i, j);
      if (next >= 0) prefetch_event(next);
      predict_pair(i, j);
      if (u2_ < threshold) rescale();
    } else {
      int dx, dy;
      cross_cell(i, dx, dy);
      if (next >= 0) prefetch_event(next);
      predict_after_crossing(i, dx, dy);
    }
  }
  return RunStop::kCollisions;
}

std::size_t Engine::memory_bytes() const {
  return p_.capacity() * sizeof(Particle) + id_.capacity() * sizeof(int) +
         (head_.capacity() + next_.capacity()) * sizeof(std::int32_t) +
         crowded_.capacity() * sizeof(int) + queue_.memory_bytes();
}

double Engine::physical_time() const {
  return time_before_ + now_ / scale_;
}

double Engine::energy_per_particle() const {
  return 0.5 * mass_ * scale_ * scale_ * scaled_energy_sum() / p_.size();
}

void Engine::total_momentum(double& px, double& py) const {
  px = py = 0;
  for (const auto& a : p_) {
    px += a.ux;
    py += a.uy;
  }
  px *= mass_ * scale_;
  py *= mass_ * scale_;
}

double Engine::min_separation() const {
  double best = INFINITY;
  for (int i = 0; i < static_cast<int>(p_.size()); ++i) {
    const int cx = p_[i].cx, cy = p_[i].cy;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (int j = cell(cell_index(wrap(cx + dx), wrap(cy + dy))); j >= 0; j = next_[j]) {
          if (j <= i) continue;
          double rx = p_[j].x - p_[i].x, ry = p_[j].y - p_[i].y;
          minimum_image(rx, ry);
          best = std::min(best, std::sqrt(rx * rx + ry * ry) / sigma_);
        }
  }
  return best;
}

// Wider cells mean fewer crossings per free path but more candidates per prediction: at
// phi = 0.2 sigma-wide cells were fastest (cells 1.2-2 sigma wide: the same or up to 20%
// slower, docs/md.md "Performance"). In dilute gases the crossings, ~ l0 / w per free path
// l0 ~ 1 / (n sigma), dominate; the candidates of a 3x3 neighbourhood, 9 n w^2, balance them
// at w ~ n^(-2/3), and the fastest widths measured (bench of 2026-12-18, elastic, N = 1e4:
// 2, 5-6 and 12-24 sigma at phi = 0.05, 0.01, 0.002, docs/md.md "Dilute gases") follow
// w = 0.26 sigma phi^(-2/3). Above phi ~ 0.13 that is below sigma.
double cell_width_rule(double sigma, double number_density) {
  const double phi = std::numbers::pi / 4.0 * number_density * sigma * sigma;
  return sigma * std::max(1.0, 0.26 * std::pow(phi, -2.0 / 3.0));
}

std::size_t initial_lattice_side(std::size_t n) {
  return static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
}

double initial_lattice_phi_limit(std::size_t n) {
  const double ratio =
      std::sqrt(static_cast<double>(n)) / static_cast<double>(initial_lattice_side(n));
  return std::numbers::pi / 4.0 * ratio * ratio;
}

namespace {
// The disks' velocities, whose sums are px and py, moved by -(px, py)/N (no momentum) and then
// scaled to (1/2N) sum m v^2 = T0 exactly.
void remove_momentum_set_energy(std::vector<Disk>& d, double px, double py, double T0,
                                double mass) {
  const auto n = static_cast<double>(d.size());
  double u2 = 0;
  for (auto& k : d) {
    k.ux -= px / n;
    k.uy -= py / n;
    u2 += k.ux * k.ux + k.uy * k.uy;
  }
  const double f = std::sqrt(T0 / (0.5 * mass * u2 / n));
  for (auto& k : d) {
    k.ux *= f;
    k.uy *= f;
  }
}
}  // namespace

std::vector<Disk> initial_disks(std::size_t n, double box_side, double sigma, double T0,
                                double mass, std::uint64_t seed) {
  const std::size_t side = initial_lattice_side(n);
  const double a = box_side / side;
  if (a <= sigma) throw std::invalid_argument("md: too dense for the initial square lattice");
  std::mt19937_64 eng(seed);
  auto uniform = [&] { return (static_cast<double>(eng() >> 11) + 0.5) * 0x1.0p-53; };
  std::vector<Disk> d(n);
  double px = 0, py = 0;
  for (std::size_t k = 0; k < n; ++k) {
    d[k].x = (k % side + 0.5) * a;
    d[k].y = (k / side + 0.5) * a;
    const double r = std::sqrt(-2.0 * std::log(uniform())),
                 phi = 2.0 * std::numbers::pi * uniform();
    d[k].ux = r * std::cos(phi);
    d[k].uy = r * std::sin(phi);
    d[k].t = 0;
    px += d[k].ux;
    py += d[k].uy;
  }
  remove_momentum_set_energy(d, px, py, T0, mass);
  return d;
}

std::vector<Disk> equilibrated_disks(const std::vector<Disk>& lattice, double box_side,
                                     double sigma, double T0, double mass,
                                     double collisions_per_particle) {
  const physics::ElasticModel elastic;
  Engine e(box_side, sigma, mass, elastic, lattice);
  e.run(static_cast<std::uint64_t>(std::llround(collisions_per_particle * lattice.size() / 2.0)));
  e.synchronise();
  std::vector<Disk> d = e.disks();
  const double s = e.velocity_scale();
  double px = 0, py = 0;
  for (auto& k : d) {
    k.ux *= s;
    k.uy *= s;
    k.t = 0;
    px += k.ux;
    py += k.uy;
  }
  remove_momentum_set_energy(d, px, py, T0, mass);
  return d;
}

namespace {
// Adds speed sin(k x) to the velocity component `u` of every disk and removes the momentum
// its sampling on the disks leaves (the flows of add_velocity_wave and add_heat_wave).
void add_sine_flow(std::vector<Disk>& disks, double k, double speed, double Disk::*u) {
  double p = 0;
  for (auto& d : disks) {
    d.*u += speed * std::sin(k * d.x);
    p += d.*u;
  }
  for (auto& d : disks) d.*u -= p / disks.size();
}
}  // namespace

void add_velocity_wave(std::vector<Disk>& disks, double box_side, double T0, double mass,
                       VelocityWave wave, double amplitude, int mode_index) {
  add_sine_flow(disks, 2.0 * std::numbers::pi * mode_index / box_side,
                amplitude * std::sqrt(2.0 * T0 / mass),
                wave == VelocityWave::kShear ? &Disk::uy : &Disk::ux);
}

void add_temperature_wave(std::vector<Disk>& disks, double box_side, double amplitude,
                          int mode_index) {
  const double k = 2.0 * std::numbers::pi * mode_index / box_side;
  double px = 0, py = 0;
  for (auto& d : disks) {
    const double f = std::sqrt(1.0 + amplitude * std::cos(k * d.x));
    d.ux *= f;
    d.uy *= f;
    px += d.ux;
    py += d.uy;
  }
  for (auto& d : disks) {
    d.ux -= px / disks.size();
    d.uy -= py / disks.size();
  }
}

double heat_wave_density_limit(std::size_t n, double box_side, double sigma) {
  return 1.0 - sigma * static_cast<double>(initial_lattice_side(n)) / box_side;
}

void add_heat_wave(std::vector<Disk>& disks, double box_side, double sigma, double amplitude,
                   double density_amplitude, double thermal_diffusivity, int mode_index) {
  const double k = 2.0 * std::numbers::pi * mode_index / box_side;
  if (std::abs(density_amplitude) >= heat_wave_density_limit(disks.size(), box_side, sigma))
    throw std::invalid_argument(
        "md: the heat mode's density wave would push the lattice start's columns closer than "
        "sigma; lower md.initial.amplitude");
  for (auto& d : disks) d.x += density_amplitude / k * std::sin(k * d.x);
  add_temperature_wave(disks, box_side, amplitude, mode_index);
  add_sine_flow(disks, k, -thermal_diffusivity * k * density_amplitude, &Disk::ux);
}

}  // namespace viscogas::md
