// The event-driven engine off its event loop: the constructor and the cell grid, installing and
// reordering the state, its sums, the invariants' check, the checkpoint and the validation of a
// loaded one.  The loop is engine.cc.  Its members are instantiated one by one below, for each
// engine the library compiles (engine.h, GRANSCALE_ENGINES), since engine.cc instantiates the class.
#include "particles/engine.h"

#include "common/binary_io.h"

#include "particles/initial_state.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace granscale::particles
{
  namespace
  {
    constexpr std::uint64_t checkpoint_magic = 0x67736361'6c650006ULL; // "gscale" v6 (v3: cell records, no slot index, 8-ary heap; v4: rods in their order, one cell; v5: the calendar's two tiers; v6: the bath's kick wheel)
  } // namespace

  template <int dim, class Forcing, class Geometry, bool Observed>
  Engine<dim, Forcing, Geometry, Observed>::Engine(const EngineSettings &settings, const Vec<dim> &box, Forcing forcing,
                                         Geometry geometry)
    : settings_(settings)
    , box_(box)
    , forcing_(std::move(forcing))
    , geometry_(std::move(geometry))
  {
    if (settings.n < 1)
      throw std::invalid_argument("the number of particles must be at least 1");
    if (!(settings.diameter > 0))
      throw std::invalid_argument("the diameter must be positive");
    if (!(settings.restitution > 0 && settings.restitution <= 1))
      throw std::invalid_argument("the restitution must lie in (0, 1]");
    sigma2_ = settings.diameter * settings.diameter;
    const double density = settings.n / volume();
    if (settings_.cell_occupancy < 0)
      throw std::invalid_argument("the cell occupancy must not be negative");
    if (settings_.cell_occupancy == 0)
      {
        settings_.cell_occupancy = automatic_cell_occupancy(
          dim, record_bytes_per_particle() * settings.n, density * particle_volume(dim, settings.diameter));
      }
    const double wanted = std::max(settings.diameter, std::pow(settings_.cell_occupancy / density, 1.0 / dim));
    std::int64_t total = 1;
    for (int k = 0; k < dim; ++k)
      {
        // a periodic side needs 3 cells so that no neighbour cell is counted
        // twice; a walled side only needs room for one particle
        const bool periodic = geometry_.periodic(k);
        if (periodic && box[k] < 3.0 * settings.diameter)
          throw std::invalid_argument("every periodic side of the box must be at least 3 diameters");
        if (!periodic && box[k] < settings.diameter)
          throw std::invalid_argument("every walled side of the box must be at least 1 diameter");
        double wanted_k = wanted;
        if constexpr (Geometry::has_walls)
          if (!periodic)
            {
              for (const bool lower : {true, false})
                {
                  const std::string problem = wall_problem(lower ? geometry_.lower[k] : geometry_.upper[k], lower, dim,
                                                           k, settings.diameter, box[0], geometry_.periodic(0));
                  if (!problem.empty())
                    throw std::invalid_argument(problem);
                }
              // a floor that reaches into the box or moves wants all its contacts in the bottom cell
              wanted_k = std::max(
                wanted, std::visit([&](const auto &floor) { return floor.cell_height(settings.diameter); },
                                   geometry_.lower[k]));
            }
        n_cells_[k] = std::max(periodic ? 3 : 1, static_cast<int>(std::floor(box[k] / wanted_k)));
        if constexpr (ordered)
          n_cells_[k] = 1; // the neighbours come from the order, the cell is the box
        // never let a cell be narrower than a diameter
        while (box[k] / n_cells_[k] < settings.diameter)
          --n_cells_[k];
        cell_size_[k] = box[k] / n_cells_[k];
        total *= n_cells_[k];
      }
    if (total > (std::int64_t(1) << 31) - 1)
      throw std::invalid_argument("the cell grid is too large");
    build_neighbour_tables();
    // Cell capacity: enough for the mean occupancy plus four standard
    // deviations, never more than close packing allows; grown on overflow.
    {
      const double mean = double(settings.n) / double(total);
      double cell_volume = 1.0, reach = 1.0;
      for (int k = 0; k < dim; ++k)
        {
          cell_volume *= cell_size_[k];
          reach *= cell_size_[k] + settings.diameter;
        }
      const double packing_bound = reach * close_packing_fraction(dim) / particle_volume(dim, settings.diameter);
      const double guess = std::min(mean + 4.0 * std::sqrt(mean) + 3.0, std::floor(packing_bound));
      // a cell record is its count and capacity slots, a multiple of four ints in all
      cell_stride_ = std::max(4, (static_cast<int>(std::ceil(guess)) + 1 + 3) / 4 * 4);
      if constexpr (ordered)
        cell_stride_ = 4; // the one cell keeps no list
      (void)cell_volume;
    }
    // one more cell than the grid: always empty, stands for the cells beyond a wall
    dummy_cell_ = static_cast<int>(total);
    n_cell_records_ = static_cast<int>(total + 1);
    allocate_cells();
    const int n = settings.n;
    particles_.resize(n);
    if constexpr (!Particle<dim>::holds_cell)
      coords_.assign(std::size_t(n) * dim, 0);
    records_.resize(n);
    for (auto &r : records_)
      r.last_collision = -std::numeric_limits<double>::infinity();
    ids_.resize(n);
    for (int i = 0; i < n; ++i)
      ids_[i] = i;
    queue_.resize(n);
    if constexpr (Forcing::active)
      forcing_.initialize(n, now_);
    if constexpr (Geometry::has_walls)
      wall_hits_.assign(n, 0);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::build_neighbour_tables()
  {
    auto linear = [&](const int *offset) {
      int index = offset[0];
      for (int k = 1; k < dim; ++k)
        index = index * n_cells_[k] + offset[k];
      return index;
    };
    for (int a = 0; a < n_full; ++a)
      {
        int rest = a;
        for (int k = 0; k < dim; ++k)
          {
            full_offsets_[a][k] = rest % 3 - 1;
            rest /= 3;
          }
        full_delta_[a] = linear(full_offsets_[a]);
      }
    for (int code = 0; code < 2 * dim; ++code)
      for (int a = 0; a < n_layer; ++a)
        {
          int rest = a;
          for (int k = 0; k < dim; ++k)
            {
              if (k == code / 2)
                layer_offsets_[code][a][k] = (code % 2) ? 1 : -1;
              else
                {
                  layer_offsets_[code][a][k] = rest % 3 - 1;
                  rest /= 3;
                }
            }
          layer_delta_[code][a] = linear(layer_offsets_[code][a]);
        }
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  double Engine<dim, Forcing, Geometry, Observed>::volume() const
  {
    double v = 1.0;
    for (int k = 0; k < dim; ++k)
      v *= box_[k];
    return v;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::grow_cells()
  {
    const LargeArray<std::int32_t> old = cells_;
    const int old_stride = cell_stride_;
    cell_stride_ += 4;
    allocate_cells();
    for (int cell = 0; cell < n_cell_records_; ++cell)
      std::copy_n(&old[std::size_t(cell) * old_stride], old_stride, cell_record(cell));
  }

  // Records of cell_stride_ ints (count, then slots) and one record of padding: a gather copies
  // cell_stride_ ints from the first slot on, one past its record.
  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::allocate_cells()
  {
    cells_.assign(std::size_t(n_cell_records_ + 1) * cell_stride_, 0);
    gather_.assign(std::size_t(n_full + 1) * cell_stride_, 0);
    gather_cell_.assign(gather_.size(), 0);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::build_cells()
  {
    if constexpr (ordered)
      return; // rods are found through their order, the one cell keeps no list
    for (int cell = 0; cell < n_cell_records_; ++cell)
      cell_record(cell)[0] = 0;
    for (int i = 0; i < settings_.n; ++i)
      insert_in_cell(i, cell_index(coords_of(i)));
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::set_state(const std::vector<Vec<dim>> &x, const std::vector<Vec<dim>> &v)
  {
    const int n = settings_.n;
    if (static_cast<int>(x.size()) != n || static_cast<int>(v.size()) != n)
      throw std::invalid_argument("set_state: wrong number of particles");
    for (int i = 0; i < n; ++i)
      {
        Particle<dim> &p = particles_[i];
        for (int k = 0; k < dim; ++k)
          {
            double xk = x[i][k];
            if (geometry_.periodic(k))
              {
                xk -= box_[k] * std::floor(xk / box_[k]);
                if (xk >= box_[k])
                  xk = 0.0;
              }
            else if (xk < 0.5 * settings_.diameter || xk > box_[k] - 0.5 * settings_.diameter)
              throw std::invalid_argument("initial state: particle " + std::to_string(i) +
                                          " is not between the walls along axis " + std::to_string(k));
            p.x[k] = xk;
          }
        p.v = v[i];
        p.t = now_;
        p.counter = 0;
        locate(p.x, coords_of(i));
      }
    if constexpr (ordered)
      {
        std::vector<int> order(n);
        for (int i = 0; i < n; ++i)
          order[i] = i;
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return particles_[a].x[0] < particles_[b].x[0]; });
        permute_storage(order);
      }
    build_cells();
    recompute_sums();
    const std::string problem = check_invariants_positions(1e-12);
    if (!problem.empty())
      throw std::invalid_argument("initial state: " + problem);
    predict_all();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::set_velocities(const std::vector<Vec<dim>> &v)
  {
    synchronize();
    for (int i = 0; i < settings_.n; ++i)
      {
        particles_[i].v = v[i];
        ++particles_[i].counter;
      }
    recompute_sums();
    predict_all();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::recompute_sums()
  {
    kinetic_tensor_ = Tensor2<dim>::zero();
    total_momentum_ = Vec<dim>::zero();
    for (const auto &p : particles_)
      {
        kinetic_tensor_.add_outer(1.0, p.v, p.v);
        total_momentum_ += p.v;
      }
    kinetic_since_ = now_;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::predict_all()
  {
    std::vector<double> times(settings_.n);
    for (int i = 0; i < settings_.n; ++i)
      {
        compute_event(i);
        times[i] = records_[i].event.time;
      }
    queue_.build(times);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::synchronize()
  {
    flush_kinetic_integral();
    const double dt = now_;
    for (int i = 0; i < settings_.n; ++i)
      {
        advance(i);
        particles_[i].t = 0.0;
        records_[i].event.time -= dt;
        records_[i].candidates.first.time -= dt;
        records_[i].candidates.second.time -= dt;
        records_[i].last_collision -= dt;
      }
    queue_.shift(dt);
    if constexpr (Forcing::active)
      forcing_.shift(dt);
    time_origin_ += dt;
    now_ = 0.0;
    recompute_sums();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::sort_spatially()
  {
    if constexpr (ordered)
      return; // rods are stored in their order along the line already
    const int n = settings_.n;
    std::vector<int> order;
    order.reserve(n);
    for (int cell = 0; cell < n_cell_records_; ++cell)
      for (int m = 0; m < cell_record(cell)[0]; ++m)
        order.push_back(cell_record(cell)[1 + m]);
    permute_storage(order);
    build_cells();
    std::vector<double> times(n);
    for (int k = 0; k < n; ++k)
      times[k] = records_[k].event.time;
    queue_.build(times);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::permute_storage(const std::vector<int> &order)
  {
    const int n = settings_.n;
    std::vector<int> inverse(n);
    for (int k = 0; k < n; ++k)
      inverse[order[k]] = k;

    auto permute = [&](auto &values, std::size_t stride) {
      auto copy = values;
      for (int k = 0; k < n; ++k)
        for (std::size_t s = 0; s < stride; ++s)
          values[k * stride + s] = copy[std::size_t(order[k]) * stride + s];
    };
    permute(particles_, 1);
    if constexpr (!Particle<dim>::holds_cell)
      permute(coords_, dim);
    permute(records_, 1);
    permute(ids_, 1);
    for (int k = 0; k < n; ++k)
      {
        if (records_[k].event.partner >= 0)
          records_[k].event.partner = inverse[records_[k].event.partner];
        for (Candidate *c : {&records_[k].candidates.first, &records_[k].candidates.second})
          if (c->partner >= 0)
            c->partner = inverse[c->partner];
      }
    if constexpr (Forcing::active)
      forcing_.permute(order);
    if constexpr (Geometry::has_walls)
      permute(wall_hits_, 1);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::reset_window()
  {
    flush_kinetic_integral();
    window_ = WindowSums<dim>();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::restart_clock()
  {
    synchronize();
    time_origin_ = 0.0;
    counts_ = EventCounts();
    window_ = WindowSums<dim>();
    for (auto &r : records_)
      r.last_collision = -std::numeric_limits<double>::infinity();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  double Engine<dim, Forcing, Geometry, Observed>::kinetic_energy() const
  {
    double e = 0.0;
    for (int i = 0; i < settings_.n; ++i)
      e += 0.5 * norm_square(velocity(i));
    return e;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  Vec<dim> Engine<dim, Forcing, Geometry, Observed>::momentum() const
  {
    Vec<dim> m = Vec<dim>::zero();
    for (int i = 0; i < settings_.n; ++i)
      m += velocity(i);
    return m;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  double Engine<dim, Forcing, Geometry, Observed>::temperature() const
  {
    const Vec<dim> m = momentum();
    return (2.0 * kinetic_energy() - norm_square(m) / settings_.n) / (dim * settings_.n);
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  std::string Engine<dim, Forcing, Geometry, Observed>::check_invariants_positions(double tolerance) const
  {
    std::ostringstream problem;
    const double limit = sigma2_ * (1.0 - tolerance);
    for (int i = 0; i < settings_.n; ++i)
      {
        const Vec<dim> xi = position(i);
        const int *coord = coords_of(i);
        for (int k = 0; k < dim; ++k)
          if (!geometry_.periodic(k))
            {
              const double slack = tolerance * box_[k] + 1e-12;
              double floor = 0.0;
              if constexpr (Geometry::has_walls)
                floor = std::visit([&](const auto &wall) { return wall.height(time()); }, geometry_.lower[k]);
              if (xi[k] < floor + 0.5 * settings_.diameter - slack ||
                  xi[k] > box_[k] - 0.5 * settings_.diameter + slack)
                {
                  problem << "particle " << ids_[i] << " is beyond a wall along axis " << k;
                  return problem.str();
                }
            }
        for (int k = 0; k < dim; ++k)
          {
            const double slack = tolerance * box_[k] + 1e-12;
            if (xi[k] < coord[k] * cell_size_[k] - slack || xi[k] > (coord[k] + 1) * cell_size_[k] + slack)
              {
                problem << "particle " << ids_[i] << " is outside its cell along axis " << k;
                return problem.str();
              }
          }
        if constexpr (ordered)
          continue; // the order is checked below
        constexpr int n_neighbours = n_full;
        for (int a = 0; a < n_neighbours; ++a)
          {
            int offset[dim];
            int rest = a;
            for (int k = 0; k < dim; ++k)
              {
                offset[k] = rest % 3 - 1;
                rest /= 3;
              }
            Vec<dim> shift;
            const int cell = neighbour(coord, offset, shift);
            for (int m = 0; m < cell_record(cell)[0]; ++m)
              {
                const int j = cell_record(cell)[1 + m];
                if (j <= i)
                  continue;
                const Vec<dim> dr = xi - position(j) + shift;
                if (norm_square(dr) < limit)
                  {
                    problem << "particles " << ids_[i] << " and " << ids_[j] << " overlap: distance "
                            << std::sqrt(norm_square(dr)) << " < diameter " << settings_.diameter;
                    return problem.str();
                  }
              }
          }
      }
    if constexpr (ordered)
      {
        // rods: each one and the next in the storage, which must be the next along the line, at
        // least a diameter ahead; on a periodic line the gaps must add up to one box length
        const int n = settings_.n;
        const bool periodic = geometry_.periodic(0);
        double total = 0.0;
        for (int i = 0; i < (periodic && n > 1 ? n : n - 1); ++i)
          {
            const int j = (i + 1) % n;
            double gap = position(j)[0] - position(i)[0];
            if (periodic && gap < 0.0)
              gap += box_[0];
            total += gap;
            if (gap < 0.0)
              {
                problem << "rods " << ids_[i] << " and " << ids_[j] << " are out of order";
                return problem.str();
              }
            if (gap * gap < limit)
              {
                problem << "particles " << ids_[i] << " and " << ids_[j] << " overlap: distance " << gap
                        << " < diameter " << settings_.diameter;
                return problem.str();
              }
          }
        if (periodic && n > 1 && std::abs(total - box_[0]) > 0.5 * box_[0])
          return "the rods are out of order (their gaps wind " + std::to_string(total / box_[0]) +
                 " times around the line)";
      }
    return {};
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  std::string Engine<dim, Forcing, Geometry, Observed>::check_invariants(double tolerance) const
  {
    std::string problem = check_invariants_positions(tolerance);
    if (!problem.empty())
      return problem;
    if (!queue_.valid())
      return "the event queue is not a heap";
    for (int i = 0; i < settings_.n; ++i)
      {
        if (records_[i].event.time < now_ - 1e-12 * (1.0 + std::abs(now_)))
          return "particle " + std::to_string(ids_[i]) + " has an event in the past";
        if (queue_.time_of(i) != records_[i].event.time)
          return "the queue key of particle " + std::to_string(ids_[i]) + " differs from its event";
      }
    return {};
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  double Engine<dim, Forcing, Geometry, Observed>::bytes_per_particle() const
  {
    double bytes = own_bytes_per_particle() + queue_.bytes() / settings_.n;
    bytes += (coords_.size() + cells_.size()) * sizeof(std::int32_t) / double(settings_.n);
    if constexpr (Forcing::active)
      bytes += sizeof(double) + sizeof(std::uint64_t);
    return bytes;
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::save(std::ostream &out) const
  {
    BinaryWriter w{out};
    w(checkpoint_magic);
    w(std::int32_t(dim));
    w(settings_);
    w(box_);
    w(particles_);
    w(coords_);
    w(cell_stride_);
    w(cells_);
    w(records_);
    w(ids_);
    queue_.save(w);
    w(now_);
    w(time_origin_);
    w(kinetic_tensor_);
    w(total_momentum_);
    w(kinetic_since_);
    w(window_);
    w(counts_);
    if constexpr (Forcing::active)
      forcing_.save(w);
    if constexpr (Geometry::has_walls)
      w(wall_hits_);
    if (!out)
      throw std::runtime_error("could not write the checkpoint");
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::load(std::istream &in)
  {
    BinaryReader r{in};
    std::uint64_t magic = 0;
    r(magic);
    if (magic != checkpoint_magic)
      throw std::runtime_error("not a granscale checkpoint (or a different version)");
    std::int32_t d = 0;
    r(d);
    if (d != dim)
      throw std::runtime_error("checkpoint has dimension " + std::to_string(d) + ", the run has " + std::to_string(dim));
    EngineSettings s;
    r(s);
    if (s.n != settings_.n)
      throw std::runtime_error("checkpoint has " + std::to_string(s.n) + " particles, the run has " +
                               std::to_string(settings_.n));
    settings_ = s;
    Vec<dim> box;
    r(box);
    for (int k = 0; k < dim; ++k)
      if (box[k] != box_[k])
        throw std::runtime_error("checkpoint box differs from the run's box");
    r(particles_);
    r(coords_);
    r(cell_stride_);
    r(cells_);
    gather_.assign(std::size_t(n_full + 1) * cell_stride_, 0);
    gather_cell_.assign(gather_.size(), 0);
    r(records_);
    r(ids_);
    queue_.load(r);
    r(now_);
    r(time_origin_);
    r(kinetic_tensor_);
    r(total_momentum_);
    r(kinetic_since_);
    r(window_);
    r(counts_);
    if constexpr (Forcing::active)
      forcing_.load(r);
    if constexpr (Geometry::has_walls)
      r(wall_hits_);
    validate_loaded_state();
  }

  template <int dim, class Forcing, class Geometry, bool Observed>
  void Engine<dim, Forcing, Geometry, Observed>::validate_loaded_state() const
  {
    const auto bad = [](const std::string &what) {
      throw std::runtime_error("checkpoint holds a state no run can reach: " + what);
    };
    const std::size_t n = static_cast<std::size_t>(settings_.n);
    if (particles_.size() != n || records_.size() != n || ids_.size() != n ||
        (!Particle<dim>::holds_cell && coords_.size() != n * dim))
      bad("its particle arrays have the wrong sizes");
    if (!std::isfinite(now_))
      bad("its clock is not finite");
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ids_[i] >= n || seen[ids_[i]])
          bad("its particle ids are not a permutation");
        seen[ids_[i]] = true;
      }
    double side = 1.0;
    for (int k = 0; k < dim; ++k)
      side = std::max(side, box_[k]);
    const double slack = 1e-9 * side + 1e-9 * std::abs(now_);
    for (std::size_t i = 0; i < n; ++i)
      {
        const Particle<dim> &p = particles_[i];
        const std::string which = "particle " + std::to_string(i);
        if (!std::isfinite(p.t) || p.t > now_ + slack)
          bad(which + " has a time that is not finite or lies after the clock");
        const std::int32_t *c = coords_of(static_cast<int>(i));
        for (int k = 0; k < dim; ++k)
          {
            if (!std::isfinite(p.x[k]) || !std::isfinite(p.v[k]))
              bad(which + " has a position or velocity that is not finite");
            if (p.x[k] < -slack || p.x[k] > box_[k] + slack)
              bad(which + " lies outside the box");
            if (c[k] < 0 || c[k] >= n_cells_[k])
              bad(which + " is in a cell outside the grid");
          }
      }
    if constexpr (!ordered)
      {
        if (cell_stride_ < 2 || cells_.size() != std::size_t(n_cell_records_ + 1) * cell_stride_)
          bad("its cell lists have the wrong size");
        std::vector<int> listed(n, 0);
        for (int cell = 0; cell < n_cell_records_; ++cell)
          {
            const std::int32_t *record = cell_record(cell);
            if (record[0] < 0 || record[0] > cell_stride_ - 1 || (cell == dummy_cell_ && record[0] != 0))
              bad("a cell list has an impossible count");
            for (int j = 1; j <= record[0]; ++j)
              {
                const std::int32_t i = record[j];
                if (i < 0 || std::size_t(i) >= n || cell_index(coords_of(i)) != cell)
                  bad("a cell list holds a particle that is not in that cell");
                ++listed[std::size_t(i)];
              }
          }
        for (int count : listed)
          if (count != 1)
            bad("its cell lists do not hold every particle once");
      }
    // with the arrays sound, the geometry: no overlap, nobody beyond a wall or outside its cell, rods
    // in their order (a looser round-off than the tests' check: a checkpoint's state is trusted to 1e-7)
    const std::string problem = check_invariants_positions(1e-7);
    if (!problem.empty())
      bad(problem);
  }

#define GRANSCALE_INSTANTIATE_ENGINE_STATE(d, F, G, O)                                                      \
  template Engine<d, F, G, O>::Engine(const EngineSettings &, const Vec<d> &, F, G);                       \
  template void Engine<d, F, G, O>::build_neighbour_tables();                                               \
  template double Engine<d, F, G, O>::volume() const;                                                       \
  template void Engine<d, F, G, O>::grow_cells();                                                           \
  template void Engine<d, F, G, O>::allocate_cells();                                                       \
  template void Engine<d, F, G, O>::build_cells();                                                          \
  template void Engine<d, F, G, O>::set_state(const std::vector<Vec<d>> &, const std::vector<Vec<d>> &);    \
  template void Engine<d, F, G, O>::set_velocities(const std::vector<Vec<d>> &);                            \
  template void Engine<d, F, G, O>::recompute_sums();                                                       \
  template void Engine<d, F, G, O>::predict_all();                                                          \
  template void Engine<d, F, G, O>::synchronize();                                                          \
  template void Engine<d, F, G, O>::sort_spatially();                                                       \
  template void Engine<d, F, G, O>::permute_storage(const std::vector<int> &);                              \
  template void Engine<d, F, G, O>::reset_window();                                                         \
  template void Engine<d, F, G, O>::restart_clock();                                                        \
  template double Engine<d, F, G, O>::kinetic_energy() const;                                               \
  template Vec<d> Engine<d, F, G, O>::momentum() const;                                                     \
  template double Engine<d, F, G, O>::temperature() const;                                                  \
  template std::string Engine<d, F, G, O>::check_invariants_positions(double) const;                        \
  template std::string Engine<d, F, G, O>::check_invariants(double) const;                                  \
  template double Engine<d, F, G, O>::bytes_per_particle() const;                                           \
  template void Engine<d, F, G, O>::save(std::ostream &) const;                                             \
  template void Engine<d, F, G, O>::load(std::istream &);                                                   \
  template void Engine<d, F, G, O>::validate_loaded_state() const;
  GRANSCALE_ENGINES(GRANSCALE_INSTANTIATE_ENGINE_STATE)
#undef GRANSCALE_INSTANTIATE_ENGINE_STATE
} // namespace granscale::particles
