// The event-driven engine's event loop: the cells, the predictions (the pair scan, the crossings,
// the walls), the events and `run`.  Everything off the loop (set-up, state, invariants,
// checkpoint) is in engine_state.cc; the two are one class, engine.h, and docs/design.md tells how
// the loop works.  This file is one translation unit so that the loop's parts inline into `run`.
#include "particles/engine.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace granscale::particles
{
  template <int dim, class Forcing, class Geometry, bool Observed>
  int Engine<dim, Forcing, Geometry, Observed>::cell_index(const int *coord) const
  {
    int index = coord[0];
    for (int k = 1; k < dim; ++k)
      index = index * n_cells_[k] + coord[k];
    return index;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::locate(const Vec<dim> &x, int *coord) const
  {
    for (int k = 0; k < dim; ++k)
      {
        int c = static_cast<int>(std::floor(x[k] / cell_size_[k]));
        coord[k] = std::clamp(c, 0, n_cells_[k] - 1);
      }
  }

  // Cells are fixed-capacity arrays of particle indices, so that the
  // particles around a cell can be gathered with copies of constant length
  // (no data-dependent branch per cell); removal moves the cell's last entry
  // into the hole.  A full cell makes all cells larger (rare, O(cells)).
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::insert_in_cell(int i, int cell)
  {
    if (cell_record(cell)[0] == cell_stride_ - 1)
      grow_cells();
    std::int32_t *record = cell_record(cell);
    record[1 + record[0]++] = i;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::remove_from_cell(int i, int cell)
  {
    // a linear search of the few entries (in the line the scans load anyway) instead of a
    // per-particle slot index, which would be one more random access per crossing at large N
    std::int32_t *record = cell_record(cell);
    std::int32_t *slots = record + 1;
    const int last = --record[0];
    int m = 0;
    while (slots[m] != i)
      ++m;
    slots[m] = slots[last];
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  Vec<dim> Engine<dim, Forcing, Geometry, Observed>::position(int i) const
  {
    const Particle<dim> &p = particles_[i];
    const double dt = now_ - p.t;
    Vec<dim> x = axpy(p.x, dt, p.v);
    if constexpr (Geometry::has_gravity)
      x = axpy(x, 0.5 * dt * dt, geometry_.gravity);
    return x;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  Vec<dim> Engine<dim, Forcing, Geometry, Observed>::velocity(int i) const
  {
    const Particle<dim> &p = particles_[i];
    if constexpr (Geometry::has_gravity)
      return axpy(p.v, now_ - p.t, geometry_.gravity);
    else
      return p.v;
  }

  // Free flight to the present.  Under gravity the flight is a parabola and
  // the kinetic stress integral of the particle over it is added here, in
  // closed form: int_0^T (v + g s)(x)(v + g s) ds.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::advance(int i)
  {
    Particle<dim> &p = particles_[i];
    const double dt = now_ - p.t;
    if constexpr (Observed)
      if (observer_ != nullptr && dt > 0.0)
      {
        if constexpr (Geometry::has_gravity)
          observer_->flight(p.x, p.v, geometry_.gravity, dt);
        else
          observer_->flight(p.x, p.v, Vec<dim>::zero(), dt);
      }
    if constexpr (Geometry::has_gravity)
      {
        const Vec<dim> &g = geometry_.gravity;
        Tensor2<dim> &k = window_.kinetic_integral;
        k.add_outer(dt, p.v, p.v);
        k.add_outer(0.5 * dt * dt, p.v, g);
        k.add_outer(0.5 * dt * dt, g, p.v);
        k.add_outer(dt * dt * dt / 3.0, g, g);
        p.x = axpy(axpy(p.x, dt, p.v), 0.5 * dt * dt, g);
        p.v = axpy(p.v, dt, g);
      }
    else
      p.x = axpy(p.x, dt, p.v);
    p.t = now_;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  int Engine<dim, Forcing, Geometry, Observed>::neighbour(const int *coord, const int *offset, Vec<dim> &shift) const
  {
    int index = 0;
    for (int k = 0; k < dim; ++k)
      {
        int c = coord[k] + offset[k];
        double s = 0.0;
        if (!geometry_.periodic(k) && (c < 0 || c >= n_cells_[k]))
          {
            shift = Vec<dim>::zero();
            return dummy_cell_; // beyond a wall: nobody there
          }
        if (c < 0)
          {
            c += n_cells_[k];
            s = box_[k];
          }
        else if (c >= n_cells_[k])
          {
            c -= n_cells_[k];
            s = -box_[k];
          }
        shift[k] = s;
        index = index * n_cells_[k] + c;
      }
    return index;
  }

  // The hot loop: the two earliest collisions of i with the particles of a
  // set of cells.  The second one lets a stale prediction be replaced
  // without a new scan (see run()).  The lower bound of the root,
  // c / (-2b), rejects most approaching pairs before the square root.
  template <int dim, class Forcing, class Geometry, bool Observed>
  template <bool wraps>
  inline void Engine<dim, Forcing, Geometry, Observed>::scan_cells(int i, const Vec<dim> &xi, const Vec<dim> &vi, const int *cells,
                                              const Vec<dim> *shifts, int n_cells, Candidates &best)
  {
    // gather: copy whole cell arrays (constant length), advance by the count
    const int capacity = cell_stride_;
    int *gathered = gather_.data();
    std::uint8_t *from = gather_cell_.data();
    int count = 0;
    auto gather = [&](auto chunks) {
      // `chunks` is a compile-time constant when known, so the copy unrolls
      constexpr int fixed = decltype(chunks)::value;
      const int n_chunks = fixed > 0 ? fixed : capacity / 4;
      for (int a = 0; a < n_cells; ++a)
        {
          const int cell = cells[a];
          const std::int32_t *record = &cells_[std::size_t(cell) * capacity];
          for (int m = 0; m < n_chunks; ++m)
            std::memcpy(gathered + count + 4 * m, record + 1 + 4 * m, 4 * sizeof(std::int32_t));
          if constexpr (wraps)
            std::memset(from + count, a, capacity);
          count += record[0];
        }
    };
    switch (capacity)
      {
        case 4:
          gather(std::integral_constant<int, 1>());
          break;
        case 8:
          gather(std::integral_constant<int, 2>());
          break;
        case 12:
          gather(std::integral_constant<int, 3>());
          break;
        case 16:
          gather(std::integral_constant<int, 4>());
          break;
        default:
          gather(std::integral_constant<int, 0>());
      }
    for (int k = 0; k < count; ++k)
      __builtin_prefetch(&particles_[gathered[k]]);

    double dt1 = best.first.time - now_, dt2 = best.second.time - now_;
    int j1 = -1, j2 = -1;
    for (int k = 0; k < count; ++k)
      {
        const int j = gathered[k];
        Vec<dim> dr, dv;
        separation(xi, vi, particles_[j], dr, dv);
        if constexpr (wraps)
          dr += shifts[from[k]];
        offer(i, j, dr, dv, dt1, dt2, j1, j2);
      }
    finish_scan(dt1, dt2, j1, j2, best);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  [[gnu::always_inline]] inline void Engine<dim, Forcing, Geometry, Observed>::separation(const Vec<dim> &xi,
                                                                                        const Vec<dim> &vi,
                                                                                        const Particle<dim> &pj,
                                                                                        Vec<dim> &dr,
                                                                                        Vec<dim> &dv) const
  {
    const double dtj = now_ - pj.t;
    for (int d = 0; d < dim; ++d)
      {
        dr[d] = xi[d] - (pj.x[d] + pj.v[d] * dtj);
        dv[d] = vi[d] - pj.v[d];
        if constexpr (Geometry::has_gravity)
          {
            // both fall alike: only j's own flight time enters
            dr[d] -= 0.5 * geometry_.gravity[d] * dtj * dtj;
            dv[d] -= geometry_.gravity[d] * dtj;
          }
      }
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  [[gnu::always_inline]] inline void Engine<dim, Forcing, Geometry, Observed>::offer(int i, int j, const Vec<dim> &dr,
                                                                                   const Vec<dim> &dv, double &dt1,
                                                                                   double &dt2, int &j1,
                                                                                   int &j2) const
  {
    // One branch for both filters: approaching (b < 0) and able to beat the
    // second candidate (lower bound c / (-2b) of the root). Most pairs fail
    // one of them, so the branch is well predicted; two separate branches
    // would mispredict on the coin toss of b.
    const double b = dot(dr, dv);
    const double c = dot(dr, dr) - sigma2_;
    if (!((b < 0.0) & (c <= -2.0 * b * dt2)))
      return;
    const double disc = b * b - dot(dv, dv) * c;
    if (disc < 0.0 || j == i)
      return;
    // smaller root, in the cancellation-free form c / (-b + sqrt(disc));
    // an approaching pair found overlapping by round-off collides now
    const double dt = c <= 0.0 ? 0.0 : c / (-b + std::sqrt(disc));
    if (dt < dt1)
      {
        dt2 = dt1;
        j2 = j1;
        dt1 = dt;
        j1 = j;
      }
    else if (dt < dt2)
      {
        dt2 = dt;
        j2 = j;
      }
  }

  // The scan's winners become the candidates. A winner found (j1) with no second from the scan
  // (j2) means the old first candidate was displaced into second place, where it keeps its record.
  template <int dim, class Forcing, class Geometry, bool Observed>
  [[gnu::always_inline]] inline void Engine<dim, Forcing, Geometry, Observed>::finish_scan(double dt1, double dt2,
                                                                                         int j1, int j2,
                                                                                         Candidates &best) const
  {
    if (j1 >= 0 && j2 < 0)
      best.second = best.first;
    if (j1 >= 0)
      best.first = {now_ + dt1, j1, particles_[j1].counter};
    if (j2 >= 0)
      best.second = {now_ + dt2, j2, particles_[j2].counter};
  }

  // Rods keep their order: the partners of rod i can only be rods i - 1 and i + 1. On a periodic
  // line the storage is a ring and the neighbour's image is the one on its side (the separations
  // are below one box length, so one wrap suffices); beyond a wall there is nobody.
  template <int dim, class Forcing, class Geometry, bool Observed>
  inline void Engine<dim, Forcing, Geometry, Observed>::scan_neighbours(int i, const Vec<dim> &xi, const Vec<dim> &vi,
                                                                        Candidates &best)
  {
    const int n = settings_.n;
    const bool periodic = geometry_.periodic(0);
    double dt1 = best.first.time - now_, dt2 = best.second.time - now_;
    int j1 = -1, j2 = -1;
    const int left = i > 0 ? i - 1 : (periodic ? n - 1 : -1);
    const int right = i < n - 1 ? i + 1 : (periodic ? 0 : -1);
    Vec<dim> dr, dv;
    if (left >= 0)
      {
        separation(xi, vi, particles_[left], dr, dv); // > 0: the left rod is behind
        if (periodic && dr[0] < 0.0)
          dr[0] += box_[0];
        offer(i, left, dr, dv, dt1, dt2, j1, j2);
      }
    if (right >= 0)
      {
        separation(xi, vi, particles_[right], dr, dv); // < 0: the right rod is ahead
        if (periodic && dr[0] > 0.0)
          dr[0] -= box_[0];
        offer(i, right, dr, dv, dt1, dt2, j1, j2);
      }
    finish_scan(dt1, dt2, j1, j2, best);
  }

  // Cells around `coord` from a table of offsets.  Away from the box faces
  // they are the cell plus precomputed linear deltas and need no image
  // shift; only cells on a face take the slow path.  Returns whether any
  // periodic image shift is non-zero.
  template <int dim, class Forcing, class Geometry, bool Observed>
  inline bool Engine<dim, Forcing, Geometry, Observed>::neighbour_cells(const int *coord, const int *offsets, const int *deltas, int count,
                                                   int *cells, Vec<dim> *shifts) const
  {
    bool interior = true;
    for (int k = 0; k < dim; ++k)
      interior &= (coord[k] > 0) & (coord[k] < n_cells_[k] - 1);
    if (interior)
      {
        const int base = cell_index(coord);
        for (int a = 0; a < count; ++a)
          cells[a] = base + deltas[a];
        return false;
      }
    for (int a = 0; a < count; ++a)
      cells[a] = neighbour(coord, offsets + a * dim, shifts[a]);
    return true;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  inline void Engine<dim, Forcing, Geometry, Observed>::prefetch_particle(int i) const
  {
    if (i < 0)
      return;
    __builtin_prefetch(&particles_[i]);
    __builtin_prefetch(&records_[i]);
    if constexpr (!Particle<dim>::holds_cell)
      __builtin_prefetch(coords_of(i));
  }

  // The cell records of the 3^d cells around particle i (its
  // coordinates must be loaded already).  Rows along the last axis are
  // contiguous: a few lines per row.  At the box faces the wrapped cells are
  // not fetched (a prefetch is only a hint).
  template <int dim, class Forcing, class Geometry, bool Observed>
  inline void Engine<dim, Forcing, Geometry, Observed>::prefetch_neighbourhood(int i) const
  {
    if constexpr (ordered)
      {
        // rods: the neighbours' records, next to i's own (the wrapped ones at the ends are not fetched)
        __builtin_prefetch(&particles_[std::max(i - 1, 0)]);
        __builtin_prefetch(&particles_[std::min(i + 1, settings_.n - 1)]);
        return;
      }
    const int base = cell_index(coords_of(i));
    // the last axis is the fastest in the linear index and the slowest digit
    // of the table: entries a < 3^(dim-1) start the rows (last offset -1)
    for (int a = 0; a < n_full / 3; ++a)
      prefetch_cells(base + full_delta_[a], 3);
  }

  // The records of `count` consecutive cells from `first` (clamped to the grid: a hint only).
  template <int dim, class Forcing, class Geometry, bool Observed>
  inline void Engine<dim, Forcing, Geometry, Observed>::prefetch_cells(int first, int count) const
  {
    first = std::clamp(first, 0, n_cell_records_ - 1);
    const int end = std::min(first + count - 1, n_cell_records_ - 1);
    const char *records = reinterpret_cast<const char *>(cell_record(first));
    const std::size_t bytes = std::size_t(end - first + 1) * cell_stride_ * sizeof(std::int32_t);
    for (std::size_t b = 0; b < bytes; b += 64)
      __builtin_prefetch(records + b);
    __builtin_prefetch(records + bytes - 1);
  }

  // A crossing touches the cell it leaves, the cell it enters and the layer beyond: request them
  // all at once, so that at large N their misses overlap instead of following one another (the
  // wrapped cells at a box face are not fetched).
  template <int dim, class Forcing, class Geometry, bool Observed>
  inline void Engine<dim, Forcing, Geometry, Observed>::prefetch_crossing(int i, int axis_code) const
  {
    if constexpr (ordered)
      return; // a periodic wrap touches no cell
    const int *coord = coords_of(i);
    const int base = cell_index(coord);
    int stride = 1;
    for (int k = dim - 1; k > axis_code / 2; --k)
      stride *= n_cells_[k];
    const int entered = base + (axis_code % 2 ? stride : -stride);
    prefetch_cells(base, 1);
    prefetch_cells(entered, 1);
    for (int a = 0; a < n_layer; ++a)
      prefetch_cells(entered + layer_delta_[axis_code][a], 1);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::compute_event(int i)
  {
    const Vec<dim> xi = position(i);
    const Vec<dim> vi = velocity(i);
    const int *coord = coords_of(i);
    const double h = horizon(i);
    Candidates best{{h, -1, 0}, {h, -1, 0}};
    if constexpr (ordered)
      scan_neighbours(i, xi, vi, best);
    else
      {
        constexpr int n_neighbours = n_full;
        int cells[n_neighbours];
        Vec<dim> shifts[n_neighbours];
        const bool wraps = neighbour_cells(coord, full_offsets_[0], full_delta_, n_neighbours, cells, shifts);
        if (wraps)
          scan_cells<true>(i, xi, vi, cells, shifts, n_neighbours, best);
        else
          scan_cells<false>(i, xi, vi, cells, shifts, n_neighbours, best);
      }
    records_[i].candidates = best;
    finish_prediction(i, xi, vi, best.first);
  }

  // Combine the collision candidate with the particle's own events.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::finish_prediction(int i, const Vec<dim> &xi, const Vec<dim> &vi,
                                                        const Candidate &best)
  {
    const int *coord = coords_of(i);
    // no candidate before the horizon (best.time is then the horizon itself): the event is the
    // particle's own crossing or wall hit, or none; the kick at the horizon comes from the bath
    Event e{best.time, best.partner, best.partner_counter, EventKind::collision, 0};
    if (best.partner < 0)
      {
        e.time = std::numeric_limits<double>::infinity();
        e.kind = EventKind::none;
      }
    auto consider = [&](double dt, EventKind kind, int code) { consider_event(e, dt, kind, code, -1); };
    for (int k = 0; k < dim; ++k)
      {
        const double vk = vi[k];
        if constexpr (!Geometry::has_gravity)
          {
            if (vk > 0.0)
              consider(((coord[k] + 1) * cell_size_[k] - xi[k]) / vk, EventKind::cell_crossing, 2 * k + 1);
            else if (vk < 0.0)
              consider((coord[k] * cell_size_[k] - xi[k]) / vk, EventKind::cell_crossing, 2 * k);
          }
        else
          {
            // parabolic flight: crossings of the cell faces, and the walls
            // where the side is walled (the centre stops sigma/2 from them)
            const double ak = geometry_.gravity[k];
            const bool walled = !geometry_.periodic(k);
            const double lower = coord[k] * cell_size_[k], upper = (coord[k] + 1) * cell_size_[k];
            // next to a wall: in the cell at the wall, or (rods) first or last in the order;
            // rods between walls have no crossings at all
            bool at_lower = coord[k] == 0, at_upper = coord[k] == n_cells_[k] - 1;
            if constexpr (ordered)
              {
                at_lower = i == 0;
                at_upper = i == settings_.n - 1;
              }
            const bool crossings = !(ordered && walled);
            // the walls' own contact searches: gap, vn, an are the distance to the resting face's
            // contact plane and the normal velocity and acceleration
            const auto contacts = [&](const Wall &wall, double gap, double vn, double an, int code) {
              wall_contacts(wall,
                            Approach<dim>{gap, vn, an, xi, vi, geometry_.gravity, k, 0.5 * settings_.diameter,
                                          time(), coord[0] * cell_size_[0], (coord[0] + 1) * cell_size_[0]},
                            code, e);
            };
            if (walled && at_upper)
              contacts(geometry_.upper[k], box_[k] - 0.5 * settings_.diameter - xi[k], -vk, -ak, 2 * k + 1);
            else if (crossings)
              consider(time_to_plane(upper - xi[k], -vk, -ak), EventKind::cell_crossing, 2 * k + 1);
            if (!(walled && at_lower))
              {
                if (crossings)
                  consider(time_to_plane(xi[k] - lower, vk, ak), EventKind::cell_crossing, 2 * k);
              }
            else
              contacts(geometry_.lower[k], xi[k] - 0.5 * settings_.diameter, vk, ak, 2 * k);
          }
      }
    // (a forcing's kicks are not in the calendar: run() takes them from the forcing's wheel)
    records_[i].event = e;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::wall_contacts(const Wall &wall, const Approach<dim> &a, int code,
                                                               Event &e) const
  {
    if constexpr (Geometry::has_walls) // the periodic engines compile none of the kinds
      visit_wall(
        [&](const auto &kind) {
          kind.contacts(
            a, [&](double dt, int bump) { consider_event(e, dt, EventKind::wall, code, bump); },
            [&] { return e.time - now_; });
        },
        wall);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::predict(int i)
  {
    compute_event(i);
    queue_.update(i, records_[i].event.time);
  }

  // A stale collision event (its partner has changed since) is replaced by
  // the second-best candidate of the same scan if that partner is still
  // unchanged.  This is exact: every pair (i, k) with k unchanged collides no
  // earlier than the second candidate, and a k that changed has re-predicted
  // and scanned i itself, so its own event covers the pair.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::repredict_stale(int i)
  {
    Candidates &best = records_[i].candidates;
    const Candidate second = best.second;
    if (second.partner >= 0 && particles_[second.partner].counter == second.partner_counter)
      {
        best.first = second;
        best.second = {horizon(i), -1, 0};
        finish_prediction(i, position(i), velocity(i), best.first);
        queue_.update(i, records_[i].event.time);
        return;
      }
    predict(i);
  }

  // After a crossing only the layer of cells the particle moved towards is
  // new; the old candidate is still exact if its partner has not changed.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::predict_after_crossing(int i, int axis_code)
  {
    Candidates best = records_[i].candidates;
    if (best.first.partner >= 0 && particles_[best.first.partner].counter != best.first.partner_counter)
      {
        predict(i);
        return;
      }
    if (best.second.partner >= 0 && particles_[best.second.partner].counter != best.second.partner_counter)
      best.second = {horizon(i), -1, 0};
    const Vec<dim> xi = position(i);
    const Vec<dim> vi = velocity(i);
    if constexpr (ordered)
      {
        // a periodic wrap: the neighbours and their candidate times are unchanged
        records_[i].candidates = best;
        finish_prediction(i, xi, vi, best.first);
        queue_.update(i, records_[i].event.time);
        return;
      }
    const int *coord = coords_of(i);
    int cells[n_layer];
    Vec<dim> shifts[n_layer];
    if (neighbour_cells(coord, layer_offsets_[axis_code][0], layer_delta_[axis_code], n_layer, cells, shifts))
      scan_cells<true>(i, xi, vi, cells, shifts, n_layer, best);
    else
      scan_cells<false>(i, xi, vi, cells, shifts, n_layer, best);
    records_[i].candidates = best;
    finish_prediction(i, xi, vi, best.first);
    queue_.update(i, records_[i].event.time);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::flush_kinetic_integral()
  {
    const double dt = now_ - kinetic_since_;
    if (dt == 0.0)
      return;
    if constexpr (!Geometry::has_gravity)
      {
        // velocities are constant between events: the integral is K dt
        const double inv_mass = 1.0 / settings_.n;
        Tensor2<dim> k = kinetic_tensor_;
        k.add_outer(-inv_mass, total_momentum_, total_momentum_);
        window_.kinetic_integral.add(dt, k);
        window_.energy_integral += 0.5 * kinetic_tensor_.trace() * dt;
      }
    // (under gravity each particle adds its own flight integral in advance())
    window_.duration += dt;
    kinetic_since_ = now_;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::change_velocity(int i, const Vec<dim> &v_new)
  {
    Particle<dim> &p = particles_[i];
    kinetic_tensor_.add_outer(-1.0, p.v, p.v);
    kinetic_tensor_.add_outer(1.0, v_new, v_new);
    total_momentum_ += v_new;
    total_momentum_ -= p.v;
    p.v = v_new;
    ++p.counter;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::collide(int i, int j)
  {
    advance(i);
    advance(j);
    Particle<dim> &pi = particles_[i];
    Particle<dim> &pj = particles_[j];
    Vec<dim> dr = pi.x - pj.x;
    // minimum image: partners are in neighbouring cells, so at most one box
    // length off (no library call to round on the collision path)
    for (int k = 0; k < dim; ++k)
      if (geometry_.periodic(k))
        {
          if (dr[k] > 0.5 * box_[k])
            dr[k] -= box_[k];
          else if (dr[k] < -0.5 * box_[k])
            dr[k] += box_[k];
        }
    const double distance = std::sqrt(norm_square(dr));
    Vec<dim> normal = (1.0 / distance) * dr;
    const double gn = dot(pi.v - pj.v, normal);

    double alpha = settings_.restitution;
    if (settings_.collapse_time > 0.0)
      {
        if (now_ - records_[i].last_collision < settings_.collapse_time || now_ - records_[j].last_collision < settings_.collapse_time)
          alpha = 1.0;
        records_[i].last_collision = now_;
        records_[j].last_collision = now_;
      }

    // dv_i = -(1+alpha)/2 (g.n) n, dv_j = -dv_i  (m = 1)
    const Vec<dim> dv = (-0.5 * (1.0 + alpha) * gn) * normal;
    flush_kinetic_integral();
    change_velocity(i, pi.v + dv);
    change_velocity(j, pj.v - dv);

    window_.collisional_virial.add_outer(1.0, dr, dv);
    const double dissipated = 0.25 * (1.0 - alpha * alpha) * gn * gn;
    window_.energy_dissipated += dissipated;
    if constexpr (Observed)
      if (observer_ != nullptr)
        observer_->collision(pi.x, dr, dv, dissipated);
    ++window_.collisions;
    ++counts_.collisions;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::cross_cell(int i, int axis_code)
  {
    const int axis = axis_code / 2;
    int *coord = coords_of(i);
    if constexpr (ordered)
      {
        // the one cell is the box: a crossing is a periodic wrap
        particles_[i].x[axis] += axis_code % 2 ? -box_[axis] : box_[axis];
        ++counts_.cell_crossings;
        return;
      }
    remove_from_cell(i, cell_index(coord));
    if (axis_code % 2)
      {
        if (++coord[axis] == n_cells_[axis])
          {
            coord[axis] = 0;
            particles_[i].x[axis] -= box_[axis];
          }
      }
    else
      {
        if (--coord[axis] < 0)
          {
            coord[axis] = n_cells_[axis] - 1;
            particles_[i].x[axis] += box_[axis];
          }
      }
    insert_in_cell(i, cell_index(coord));
    ++counts_.cell_crossings;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::kick(int i)
  {
    if constexpr (Forcing::active)
      {
        advance(i);
        Vec<dim> v = particles_[i].v;
        const double e_old = 0.5 * norm_square(v);
        forcing_.kick(i, ids_[i], v);
        flush_kinetic_integral();
        window_.energy_injected += 0.5 * norm_square(v) - e_old;
        change_velocity(i, v);
        ++counts_.kicks;
      }
  }

  // A particle meets a wall: the wall's kind decides where the contact is and the bounce
  // (particles/walls.h); the TC model applies to walls as to pairs.  Resting-particle rule: under
  // gravity towards the wall, a particle that would leave with a normal speed below
  // v_rest = sqrt(2 |g_n| h_rest), h_rest = `rest_height` sigma, leaves with v_rest instead, so that a
  // particle coming to rest on a floor (inelastic collapse against the wall) cannot stall the event
  // loop; the energy this adds (at most m |g_n| h_rest per application) is booked as injected, and the
  // applications are counted.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::hit_wall(int i, int axis_code, int bump)
  {
    if constexpr (Geometry::has_walls)
      {
        const int k = axis_code / 2;
        visit_wall([&](const auto &wall) { hit_wall_of(wall, i, axis_code, bump); },
                   axis_code % 2 ? geometry_.upper[k] : geometry_.lower[k]);
      }
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  template <class Kind>
  void Engine<dim, Forcing, Geometry, Observed>::hit_wall_of(const Kind &wall, int i, int axis_code, int bump)
  {
    static_assert(!Kind::moves || Kind::floor_only, "a moving face is a floor's");
    advance(i);
    if constexpr (Kind::has_bumps)
      if (bump != -1)
        {
          hit_bump(wall, i, axis_code, bump);
          return;
        }
    const int k = axis_code / 2;
    const bool upper = axis_code % 2;
    const int inward = upper ? -1 : 1;
    Particle<dim> &p = particles_[i];
    double wall_position = upper ? box_[k] : 0.0, wall_velocity = 0.0;
    if constexpr (Kind::moves)
      {
        wall_position = wall.height(time());
        wall_velocity = wall.velocity(time());
        // a check scheduled where the root search did not settle: no contact yet
        const double gap = p.x[k] - 0.5 * settings_.diameter - wall_position;
        if (gap > 1e-9 * settings_.diameter || p.v[k] - wall_velocity >= 0.0)
          return;
      }
    p.x[k] = wall_position + inward * 0.5 * settings_.diameter; // no round-off drift
    bool elastic = false;
    if (settings_.collapse_time > 0.0)
      {
        elastic = now_ - records_[i].last_collision < settings_.collapse_time;
        records_[i].last_collision = now_;
      }
    const Vec<dim> v = p.v;
    Vec<dim> w = plane_bounce<dim>(wall, k, inward, v, WallDraw{geometry_.seed, ids_[i], wall_hits_[i]++}, elastic,
                                   time());
    const double pull = -inward * geometry_.gravity[k]; // > 0: gravity presses on this wall
    if (apply_resting_rule(w[k], inward, wall_velocity, pull, settings_.rest_height, settings_.diameter))
      ++counts_.resting;
    book_wall_hit(i, axis_code, v, w, Kind::driving);
  }

  // A wall hit's books (book_wall_sums, engine.h), its report to the observer, then the new velocity.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::book_wall_hit(int i, int axis_code, const Vec<dim> &v, const Vec<dim> &w,
                                                     bool driving)
  {
    flush_kinetic_integral();
    book_wall_sums(window_, axis_code, v, w, driving);
    if constexpr (Observed)
      if (observer_ != nullptr)
        observer_->wall_hit(particles_[i].x, axis_code, w - v);
    change_velocity(i, w);
    ++counts_.wall_hits;
  }

  // A particle meets fixed bump m of a bumpy floor: the collision rule with an
  // infinitely heavy partner along the line of centres, the TC model and the
  // resting-particle rule as for plane walls.  A check scheduled where the
  // contact search did not settle finds no contact and changes nothing.
  template <int dim, class Forcing, class Geometry, bool Observed>
  template <class Kind>
  void Engine<dim, Forcing, Geometry, Observed>::hit_bump(const Kind &wall, int i, int axis_code, int bump)
  {
    Particle<dim> &p = particles_[i];
    const double R = wall.reach(settings_.diameter);
    Vec<dim> d = p.x;
    d[0] -= wall.bump_offset(bump);
    const double distance = std::sqrt(norm_square(d));
    const Vec<dim> normal = (1.0 / distance) * d;
    const Vec<dim> v = p.v;
    const double vn = dot(v, normal);
    if (distance > R * (1.0 + 1e-9) || vn >= 0.0)
      return;
    p.x = axpy(d, R / distance - 1.0, d); // exactly at contact
    p.x[0] += wall.bump_offset(bump);
    bool elastic = false;
    if (settings_.collapse_time > 0.0)
      {
        elastic = now_ - records_[i].last_collision < settings_.collapse_time;
        records_[i].last_collision = now_;
      }
    Vec<dim> w = wall.bump_bounce(normal, v, elastic);
    const double pull = -dot(geometry_.gravity, normal);
    if (pull > 0.0)
      {
        const double v_rest = std::sqrt(2.0 * pull * settings_.rest_height * settings_.diameter);
        const double wn = dot(w, normal);
        if (wn < v_rest)
          {
            w = axpy(w, v_rest - wn, normal);
            ++counts_.resting;
          }
      }
    ++wall_hits_[i];
    book_wall_hit(i, axis_code, v, w, Kind::driving);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  StopReason Engine<dim, Forcing, Geometry, Observed>::run(double t_stop, std::uint64_t collision_limit)
  {
    while (true)
      {
        if constexpr (Forcing::active)
          {
            // the bath's next kick, if it comes before the calendar's next event
            const double t = forcing_.next_kick_time();
            if (t < queue_.top_time())
              {
                if (!(t < t_stop))
                  {
                    if (t_stop > now_)
                      now_ = t_stop;
                    return StopReason::time_reached;
                  }
                now_ = t;
                const int i = forcing_.next_kicked();
                kick(i);
                predict(i);
                continue;
              }
          }
        const int i = queue_.top();
        const double t = queue_.top_time();
        if (!(t < t_stop))
          {
            if (t_stop > now_)
              now_ = t_stop;
            return StopReason::time_reached;
          }
        now_ = t;
        // The next event is one of the top's eight children or one of the
        // particles this event re-predicts: start loading the children's data
        // now, so that at large N their cache misses overlap this event's work.
        for (int k = 0; k < EventQueue::arity; ++k)
          prefetch_particle(queue_.near_top(k));
        const Event e = records_[i].event;
        switch (e.kind)
          {
            case EventKind::collision:
              {
                const int j = e.partner;
                if (particles_[j].counter != e.partner_counter)
                  {
                    ++counts_.stale;
                    repredict_stale(i);
                    break;
                  }
                prefetch_particle(j);
                // i's cells load while j's record is awaited
                prefetch_neighbourhood(i);
                queue_.prefetch(j);
                collide(i, j);
                // j's neighbourhood loads while i's is scanned
                prefetch_neighbourhood(j);
                predict(i);
                predict(j);
                if (counts_.collisions >= collision_limit)
                  return StopReason::collision_limit;
                break;
              }
            case EventKind::cell_crossing:
              prefetch_crossing(i, e.axis);
              cross_cell(i, e.axis);
              predict_after_crossing(i, e.axis);
              break;
            case EventKind::wall:
              if constexpr (Geometry::has_walls)
                hit_wall(i, e.axis, e.partner);
              predict(i);
              break;
            case EventKind::none:
              // only reachable if the top event is at infinity
              if (t_stop > now_)
                now_ = t_stop;
              return StopReason::time_reached;
          }
      }
  }

#define GRANSCALE_INSTANTIATE_ENGINE(d, F, G, O) template class Engine<d, F, G, O>;
  GRANSCALE_ENGINES(GRANSCALE_INSTANTIATE_ENGINE)
#undef GRANSCALE_INSTANTIATE_ENGINE
} // namespace granscale::particles
