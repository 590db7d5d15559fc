#pragma once
// Event-driven molecular dynamics of smooth hard disks in a periodic square box
// (physics.md section 7). Collision rule for an approaching pair with unit vector e from i
// to j and normal impact speed g = -(v_j - v_i).e > 0:
//     v_i' = v_i - ((1 + eps)/2) ((v_i - v_j).e) e,   v_j' = v_j + ((1 + eps)/2) ((v_i - v_j).e) e,
// eps = eps(g_physical) from the case's collision model (physics::CollisionModel).
//
// Algorithm (docs/md.md): cell lists with cells at least sigma wide (wider in dilute gases,
// cell_width_rule), stored as singly linked lists (a 4-byte head per cell, a 4-byte link per
// disk: at N = 1e5 the data must stay small to stay in the caches); one predicted event per disk,
// its earliest collision or cell crossing, in the O(1) calendar queue of Paul, J. Comput. Phys.
// 221, 615 (2007) (event_calendar.hpp); a predicted collision with partner j is valid only if j's
// collision counter is unchanged (lazy invalidation); after a cell crossing the disk keeps its
// predicted collision and looks only at the three cells that came into its 3x3
// neighbourhood (Rapaport, "The Art of Molecular Dynamics Simulation", ch. 14); after a
// collision both disks are predicted in one pass over their two neighbourhoods
// (predict_pair, the same results as two predict() calls); disks are
// advanced only when they take part in an event (each carries its own time). Disks are
// stored in cell order, re-sorted at every resync(), so that neighbours are close in
// memory; ids (the order of the initial state, of snapshots and checkpoints) are kept.
// At N = 1e5 an event mostly waits for memory: the disk of the likely next event (the
// calendar's next_hint()) is fetched during the current one, and the cells it will read
// once that disk is in; the random choices (wall, direction) are made without branches.
//
// Keeping numbers O(1) over 27 decades of cooling: the engine integrates scaled velocities
// u = v / S. When the scaled energy (kept up to date collision by collision) falls below
// 1/4 of its initial value, all disks are brought to the current time, u is doubled and S
// halved (exact in binary) until it is back above, and the epoch clock is reset to 0; the
// physical time is the sum over epochs of (epoch time)/S. eps is evaluated at the physical
// speed S g. So neither velocities nor the clock the events are scheduled on leave O(1).
// Overlaps: a pair found overlapping and approaching (round-off) collides at once.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>
#include <viscogas/md/event_calendar.hpp>
#include <viscogas/physics/collision_model.hpp>

namespace viscogas::md {

// A disk as the engine's users see it (initial state, snapshots, checkpoints).
struct Disk {
  double x, y;    // position at the disk's own time t
  double ux, uy;  // scaled velocity (physical velocity = S u)
  double t;       // epoch time of the last update
};

struct MdStats {
  std::uint64_t collisions = 0;  // binary collisions
  std::uint64_t cell_crossings = 0;
  std::uint64_t invalid_events = 0;  // predictions found stale when popped
  std::uint64_t rescalings = 0;
  double virial = 0.0;  // sum over collisions of sigma x impulse (physical), for P
};

// The energy's Helfand moment G(t) = integral over [t0, t] of the energy current
//     J_E = sum_i v_i e_i + sum over collisions of delta(t - t_c) (r_i - r_j) De_i,
// e_i = m v_i^2 / 2, De_i the energy disk i gains at the collision (De_j = -De_i: elastic
// gas only). Physical units. With the total momentum zero J_E is the heat current, and
// Helfand's form of the Green-Kubo relation gives the heat conductivity (docs/md.md,
// "Green-Kubo"): kappa(tau) = <|G(t + tau) - G(t)|^2> / (4 A T^2 tau) in 2D, A the box area.
// Sum v_i e_i changes only at collisions, so G is exact: linear in t between them.
struct HeatMoment {
  double interval = 0.0;      // physical time between samples of G; 0: G is not computed
  double next = 0.0;          // physical time of the next sample
  double gx = 0.0, gy = 0.0;  // G at physical time t
  double t = 0.0;
};

// Everything that determines the future of a run right after Engine::resync(): a
// checkpoint. Restoring it and continuing reproduces the uninterrupted run exactly. Disks
// and counts are in id order.
struct EngineState {
  std::vector<Disk> disks;
  std::vector<std::uint64_t> counts;
  double scale = 1.0, time_before = 0.0, energy_ref = 1.0;
  MdStats stats;
  HeatMoment heat;  // heat.interval = 0: not computed
  // The TC model (Engine::enable_tc_model): tc = 0 off; each disk's last collision (physical
  // time, id order) and the collisions it made elastic.
  double tc = 0.0;
  std::vector<double> last_collision;
  std::uint64_t tc_elastic = 0;
};

enum class RunStop {
  kCollisions,   // the requested number of collisions happened
  kTime,         // physical time t_max reached
  kNoEvents,     // nothing will ever happen in the box (every disk at rest)
  kInterrupted,  // the stop check (set_stop_check) asked to stop
};

class Engine {
 public:
  Engine(double box_side, double sigma, double mass, const physics::CollisionModel& model,
         const std::vector<Disk>& disks);
  Engine(double box_side, double sigma, double mass, const physics::CollisionModel& model,
         const EngineState& state);
  // Brings every disk to the current time, folds the epoch clock into the physical time
  // (epoch time 0 again) and predicts every event anew: the state is then fully given by
  // state(). Runs call it at fixed collision counts, so that a run resumed from a
  // checkpoint taken there repeats the uninterrupted one bit for bit.
  void resync();
  EngineState state() const;
  // Processes events until `collisions` more binary collisions have happened, or until
  // physical time t_max: then the clock is set to t_max exactly (no event at or after it is
  // processed; disks reach it at the next synchronise() or resync()). UINT64_MAX collisions:
  // no limit.
  RunStop run(std::uint64_t collisions, double t_max = INFINITY);
  // Brings every disk to the current time (positions then valid for all).
  void synchronise();

  std::size_t size() const { return p_.size(); }
  // The disks in id order (a copy; positions at each disk's own time: call after
  // synchronise() or resync() for a snapshot at one time).
  std::vector<Disk> disks() const;
  double velocity_scale() const { return scale_; }
  double physical_time() const;
  double energy_per_particle() const;                 // (1/2N) sum m v^2, physical
  void total_momentum(double& px, double& py) const;  // physical, sum m v
  const MdStats& stats() const { return stats_; }
  double collisions_per_particle() const {
    return 2.0 * static_cast<double>(stats_.collisions) / size();
  }
  // From now on the energy's Helfand moment G (HeatMoment) is sampled every `interval` of
  // physical time, the first sample (G = 0) now. Only for energy-conserving collisions (the
  // caller checks the model). Off, it costs nothing (run() picks an event loop without it).
  void enable_heat_moment(double interval);
  // The samples of G since the last call, up to the current time (x, y interleaved): the
  // k-th sample since enable_heat_moment at its time + k interval.
  std::vector<double> take_heat_moment_samples();
  // The TC model of Luding & McNamara, Granular Matter 1, 113 (1998): a collision is elastic
  // if either disk collided less than physical time tc before, so that no cluster can collapse
  // inelastically (infinitely many collisions in finite time). tc = 0: off (the default; the
  // viscoelastic eps tends to 1 at small impact speeds and needs none).
  void enable_tc_model(double tc);
  std::uint64_t tc_elastic_collisions() const { return tc_elastic_; }
  // A check that run() calls every 65 536 events (~30 ms at N = 1e5); when it returns true,
  // run() stops between two events with RunStop::kInterrupted (the state stays consistent:
  // resync() then state() is a checkpoint). nullptr: none.
  void set_stop_check(bool (*stop)()) { stop_check_ = stop; }
  // Smallest pair distance / sigma over all pairs (cell lists; call after synchronise()).
  double min_separation() const;
  double box_side() const { return L_; }
  // Heap memory held by the engine (disks, events, counters, cell lists, heap).
  std::size_t memory_bytes() const;
  // The cells: width (at least sigma, wider in dilute gases: cell_width_rule) and number per
  // side of the box.
  double cell_width() const { return cell_; }
  int cells_per_side() const { return m_; }
  // Cells at least w wide from the next resync() on, instead of cell_width_rule's (0: the
  // rule again). The trajectory is the same up to round-off (tests compare widths with it).
  void set_min_cell_width(double w) { min_cell_width_ = w; }

 private:
  // One disk as the engine keeps it: 64 bytes, one cache line, so that an event touches
  // one line per disk.
  struct alignas(64) Particle {
    double x, y, ux, uy, t;       // as in Disk
    double coll_time;             // predicted collision (epoch time), INFINITY if none
    std::uint32_t count;          // collisions so far (validity of predictions; 70 000 in
                                  // the paper run, 32 bits last to 4e9)
    std::int16_t cx, cy;          // cell (column, row): index cy * m + cx
    std::int32_t partner;         // predicted collision partner, -1 if none
    std::uint32_t partner_count;  // the partner's count when it was predicted
  };
  // No more non-overlapping disk centres fit in a cell narrower than sqrt(2) sigma: the
  // candidate arrays on the stack hold this many per cell. Wider cells (dilute gases) hold
  // up to cell_capacity_, and a neighbourhood with more candidates than the stack arrays
  // takes the slower path through crowded_.
  static constexpr int kCellCapacity = 4;

  void load(const std::vector<Disk>& disks, const std::vector<std::uint64_t>& counts);
  void rebuild();
  void find_collision(int i);
  void predict(int i);
  void predict_after_crossing(int i, int dx, int dy);
  void predict_pair(int i, int j);  // predict(i), then predict(j), after they collided
  void predict_crowded_pair(int i, int j);
  // `interior`: disk i is away_from_edges(1), so no separation needs periodic wrapping.
  void scan_cells(int i, const int* cells, int ncells, double xi, double yi, bool interior,
                  Particle& best) const;
  void scan_crowded_cells(int i, const int* cells, int ncells, double xi, double yi, bool interior,
                          Particle& best) const;
  void test_candidates(int i, const int* cand, int n, double xi, double yi, bool interior,
                       Particle& best) const;
  static void pair_test(const Particle& a, const Particle& b, int j, double rx, double ry,
                        double s2, double now, Particle& best);
  void wall_distances(const Particle& a, double& rx, double& ry) const;
  double crossing_time(const Particle& a) const;
  void advance(Particle& a) const;
  // The event loop and the collision rule, with or without the heat moment's bookkeeping
  // (HeatMoment): two instantiations, so that a run without it pays nothing for it.
  template <bool kHeatMoment>
  RunStop run_events(std::uint64_t target, double t_max);
  template <bool kHeatMoment>
  void collide(int i, int j);
  // G's bookkeeping at a collision of a and b (velocities already changed by dv along e;
  // (rx, ry) from a to b).
  void heat_moment_collision(const Particle& a, const Particle& b, double rx, double ry, double dv,
                             double ex, double ey);
  void heat_moment_advance(double t);  // G to physical time t, with the samples up to t
  void heat_moment_current();          // heat_kx_, heat_ky_ = sum v_i e_i from the velocities
  void cross_cell(int i, int& dx, int& dy);
  void rescale();
  void prefetch_event(int i) const;
  void crossing_direction(const Particle& a, int& dx, int& dy) const;
  void cell_coords(double x, double y, int& cx, int& cy) const;
  int cell_index(int cx, int cy) const { return cy * m_ + cx; }
  int cell_of(const Particle& a) const { return cell_index(a.cx, a.cy); }
  // A cell's list head (what prefetches ask for; the lists are in head_ and next_).
  const std::int32_t& cell(int c) const { return head_[c]; }
  int wrap(int c) const { return c < 0 ? c + m_ : (c >= m_ ? c - m_ : c); }  // periodic
  // Whether disk a's cell is at least r cells from the box edges: then the cells up to r
  // away are at fixed index offsets, without periodic wrapping (all but ~4r/m of cells).
  bool away_from_edges(const Particle& a, int r) const {
    return static_cast<unsigned>(a.cx - r) < inner_[r] &&
           static_cast<unsigned>(a.cy - r) < inner_[r];
  }

  void minimum_image(double& rx, double& ry) const;
  void cell_insert(int i, int c);
  void cell_remove(int i, int c);
  void schedule(int i) { queue_.update(i, std::min(p_[i].coll_time, crossing_time(p_[i]))); }
  double scaled_energy_sum() const;

  double L_, sigma_, mass_;
  const physics::CollisionModel& model_;
  std::vector<Particle> p_;            // in cell order as of the last resync()
  std::vector<int> id_;                // id of p_[k]
  int m_;                              // cells per side
  double cell_;                        // their width
  double min_cell_width_ = 0.0;        // set_min_cell_width (0: cell_width_rule)
  int cell_capacity_ = kCellCapacity;  // most disk centres a cell can hold without overlaps
  mutable std::vector<int> crowded_;   // candidates of a crowded neighbourhood
  std::vector<std::int32_t> head_;     // row by row: first disk of cell(cell_index(cx, cy)), -1
  std::vector<std::int32_t> next_;     // next disk in the same cell, -1
  std::array<int, 9> around_{};        // index offsets of the 3x3 cells around one, row by row
  // For predict_pair: the cells around two adjacent cells, as offsets from the first, with
  // bit 0 set if around the first, bit 1 if around the second; by step (dcy + 1) * 3 + dcx + 1.
  struct Union {
    int cells;
    std::array<int, 16> offset;
    std::array<unsigned char, 16> near;
  };
  std::array<Union, 9> unions_{};
  std::array<unsigned, 3> inner_{};  // cells per side at least r from the edges: max(m - 2r, 0)
  EventCalendar queue_;
  double now_ = 0.0;          // epoch time
  double scale_ = 1.0;        // S
  double time_before_ = 0.0;  // physical time of completed epochs
  double energy_ref_;  // initial scaled energy: the scaled energy stays within ~[0.2, 1] of it
  double u2_ = 0.0;    // sum of u^2, updated at each collision, recomputed at each rebuild
  MdStats stats_;
  HeatMoment heat_;
  double tc_ = 0.0;                     // the TC model's tc (0: off)
  std::vector<double> last_collision_;  // by id, physical time (TC model only)
  std::uint64_t tc_elastic_ = 0;
  bool (*stop_check_)() = nullptr;
  double heat_kx_ = 0.0, heat_ky_ = 0.0;  // sum_i v_i e_i (physical), if heat_.interval > 0
  std::vector<double> heat_samples_;      // not yet taken
};

// The narrowest cells the engine uses in a gas of `number_density` disks per unit area:
// sigma wide in dense gases (phi = 0.2: measured fastest, docs/md.md), wider in dilute ones,
// where sigma-wide cells would make a disk cross many cells per free path (crossings per
// collision grow as 1/phi) and the cell array outgrow the disks (docs/md.md, "Dilute gases").
double cell_width_rule(double sigma, double number_density);

// Initial state of physics.md section 7: a square lattice filling the box (melted by the
// dynamics), Maxwellian velocities with total momentum exactly zero and E = T0 exactly.
std::vector<Disk> initial_disks(std::size_t n, double box_side, double sigma, double T0,
                                double mass, std::uint64_t seed);
// That lattice has side x side sites, side = ceil(sqrt n); it holds n disks (spacing
// L / side > sigma) below phi = (pi / 4) (sqrt n / side)^2.
std::size_t initial_lattice_side(std::size_t n);
double initial_lattice_phi_limit(std::size_t n);
// md.initial.kind = "equilibrated": the disks melted by `collisions_per_particle` elastic
// collisions per particle, then their momentum removed and their velocities scaled to
// E = T0 exactly; positions at one time, each disk's own time 0 (the clock starts there).
std::vector<Disk> equilibrated_disks(const std::vector<Disk>& lattice, double box_side,
                                     double sigma, double T0, double mass,
                                     double collisions_per_particle);
// md.initial.kind = "shear_mode" / "longitudinal_mode": adds the flow
// u_y (shear) or u_x (longitudinal) = amplitude v_T sin(2 pi l x / L), v_T = sqrt(2 T0 / m),
// to such a state (hydro's starts of those names, physics.md s.6), and removes the momentum
// its sampling on n disks leaves. The thermal part keeps T0, so E = T0 (1 + amplitude^2 / 2)
// up to that sampling.
enum class VelocityWave { kShear, kLongitudinal };
void add_velocity_wave(std::vector<Disk>& disks, double box_side, double T0, double mass,
                       VelocityWave wave, double amplitude, int mode_index);
// md.initial.kind = "temperature_mode": T = T0 (1 + amplitude cos(2 pi l x / L)) at uniform
// density (hydro's temperature_mode): each disk's velocity scaled by sqrt(1 + amplitude
// cos(k x)); the momentum this leaves is removed, and E stays T0 up to the sampling.
void add_temperature_wave(std::vector<Disk>& disks, double box_side, double amplitude,
                          int mode_index);
// md.initial.kind = "heat_mode": the same temperature wave at uniform pressure, the elastic
// gas's heat mode (it decays at D_T k^2, D_T = kappa / (n c_p), without sound): the lattice
// columns moved to x = X + (a_n / k) sin(k X), so n = n0 (1 - a_n cos(k x)) to first order,
// a_n = amplitude x Gas::isobaric_density_response(), then add_temperature_wave, then the
// mode's own flow u_x = -D_T k a_n sin(k x), D_T = thermal_diffusivity
// (Gas::thermal_diffusivity): the density wave's decay at D_T k^2 needs it by continuity
// (without it the start is the heat mode minus that flow, and the missing flow rings as a
// sound wave of D_T k / c times the heat mode's amplitude; docs/md.md, "Heat conductivity
// from the heat mode"). The momentum the flow's sampling leaves is removed. Throws if
// |a_n| >= heat_wave_density_limit (the compressed columns would be closer than sigma).
double heat_wave_density_limit(std::size_t n, double box_side, double sigma);  // 1 - sigma/spacing
void add_heat_wave(std::vector<Disk>& disks, double box_side, double sigma, double amplitude,
                   double density_amplitude, double thermal_diffusivity, int mode_index);

}  // namespace viscogas::md
