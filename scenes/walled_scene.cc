// Runner of the walled scenes: the set-up, the engine's windows and their coarse-graining, the
// checkpoints; what is measured comes from the walled series (walled_series.h) and the
// measurements the settings switch on (measurements/).  See walled_scene.h.
#include "scenes/walled_scene.h"

#include "common/binary_io.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/progress.h"
#include "coupling/event_log.h"
#include "coupling/grid_observer.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_observer.h"
#include "particles/dsmc.h"
#include "particles/engine.h"
#include "particles/initial_state.h"
#include "scenes/checkpoint.h"
#include "scenes/statistics_file.h"
#include "scenes/field_output.h"
#include "scenes/measurements/intermittency.h"
#include "scenes/measurements/lateral_rolls.h"
#include "scenes/measurements/seed_statistics.h"
#include "scenes/measurements/slab_correlations.h"
#include "scenes/measurements/slab_profiles.h"
#include "scenes/measurements/velocity_slabs.h"
#include "scenes/sampling_loop.h"
#include "scenes/summary_keys.h"
#include "scenes/walled_series.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace granscale::scenes
{
  using namespace particles; // the engine, its walls, forcings and initial states
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    /// `EngineT`: the event-driven engine, or the DSMC gas in the walled box (Dsmc<dim, NoForcing,
    /// WalledBox<dim>>, never observed).
    template <int dim, bool Observed, class EngineT = Engine<dim, NoForcing, WalledBox<dim>, Observed>>
    class WalledRunner
    {
      static constexpr bool is_dsmc = std::is_same_v<EngineT, Dsmc<dim, NoForcing, WalledBox<dim>>>;
      static_assert(!(is_dsmc && Observed), "the DSMC gas reports no events");

    public:
      using EngineType = EngineT;
      static constexpr int axis = dim - 1; ///< the walled axis

      explicit WalledRunner(const WalledSceneSettings &s)
        : s_(s)
        , box_(make_box(s))
        , engine_(make_engine(s, box_))
        , series_(s, cross_section())
      {
        // in the order of their keys in summary.json
        measurements_.push_back(std::make_unique<SlabProfiles>(
          dim, axis, s.height, s.profile_bin, cross_section(),
          s.profile_minimum_solid_fraction / particles::particle_volume(dim, s.diameter)));
        if (!s.slab_positions.empty())
          measurements_.push_back(
            std::make_unique<SlabCorrelations>(axis, s.slab_positions, s.slab_thickness, s.correlation, s.diameter));
        if (s.velocity_slab > 0)
          measurements_.push_back(std::make_unique<VelocitySlabs>(dim, axis, s.height, s.velocity_slab, s.tail_range));
        if (s.lateral_modes > 0)
          measurements_.push_back(std::make_unique<LateralRolls>(dim, s.lateral_modes, s.width, s.height,
                                                                 s.lateral_slab, s.sample_interval));
        const coupling::SeedStatisticsSettings statistics = statistics_settings();
        if (statistics.active())
          measurements_.push_back(std::make_unique<SeedStatisticsMeasurement>(statistics));
        if (s.intermittency_cell > 0)
          measurements_.push_back(std::make_unique<Intermittency>(dim, axis, &box_[0], s.height,
                                                                  s.intermittency_cell, s.sample_interval));
      }

      JsonObject run(const std::string &dir)
      {
        const auto wall_start = std::chrono::steady_clock::now();
        dir_ = dir;
        if constexpr (Observed)
          if (!s_.cg_widths.empty())
            setup_coarse_graining();
        production_windows_ = std::max(1.0, std::ceil((s_.end_time - s_.transient) / s_.sample_interval - 1e-9));
        if (s_.restart_from.empty())
          {
            initialize();
            if (s_.snapshot_interval > 0)
              {
                make_directories(dir_);
                write_snapshot();
                loop_.next_snapshot = s_.snapshot_interval;
              }
          }
        else
          {
            load_restart(s_.restart_from, [&] { load_checkpoint(s_.restart_from); });
            check_restart_time(engine_.time(), s_.end_time, s_.restart_from);
          }
        Progress progress(walled_scene_names.name(s_.scene), 10.0, s_.quiet);
        SamplingLoop loop = sampling_loop_for(s_, s_);
        if constexpr (Observed)
          {
            loop.begin_window = [this](double window) { attach_block(window); };
            loop.end_window = [this] {
              if (!in_production_)
                return;
              if (current_block_ >= 0)
                {
                  cg_[current_block_]->bins().add_weight(engine_.window().duration);
                  if (!grids_.empty())
                    grids_[current_block_]->bins().add_weight(engine_.window().duration);
                }
              if (s_.event_log)
                recorder_.end_window(engine_.window().duration);
            };
          }
        std::unique_ptr<StatisticsFile> statistics_file;
        if (!dir_.empty())
          {
            StatisticsFile::Columns columns = WalledSeries::columns();
            columns.push_back({"wall_seconds", "since this run, or its continuation, started"});
            statistics_file = std::make_unique<StatisticsFile>(dir_, columns, s_.restart_from, engine_.time());
          }
        loop.sample = [&, this] {
          sample();
          if (statistics_file)
            {
              std::vector<double> line = series_.last_line();
              line.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
              statistics_file->add(line);
            }
        };
        loop.write_snapshot = [this] { write_snapshot(); };
        loop.write_checkpoint = [this] {
          make_directories(dir_);
          write_checkpoint();
        };
        loop.status = [this] {
          char status[128];
          std::snprintf(status, sizeof status, "t = %.4g / %.4g | T = %.4g", engine_.time(), s_.end_time,
                        engine_.temperature());
          return std::make_pair(std::min(1.0, engine_.time() / s_.end_time), std::string(status));
        };
        run_sampling_loop(engine_, loop, loop_, progress);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        JsonObject summary = make_summary(wall);
        set_interrupted(summary);
        make_directories(dir);
        final_checkpoint(s_.keep_checkpoint, dir_, [this] { write_checkpoint(); });
        summary.write(dir + "/summary.json");
        write_output(dir);
        progress.finish(std::to_string(engine_.counts().collisions) + " collisions");
        return summary;
      }

    private:
      /// One SlabObserver per block of production windows.
      void setup_coarse_graining()
      {
        const coupling::SlabGeometry g =
          coupling::walled_slab_geometry(dim, s_.height, cross_section(), s_.diameter, s_.cg_widths,
                                         s_.cg_kernel, s_.cg_bin);
        for (int b = 0; b < s_.cg_blocks; ++b)
          cg_.push_back(std::make_unique<coupling::SlabObserver<dim>>(g, s_.diameter));
        if (s_.cg_grid > 0 && dim >= 2)
          {
            // the grid: cells of about cg_grid, extended beyond the walls by the slabs' padding (the
            // widest kernel's support and a diameter)
            const coupling::GridGeometry grid =
              coupling::walled_grid_geometry(dim, s_.height, s_.width, g.padding, s_.cg_grid);
            coupling::check_grid_widths(grid, s_.cg_kernel, s_.cg_widths);
            for (int b = 0; b < s_.cg_blocks; ++b)
              grids_.push_back(std::make_unique<coupling::GridWallObserver<dim>>(grid, s_.diameter, axis));
          }
      }

      /// Observe the coming window with the observer of its block (none during the transient).
      void attach_block(double window)
      {
        const double start = engine_.time();
        if (!s_.in_production(start) || window <= 0)
          {
            current_block_ = -1;
            in_production_ = false;
            engine_.set_observer(nullptr);
            return;
          }
        in_production_ = true;
        particles::EventObserver<dim> *observer = nullptr;
        current_block_ = -1;
        if (!cg_.empty())
          {
            const int block = coupling::block_of(production_index_, production_windows_, s_.cg_blocks);
            current_block_ = block;
            observer = cg_[block].get();
            if (!grids_.empty())
              {
                pair_.set(cg_[block].get(), grids_[block].get());
                observer = &pair_;
              }
          }
        ++production_index_;
        if (s_.event_log)
          {
            recorder_.set_next(observer);
            observer = &recorder_;
          }
        engine_.set_observer(observer);
      }

      void write_coarse_grained(Hdf5File &h5) const
      {
        std::vector<const coupling::SlabBins *> blocks;
        for (const auto &o : cg_)
          blocks.push_back(&o->bins());
        write_slab_fields(h5, blocks, s_.cg_kernel, s_.cg_widths);
        if (!grids_.empty())
          {
            std::vector<const coupling::GridBins *> grid_blocks;
            for (const auto &o : grids_)
              grid_blocks.push_back(&o->bins());
            write_grid_fields(h5, grid_blocks, nullptr, s_.cg_kernel, s_.cg_widths, box_[0]);
          }
      }

      static Vec<dim> make_box(const WalledSceneSettings &s)
      {
        Vec<dim> box;
        for (int k = 0; k < dim; ++k)
          box[k] = k == axis ? s.height : s.width;
        return box;
      }
      static EngineT make_engine(const WalledSceneSettings &s, const Vec<dim> &box)
      {
        const EngineSettings e = particles::engine_settings(s.n, s.diameter, s.restitution, s.collapse_time);
        if constexpr (is_dsmc)
          {
            // the Boltzmann rate (chi = 1): the seed's molecular chaos, in cells
            DsmcSettings d;
            d.time_step = s.dsmc_time_step;
            d.cell = s.dsmc_cell;
            d.contact_value = 1.0;
            d.seed = s.seed;
            return EngineT(e, box, NoForcing(), d, geometry(s));
          }
        else
          return EngineT(e, box, NoForcing(), geometry(s));
      }

      static WalledBox<dim> geometry(const WalledSceneSettings &s)
      {
        WalledBox<dim> g;
        g.gravity[axis] = -s.gravity;
        if (dim > 1)
          g.gravity[0] = s.gravity_along;
        g.is_periodic[axis] = false;
        g.lower[axis] = s.bottom;
        g.upper[axis] = s.top;
        g.seed = s.seed;
        return g;
      }

      double cross_section() const
      {
        double a = 1.0;
        for (int k = 0; k < dim; ++k)
          if (k != axis)
            a *= box_[k];
        return a;
      }

      /// Identifies the set-up a checkpoint belongs to (everything but the end time, the collision
      /// limit and the output options), with the layout version.
      static std::uint64_t hash_settings(const WalledSceneSettings &s)
      {
        std::ostringstream o;
        o.precision(17);
        o << "walled checkpoint v5 " << walled_scene_names.name(s.scene) << ' ' << s.dimension << ' ' << s.n << ' ' << s.width << ' ' << s.height
          << ' ' << s.diameter << ' ' << s.restitution << ' ' << s.collapse_time << ' ' << s.gravity << ' '
          << s.gravity_along << ' ' << s.initial_temperature << ' ' << s.transient << ' ' << s.sample_interval << ' '
          << s.profile_bin << ' ' << s.seed << ' ' << coupling::kernel_names.name(s.cg_kernel) << ' ' << s.cg_bin << ' ' << s.cg_blocks << ' '
          << s.event_log << ' ' << s.slab_thickness << ' ' << s.correlation.r_min << ' ' << s.correlation.r_max << ' ' << s.correlation.radii
          << ' ' << s.velocity_slab << ' ' << s.cluster_box << ' ' << s.global_correlation << ' ' << s.cg_grid;
        for (const Wall &w : {s.bottom, s.top})
          o << ' ' << wall_text(w);
        for (double w : s.cg_widths)
          o << " w" << w;
        for (double y : s.slab_positions)
          o << " y" << y;
        if (s.velocity_slab > 0) // the slabs' histograms per direction (only then: others keep their hash)
          o << " velocity slabs per direction";
        if (s.lateral_modes > 0) // only then: checkpoints of runs without keep their hash
          o << " lateral " << s.lateral_modes << ' ' << s.lateral_slab;
        if (s.intermittency_cell > 0) // as above
          o << " intermittency " << s.intermittency_cell << " with columns and energy v2";
        if (s.dynamics == Dynamics::dsmc)
          o << " dsmc cell " << s.dsmc_cell << " step " << s.dsmc_time_step;
        return text_hash(o.str());
      }

      void write_checkpoint()
      {
        CheckpointWriter w(hash_settings(s_));
        BinaryWriter &put = w.put;
        put(std::uint64_t(loop_.samples));
        put(std::uint64_t(snapshots_written_));
        put(loop_.next_snapshot);
        put(production_index_);
        series_.save(put);
        save_all(measurements_, put);
        const auto put_blocks = [&](const auto &observers) {
          put(std::uint64_t(observers.size()));
          for (const auto &o : observers)
            {
              put(o->bins().data());
              put(o->bins().weight());
            }
        };
        put_blocks(cg_);
        put_blocks(grids_);
        engine_.save(w.stream());
        w.write(dir_);
      }

      void load_checkpoint(const std::string &path)
      {
        if (s_.event_log)
          throw std::invalid_argument("a restarted run cannot keep an event log (the log of the first part is "
                                      "not in the checkpoint): set Run/Event log = false");
        CheckpointReader r(path, hash_settings(s_), "scene, particles, walls, sampling, coarse-graining or seed");
        BinaryReader &get = r.get;
        std::uint64_t samples = 0, snapshots = 0, count = 0;
        get(samples);
        get(snapshots);
        get(loop_.next_snapshot);
        get(production_index_);
        loop_.samples = samples;
        snapshots_written_ = int(snapshots);
        series_.load(get);
        load_all(measurements_, get);
        const auto get_blocks = [&](auto &observers, const char *what) {
          get(count);
          if (count != observers.size())
            throw std::runtime_error("checkpoint " + path + " has " + std::to_string(count) + " " + what +
                                     ", the set-up " + std::to_string(observers.size()));
          for (auto &o : observers)
            {
              std::vector<double> data;
              double weight = 0;
              get(data);
              get(weight);
              o->bins().restore(data, weight);
            }
        };
        get_blocks(cg_, "coarse-graining blocks");
        get_blocks(grids_, "grid blocks");
        engine_.load(r.stream());
      }

      void initialize()
      {
        // place in a periodic box shrunk by sigma along the walled axis (no
        // pair closer than sigma in it is closer in the real box), lifted by sigma/2
        RandomStream rng(s_.seed, 0x1417ULL);
        // start everybody above the floor's highest point (a sinusoidal floor sweeps [0, 2A], bumps
        // reach half their diameter above the face)
        const double floor_top = std::visit([](const auto &floor) { return floor.top(); }, s_.bottom);
        Vec<dim> inner = box_;
        inner[axis] -= s_.diameter + floor_top;
        std::vector<Vec<dim>> x;
        try
          {
            x = random_positions<dim>(s_.n, inner, s_.diameter, rng);
          }
        catch (const std::invalid_argument &)
          {
            x = lattice_positions<dim>(s_.n, inner, s_.diameter, rng);
          }
        for (auto &p : x)
          p[axis] = std::clamp(p[axis], 0.0, inner[axis]) + 0.5 * s_.diameter + floor_top;
        engine_.set_state(x, maxwellian_velocities<dim>(s_.n, s_.initial_temperature, rng));
        engine_.restart_clock();
        engine_.reset_window();
      }

      /// The window that just ended: its row of the series and, in the production, a sample of
      /// every measurement.
      void sample()
      {
        const WindowSums<dim> &w = engine_.window();
        const ParticleSample now = particles_now();
        double leftmost_energy = 0.0, lowest = std::numeric_limits<double>::infinity(), flow = 0.0;
        for (std::size_t i = 0; i < now.size(); ++i)
          {
            flow += now.velocity(i, 0);
            if (now.position(i, axis) < lowest)
              {
                lowest = now.position(i, axis);
                double v2 = 0;
                for (int a = 0; a < dim; ++a)
                  v2 += now.velocity(i, a) * now.velocity(i, a);
                leftmost_energy = 0.5 * v2;
              }
          }
        if (s_.in_production(engine_.time() - w.duration))
          add_to_all(measurements_, now);
        const double energy = engine_.kinetic_energy();
        WalledWindow row;
        row.time = engine_.time();
        row.window = w.duration;
        row.temperature = 2.0 * energy / (dim * s_.n);
        row.collisions = double(engine_.counts().collisions);
        row.injected = w.energy_injected;
        row.dissipated = w.energy_dissipated;
        row.floor_impulse = w.wall_impulse[2 * axis];
        row.lid_impulse = w.wall_impulse[2 * axis + 1];
        row.floor_energy = w.wall_energy[2 * axis];
        row.lid_energy = w.wall_energy[2 * axis + 1];
        row.lid_hits = w.wall_hits[2 * axis + 1];
        row.leftmost_fraction = energy > 0 ? leftmost_energy / energy : nan;
        row.flow = flow / s_.n;
        row.shear = w.wall_shear[2 * axis] + w.wall_shear[2 * axis + 1];
        series_.add(row);
        engine_.reset_window();
      }

      /// The seed's statistics over the production samples (coupling/seed_statistics.h): P(m) and
      /// T_g(m) in boxes of side about `Cluster box size` (a whole number per axis), in rows across
      /// the walls; the global C(R) with the slabs' radii and fit range.
      coupling::SeedStatisticsSettings statistics_settings() const
      {
        coupling::SeedStatisticsSettings c;
        c.dim = dim;
        c.velocity_histogram = false; // the walled scenes' tails are per slab (Velocity slab width)
        if (s_.cluster_box > 0)
          {
            for (int k = 0; k < dim; ++k)
              c.boxes[k] = std::max(1, int(std::lround(box_[k] / s_.cluster_box)));
            c.row_axis = axis;
            // the most particles a box can hold: close packing of a box one diameter larger
            double side = 1.0, volume = 1.0;
            for (int k = 0; k < dim; ++k)
              {
                side = box_[k] / c.boxes[k] / s_.diameter + 1.0;
                volume *= side;
              }
            const double packing = dim == 1 ? 1.0 : dim == 2 ? 2.0 / std::sqrt(3.0) : std::sqrt(2.0);
            c.cap = int(std::ceil(volume * packing));
          }
        if (s_.global_correlation)
          {
            c.r_min = s_.correlation.r_min;
            c.r_max = s_.correlation.r_max;
            c.radii = s_.correlation.radii;
            c.fit_min = s_.correlation.fit_min > 0 ? s_.correlation.fit_min : 2.0 * s_.diameter;
            c.fit_max = s_.correlation.fit_max > 0 ? s_.correlation.fit_max : s_.correlation.r_max;
          }
        return c;
      }

      /// snapshot_NNNNNN.h5 of the present state (docs/outputs.md).
      void write_snapshot()
      {
        make_directories(dir_);
        scenes::write_snapshot(snapshot_file(dir_, snapshots_written_++),
                               snapshot_of<dim>(engine_, s_.n, s_.diameter, box_.c, axis));
      }

      /// The particles at the present, walls along the walled axis (not periodic there).
      ParticleSample particles_now() const { return particle_sample<dim>(engine_, s_.n, box_.c, axis); }


      JsonObject make_summary(double wall)
      {
        const EventCounts c = engine_.counts();
        JsonObject j;
        j.set(keys::scene, walled_scene_names.name(s_.scene));
        j.set(keys::dimension, dim);
        j.set(keys::dynamics, dynamics_names.name(s_.dynamics));
        if constexpr (is_dsmc)
          {
            j.set("dsmc_time_step", s_.dsmc_time_step);
            j.set("dsmc_cell", s_.dsmc_cell);
            j.set(keys::dsmc_repeated_collision_fraction, engine_.repeated_collision_fraction());
          }
        j.set(keys::particles, s_.n);
        j.set(keys::restitution, s_.restitution);
        j.set("N_one_minus_r", s_.n * (1.0 - s_.restitution));
        j.set("height", s_.height);
        j.set("width", dim > 1 ? s_.width : nan);
        j.set("gravity", s_.gravity);
        j.set(keys::collisions, c.collisions);
        j.set("events", c.events());
        j.set("wall_hits", c.wall_hits);
        j.set("resting_rule_applications", c.resting);
        j.set(keys::simulated_time, engine_.time());
        j.set(keys::wall_seconds, wall);
        j.set("collisions_per_second", wall > 0 ? c.collisions / wall : nan);
        j.set("events_per_second", wall > 0 ? c.events() / wall : nan);
        series_.summarize(j);
        summarize_all(measurements_, j);
        if constexpr (Observed)
          {
            j.set("cg_kernel", coupling::kernel_names.name(s_.cg_kernel));
            j.set("cg_widths", s_.cg_widths);
          }
        return j;
      }

      void write_output(const std::string &dir)
      {
        Hdf5File h5(dir + "/output.h5");
        series_.write(h5);
        write_all(measurements_, h5);
        h5.attribute("/", "scene", std::string(walled_scene_names.name(s_.scene)));
        h5.attribute("/", "dimension", std::int64_t(dim));
        h5.attribute("/", "N", std::int64_t(s_.n));
        h5.attribute("/", "format", std::string("granscale walled-scene output v1 (docs/outputs.md)"));
        write_coarse_grained(h5);
        h5.close();
        if constexpr (Observed)
          if (s_.event_log)
            write_event_log(dir + "/events.h5", recorder_.log(),
                            EventLogHeader{walled_scene_names.name(s_.scene), dim, s_.height, cross_section(), s_.diameter});
      }

      WalledSceneSettings s_;
      Vec<dim> box_;
      EngineType engine_;
      SamplingLoopState loop_; ///< samples taken, the next snapshot's time
      WalledSeries series_;    ///< one row per sample
      Measurements measurements_; ///< of the production samples
      std::vector<std::unique_ptr<coupling::SlabObserver<dim>>> cg_;
      std::vector<std::unique_ptr<coupling::GridWallObserver<dim>>> grids_; ///< Coarse graining/Grid cell size
      particles::ObserverPair<dim> pair_;
      int current_block_ = -1;
      bool in_production_ = false;
      std::string dir_;
      coupling::EventRecorder<dim> recorder_; ///< Run/Event log: every production event, for granscale cg
      double production_index_ = 0, production_windows_ = 1;
      int snapshots_written_ = 0;
    };
  } // namespace

  JsonObject run_walled_scene(const WalledSceneSettings &s, const std::string &output_dir)
  {
    const bool cg = !s.cg_widths.empty() || s.event_log; // the engine reports events
    if (!s.cg_widths.empty())
      {
        for (double w : s.cg_widths)
          if (!(w > 0))
            throw std::invalid_argument("coarse-graining widths must be positive");
        if (s.cg_blocks < 1 || s.cg_bin < 0)
          throw std::invalid_argument("coarse-graining blocks must be >= 1 and the bin >= 0");
      }
    if (s.dynamics == Dynamics::dsmc)
      {
        if (cg)
          throw std::invalid_argument("the DSMC gas reports no flights or collisions: no coarse-graining or event "
                                      "log with it");
        switch (s.dimension)
          {
            case 1:
              return WalledRunner<1, false, Dsmc<1, NoForcing, WalledBox<1>>>(s).run(output_dir);
            case 2:
              return WalledRunner<2, false, Dsmc<2, NoForcing, WalledBox<2>>>(s).run(output_dir);
            case 3:
              return WalledRunner<3, false, Dsmc<3, NoForcing, WalledBox<3>>>(s).run(output_dir);
          }
      }
    switch (s.dimension)
      {
        case 1:
          return cg ? WalledRunner<1, true>(s).run(output_dir) : WalledRunner<1, false>(s).run(output_dir);
        case 2:
          return cg ? WalledRunner<2, true>(s).run(output_dir) : WalledRunner<2, false>(s).run(output_dir);
        case 3:
          return cg ? WalledRunner<3, true>(s).run(output_dir) : WalledRunner<3, false>(s).run(output_dir);
      }
    throw std::invalid_argument("dimension must be 1, 2 or 3");
  }
} // namespace granscale::scenes
