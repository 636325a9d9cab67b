// Runner of the homogeneous scenes: set-up, sampling loop, checkpoints,
// output.  The engine does the dynamics; this file decides what is measured
// and when, and writes it down.
#include "scenes/homogeneous_scene.h"

#include "common/binary_io.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/kinetic_theory.h"
#include "common/progress.h"
#include "common/statistics.h"
#include "continuum/hcs_dispersion.h"
#include "coupling/event_log.h"
#include "coupling/grid_observer.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_observer.h"
#include "particles/engine.h"
#include "particles/initial_state.h"
#include "scenes/checkpoint.h"
#include "scenes/statistics_file.h"
#include "scenes/field_output.h"
#include "scenes/sampling_loop.h"
#include "scenes/summary_keys.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace granscale::scenes
{
  using namespace particles; // the engine, its walls, forcings and initial states
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    /// Columns of the time series, in output order, with what each holds (reduced units: sigma = m =
    /// k_B = 1); documented in docs/outputs.md.
    const StatisticsFile::Columns &series_columns()
    {
      static const StatisticsFile::Columns columns = {
        {"time", "simulated time at the end of the window"},
        {"window", "length of the window"},
        {"temperature", "granular temperature, instantaneous at the end of the window"},
        {"temperature_mean", "time average over the window, from the kinetic integral"},
        {"pressure", "window average, kinetic + collisional"},
        {"pressure_kinetic", "window average"},
        {"pressure_collisional", "window average"},
        {"collisions", "binary collisions since t = 0"},
        {"collision_frequency", "per particle, window average: 2 C_w / (N window)"},
        {"sonine_a2", "instantaneous"},
        {"flatness", "<v_x^4> / <v_x^2>^2, instantaneous, averaged over the axes"},
        {"energy_injected", "by the bath during the window"},
        {"energy_dissipated", "by collisions during the window"},
        {"kinetic_energy", "instantaneous"},
        {"collisions_per_particle", "2 C / N since t = 0"}};
      return columns;
    }

    struct Series
    {
      std::vector<std::vector<double>> columns;
      std::vector<std::vector<double>> pressure_tensor; // per sample, dim*dim
      Series() : columns(series_columns().size()) {}
      std::size_t size() const { return columns[0].size(); }
      std::vector<double> &operator[](const std::string &name)
      {
        const auto &names = series_columns();
        const auto it = std::find_if(names.begin(), names.end(), [&](const auto &c) { return c.first == name; });
        return columns[it - names.begin()];
      }
    };

    std::uint64_t hash_settings(const HomogeneousSceneSettings &s)
    {
      // identifies the physical set-up a checkpoint belongs to (the kick interval as run) and the
      // checkpoint layout (its version), so that another one is refused with a message
      std::ostringstream o;
      o.precision(17);
      o << "checkpoint v6 " << homogeneous_scene_names.name(s.scene) << ' ' << s.dimension << ' ' << s.n << ' ' << s.packing_fraction << ' ' << s.diameter << ' '
        << s.restitution << ' ' << s.collapse_time << ' ' << s.bath_temperature << ' ' << s.damping_time << ' '
        << bath_kick_interval(s) << ' ' << s.sample_interval << ' ' << s.seed << ' ' << s.cluster_cells << ' '
        << s.correlation.r_min << ' ' << s.correlation.r_max << ' ' << s.correlation.radii << ' ' << s.cg_cells << ' '
        << coupling::kernel_names.name(s.cg_kernel) << ' ' << s.cg_slabs << ' ' << s.cg_widths.size();
      for (double w : s.cg_widths)
        o << ' ' << w;
      o << " modes " << s.fourier_modes << (s.fourier_modes ? " and energy modes" : "");
      return text_hash(o.str());
    }

    template <int dim, class Forcing, bool Observed = false>
    class Runner
    {
    public:
      Runner(const HomogeneousSceneSettings &s, const std::string &dir, Forcing forcing)
        : s_(s)
        , dir_(dir)
        , box_(periodic_cube<dim>(s.n, s.packing_fraction, s.diameter))
        , engine_(particles::engine_settings(s.n, s.diameter, s.restitution, s.collapse_time), box_, std::move(forcing))
      {
        statistics_ = make_statistics();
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
            loop.begin_window = [this](double) { start_grid_window(); };
            loop.end_window = [this] { finish_grid_window(); };
          }
        std::unique_ptr<StatisticsFile> statistics_file;
        if (!dir_.empty())
          {
            StatisticsFile::Columns columns = series_columns();
            columns.push_back({"wall_seconds", "since this run, or its continuation, started"});
            columns.push_back({"collisions_per_wall_second", "this run's collisions over its wall seconds"});
            statistics_file = std::make_unique<StatisticsFile>(dir_, columns, s_.restart_from, engine_.time());
          }
        loop.sample = [&, this] {
          record_sample();
          if (statistics_.active())
            record_statistics();
          if (statistics_file)
            {
              std::vector<double> line;
              for (const auto &column : series_.columns)
                line.push_back(column.back());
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
        write_series();
        progress.finish(std::to_string(engine_.counts().collisions) + " collisions");
        return summary;
      }

    private:

      void initialize()
      {
        RandomStream rng(s_.seed, 0x1417ULL);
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
        engine_.restart_clock();
        engine_.reset_window();
        loop_.next_snapshot = s_.snapshot_interval > 0 ? 0.0 : nan;
        if (s_.snapshot_interval > 0)
          {
            write_snapshot();
            loop_.next_snapshot = s_.snapshot_interval;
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

      static constexpr int resolution_fields = 6;

      int grid_cells() const
      {
        if (s_.cg_cells > 0)
          return s_.cg_cells;
        return coupling::default_grid_cells(box_[0], *std::min_element(s_.cg_widths.begin(), s_.cg_widths.end()));
      }

      void start_grid_window()
      {
        recording_ = s_.event_log && engine_.time() >= s_.transient - 1e-12 * std::max(1.0, s_.transient);
        if (s_.cg_widths.empty())
          {
            // an event log only
            recorder_.set_next(nullptr);
            engine_.set_observer(recording_ ? &recorder_ : nullptr);
            return;
          }
        if (!grid_)
          {
            coupling::GridGeometry g;
            g.dim = dim;
            for (int k = 0; k < dim; ++k)
              {
                g.box[k] = box_[k];
                g.cells[k] = grid_cells();
              }
            grid_ = std::make_unique<coupling::GridObserver<dim>>(g);
          }
        grid_->bins().clear();
        // the slab blocks see the production windows only
        particles::EventObserver<dim> *cg = grid_.get();
        slab_block_ = -1;
        if (s_.cg_slabs && engine_.time() >= s_.transient - 1e-12 * std::max(1.0, s_.transient))
          {
            make_slabs();
            slab_block_ = coupling::block_of(slab_windows_, production_window_count(), field_block_count);
            pair_.set(grid_.get(), slabs_[slab_block_].get());
            cg = &pair_;
          }
        if (recording_)
          {
            recorder_.set_next(cg);
            engine_.set_observer(&recorder_);
          }
        else
          engine_.set_observer(cg);
      }

      /// The slab blocks (Slab fields): periodic along the last axis, fine bins of the smallest width / 5.
      void make_slabs()
      {
        if (!slabs_.empty())
          return;
        coupling::SlabGeometry g;
        g.dim = dim;
        g.axis = dim - 1;
        g.lower = 0.0;
        g.upper = box_[dim - 1];
        g.periodic = true;
        g.cross_section = 1.0;
        for (int k = 0; k < dim - 1; ++k)
          g.cross_section *= box_[k];
        g.bin = *std::min_element(s_.cg_widths.begin(), s_.cg_widths.end()) / 5.0;
        for (int b = 0; b < field_block_count; ++b)
          slabs_.push_back(std::make_unique<coupling::SlabObserver<dim>>(g, s_.diameter));
      }

      /// Production windows of the whole run (known from its length): the blocks' assignment.
      double production_window_count() const
      {
        return std::max(1.0, std::ceil((s_.end_time - s_.transient) / s_.sample_interval - 1e-9));
      }

      /// Reduce the window's grid fields at every width to the resolution scalars.
      void finish_grid_window()
      {
        engine_.set_observer(nullptr);
        if (recording_)
          recorder_.end_window(engine_.window().duration);
        if (s_.cg_widths.empty())
          return;
        grid_->bins().add_weight(engine_.window().duration);
        if (slab_block_ >= 0)
          {
            slabs_[slab_block_]->bins().add_weight(engine_.window().duration);
            ++slab_windows_;
          }
        if (s_.cg_fields && engine_.time() - engine_.window().duration >=
                              s_.transient - 1e-12 * std::max(1.0, s_.transient))
          {
            // blocks of production windows (the window count is known from the run's length)
            const double windows = std::max(1.0, std::ceil((s_.end_time - s_.transient) / s_.sample_interval - 1e-9));
            if (field_blocks_.empty())
              field_blocks_.assign(field_block_count, coupling::GridBins(grid_->bins().geometry()));
            const int b = coupling::block_of(field_windows_, windows, field_block_count);
            field_blocks_[b].accumulate(grid_->bins());
            ++field_windows_;
            last_window_ = std::make_unique<coupling::GridBins>(grid_->bins());
          }
        const auto kind = s_.cg_kernel;
        std::vector<std::array<double, 3>> probes;
        for (const auto &fraction : probe_fractions)
          probes.push_back({{fraction[0], fraction[1], fraction[2]}});
        for (const coupling::GridScalars &f : coupling::grid_scalars(grid_->bins(), kind, s_.cg_widths, probes))
          {
            const double r[resolution_fields] = {f.pressure_volume,           f.pressure_mass,
                                                 f.pressure_kinetic_mass,     f.pressure_collisional_mass,
                                                 f.temperature_mass,          f.density_mass};
            resolution_.insert(resolution_.end(), r, r + resolution_fields);
            // the local pressure tensor (kinetic + collisional) at the probe cells
            for (const auto &t : f.probe_tensors)
              probes_.insert(probes_.end(), t.begin(), t.end());
          }
      }

      /// The grid fields of every width: production mean with block errors, and the last window.
      /// /coarse_grained: the slab profiles across the last axis (production mean and block errors).
      void write_slabs(Hdf5File &h5) const
      {
        if (slabs_.empty())
          return;
        std::vector<const coupling::SlabBins *> blocks;
        for (const auto &b : slabs_)
          blocks.push_back(&b->bins());
        write_slab_fields(h5, blocks, s_.cg_kernel, s_.cg_widths);
      }

      void write_fields(Hdf5File &h5) const
      {
        if (field_blocks_.empty() || !last_window_)
          return;
        std::vector<const coupling::GridBins *> blocks;
        for (const auto &b : field_blocks_)
          blocks.push_back(&b);
        write_grid_fields(h5, blocks, last_window_.get(), s_.cg_kernel, s_.cg_widths, box_[0]);
      }

      static constexpr int field_block_count = 10;

      /// Where the local pressure tensor is recorded: fractions of the box along each axis (any point
      /// of a homogeneous box is equivalent; four well apart give four series per width).
      static constexpr double probe_fractions[4][3] = {
        {0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}, {0.25, 0.75, 0.5}, {0.75, 0.25, 0.25}};
      static constexpr int n_probes = 4;

      void evaluate_resolution(const std::vector<std::size_t> &k, JsonObject &j, Hdf5File *h5) const
      {
        if constexpr (Observed)
          {
            const std::size_t nw = s_.cg_widths.size(), row = nw * resolution_fields;
            if (nw == 0 || k.empty() || resolution_.size() < (k.back() + 1) * row)
              return;
            const char *names[resolution_fields] = {"pressure_volume", "pressure_mass", "pressure_kinetic_mass",
                                                     "pressure_collisional_mass", "temperature_mass", "density_mass"};
            std::vector<std::vector<double>> mean(resolution_fields), error(resolution_fields);
            for (std::size_t iw = 0; iw < nw; ++iw)
              for (int f = 0; f < resolution_fields; ++f)
                {
                  std::vector<double> series;
                  for (auto i : k)
                    series.push_back(resolution_[i * row + iw * resolution_fields + f]);
                  const Estimate e = block_average(series);
                  mean[f].push_back(e.mean);
                  error[f].push_back(e.error);
                }
            // plateau of the mass-weighted pressure: consecutive widths with |d ln p / d ln w| < 0.02
            int best_lo = -1, best_hi = -1;
            for (std::size_t a = 0; a + 1 < nw;)
              {
                std::size_t b = a;
                while (b + 1 < nw && std::abs(std::log(mean[1][b + 1] / mean[1][b]) /
                                              std::log(s_.cg_widths[b + 1] / s_.cg_widths[b])) < 0.02)
                  ++b;
                if (b >= a + 2 && (best_lo < 0 || int(b - a) > best_hi - best_lo))
                  {
                    best_lo = int(a);
                    best_hi = int(b);
                  }
                a = b + 1;
              }
            j.set("pressure_mass_smallest_width", mean[1].front());
            j.set("pressure_mass_largest_width", mean[1].back());
            // the scale dependence in one number; the error treats the two widths as independent
            // (they are positively correlated, so it is an overestimate)
            const double ratio = mean[1].back() / mean[1].front();
            j.set("pressure_mass_scale_ratio", ratio);
            j.set("pressure_mass_scale_ratio_error",
                  ratio * std::hypot(error[1].back() / mean[1].back(), error[1].front() / mean[1].front()));
            j.set("pressure_plateau", best_lo >= 0);
            j.set("pressure_plateau_w_min", best_lo >= 0 ? s_.cg_widths[best_lo] : std::nan(""));
            j.set("pressure_plateau_w_max", best_lo >= 0 ? s_.cg_widths[best_hi] : std::nan(""));
            if (h5)
              {
                h5->write("/resolution/widths", s_.cg_widths);
                for (int f = 0; f < resolution_fields; ++f)
                  {
                    h5->write(std::string("/resolution/") + names[f], mean[f]);
                    h5->write(std::string("/resolution/") + names[f] + "_error", error[f]);
                  }
                h5->attribute("/resolution", "kernel", std::string(coupling::kernel_names.name(s_.cg_kernel)));
                h5->attribute("/resolution", "cells_per_side", std::int64_t(grid_cells()));
                h5->attribute("/resolution", "description",
                              "fields coarse-grained on a grid at each width, reduced per sample window to the "
                              "volume average of the local pressure (its kinetic part is about the local mean "
                              "velocity, so it depends on w) and mass averages sum rho X / sum rho of pressure (total, kinetic, collisional), temperature "
                              "and density; mean and block error over the production windows; docs/outputs.md");
              }
          }
        else
          {
            (void)k;
            (void)j;
            (void)h5;
          }
      }

      /// Flatness of the pressure against the averaging window (windows of 1, 2, 4, ... samples), for the
      /// global pressure and, with coarse-graining, for the mass-averaged local pressure at each width.
      void write_intermittency(Hdf5File &h5)
      {
        const auto k = production();
        std::vector<int> levels;
        for (int m = 1; m * 8 <= int(k.size()); m *= 2)
          levels.push_back(m);
        if (levels.empty())
          return;
        std::vector<double> as_double(levels.begin(), levels.end());
        h5.write("/intermittency/samples_per_window", as_double);
        h5.write("/intermittency/pressure_flatness", coupling::flatness_against_window(pick("pressure", k), levels));
        if constexpr (Observed)
          if (!s_.cg_widths.empty())
          {
            const std::size_t nw = s_.cg_widths.size(), row = nw * resolution_fields;
            std::vector<double> flat;
            for (std::size_t iw = 0; iw < nw; ++iw)
              {
                std::vector<double> series;
                for (auto i : k)
                  if ((i + 1) * row <= resolution_.size())
                    series.push_back(resolution_[i * row + iw * resolution_fields + 1]);
                const auto f = coupling::flatness_against_window(series, levels);
                flat.insert(flat.end(), f.begin(), f.end());
              }
            h5.write("/intermittency/pressure_mass_flatness", flat, nw, levels.size());
            // the local pressure at each width: flatness against the window, averaged over the probes
            const std::size_t prow = nw * n_probes * dim * dim;
            std::vector<double> local(nw * levels.size(), 0.0), tensor;
            for (std::size_t iw = 0; iw < nw; ++iw)
              for (int q = 0; q < n_probes; ++q)
                {
                  std::vector<double> series;
                  for (auto i : k)
                    if ((i + 1) * prow <= probes_.size())
                      {
                        const double *t = &probes_[i * prow + (iw * n_probes + q) * dim * dim];
                        double trace = 0;
                        for (int a = 0; a < dim; ++a)
                          trace += t[a * dim + a];
                        series.push_back(trace / dim);
                      }
                  const auto fl = coupling::flatness_against_window(series, levels);
                  for (std::size_t l = 0; l < levels.size(); ++l)
                    local[iw * levels.size() + l] += fl[l] / n_probes;
                }
            h5.write("/intermittency/local_pressure_flatness", local, nw, levels.size());
            for (auto i : k)
              if ((i + 1) * prow <= probes_.size())
                tensor.insert(tensor.end(), probes_.begin() + i * prow, probes_.begin() + (i + 1) * prow);
            h5.write("/resolution/local_pressure_tensor", tensor, tensor.size() / prow, prow);
            h5.attribute("/resolution/local_pressure_tensor", "description",
                         "per production sample (rows): for each width, each of 4 probe cells (at fractions "
                         "(0,0,0), (1/2,1/2,1/2), (1/4,3/4,1/2), (3/4,1/4,1/4) of the box) the coarse-grained "
                         "pressure tensor (kinetic + collisional, dim x dim, row major), averaged over the sample "
                         "window");
          }
        h5.attribute("/intermittency", "description",
                     "flatness <(p - <p>)^4>/<(p - <p>)^2>^2 of the pressure averaged over windows of m samples "
                     "(3 for Gaussian fluctuations); pressure_mass_flatness: rows are the coarse-graining widths");
      }

      /// The seed's statistics of every sample (coupling/seed_statistics.h): boxes of the cube in one
      /// row, occupations above 6 means + 20 dropped (counted), C(R) with the d2 fit range resolved
      /// here, and the velocity tails.
      coupling::SeedStatistics make_statistics() const
      {
        coupling::SeedStatisticsSettings c;
        c.dim = dim;
        if (s_.cluster_cells > 0)
          {
            c.boxes = {{s_.cluster_cells, dim > 1 ? s_.cluster_cells : 1, dim > 2 ? s_.cluster_cells : 1}};
            const double mean = double(s_.n) / std::pow(double(s_.cluster_cells), dim);
            c.cap = int(std::ceil(6 * mean + 20));
          }
        c.r_min = s_.correlation.r_min;
        c.r_max = s_.correlation.r_max;
        c.radii = s_.correlation.radii;
        c.fit_min = s_.correlation.fit_min > 0 ? s_.correlation.fit_min : 4.0 * s_.diameter;
        c.fit_max = s_.correlation.fit_max > 0 ? s_.correlation.fit_max : 0.5 * s_.correlation.r_max;
        if (s_.correlation.fit_min <= 0 && c.fit_max <= c.fit_min)
          c.fit_min = s_.correlation.r_min; // a small largest radius: fit what there is
        return coupling::SeedStatistics(c);
      }

      void record_statistics()
      {
        coupling::PointSet p;
        p.dim = dim;
        for (int k = 0; k < dim; ++k)
          p.box[k] = box_[k];
        std::vector<double> v;
        p.x.reserve(std::size_t(s_.n) * dim);
        v.reserve(std::size_t(s_.n) * dim);
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> x = engine_.position(i), u = engine_.velocity(i);
            p.x.insert(p.x.end(), x.c, x.c + dim);
            v.insert(v.end(), u.c, u.c + dim);
          }
        statistics_.add(p, v);
      }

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
        series_["time"].push_back(engine_.time());
        series_["window"].push_back(duration);
        series_["temperature"].push_back(engine_.temperature());
        series_["temperature_mean"].push_back(duration > 0 ? p_kin.trace() / (dim * s_.n * duration) : nan);
        series_["pressure_kinetic"].push_back(p_kin.trace() / dim * scale);
        series_["pressure_collisional"].push_back(p_coll.trace() / dim * scale);
        series_["pressure"].push_back((p_kin.trace() + p_coll.trace()) / dim * scale);
        series_["collisions"].push_back(double(engine_.counts().collisions));
        series_["collision_frequency"].push_back(duration > 0 ? 2.0 * w.collisions / (s_.n * duration) : nan);
        series_["sonine_a2"].push_back(a2);
        series_["flatness"].push_back(flatness);
        series_["energy_injected"].push_back(w.energy_injected);
        series_["energy_dissipated"].push_back(w.energy_dissipated);
        series_["kinetic_energy"].push_back(engine_.kinetic_energy());
        series_["collisions_per_particle"].push_back(2.0 * engine_.counts().collisions / s_.n);
        series_.pressure_tensor.push_back(tensor);
        if (records_modes())
          record_fourier_modes();
        engine_.reset_window();
      }

      bool records_modes() const { return s_.scene == HomogeneousScene::cooling && s_.fourier_modes; }

      /// The particles' density, momentum and energy modes at the box's lowest wavevectors
      /// k_a = 2 pi e_a / L: per axis a, Re and Im of sum exp(-i k.x) and of sum v_b exp(-i k.x) for each
      /// b, then per axis Re and Im of sum |v|^2 exp(-i k.x) (one row per sample, 2 (2 + dim) dim
      /// values).  The linear modes of the cooling state (docs/models.md) are read from these by a study.
      void record_fourier_modes()
      {
        std::vector<double> row(fourier_row, 0.0);
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> x = engine_.position(i), v = engine_.velocity(i);
            for (int a = 0; a < dim; ++a)
              {
                const double phase = 2 * M_PI * x.c[a] / box_[a], c = std::cos(phase), s = -std::sin(phase);
                double *r = &row[a * 2 * (1 + dim)];
                r[0] += c;
                r[1] += s;
                double v2 = 0;
                for (int b = 0; b < dim; ++b)
                  {
                    r[2 + 2 * b] += v.c[b] * c;
                    r[3 + 2 * b] += v.c[b] * s;
                    v2 += v.c[b] * v.c[b];
                  }
                double *e = &row[dim * 2 * (1 + dim) + 2 * a];
                e[0] += v2 * c;
                e[1] += v2 * s;
              }
          }
        modes_.insert(modes_.end(), row.begin(), row.end());
      }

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

      /// Indices of the production samples (after the transient).
      std::vector<std::size_t> production() const
      {
        std::vector<std::size_t> k;
        const auto &t = series_.columns[0];
        for (std::size_t i = 0; i < t.size(); ++i)
          if (t[i] - series_.columns[1][i] >= s_.transient - 1e-12 * std::max(1.0, s_.transient))
            k.push_back(i);
        return k;
      }

      std::vector<double> pick(const std::string &name, const std::vector<std::size_t> &k)
      {
        std::vector<double> out;
        const auto &col = series_[name];
        for (auto i : k)
          out.push_back(col[i]);
        return out;
      }

      JsonObject make_summary(double wall)
      {
        const bool driven = Forcing::active;
        const auto k = production();
        const EventCounts c = engine_.counts();
        const double volume = engine_.volume();
        const double number_density = s_.n / volume;
        JsonObject j;
        j.set(keys::scene, homogeneous_scene_names.name(s_.scene));
        j.set(keys::dimension, dim);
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

        // Weighted window averages of rates are plain means here, because all
        // production windows have the same length except possibly the last.
        auto put = [&](const std::string &key, const Estimate &e) {
          j.set(key, e.mean);
          j.set(key + "_error", e.error);
        };
        const Estimate T = block_average(pick("temperature_mean", k));
        const Estimate p = block_average(pick("pressure", k));
        const Estimate pk = block_average(pick("pressure_kinetic", k));
        const Estimate pc = block_average(pick("pressure_collisional", k));
        const Estimate w = block_average(pick("collision_frequency", k));
        const Estimate a2 = block_average(pick("sonine_a2", k));
        const Estimate fl = block_average(pick("flatness", k));
        // Z = p / (n T) per window, so that fluctuations of T cancel
        std::vector<double> z;
        for (auto i : k)
          z.push_back(series_["pressure"][i] / (number_density * series_["temperature_mean"][i]));
        const Estimate Z = block_average(z);
        double injected = 0, dissipated = 0, production_time = 0;
        for (auto i : k)
          {
            injected += series_["energy_injected"][i];
            dissipated += series_["energy_dissipated"][i];
            production_time += series_["window"][i];
          }
        // free cooling is stationary only in the elastic limit
        const bool stationary = driven || s_.restitution == 1.0;
        j.set("stationary", stationary);
        if (stationary)
          {
            put(keys::granular_temperature, T);
            put("pressure", p);
            put("pressure_kinetic", pk);
            put("pressure_collisional", pc);
            put("collision_frequency", w);
          }
        else
          {
            // inelastic free cooling: headline values are those of the last window
            const std::size_t last = series_.size() - 1;
            j.set(keys::granular_temperature, series_["temperature_mean"][last]);
            j.set("granular_temperature_error", nan);
            j.set("pressure", series_["pressure"][last]);
            j.set("pressure_error", nan);
            j.set("pressure_kinetic", series_["pressure_kinetic"][last]);
            j.set("pressure_collisional", series_["pressure_collisional"][last]);
            j.set("collision_frequency", series_["collision_frequency"][last]);
            j.set("collision_frequency_error", nan);
          }
        put("compressibility_factor", Z);
        put("sonine_a2", a2);
        put("flatness", fl);
        j.set("energy_injected", injected);
        j.set("energy_dissipated", dissipated);
        j.set("energy_injection_rate", production_time > 0 ? injected / (s_.n * production_time) : nan);
        j.set("energy_dissipation_rate", production_time > 0 ? dissipated / (s_.n * production_time) : nan);

        // kinetic-theory references at the measured state
        const double nu = s_.packing_fraction;
        j.set("contact_value_theory", kinetic_theory::contact_value(dim, nu));
        j.set("compressibility_factor_enskog", kinetic_theory::compressibility_factor(dim, nu, s_.restitution));
        if (std::isfinite(T.mean))
          j.set("collision_frequency_enskog",
                kinetic_theory::collision_frequency(dim, number_density, nu, T.mean, s_.diameter));
        if constexpr (Forcing::active)
          {
            const double dt = engine_.forcing().interval();
            j.set(keys::bath_temperature, s_.bath_temperature);
            j.set(keys::damping_time, s_.damping_time);
            j.set(keys::kick_interval, dt);
            j.set("temperature_ratio", T.mean / s_.bath_temperature);
            j.set("temperature_ratio_error", T.error / s_.bath_temperature);
            j.set("temperature_ratio_theory",
                  kinetic_theory::kramers_steady_temperature(dim, number_density, nu, s_.restitution,
                                                             s_.bath_temperature, s_.damping_time, dt) /
                    s_.bath_temperature);
            if (std::isfinite(a2.mean))
              j.set("temperature_ratio_theory_sonine",
                    kinetic_theory::kramers_steady_temperature(dim, number_density, nu, s_.restitution,
                                                               s_.bath_temperature, s_.damping_time, dt, a2.mean) /
                      s_.bath_temperature);
            j.set("sonine_a2_theory_white_noise", kinetic_theory::sonine_a2_white_noise(dim, s_.restitution));
          }
        else
          {
            // Haff's law: slope of ln T against collisions per particle
            std::vector<double> tau, lnT;
            for (auto i : k)
              {
                tau.push_back(series_["collisions_per_particle"][i]);
                lnT.push_back(std::log(series_["temperature"][i]));
              }
            const Estimate slope = fit_slope(tau, lnT);
            put("haff_slope", slope);
            const auto [shear, longitudinal] = critical_box_sizes();
            j.set("critical_box_size_shear", shear);
            j.set("critical_box_size_longitudinal", longitudinal);
            j.set("box_exceeds_critical_size", box_[0] > shear);
            const double a2_theory = kinetic_theory::sonine_a2_cooling(dim, s_.restitution);
            j.set("sonine_a2_theory_cooling", a2_theory);
            j.set("haff_slope_theory", kinetic_theory::haff_slope_per_collision(dim, s_.restitution, a2_theory));
          }
        evaluate_resolution(k, j, nullptr);
        statistics_.evaluate(k, j, nullptr);
        return j;
      }

      void write_series()
      {
        Hdf5File h5(dir_ + "/output.h5");
        const auto &names = series_columns();
        for (std::size_t c = 0; c < names.size(); ++c)
          h5.write("/timeseries/" + names[c].first, series_.columns[c]);
        std::vector<double> flat;
        for (const auto &t : series_.pressure_tensor)
          flat.insert(flat.end(), t.begin(), t.end());
        h5.write("/timeseries/pressure_tensor", flat, series_.pressure_tensor.size(), dim * dim);
        if (records_modes())
          {
            h5.write("/timeseries/fourier_modes", modes_, modes_.size() / fourier_row, fourier_row);
            h5.attribute("/timeseries/fourier_modes", "description",
                     "per sample (rows), for each axis a the lowest wavevector k = 2 pi e_a / L: Re, Im of "
                     "sum_i exp(-i k.x_i), then Re, Im of sum_i v_ib exp(-i k.x_i) for b = 0 .. dim-1; after "
                     "the dim such blocks, for each axis a Re, Im of sum_i |v_i|^2 exp(-i k.x_i)");
          }
        h5.attribute("/", "scene", std::string(homogeneous_scene_names.name(s_.scene)));
        h5.attribute("/", "dimension", std::int64_t(dim));
        h5.attribute("/", "N", std::int64_t(s_.n));
        h5.attribute("/", "box_length", box_[0]);
        h5.attribute("/", "format", std::string("granscale particle time series v1 (docs/outputs.md)"));
        JsonObject unused;
        {
          coupling::Datasets datasets;
          statistics_.evaluate(production(), unused, &datasets);
          write_datasets(h5, datasets);
        }
        evaluate_resolution(production(), unused, &h5);
        write_intermittency(h5);
        if constexpr (Observed)
          {
            write_fields(h5);
            write_slabs(h5);
            if (s_.event_log)
              write_event_log(dir_ + "/events.h5", recorder_.log(),
                              EventLogHeader{homogeneous_scene_names.name(s_.scene), dim, box_[dim - 1], 1.0, s_.diameter, true});
          }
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
        for (const auto &col : series_.columns)
          put(col);
        std::vector<double> flat;
        for (const auto &t : series_.pressure_tensor)
          flat.insert(flat.end(), t.begin(), t.end());
        put(flat);
        statistics_.for_each_vector(put);
        put(resolution_);
        put(probes_);
        put(modes_);
        put(std::vector<double>{double(slabs_.size()), slab_windows_});
        for (const auto &o : slabs_)
          {
            put(o->bins().data());
            put(std::vector<double>{o->bins().weight()});
          }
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
        for (auto &col : series_.columns)
          get(col);
        std::vector<double> flat;
        get(flat);
        series_.pressure_tensor.clear();
        for (std::size_t i = 0; i + dim * dim <= flat.size(); i += dim * dim)
          series_.pressure_tensor.emplace_back(flat.begin() + i, flat.begin() + i + dim * dim);
        statistics_.for_each_vector(get);
        get(resolution_);
        get(probes_);
        get(modes_);
        {
          std::vector<double> head;
          get(head);
          if (head.size() != 2)
            throw std::runtime_error("checkpoint " + path + " is corrupt (slab blocks)");
          slab_windows_ = head[1];
          for (std::size_t b = 0; b < std::size_t(head[0]); ++b)
            {
              std::vector<double> data, weight;
              get(data);
              get(weight);
              if constexpr (Observed)
                {
                  make_slabs();
                  if (b >= slabs_.size())
                    throw std::runtime_error("checkpoint " + path + " has more slab blocks than the set-up");
                  slabs_[b]->bins().restore(data, weight.empty() ? 0.0 : weight[0]);
                }
            }
        }
        engine_.load(r.stream());
        collisions_at_start_ = engine_.counts().collisions;
        events_at_start_ = engine_.counts().events();
      }

      HomogeneousSceneSettings s_;
      std::string dir_;
      Vec<dim> box_;
      Engine<dim, Forcing, PeriodicBox<dim>, Observed> engine_;
      std::unique_ptr<coupling::GridObserver<dim>> grid_;
      std::vector<double> resolution_; ///< per sample and width: p_volume, p_mass, p_kin_mass, p_coll_mass, T_mass, n_mass
      std::vector<double> probes_;     ///< per sample, width and probe: the local pressure tensor (dim x dim)
      static constexpr int fourier_row = 2 * (2 + dim) * dim;
      std::vector<double> modes_; ///< per sample: record_fourier_modes()
      std::vector<coupling::GridBins> field_blocks_;  ///< Coarse graining/Field output: blocks of windows
      std::unique_ptr<coupling::GridBins> last_window_;
      std::vector<std::unique_ptr<coupling::SlabObserver<dim>>> slabs_; ///< Slab fields: blocks of production
      double slab_windows_ = 0;
      int slab_block_ = -1;
      particles::ObserverPair<dim> pair_;
      double field_windows_ = 0;
      coupling::EventRecorder<dim> recorder_; ///< Run/Event log: the production windows' events
      bool recording_ = false;
      Series series_;
      coupling::SeedStatistics statistics_; ///< the seed's statistics, one row per sample
      SamplingLoopState loop_; ///< samples taken, the next snapshot's time
      int snapshots_written_ = 0;
      std::uint64_t collisions_at_start_ = 0, events_at_start_ = 0;
    };

    template <int dim>
    JsonObject run_in_dimension(const HomogeneousSceneSettings &s, const std::string &dir)
    {
      const bool observed = !s.cg_widths.empty() || s.event_log; // the engine reports events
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
            if (s.scene == HomogeneousScene::driven)
              return Runner<dim, KramersBath<dim>, true>(
                       s, dir, KramersBath<dim>(s.bath_temperature, s.damping_time, bath_kick_interval(s), s.seed))
                .run();
            return Runner<dim, NoForcing, true>(s, dir, NoForcing()).run();
          }
      if (observed)
        throw std::invalid_argument("coarse-graining and event logs need dimension 2 or 3");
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
