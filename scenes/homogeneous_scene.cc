// Runner of the homogeneous scenes: set-up, sampling loop, checkpoints,
// output.  The engine does the dynamics; this file decides what is measured
// and when, and writes it down.
#include "scenes/homogeneous_scene.h"

#include "common/bath_tail.h"
#include "common/binary_io.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/kinetic_theory.h"
#include "common/progress.h"
#include "common/statistics.h"
#include "continuum/hcs_dispersion.h"
#include "coupling/seed_statistics.h"
#include "coupling/statistics.h"
#include "particles/dsmc.h"
#include "particles/engine.h"
#include "particles/initial_state.h"
#include "scenes/checkpoint.h"
#include "scenes/statistics_file.h"
#include "scenes/field_output.h"
#include "scenes/homogeneous_coarse_graining.h"
#include "scenes/homogeneous_series.h"
#include "scenes/measurements/fourier_modes.h"
#include "scenes/sampling_loop.h"
#include "scenes/summary_keys.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>

namespace granscale::scenes
{
  using namespace particles; // the engine, its walls, forcings and initial states
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    std::uint64_t hash_settings(const HomogeneousSceneSettings &s)
    {
      // identifies the physical set-up a checkpoint belongs to (the kick interval as run) and the
      // checkpoint layout (its version), so that another one is refused with a message
      std::ostringstream o;
      o.precision(17);
      o << "checkpoint v7 " << homogeneous_scene_names.name(s.scene) << ' ' << s.dimension << ' ' << s.n << ' ' << s.packing_fraction << ' ' << s.diameter << ' '
        << s.restitution << ' ' << s.collapse_time << ' ' << s.bath_temperature << ' ' << s.damping_time << ' '
        << bath_kick_interval(s) << ' ' << s.sample_interval << ' ' << s.seed << ' ' << s.cluster_cells << ' '
        << s.correlation.r_min << ' ' << s.correlation.r_max << ' ' << s.correlation.radii << ' ' << s.cg_cells << ' '
        << coupling::kernel_names.name(s.cg_kernel) << ' ' << s.cg_slabs << ' ' << s.cg_widths.size();
      for (double w : s.cg_widths)
        o << ' ' << w;
      o << " modes " << s.fourier_modes << (s.fourier_modes ? " and energy modes" : "");
      if (s.cluster_boxes != coupling::ClusterBoxes::space) // only then: other checkpoints keep their hash
        o << " cluster boxes " << coupling::cluster_box_names.name(s.cluster_boxes);
      if (s.local_tails_from > 0)
        o << " local tails from " << s.local_tails_from;
      if (s.dynamics == Dynamics::dsmc)
        o << " dsmc cell " << s.dsmc_cell << " step " << dsmc_time_step(s);
      return text_hash(o.str());
    }

    /// `EngineT`: the event-driven engine, or the DSMC gas (Dsmc<dim, Forcing>; observed: coarse-grained).
    template <int dim, class Forcing, bool Observed = false, class EngineT = Engine<dim, Forcing, PeriodicBox<dim>, Observed>>
    class Runner
    {
      static constexpr bool is_dsmc = std::is_same_v<EngineT, Dsmc<dim, Forcing>>;

      static EngineT make_engine(const HomogeneousSceneSettings &s, const Vec<dim> &box, Forcing forcing)
      {
        const EngineSettings e = particles::engine_settings(s.n, s.diameter, s.restitution, s.collapse_time);
        if constexpr (is_dsmc)
          {
            // the Enskog contact value at the packing fraction, the cells and the step of `s`
            DsmcSettings d;
            d.time_step = dsmc_time_step(s);
            d.cell = s.dsmc_cell;
            d.contact_value = kinetic_theory::contact_value(dim, s.packing_fraction);
            d.seed = s.seed;
            return EngineT(e, box, std::move(forcing), d);
          }
        else
          return EngineT(e, box, std::move(forcing));
      }

    public:
      Runner(const HomogeneousSceneSettings &s, const std::string &dir, Forcing forcing)
        : s_(s)
        , dir_(dir)
        , box_(periodic_cube<dim>(s.n, s.packing_fraction, s.diameter))
        , engine_(make_engine(s, box_, std::move(forcing)))
        , series_(s, dim)
        , statistics_(statistics_settings())
      {
        if constexpr (Observed)
          coarse_graining_ = std::make_unique<CoarseGraining>(s, box_, engine_);
        if (records_modes())
          modes_ = std::make_unique<FourierModes>(dim);
      }

      JsonObject run()
      {
        const auto wall_start = std::chrono::steady_clock::now();
        if (s_.restart_from.empty())
          initialize();
        else
          {
            load_restart(s_.restart_from, [&] { load_checkpoint(s_.restart_from); });
            check_restart_time(engine_.time(), s_.end_time, s_.restart_from);
          }

        if (s_.scene == HomogeneousScene::cooling && !s_.quiet)
          {
            const auto [shear, longitudinal] = critical_box_sizes();
            if (box_[0] > shear)
              std::fprintf(stderr,
                           "granscale: warning: the box (L = %.4g) exceeds the critical size of the shear mode, "
                           "%.4g (longitudinal mode: %.4g), predicted by the linear stability of the cooling "
                           "state: the gas will not stay homogeneous, and a Haff fit in it is biased "
                           "(docs/models.md)\n",
                           box_[0], shear, longitudinal);
          }
        Progress progress(homogeneous_scene_names.name(s_.scene), 10.0, s_.quiet);
        SamplingLoop loop = sampling_loop_for(s_, s_);
        if constexpr (Observed)
          {
            loop.begin_window = [this](double) { coarse_graining_->begin_window(); };
            loop.end_window = [this] { coarse_graining_->end_window(); };
          }
        std::unique_ptr<StatisticsFile> statistics_file;
        if (!dir_.empty())
          {
            StatisticsFile::Columns columns = HomogeneousSeries::columns();
            columns.push_back({"wall_seconds", "since this run, or its continuation, started"});
            columns.push_back({"collisions_per_wall_second", "this run's collisions over its wall seconds"});
            statistics_file = std::make_unique<StatisticsFile>(dir_, columns, s_.restart_from, engine_.time());
          }
        loop.sample = [&, this] {
          record_sample();
          if (statistics_file)
            {
              std::vector<double> line = series_.last_line();
              const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
              line.push_back(wall);
              line.push_back(double(engine_.counts().collisions - collisions_at_start_) / std::max(wall, 1e-9));
              statistics_file->add(line);
            }
        };
        loop.write_snapshot = [this] { write_snapshot(); };
        loop.write_checkpoint = [this] { write_checkpoint(); };
        loop.status = [this, &progress] {
          const double elapsed = progress.elapsed();
          char status[160];
          std::snprintf(status, sizeof status, "t = %.4g / %.4g | %.3g collisions/s | T = %.4g", engine_.time(),
                        s_.end_time, (engine_.counts().collisions - collisions_at_start_) / std::max(elapsed, 1e-9),
                        engine_.temperature());
          double fraction = engine_.time() / s_.end_time;
          if (s_.max_collisions > 0)
            fraction = std::max(fraction, double(engine_.counts().collisions) / s_.max_collisions);
          return std::make_pair(std::min(fraction, 1.0), std::string(status));
        };
        run_sampling_loop(engine_, loop, loop_, progress);
        final_checkpoint(s_.keep_checkpoint, dir_, [this] { write_checkpoint(); });
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        JsonObject summary = make_summary(wall);
        set_interrupted(summary);
        summary.write(dir_ + "/summary.json");
        write_output();
        progress.finish(std::to_string(engine_.counts().collisions) + " collisions");
        return summary;
      }

    private:

      void initialize()
      {
        RandomStream rng(s_.seed, 0x1417ULL);
        if constexpr (is_dsmc)
          {
            // the kinetic equation's gas has no excluded volume: uniform positions, nothing to melt
            std::vector<Vec<dim>> x(s_.n);
            for (auto &xi : x)
              for (int k = 0; k < dim; ++k)
                xi[k] = std::min(rng.uniform() * box_[k], std::nextafter(box_[k], 0.0));
            engine_.set_state(x, maxwellian_velocities<dim>(s_.n, s_.initial_temperature, rng));
          }
        else
          place_and_melt(rng);
        engine_.restart_clock();
        engine_.reset_window();
        loop_.next_snapshot = s_.snapshot_interval > 0 ? 0.0 : nan;
        if (s_.snapshot_interval > 0)
          {
            write_snapshot();
            loop_.next_snapshot = s_.snapshot_interval;
          }
      }

      /// The hard particles' start: random or lattice placement, then the elastic melting.
      void place_and_melt(RandomStream &rng)
      {
        Placement placement = s_.placement;
        if (placement == Placement::automatic)
          placement =
            (dim == 1 || s_.packing_fraction <= (dim == 2 ? 0.4 : 0.25)) ? Placement::random : Placement::lattice;
        std::vector<Vec<dim>> x = placement == Placement::random
                                    ? random_positions<dim>(s_.n, box_, s_.diameter, rng)
                                    : lattice_positions<dim>(s_.n, box_, s_.diameter, rng);
        engine_.set_state(x, maxwellian_velocities<dim>(s_.n, s_.initial_temperature, rng));
        if (s_.melting_collisions > 0 && s_.n > 1)
          {
            // elastic melting of the initial structure, then fresh velocities
            engine_.set_restitution(1.0);
            engine_.run(std::numeric_limits<double>::infinity(),
                        static_cast<std::uint64_t>(s_.melting_collisions * s_.n / 2.0));
            engine_.synchronize();
            engine_.sort_spatially();
            engine_.set_restitution(s_.restitution);
            engine_.set_velocities(maxwellian_velocities<dim>(s_.n, s_.initial_temperature, rng));
          }
      }

      /// Velocity moments at the present: a2 and the flatness of one component.
      void velocity_moments(double &a2, double &flatness) const
      {
        const Vec<dim> m = engine_.momentum();
        const Vec<dim> u = (1.0 / s_.n) * m;
        double s2 = 0, s4 = 0;
        double c2[dim] = {}, c4[dim] = {};
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> w = engine_.velocity(i) - u;
            const double w2 = norm_square(w);
            s2 += w2;
            s4 += w2 * w2;
            for (int k = 0; k < dim; ++k)
              {
                c2[k] += w[k] * w[k];
                c4[k] += w[k] * w[k] * w[k] * w[k];
              }
          }
        s2 /= s_.n;
        s4 /= s_.n;
        // a2 = d/(d+2) <w^4>/<w^2>^2 - 1
        a2 = s2 > 0 ? double(dim) / (dim + 2) * s4 / (s2 * s2) - 1.0 : nan;
        flatness = 0;
        for (int k = 0; k < dim; ++k)
          flatness += c2[k] > 0 ? (c4[k] / s_.n) / ((c2[k] / s_.n) * (c2[k] / s_.n)) : nan;
        flatness /= dim;
      }

      /// The seed's statistics of every sample (coupling/seed_statistics.h): boxes of the cube in one
      /// row, occupations above 6 means + 20 dropped (counted), C(R) with the d2 fit range resolved
      /// here, and the velocity tails.
      coupling::SeedStatisticsSettings statistics_settings() const
      {
        coupling::SeedStatisticsSettings c;
        c.dim = dim;
        if (s_.cluster_cells > 0)
          {
            c.boxes = {{s_.cluster_cells, dim > 1 ? s_.cluster_cells : 1, dim > 2 ? s_.cluster_cells : 1}};
            const double mean = double(s_.n) / std::pow(double(s_.cluster_cells), dim);
            c.cap = int(std::ceil(6 * mean + 20));
            c.cluster_boxes = s_.cluster_boxes;
            c.local_tails_from = s_.local_tails_from;
            c.tail_range = s_.tail_range;
            c.rod_length = s_.diameter;
            if (s_.cluster_boxes == coupling::ClusterBoxes::free_length)
              c.cap = std::max(c.cap, s_.n); // a box of the free line holds up to every rod
          }
        c.r_min = s_.correlation.r_min;
        c.r_max = s_.correlation.r_max;
        c.radii = s_.correlation.radii;
        c.fit_min = s_.correlation.fit_min > 0 ? s_.correlation.fit_min : 4.0 * s_.diameter;
        c.fit_max = s_.correlation.fit_max > 0 ? s_.correlation.fit_max : 0.5 * s_.correlation.r_max;
        if (s_.correlation.fit_min <= 0 && c.fit_max <= c.fit_min)
          c.fit_min = s_.correlation.r_min; // a small largest radius: fit what there is
        return c;
      }

      /// The particles at the present (the box periodic along every axis).
      ParticleSample particles_now() const { return particle_sample<dim>(engine_, s_.n, box_.c, -1); }

      /// The window that just ended: its row of the series, and a sample of the seed's statistics
      /// and of the Fourier modes where they are on.
      void record_sample()
      {
        const WindowSums<dim> &w = engine_.window();
        const double volume = engine_.volume();
        const double duration = w.duration;
        Tensor2<dim> p_kin = w.kinetic_integral, p_coll = w.collisional_virial;
        double a2, flatness;
        velocity_moments(a2, flatness);
        const double scale = duration > 0 ? 1.0 / (volume * duration) : nan;
        std::vector<double> tensor(dim * dim);
        for (int a = 0; a < dim; ++a)
          for (int b = 0; b < dim; ++b)
            tensor[a * dim + b] = (p_kin.c[a][b] + p_coll.c[a][b]) * scale;
        using C = HomogeneousSeries::Column;
        HomogeneousSeries::Row row;
        const auto set = [&row](C c, double value) { row[int(c)] = value; };
        set(C::time, engine_.time());
        set(C::window, duration);
        set(C::temperature, engine_.temperature());
        set(C::temperature_mean, duration > 0 ? p_kin.trace() / (dim * s_.n * duration) : nan);
        set(C::pressure_kinetic, p_kin.trace() / dim * scale);
        set(C::pressure_collisional, p_coll.trace() / dim * scale);
        set(C::pressure, (p_kin.trace() + p_coll.trace()) / dim * scale);
        set(C::collisions, double(engine_.counts().collisions));
        set(C::collision_frequency, duration > 0 ? 2.0 * w.collisions / (s_.n * duration) : nan);
        set(C::sonine_a2, a2);
        set(C::flatness, flatness);
        set(C::energy_injected, w.energy_injected);
        set(C::energy_dissipated, w.energy_dissipated);
        set(C::kinetic_energy, engine_.kinetic_energy());
        set(C::collisions_per_particle, 2.0 * engine_.counts().collisions / s_.n);
        series_.add(row, tensor);
        if (statistics_.active() || modes_)
          {
            const ParticleSample now = particles_now();
            if (statistics_.active())
              statistics_.add(now.points, now.velocities);
            if (modes_)
              modes_->add(now);
          }
        engine_.reset_window();
      }

      bool records_modes() const { return s_.scene == HomogeneousScene::cooling && s_.fourier_modes; }

      /// The critical box sizes 2 pi / k_c of the linear stability of the cooling state at this
      /// scene's density and restitution (sonine closure for disks, jenkins_richman for spheres).
      std::pair<double, double> critical_box_sizes() const
      {
        continuum::ClosureSettings c;
        c.dimension = dim;
        c.kind = dim == 2 ? continuum::ClosureKind::sonine : continuum::ClosureKind::jenkins_richman;
        c.radial_distribution = dim == 2 ? continuum::RadialDistribution::henderson
                                         : continuum::RadialDistribution::carnahan_starling;
        c.restitution = s_.restitution;
        c.diameter = s_.diameter;
        if (!(s_.restitution < 1.0))
          return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        const continuum::HcsCoefficients h = continuum::hcs_coefficients(c, s_.n / engine_.volume());
        const double ks = continuum::hcs_shear_critical_wavenumber(h), kl = continuum::hcs_longitudinal_critical_wavenumber(h);
        return {2 * M_PI / ks, kl > 0 ? 2 * M_PI / kl : std::numeric_limits<double>::infinity()};
      }

      JsonObject make_summary(double wall)
      {
        const auto k = series_.production();
        const EventCounts c = engine_.counts();
        const double volume = engine_.volume();
        const double number_density = s_.n / volume;
        JsonObject j;
        j.set(keys::scene, homogeneous_scene_names.name(s_.scene));
        j.set(keys::dimension, dim);
        j.set(keys::dynamics, dynamics_names.name(s_.dynamics));
        if constexpr (is_dsmc)
          {
            j.set("dsmc_time_step", engine_.time_step());
            j.set("dsmc_cells_per_side", engine_.cells_per_side());
            j.set(keys::dsmc_repeated_collision_fraction, engine_.repeated_collision_fraction());
          }
        j.set(keys::particles, s_.n);
        j.set(keys::packing_fraction, s_.packing_fraction);
        j.set(keys::restitution, s_.restitution);
        j.set("collapse_time", s_.collapse_time);
        j.set(keys::initial_temperature, s_.initial_temperature);
        j.set(keys::box_length, box_[0]);
        j.set("number_density", number_density);
        j.set("seed", static_cast<std::uint64_t>(s_.seed));
        j.set(keys::collisions, c.collisions);
        j.set("events", c.events());
        j.set("cell_crossings", c.cell_crossings);
        j.set("bath_kicks", c.kicks);
        j.set("stale_predictions", c.stale);
        j.set(keys::simulated_time, engine_.time());
        j.set(keys::wall_seconds, wall);
        const double run_collisions = double(c.collisions - collisions_at_start_);
        j.set("collisions_per_second", wall > 0 ? run_collisions / wall : nan);
        j.set("events_per_second", wall > 0 ? double(c.events() - events_at_start_) / wall : nan);
        j.set("bytes_per_particle", engine_.bytes_per_particle());
        j.set("production_samples", static_cast<int>(k.size()));
        j.set("transient", s_.transient);

        HomogeneousSeries::Theory theory;
        theory.number_density = number_density;
        if constexpr (Forcing::active)
          theory.kick_interval = engine_.forcing().interval();
        else
          std::tie(theory.critical_shear, theory.critical_longitudinal) = critical_box_sizes();
        theory.box_length = box_[0];
        series_.summarize(j, theory);
        if constexpr (Observed)
          coarse_graining_->summarize(k, j);
        statistics_.evaluate(k, j, nullptr);
        if constexpr (Forcing::active)
          if (statistics_.active())
            set_bath_tail(j, number_density);
        return j;
      }

      /// The stationary tail law of the bath (common/bath_tail.h) at the measured T_g with the Enskog
      /// collision rate: the exponent it shows over the tail fit's range (tail_exponent_bath_balance)
      /// and where the bath's own Gaussian takes over from its 3/2 law (tail_crossover_bath, in c).
      void set_bath_tail(JsonObject &j, double number_density) const
      {
        const double T = j.number(keys::granular_temperature);
        if (!(T > 0))
          return;
        kinetic_theory::BathTail law;
        law.dim = dim;
        law.temperature = T;
        law.bath_temperature = s_.bath_temperature;
        law.damping_time = s_.damping_time;
        law.collision_frequency =
          kinetic_theory::collision_frequency(dim, number_density, s_.packing_fraction, T, s_.diameter);
        j.set("tail_crossover_bath", kinetic_theory::bath_tail_crossover(law));
        if (s_.tail_range.min >= 0.5) // a law of the tail: none for a range that reaches into the core
          {
            const auto counts = coupling::bath_tail_counts(law, s_.tail_range.min, s_.tail_range.max);
            j.set("tail_exponent_bath_balance", coupling::fit_tails(counts, s_.tail_range).exponent);
          }
        else
          j.set("tail_exponent_bath_balance", std::numeric_limits<double>::quiet_NaN());
      }

      void write_output()
      {
        Hdf5File h5(dir_ + "/output.h5");
        series_.write(h5);
        if (modes_)
          modes_->write(h5);
        h5.attribute("/", "scene", std::string(homogeneous_scene_names.name(s_.scene)));
        h5.attribute("/", "dimension", std::int64_t(dim));
        h5.attribute("/", "N", std::int64_t(s_.n));
        h5.attribute("/", "box_length", box_[0]);
        h5.attribute("/", "format", std::string("granscale particle time series v1 (docs/outputs.md)"));
        const auto k = series_.production();
        {
          JsonObject unused;
          coupling::Datasets datasets;
          statistics_.evaluate(k, unused, &datasets);
          write_datasets(h5, datasets);
        }
        if constexpr (Observed)
          coarse_graining_->write(k, h5, dir_);
        h5.close();
      }

      void write_snapshot()
      {
        scenes::write_snapshot(snapshot_file(dir_, snapshots_written_++),
                               snapshot_of<dim>(engine_, s_.n, s_.diameter, box_.c, -1));
      }

      void write_checkpoint()
      {
        CheckpointWriter w(hash_settings(s_));
        BinaryWriter &put = w.put;
        const std::uint64_t counters[3] = {loop_.samples, std::uint64_t(snapshots_written_), 0};
        put(counters);
        put(loop_.next_snapshot);
        series_.save(put);
        statistics_.for_each_vector(put);
        if (modes_)
          modes_->save(put);
        if constexpr (Observed)
          coarse_graining_->save(put);
        engine_.save(w.stream());
        w.write(dir_);
      }

      void load_checkpoint(const std::string &path)
      {
        CheckpointReader r(path, hash_settings(s_),
                           "scene, particles, restitution, bath, sampling or seed");
        BinaryReader &get = r.get;
        std::uint64_t counters[3];
        get(counters);
        get(loop_.next_snapshot);
        loop_.samples = counters[0];
        snapshots_written_ = static_cast<int>(counters[1]);
        series_.load(get);
        statistics_.for_each_vector(get);
        if (modes_)
          modes_->load(get);
        if constexpr (Observed)
          coarse_graining_->load(get, path);
        engine_.load(r.stream());
        collisions_at_start_ = engine_.counts().collisions;
        events_at_start_ = engine_.counts().events();
      }

      using EngineType = EngineT;
      using CoarseGraining = HomogeneousCoarseGraining<dim, EngineType>;

      HomogeneousSceneSettings s_;
      std::string dir_;
      Vec<dim> box_;
      EngineType engine_;
      HomogeneousSeries series_;
      coupling::SeedStatistics statistics_; ///< the seed's statistics, one row per sample
      std::unique_ptr<FourierModes> modes_; ///< Statistics/Fourier modes (cooling)
      std::unique_ptr<CoarseGraining> coarse_graining_; ///< Coarse graining, Run/Event log (observed runs)
      SamplingLoopState loop_; ///< samples taken, the next snapshot's time
      int snapshots_written_ = 0;
      std::uint64_t collisions_at_start_ = 0, events_at_start_ = 0;
    };
    template <int dim>
    JsonObject run_in_dimension(const HomogeneousSceneSettings &s, const std::string &dir)
    {
      const bool observed = !s.cg_widths.empty() || s.event_log; // the engine reports events
      const bool dsmc = s.dynamics == Dynamics::dsmc;
      if (dsmc && s.event_log)
        throw std::invalid_argument("the DSMC gas has no events to log");
      if (!s.cg_widths.empty())
        {
          const Vec<dim> box = periodic_cube<dim>(s.n, s.packing_fraction, s.diameter);
          const auto kind = s.cg_kernel;
          for (double w : s.cg_widths)
            if (!(w > 0) || coupling::Kernel(kind, w).support() > 0.5 * box[0])
              throw std::invalid_argument("coarse-graining width " + std::to_string(w) +
                                          " must be positive with its kernel's support (" +
                                          std::to_string(w > 0 ? coupling::Kernel(kind, w).support() : 0.0) +
                                          ") within half the box (" + std::to_string(0.5 * box[0]) + ")");
        }
      if constexpr (dim >= 2)
        if (observed)
          {
            if (dsmc && s.scene == HomogeneousScene::driven)
              return Runner<dim, KramersBath<dim>, true, Dsmc<dim, KramersBath<dim>>>(
                       s, dir, KramersBath<dim>(s.bath_temperature, s.damping_time, dsmc_time_step(s), s.seed))
                .run();
            if (dsmc)
              return Runner<dim, NoForcing, true, Dsmc<dim, NoForcing>>(s, dir, NoForcing()).run();
            if (s.scene == HomogeneousScene::driven)
              return Runner<dim, KramersBath<dim>, true>(
                       s, dir, KramersBath<dim>(s.bath_temperature, s.damping_time, bath_kick_interval(s), s.seed))
                .run();
            return Runner<dim, NoForcing, true>(s, dir, NoForcing()).run();
          }
      if (observed)
        throw std::invalid_argument("coarse-graining and event logs need dimension 2 or 3");
      if (dsmc)
        {
          if (s.scene == HomogeneousScene::driven)
            return Runner<dim, KramersBath<dim>, false, Dsmc<dim, KramersBath<dim>>>(
                     s, dir, KramersBath<dim>(s.bath_temperature, s.damping_time, dsmc_time_step(s), s.seed))
              .run();
          return Runner<dim, NoForcing, false, Dsmc<dim, NoForcing>>(s, dir, NoForcing()).run();
        }
      if (s.scene == HomogeneousScene::driven)
        {
          Runner<dim, KramersBath<dim>> runner(
            s, dir, KramersBath<dim>(s.bath_temperature, s.damping_time, bath_kick_interval(s), s.seed));
          return runner.run();
        }
      Runner<dim, NoForcing> runner(s, dir, NoForcing());
      return runner.run();
    }
  } // namespace

  double bath_kick_interval(const HomogeneousSceneSettings &s)
  {
    if (s.kick_interval > 0.0)
      return s.kick_interval;
    const double volume = s.n * particle_volume(s.dimension, s.diameter) / s.packing_fraction;
    const double omega =
      kinetic_theory::collision_frequency(s.dimension, s.n / volume, s.packing_fraction, s.bath_temperature, s.diameter);
    const double mean_free_time = 1.0 / omega;
    // the measured splitting error of T_g is about 0.1 dt / sqrt(tau_b t_mft) (docs/performance.md)
    return std::min({0.02 * std::sqrt(s.damping_time * mean_free_time), mean_free_time, 0.25 * s.damping_time});
  }

  double dsmc_time_step(const HomogeneousSceneSettings &s)
  {
    if (s.dsmc_time_step > 0.0)
      return s.dsmc_time_step;
    const bool driven = s.scene == HomogeneousScene::driven;
    const double hottest = driven ? std::max(s.initial_temperature, s.bath_temperature) : s.initial_temperature;
    const double volume = s.n * particle_volume(s.dimension, s.diameter) / s.packing_fraction;
    const double omega =
      kinetic_theory::collision_frequency(s.dimension, s.n / volume, s.packing_fraction, hottest, s.diameter);
    const double step = 0.02 / omega;
    return driven ? std::min(step, bath_kick_interval(s)) : step;
  }

  JsonObject run_homogeneous_scene(const HomogeneousSceneSettings &s, const std::string &output_dir)
  {
    make_directories(output_dir);
    switch (s.dimension)
      {
        case 1:
          return run_in_dimension<1>(s, output_dir);
        case 2:
          return run_in_dimension<2>(s, output_dir);
        case 3:
          return run_in_dimension<3>(s, output_dir);
      }
    throw std::invalid_argument("dimension must be 1, 2 or 3");
  }
} // namespace granscale::scenes
