// The event-driven engine for smooth inelastic hard rods, disks and spheres.
//
// Design (see docs/design.md for the full story):
//  - Delayed states: each particle stores (x, v, t), its position at its own
//    last update time t.  Only the particles taking part in an event are
//    advanced; everybody else is evaluated on the fly.
//  - One scheduled event per particle in an indexed 8-ary heap
//    (`EventQueue`); stale collision events are detected with per-particle
//    event counters and re-predicted when they surface (lazy invalidation).
//  - Periodic cell grid with cells of side >= sigma; a cell crossing is an
//    event of its own, so the neighbourhood of a particle is always the 3^d
//    cells around its own.  Crossing a box face wraps the stored position.
//  - Compile-time forcing policy (`NoForcing`, `KramersBath`): a scene
//    without forcing compiles without it.
//  - The clock is kept small: `synchronize()` advances every particle to the
//    present and moves the time origin there, so time differences keep full
//    precision in long runs.
//  - Observables that change only at events are integrated exactly: the
//    kinetic stress integral, the collisional virial from the impulses, the
//    energy dissipated and injected.
#pragma once

#include "common/huge_page_allocator.h"
#include "common/vec.h"
#include "particles/event_queue.h"
#include "particles/observer.h"
#include "particles/forcing.h"
#include "particles/geometry.h"

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace granscale::particles
{
  enum class EventKind : std::uint8_t
  {
    none = 0,
    collision = 1,
    cell_crossing = 2,
    wall = 4
  };

  /// Hot per-particle data, aligned so that a record never straddles two cache lines: 32 bytes
  /// for rods, one line for disks and spheres.  Disks keep their cell coordinates here (one access
  /// less per event at large N; a rod's is always 0, the line is one cell); spheres have no room
  /// left and keep them apart.
  template <int dim>
  struct alignas(dim == 1 ? 32 : 64) Particle
  {
    static constexpr bool holds_cell = dim < 3;
    Vec<dim> x;            ///< position at time t (inside the stored cell up to round-off)
    Vec<dim> v;            ///< velocity
    double t;              ///< time of the last update of x
    std::uint32_t counter; ///< incremented whenever v changes
    std::int32_t cell[holds_cell ? dim : 1]; ///< cell coordinates (unused padding for spheres)
  };
  static_assert(sizeof(Particle<1>) == 32 && sizeof(Particle<2>) == 64 && sizeof(Particle<3>) == 64);

  struct Event
  {
    double time;
    std::int32_t partner;          ///< other particle for a collision
    std::uint32_t partner_counter; ///< partner's counter at prediction
    EventKind kind;
    std::uint8_t axis; ///< cell crossing or wall: 2*dim_index + (direction > 0)
  };

  /// Counters and sums over the current measurement window.  The runner reads
  /// them at each synchronisation and calls `Engine::reset_window()`.
  template <int dim>
  struct WindowSums
  {
    double duration = 0.0;             ///< simulated time covered
    std::uint64_t collisions = 0;      ///< binary collisions
    double energy_dissipated = 0.0;    ///< by collisions, > 0
    double energy_injected = 0.0;      ///< net work of the forcing
    Tensor2<dim> kinetic_integral{};   ///< integral of sum m (v-u)(x)(v-u) dt
    Tensor2<dim> collisional_virial{}; ///< sum over collisions r_ij (x) dp_i
    double energy_integral = 0.0;      ///< integral of total kinetic energy dt
    /// walls (WalledBox only), index 2k (lower) and 2k+1 (upper) for axis k:
    double wall_energy[6] = {};  ///< kinetic energy the wall gave to particles (negative: taken)
    double wall_impulse[6] = {}; ///< momentum along +axis the wall gave to particles
    double wall_shear[6] = {};   ///< momentum along axis 0 the wall gave to particles
    std::uint64_t wall_hits[6] = {};
  };

  /// The window's books of a wall hit that took a particle's velocity from v to w at face `axis_code`
  /// (2k: the lower, 2k + 1: the upper face of axis k): the energy a driving wall (thermal,
  /// vibrating, moving) exchanges is booked as injected (net, either sign), a passive one's as
  /// dissipated but for what the resting-particle rule adds; the face's energy, normal impulse,
  /// shear along axis 0 and hit count.  The engine and the DSMC gas book alike.
  template <int dim>
  inline void book_wall_sums(WindowSums<dim> &window, int axis_code, const Vec<dim> &v, const Vec<dim> &w, bool driving)
  {
    const int k = axis_code / 2;
    const double de = 0.5 * (norm_square(w) - norm_square(v));
    if (driving || de > 0.0)
      window.energy_injected += de;
    else
      window.energy_dissipated -= de;
    window.wall_energy[axis_code] += de;
    window.wall_impulse[axis_code] += w[k] - v[k];
    window.wall_shear[axis_code] += w[0] - v[0];
    ++window.wall_hits[axis_code];
  }

  struct EventCounts
  {
    std::uint64_t collisions = 0;
    std::uint64_t cell_crossings = 0;
    std::uint64_t kicks = 0;
    std::uint64_t wall_hits = 0;
    std::uint64_t resting = 0; ///< wall hits where the resting-particle rule applied
    std::uint64_t stale = 0;   ///< invalidated collision predictions re-done
    std::uint64_t events() const { return collisions + cell_crossings + kicks + wall_hits + stale; }
  };

  /// Best collision found for a particle, kept apart from its scheduled
  /// event so that a cell crossing only needs to scan the new layer of cells.
  struct Candidate
  {
    double time;
    std::int32_t partner;
    std::uint32_t partner_counter;
  };

  /// The two best collisions of the last scan of a particle.
  struct Candidates
  {
    Candidate first, second;
  };

  /// Everything the event loop reads about a particle's schedule, in one
  /// cache line: its event, its two best candidates and (TC model) the time
  /// of its last collision.
  struct alignas(64) EventRecord
  {
    Event event;
    Candidates candidates;
    double last_collision;
  };

  struct EngineSettings
  {
    int n = 0;
    double diameter = 1.0;
    double restitution = 1.0;
    double collapse_time = 0.0; ///< TC model t_c; 0 disables it
    /// Cells are at least one diameter wide and hold about this many
    /// particles on average (larger cells at low density mean fewer crossings);
    /// 0: the measured best, `automatic_cell_occupancy`.
    double cell_occupancy = 0.0;
    /// Resting-particle rule (walls under gravity): a particle leaving a wall
    /// it is pressed on by gravity leaves at least as fast as a fall from
    /// this height, in diameters.
    double rest_height = 1e-6;
  };

  /// The cell occupancy measured fastest (docs/performance.md, "Cell width"): 0.5 while the
  /// engine's arrays (`bytes` in all) stay within a few MB of cache, or the gas is dense; for
  /// larger disk systems below packing fraction 0.3, where every cell crossing is an event on cold
  /// data, 1.5 (fewer crossings for more candidates per scan).  Spheres: 0.5 (at N = 1e6, 1.5 is
  /// slower at packing 0.2, 5 % faster at 0.05).  Rods have no cells (`Engine::ordered`).
  inline double automatic_cell_occupancy(int dim, double bytes, double packing_fraction)
  {
    return dim == 2 && bytes > 4.0 * (1 << 20) && packing_fraction < 0.3 ? 1.5 : 0.5;
  }

  /// The settings every scene passes on from its own (the rest keep their defaults).
  inline EngineSettings engine_settings(int n, double diameter, double restitution, double collapse_time)
  {
    EngineSettings e;
    e.n = n;
    e.diameter = diameter;
    e.restitution = restitution;
    e.collapse_time = collapse_time;
    return e;
  }

  enum class StopReason
  {
    time_reached,
    collision_limit
  };

  /// Storage of the large per-particle and per-cell arrays.
  template <class T>
  using LargeArray = std::vector<T, HugePageAllocator<T>>;

  /// `Observed`: report flights, collisions and wall hits to an EventObserver (set_observer); an
  /// engine with Observed = false compiles without any trace of it.
  template <int dim, class Forcing = NoForcing, class Geometry = PeriodicBox<dim>, bool Observed = false>
  class Engine
  {
  public:
    /// Rods cannot pass one another: the storage is kept in their order along the line, the only
    /// possible partners of rod i are rods i - 1 and i + 1 (a ring if periodic), and the line is
    /// one cell whose faces are the box's, so there are no cell crossings but the periodic wraps.
    static constexpr bool ordered = dim == 1;

    Engine(const EngineSettings &settings, const Vec<dim> &box, Forcing forcing = Forcing(),
           Geometry geometry = Geometry());

    /// Install positions and velocities (all at time 0) and predict all events.
    /// Throws std::invalid_argument on overlaps or positions outside the box.
    /// Rods are stored in their order along the line (`id(i)` tells which is which).
    void set_state(const std::vector<Vec<dim>> &x, const std::vector<Vec<dim>> &v);

    /// Process events until the clock reaches `t_stop` (relative to the
    /// current time origin) or `collision_limit` total collisions were done.
    StopReason run(double t_stop, std::uint64_t collision_limit = std::numeric_limits<std::uint64_t>::max());

    /// Advance all particles to the present and move the time origin there.
    void synchronize();

    /// Reorder particle storage along the cell grid, for cache locality (rods: already in
    /// their order, nothing to do). Requires a synchronized state. Identities are kept in `ids()`.
    void sort_spatially();

    void reset_window();
    /// After an equilibration: synchronize, set the absolute time to zero and
    /// clear all counters, sums and TC memories (the state is kept).
    void restart_clock();
    const WindowSums<dim> &window() const { return window_; }
    const EventCounts &counts() const { return counts_; }

    /// Absolute simulated time.
    double time() const { return time_origin_ + now_; }
    /// Clock relative to the current origin.
    double clock() const { return now_; }

    int size() const { return settings_.n; }
    const Vec<dim> &box() const { return box_; }
    double volume() const;
    const EngineSettings &settings() const { return settings_; }
    void set_restitution(double r) { settings_.restitution = r; }
    Forcing &forcing() { return forcing_; }

    /// Position of particle i at the present (not stored).
    Vec<dim> position(int i) const;
    /// Velocity of particle i at the present.
    Vec<dim> velocity(int i) const;
    std::uint64_t id(int i) const { return ids_[i]; }
    const std::vector<std::uint64_t> &ids() const { return ids_; }

    double kinetic_energy() const;
    Vec<dim> momentum() const;
    /// (sum m |v - u|^2) / (d N) with u the mean velocity.
    double temperature() const;

    /// Overwrite velocities (e.g. after melting); re-predicts everything.
    void set_velocities(const std::vector<Vec<dim>> &v);

    /// Exhaustive consistency check for tests: no overlaps (beyond a relative
    /// round-off `tolerance`), every particle in its cell, the heap valid and
    /// no event in the past. Returns an empty string or a description.
    std::string check_invariants(double tolerance = 1e-9) const;

    /// Report flights, collisions and wall hits to `observer` (Observed engines only; nullptr:
    /// nobody). The observer must outlive the engine's use of it.
    template <bool O = Observed, std::enable_if_t<O, int> = 0>
    void set_observer(EventObserver<dim> *observer)
    {
      observer_ = observer;
    }

    /// Bytes held per particle by the engine's arrays.
    double bytes_per_particle() const;

    /// Binary checkpoint of the complete dynamical state.
    void save(std::ostream &out) const;
    void load(std::istream &in);

  private:
    void predict(int i);
    /// Software prefetch of a particle's record, schedule and cell coordinates.
    void prefetch_particle(int i) const;
    /// Software prefetch of the cell arrays around particle i.
    void prefetch_neighbourhood(int i) const;
    /// Software prefetch of the cells a crossing of particle i along axis_code touches.
    void prefetch_crossing(int i, int axis_code) const;
    void prefetch_cells(int first, int count) const;
    /// Bytes per particle of the record, the schedule and the id.
    static constexpr double own_bytes_per_particle()
    {
      return sizeof(Particle<dim>) + sizeof(EventRecord) + sizeof(std::uint64_t);
    }
    /// The same with one heap entry, before the engine exists (the cell-occupancy rule).
    static constexpr double record_bytes_per_particle()
    {
      return own_bytes_per_particle() + EventQueue::bytes_per_entry();
    }
    void compute_event(int i);
    /// How far ahead a prediction of particle i must look: to its next kick under a forcing (it
    /// is predicted afresh then, so no later collision can be its next event), else forever.
    double horizon(int i) const
    {
      if constexpr (Forcing::active)
        return forcing_.next_kick(i);
      else
        return std::numeric_limits<double>::infinity();
    }
    void recompute_sums();
    std::string check_invariants_positions(double tolerance) const;
    void predict_after_crossing(int i, int axis_code);
    void finish_prediction(int i, const Vec<dim> &xi, const Vec<dim> &vi, const Candidate &best);
    /// Event e becomes the event `kind` (`code`, `partner`) dt from now if that is earlier.
    void consider_event(Event &e, double dt, EventKind kind, int code, int partner) const
    {
      const double t = now_ + std::max(dt, 0.0);
      if (t < e.time)
        {
          e.time = t;
          e.kind = kind;
          e.axis = static_cast<std::uint8_t>(code);
          if (kind != EventKind::collision)
            e.partner = partner; // a wall event keeps the bump it will hit (-1: the plane)
        }
    }
    /// The contacts of particle a with `wall` (its kind's search, particles/walls.h) into e.  Out of
    /// line, so that a prediction away from the walls carries none of the kinds' code.
    [[gnu::noinline]] void wall_contacts(const Wall &wall, const Approach<dim> &a, int code, Event &e) const;
    template <bool wraps>
    void scan_cells(int i, const Vec<dim> &xi, const Vec<dim> &vi, const int *cells, const Vec<dim> *shifts,
                    int n_cells, Candidates &best);
    /// Rods: the two neighbours in the order.
    void scan_neighbours(int i, const Vec<dim> &xi, const Vec<dim> &vi, Candidates &best);
    /// Separation and relative velocity of i (at xi, vi now) from particle j's delayed state.
    void separation(const Vec<dim> &xi, const Vec<dim> &vi, const Particle<dim> &pj, Vec<dim> &dr,
                    Vec<dim> &dv) const;
    /// The pair test: j becomes the first or second candidate if it collides sooner.
    void offer(int i, int j, const Vec<dim> &dr, const Vec<dim> &dv, double &dt1, double &dt2, int &j1,
               int &j2) const;
    void finish_scan(double dt1, double dt2, int j1, int j2, Candidates &best) const;
    /// Reorder the storage so that slot k holds what slot order[k] held.
    void permute_storage(const std::vector<int> &order);
    void grow_cells();
    void repredict_stale(int i);
    void build_neighbour_tables();
    bool neighbour_cells(const int *coord, const int *offsets, const int *deltas, int count, int *cells,
                         Vec<dim> *shifts) const;
    /// Neighbour cell of coord + offset with its periodic image shift.
    int neighbour(const int *coord, const int *offset, Vec<dim> &shift) const;
    void collide(int i, int j);
    void cross_cell(int i, int axis_code);
    void kick(int i);
    void hit_wall(int i, int axis_code, int bump);
    /// A hit of the plane face of a wall of kind `Kind` (or, for bump >= 0, of bump `bump` of it).
    template <class Kind>
    void hit_wall_of(const Kind &wall, int i, int axis_code, int bump);
    template <class Kind>
    void hit_bump(const Kind &wall, int i, int axis_code, int bump);
    void book_wall_hit(int i, int axis_code, const Vec<dim> &v, const Vec<dim> &w, bool driving);
    void advance(int i);
    void flush_kinetic_integral();
    void change_velocity(int i, const Vec<dim> &v_new);

    int cell_index(const int *coord) const;
    void locate(const Vec<dim> &x, int *coord) const;
    void insert_in_cell(int i, int cell);
    void remove_from_cell(int i, int cell);
    void build_cells();
    void predict_all();
    /// After load: std::runtime_error naming what a checkpoint's state holds that no run can reach
    /// (arrays of the wrong size, ids that are not a permutation, a position, velocity or time that
    /// is not finite or lies outside the box or after the clock, cells out of range, cell lists
    /// that do not hold every particle once in its own cell), then overlaps, walls and the rods' order
    /// (`check_invariants_positions`).  O(N).
    void validate_loaded_state() const;

    EngineSettings settings_;
    Vec<dim> box_;
    Forcing forcing_;
    Geometry geometry_;
    int dummy_cell_ = 0; ///< an always-empty cell, neighbour of cells at a wall
    LargeArray<std::uint64_t> wall_hits_; ///< per particle, for the thermal-wall noise (walls only)

    // cell grid
    int n_cells_[dim];
    // neighbour tables: offsets and linear index deltas of the 3^d cells
    // around a cell, and of the layer entered by a crossing (per axis code)
    static constexpr int n_full = dim == 1 ? 3 : (dim == 2 ? 9 : 27);
    static constexpr int n_layer = n_full / 3;
    int full_offsets_[n_full][dim];
    int full_delta_[n_full];
    int layer_offsets_[2 * dim][n_layer][dim];
    int layer_delta_[2 * dim][n_layer];
    double sigma2_;
    double cell_size_[dim];
    /// Cell c is the record cells_[c * cell_stride_ ...]: its count, then up to cell_stride_ - 1
    /// particle indices, so that a row of cells is a few consecutive cache lines.
    int cell_stride_ = 4;
    int n_cell_records_ = 0;
    LargeArray<std::int32_t> cells_;
    std::int32_t *cell_record(int cell) { return &cells_[std::size_t(cell) * cell_stride_]; }
    const std::int32_t *cell_record(int cell) const { return &cells_[std::size_t(cell) * cell_stride_]; }
    void allocate_cells();
    std::vector<std::int32_t> gather_;     ///< scratch: candidates of one prediction
    std::vector<std::uint8_t> gather_cell_;

    // per-particle data
    LargeArray<Particle<dim>> particles_;
    LargeArray<std::int32_t> coords_; ///< dim cell coordinates per particle (spheres only)
    std::int32_t *coords_of(int i)
    {
      if constexpr (Particle<dim>::holds_cell)
        return particles_[i].cell;
      else
        return &coords_[std::size_t(i) * dim];
    }
    const std::int32_t *coords_of(int i) const
    {
      if constexpr (Particle<dim>::holds_cell)
        return particles_[i].cell;
      else
        return &coords_[std::size_t(i) * dim];
    }
    LargeArray<EventRecord> records_;
    std::vector<std::uint64_t> ids_;
    EventQueue queue_;

    double now_ = 0.0;
    double time_origin_ = 0.0;

    // running sums for the exact kinetic-stress integral
    Tensor2<dim> kinetic_tensor_{}; ///< sum m v (x) v, current
    Vec<dim> total_momentum_{};
    double kinetic_since_ = 0.0; ///< time up to which the integral is done

    WindowSums<dim> window_;
    EventCounts counts_;
    EventObserver<dim> *observer_ = nullptr;
  };

  /// The engines the library compiles, X(dim, Forcing, Geometry, Observed) each: declared here,
  /// instantiated by engine.cc (the class) and engine_state.cc (its members off the event loop).
  /// A scene that needs another engine adds it here.
#define GRANSCALE_ENGINES(X) \
  X(1, NoForcing, WalledBox<1>, false) \
  X(2, NoForcing, WalledBox<2>, false) \
  X(3, NoForcing, WalledBox<3>, false) \
  X(1, NoForcing, PeriodicBox<1>, false) \
  X(2, NoForcing, PeriodicBox<2>, false) \
  X(3, NoForcing, PeriodicBox<3>, false) \
  X(1, KramersBath<1>, PeriodicBox<1>, false) \
  X(2, KramersBath<2>, PeriodicBox<2>, false) \
  X(3, KramersBath<3>, PeriodicBox<3>, false) \
  X(1, NoForcing, WalledBox<1>, true) \
  X(2, NoForcing, WalledBox<2>, true) \
  X(3, NoForcing, WalledBox<3>, true) \
  X(2, NoForcing, PeriodicBox<2>, true) \
  X(3, NoForcing, PeriodicBox<3>, true) \
  X(2, KramersBath<2>, PeriodicBox<2>, true) \
  X(3, KramersBath<3>, PeriodicBox<3>, true)

#define GRANSCALE_DECLARE_ENGINE(d, F, G, O) extern template class Engine<d, F, G, O>;
  GRANSCALE_ENGINES(GRANSCALE_DECLARE_ENGINE)
#undef GRANSCALE_DECLARE_ENGINE
} // namespace granscale::particles
