// Runner of the walled scenes: set-up, sampling of profiles and wall fluxes,
// output.  See walled_scene.h.
#include "scenes/walled_scene.h"

#include "common/binary_io.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/progress.h"
#include "common/statistics.h"
#include "coupling/lateral_modes.h"
#include "coupling/event_log.h"
#include "coupling/grid_observer.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_moments.h"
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
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granscale::scenes
{
  using namespace particles; // the engine, its walls, forcings and initial states
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    template <int dim, bool Observed>
    class WalledRunner
    {
    public:
      using EngineType = Engine<dim, NoForcing, WalledBox<dim>, Observed>;
      static constexpr int axis = dim - 1; ///< the walled axis

      explicit WalledRunner(const WalledSceneSettings &s)
        : s_(s)
        , box_(make_box(s))
        , engine_(particles::engine_settings(s.n, s.diameter, s.restitution, s.collapse_time), box_, NoForcing(), geometry(s))
        , bins_(std::max(1, static_cast<int>(std::ceil(s.height / s.profile_bin))))
      {
        statistics_ = make_statistics();
        if (s.lateral_modes > 0)
          lateral_ = coupling::LateralModeSums(dim, s.lateral_modes, s.width, s.height, s.lateral_slab);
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
          statistics_file = std::make_unique<StatisticsFile>(
            dir_,
            StatisticsFile::Columns{{"time", "simulated time at the end of the window"},
                                    {"window", "length of the window"},
                                    {"temperature", "2 E / (d N) with E the kinetic energy, instantaneous"},
                                    {"collisions", "binary collisions since t = 0"},
                                    {"energy_injected", "by the driving walls (net) during the window"},
                                    {"energy_dissipated", "in collisions and at inelastic walls during the window"},
                                    {"floor_energy", "energy the floor gave the particles during the window"},
                                    {"lid_energy", "energy the lid gave the particles during the window"},
                                    {"floor_impulse", "normal impulse of the floor on the particles during the window"},
                                    {"lid_impulse", "normal impulse of the lid on the particles during the window"},
                                    {"flow", "mean velocity along axis 0, instantaneous"},
                                    {"shear", "tangential impulse of the walls during the window"},
                                    {"wall_seconds", "since this run, or its continuation, started"}},
            s_.restart_from, engine_.time());
        loop.sample = [&, this] {
          sample();
          if (statistics_file)
            statistics_file->add({time_.back(), window_.back(), temperature_.back(), collisions_.back(),
                                  injected_.back(), dissipated_.back(), floor_energy_.back(), lid_energy_.back(),
                                  floor_impulse_.back(), lid_impulse_.back(), flow_.back(), shear_.back(),
                                  std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()});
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
        if (start < s_.transient - 1e-12 * std::max(1.0, s_.transient) || window <= 0)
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
        o << "walled checkpoint v3 " << walled_scene_names.name(s.scene) << ' ' << s.dimension << ' ' << s.n << ' ' << s.width << ' ' << s.height
          << ' ' << s.diameter << ' ' << s.restitution << ' ' << s.collapse_time << ' ' << s.gravity << ' '
          << s.gravity_along << ' ' << s.initial_temperature << ' ' << s.transient << ' ' << s.sample_interval << ' '
          << s.profile_bin << ' ' << s.seed << ' ' << coupling::kernel_names.name(s.cg_kernel) << ' ' << s.cg_bin << ' ' << s.cg_blocks << ' '
          << s.event_log << ' ' << s.slab_thickness << ' ' << s.correlation.r_min << ' ' << s.correlation.r_max << ' ' << s.correlation.radii
          << ' ' << s.velocity_slab << ' ' << s.cluster_box << ' ' << s.global_correlation << ' ' << s.cg_grid;
        for (const Wall &w : {s.bottom, s.top})
          o << ' ' << int(w.kind) << ' ' << w.restitution << ' ' << w.temperature << ' ' << w.amplitude << ' '
            << w.frequency << ' ' << w.spacing << ' ' << w.bump_diameter << ' ' << w.tangential;
        for (double w : s.cg_widths)
          o << " w" << w;
        for (double y : s.slab_positions)
          o << " y" << y;
        if (s.lateral_modes > 0) // only then: checkpoints of runs without keep their hash
          o << " lateral " << s.lateral_modes << ' ' << s.lateral_slab;
        for (const Wall &w : {s.bottom, s.top})
          if (w.kind == Wall::Kind::thermal && w.thermal_rule != Wall::ThermalRule::flux_weighted)
            o << " thermal rule " << thermal_rule_names.name(w.thermal_rule); // as above: only when set
        return text_hash(o.str());
      }

      /// Every series the run has gathered, in a fixed order (written and read alike).
      template <class F>
      void for_each_series(F &&f)
      {
        for (auto *v : {&time_, &window_, &temperature_, &collisions_, &injected_, &dissipated_, &floor_energy_,
                        &lid_energy_, &floor_impulse_, &lid_impulse_, &leftmost_fraction_, &flow_, &shear_, &moments_,
                        &pooled_a2_, &slab_pairs_, &velocity_sums_})
          f(*v);
        statistics_.for_each_vector(f);
      }

      void write_checkpoint()
      {
        CheckpointWriter w(hash_settings(s_));
        BinaryWriter &put = w.put;
        put(std::uint64_t(loop_.samples));
        put(std::uint64_t(lid_hits_));
        put(production_index_);
        put(std::uint64_t(slab_samples_));
        put(std::uint64_t(snapshots_written_));
        put(loop_.next_snapshot);
        for_each_series(put);
        if (s_.lateral_modes > 0)
          {
            put(lateral_.power);
            put(lateral_.self);
            put(lateral_.count);
            put(lateral_.samples);
            put(lateral_.series);
          }
        put(std::uint64_t(profiles_.size()));
        for (const auto &p : profiles_)
          put(p);
        put(std::uint64_t(velocity_histograms_.size()));
        for (const auto &h : velocity_histograms_)
          put(h);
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
        std::uint64_t samples = 0, lid_hits = 0, slab_samples = 0, count = 0;
        get(samples);
        get(lid_hits);
        get(production_index_);
        get(slab_samples);
        std::uint64_t snapshots = 0;
        get(snapshots);
        get(loop_.next_snapshot);
        snapshots_written_ = int(snapshots);
        loop_.samples = samples;
        lid_hits_ = lid_hits;
        slab_samples_ = slab_samples;
        for_each_series(get);
        if (s_.lateral_modes > 0)
          {
            get(lateral_.power);
            get(lateral_.self);
            get(lateral_.count);
            get(lateral_.samples);
            get(lateral_.series);
          }
        get(count);
        profiles_.assign(count, {});
        for (auto &p : profiles_)
          get(p);
        get(count);
        velocity_histograms_.assign(count, {});
        for (auto &v : velocity_histograms_)
          get(v);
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
        // a sinusoidal floor sweeps [0, 2A]: start everybody above it
        double floor_top = s_.bottom.kind == Wall::Kind::sinusoidal ? 2.0 * s_.bottom.amplitude : 0.0;
        if (s_.bottom.kind == Wall::Kind::bumpy)
          floor_top = 0.5 * s_.bottom.bump_diameter; // above the bumps' tops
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

      void sample()
      {
        const WindowSums<dim> &w = engine_.window();
        const int stride = 1 + dim + dim * dim;
        std::vector<double> bins(std::size_t(bins_) * stride, 0.0);
        double leftmost_energy = 0.0, lowest = std::numeric_limits<double>::infinity(), flow = 0.0;
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> x = engine_.position(i), v = engine_.velocity(i);
            const int b = std::clamp(static_cast<int>(x[axis] / s_.profile_bin), 0, bins_ - 1);
            double *row = &bins[std::size_t(b) * stride];
            row[0] += 1.0;
            for (int a = 0; a < dim; ++a)
              {
                row[1 + a] += v[a];
                for (int c = 0; c < dim; ++c)
                  row[1 + dim + a * dim + c] += v[a] * v[c];
              }
            flow += v[0];
            if (x[axis] < lowest)
              {
                lowest = x[axis];
                leftmost_energy = 0.5 * norm_square(v);
              }
          }
        if (engine_.time() - w.duration >= s_.transient - 1e-12 * std::max(1.0, s_.transient))
          {
            accumulate_slab_moments();
            if (!s_.slab_positions.empty())
              accumulate_slab_correlations();
            if (statistics_.active())
              statistics_.add(positions(), velocities());
            if (s_.velocity_slab > 0)
              accumulate_velocity_histograms();
            if (s_.lateral_modes > 0)
              lateral_.add(positions().x, velocities());
          }
        profiles_.push_back(std::move(bins));
        const double energy = engine_.kinetic_energy();
        time_.push_back(engine_.time());
        window_.push_back(w.duration);
        temperature_.push_back(2.0 * energy / (dim * s_.n));
        collisions_.push_back(double(engine_.counts().collisions));
        injected_.push_back(w.energy_injected);
        dissipated_.push_back(w.energy_dissipated);
        floor_impulse_.push_back(w.wall_impulse[2 * axis]);
        lid_impulse_.push_back(w.wall_impulse[2 * axis + 1]);
        floor_energy_.push_back(w.wall_energy[2 * axis]);
        lid_energy_.push_back(w.wall_energy[2 * axis + 1]);
        if (time_.size() > 0 && time_.back() - w.duration >= s_.transient - 1e-12 * std::max(1.0, s_.transient))
          lid_hits_ += w.wall_hits[2 * axis + 1];
        leftmost_fraction_.push_back(energy > 0 ? leftmost_energy / energy : nan);
        flow_.push_back(flow / s_.n);
        shear_.push_back(w.wall_shear[2 * axis] + w.wall_shear[2 * axis + 1]);
        engine_.reset_window();
      }

      int velocity_slabs() const { return std::max(1, int(std::ceil(s_.height / s_.velocity_slab))); }

      /// Per velocity slab: the histogram of the components c = (v_k - u_k) / sqrt(2 T) with u and T
      /// the slab's mean velocity and temperature over the production so far (this sample included).
      /// The slab's own T of one sample would not do: with m particles a standardised component
      /// cannot exceed (m - 1)/sqrt(m), which truncates the tails of thin slabs.
      void accumulate_velocity_histograms()
      {
        const int slabs = velocity_slabs();
        if (velocity_histograms_.empty())
          {
            velocity_histograms_.assign(std::size_t(slabs), std::vector<double>(coupling::component_histogram_bins, 0.0));
            velocity_sums_.assign(std::size_t(slabs) * (2 + dim), 0.0);
          }
        std::vector<int> slab_of(s_.n);
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> x = engine_.position(i), u = engine_.velocity(i);
            const int k = std::clamp(int(x[axis] / s_.velocity_slab), 0, slabs - 1);
            slab_of[i] = k;
            double *sum = &velocity_sums_[std::size_t(k) * (2 + dim)];
            sum[0] += 1.0;
            for (int a = 0; a < dim; ++a)
              {
                sum[1 + a] += u[a];
                sum[1 + dim] += u[a] * u[a];
              }
          }
        const double limit = coupling::component_histogram_limit, bin = 2.0 * limit / coupling::component_histogram_bins;
        for (int i = 0; i < s_.n; ++i)
          {
            const int k = slab_of[i];
            const double *sum = &velocity_sums_[std::size_t(k) * (2 + dim)];
            double mean[3] = {0, 0, 0}, u2 = 0;
            for (int a = 0; a < dim; ++a)
              {
                mean[a] = sum[1 + a] / sum[0];
                u2 += mean[a] * mean[a];
              }
            const double T = (sum[1 + dim] / sum[0] - u2) / dim;
            if (!(T > 0))
              continue;
            const Vec<dim> v = engine_.velocity(i);
            for (int a = 0; a < dim; ++a)
              {
                const double c = (v[a] - mean[a]) / std::sqrt(2.0 * T);
                const int b = int(std::floor((c + limit) / bin));
                if (b >= 0 && b < coupling::component_histogram_bins)
                  velocity_histograms_[k][b] += 1.0;
              }
          }
      }

      /// Tail fits per velocity slab and pooled (summary.json tail_exponent_slabs, tail_*_pooled;
      /// output.h5 /statistics/velocity_slabs).
      void evaluate_velocity_histograms(JsonObject *j, Hdf5File *h5) const
      {
        if (velocity_histograms_.empty())
          return;
        const int slabs = velocity_slabs();
        std::vector<double> pooled(coupling::component_histogram_bins, 0.0), exponents, centres, flat;
        for (int k = 0; k < slabs; ++k)
          {
            const auto &hk = velocity_histograms_[k];
            for (std::size_t b = 0; b < hk.size(); ++b)
              pooled[b] += hk[b];
            const auto fit = coupling::fit_tails(hk, 1.0, 4.0);
            exponents.push_back(fit.points >= 4 ? fit.exponent : nan);
            centres.push_back((k + 0.5) * s_.velocity_slab);
            flat.insert(flat.end(), hk.begin(), hk.end());
          }
        const auto all = coupling::fit_tails(pooled, 1.0, 4.0);
        if (j)
          {
            j->set("tail_exponent_slabs", exponents);
            j->set("tail_exponent_pooled", all.points >= 4 ? all.exponent : nan);
            j->set("tail_rms_gaussian_pooled", all.residual_gaussian);
            j->set("tail_rms_stretched_pooled", all.residual_stretched);
            j->set("tail_rms_exponential_pooled", all.residual_exponential);
          }
        if (h5)
          {
            h5->write("/statistics/velocity_slabs/centres", centres);
            h5->write("/statistics/velocity_slabs/histograms", flat, std::size_t(slabs),
                      std::size_t(coupling::component_histogram_bins));
            h5->write("/statistics/velocity_slabs/pooled", pooled);
            h5->write("/statistics/velocity_slabs/tail_exponent", exponents);
            h5->attribute("/statistics/velocity_slabs", "description",
                          "per slab of the walled axis: histogram of the velocity components rescaled by the slab's "
                          "mean velocity and temperature over the production so far, c = (v - u)/sqrt(2T), bins of "
                          "0.1 over "
                          "[-8, 8); tail exponent alpha of log P = a - b |c|^alpha fitted over |c| in [1, 4]");
          }
      }

      /// The seed's statistics over the production samples (coupling/seed_statistics.h): P(m) and
      /// T_g(m) in boxes of side about `Cluster box size` (a whole number per axis), in rows across
      /// the walls; the global C(R) with the slabs' radii and fit range.
      coupling::SeedStatistics make_statistics() const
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
        return coupling::SeedStatistics(c);
      }

      /// snapshot_NNNNNN.h5 of the present state (docs/outputs.md).
      void write_snapshot()
      {
        make_directories(dir_);
        scenes::write_snapshot(snapshot_file(dir_, snapshots_written_++),
                               snapshot_of<dim>(engine_, s_.n, s_.diameter, box_.c, axis));
      }

      /// The present positions, walls along the walled axis (not periodic there).
      coupling::PointSet positions() const
      {
        coupling::PointSet p;
        p.dim = dim;
        for (int k = 0; k < dim; ++k)
          p.box[k] = box_[k];
        p.periodic[axis] = false;
        p.x.reserve(std::size_t(s_.n) * dim);
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> x = engine_.position(i);
            p.x.insert(p.x.end(), x.c, x.c + dim);
          }
        return p;
      }

      std::vector<double> velocities() const
      {
        std::vector<double> v;
        v.reserve(std::size_t(s_.n) * dim);
        for (int i = 0; i < s_.n; ++i)
          {
            const Vec<dim> u = engine_.velocity(i);
            v.insert(v.end(), u.c, u.c + dim);
          }
        return v;
      }

      /// All samples the statistics hold (production only).
      std::vector<std::size_t> statistics_samples() const
      {
        std::vector<std::size_t> k(statistics_.samples());
        for (std::size_t i = 0; i < k.size(); ++i)
          k[i] = i;
        return k;
      }

      /// C_dy(y, R) of the current positions in every requested slab (one row of pair counts per
      /// sample and slab, so that blocks of samples give error bars).
      void accumulate_slab_correlations()
      {
        const coupling::PointSet p = positions();
        for (double y : s_.slab_positions)
          {
            auto c = coupling::make_correlation_integral(s_.correlation.r_min, s_.correlation.r_max, s_.correlation.radii);
            coupling::add_pairs_in_slab(p, axis, y, s_.slab_thickness, c);
            slab_pairs_.insert(slab_pairs_.end(), c.pairs.begin(), c.pairs.end());
            slab_pairs_.push_back(c.normalisation);
          }
        ++slab_samples_;
      }

      /// d2 per slab over all production samples, with the spread of 10 blocks; written to output.h5
      /// /statistics/slab_correlation and (d2 per slab) summary.json.
      void evaluate_slab_correlations(JsonObject *j, Hdf5File *h5) const
      {
        if (s_.slab_positions.empty() || slab_samples_ == 0)
          return;
        const std::size_t slabs = s_.slab_positions.size(), row = std::size_t(s_.correlation.radii) + 1;
        const double lo = s_.correlation.fit_min > 0 ? s_.correlation.fit_min : 2.0 * s_.diameter;
        const double hi = s_.correlation.fit_max > 0 ? s_.correlation.fit_max : s_.correlation.r_max;
        const auto integral = [&](std::size_t slab, std::size_t from, std::size_t to) {
          auto c = coupling::make_correlation_integral(s_.correlation.r_min, s_.correlation.r_max, s_.correlation.radii);
          for (std::size_t t = from; t < to; ++t)
            {
              const double *r = &slab_pairs_[(t * slabs + slab) * row];
              for (int k = 0; k < s_.correlation.radii; ++k)
                c.pairs[k] += r[k];
              c.normalisation += r[s_.correlation.radii];
            }
          return c;
        };
        std::vector<double> d2(slabs), d2_error(slabs), C;
        const std::size_t samples = slab_samples_, blocks = std::min<std::size_t>(10, samples);
        for (std::size_t slab = 0; slab < slabs; ++slab)
          {
            const auto all = integral(slab, 0, samples);
            const auto values = all.C();
            C.insert(C.end(), values.begin(), values.end());
            d2[slab] = coupling::correlation_dimension(all, lo, hi)[0];
            std::vector<double> b;
            for (std::size_t k = 0; k < blocks && blocks >= 2; ++k)
              b.push_back(
                coupling::correlation_dimension(integral(slab, k * samples / blocks, (k + 1) * samples / blocks), lo, hi)[0]);
            double m = 0, v = 0;
            for (double x : b)
              m += x / b.size();
            for (double x : b)
              v += (x - m) * (x - m);
            d2_error[slab] = b.size() >= 2 ? std::sqrt(v / (b.size() - 1) / b.size()) : nan;
          }
        if (j)
          {
            j->set("slab_positions", s_.slab_positions);
            j->set("slab_d2", d2);
            j->set("slab_d2_error", d2_error);
            j->set("slab_d2_fit_min", lo);
            j->set("slab_d2_fit_max", hi);
          }
        if (h5)
          {
            const auto radii = coupling::make_correlation_integral(s_.correlation.r_min, s_.correlation.r_max, s_.correlation.radii).radii;
            h5->write("/statistics/slab_correlation/radii", radii);
            h5->write("/statistics/slab_correlation/positions", s_.slab_positions);
            h5->write("/statistics/slab_correlation/C", C, slabs, radii.size());
            h5->write("/statistics/slab_correlation/d2", d2);
            h5->write("/statistics/slab_correlation/d2_error", d2_error);
            h5->attribute("/statistics/slab_correlation", "thickness", s_.slab_thickness);
            h5->attribute("/statistics/slab_correlation", "fit_min", lo);
            h5->attribute("/statistics/slab_correlation", "fit_max", hi);
          }
      }

      /// Per profile bin, the velocity moments about the bins' means in this sample (coupling/slab_moments.h).
      void accumulate_slab_moments()
      {
        std::vector<int> bin(s_.n);
        std::vector<Vec<dim>> v(s_.n);
        for (int i = 0; i < s_.n; ++i)
          {
            bin[i] = std::clamp(static_cast<int>(engine_.position(i)[axis] / s_.profile_bin), 0, bins_ - 1);
            v[i] = engine_.velocity(i);
          }
        const coupling::PooledMoments m = coupling::accumulate_slab_moments<dim>(moments_, bins_, bin, v);
        pooled_a2_.insert(pooled_a2_.end(), {m.x, m.x2, m.count});
      }

      std::vector<std::size_t> production() const
      {
        std::vector<std::size_t> k;
        for (std::size_t i = 0; i < time_.size(); ++i)
          if (time_[i] - window_[i] >= s_.transient - 1e-12 * std::max(1.0, s_.transient))
            k.push_back(i);
        return k;
      }

      static std::vector<double> pick(const std::vector<double> &x, const std::vector<std::size_t> &k)
      {
        std::vector<double> out;
        for (auto i : k)
          out.push_back(x[i]);
        return out;
      }

      /// Rates per unit time: window sums divided by window lengths.
      static std::vector<double> rate(const std::vector<double> &x, const std::vector<double> &window,
                                      const std::vector<std::size_t> &k)
      {
        std::vector<double> out;
        for (auto i : k)
          out.push_back(window[i] > 0 ? x[i] / window[i] : nan);
        return out;
      }

      JsonObject make_summary(double wall)
      {
        const auto k = production();
        const EventCounts c = engine_.counts();
        JsonObject j;
        auto put = [&](const std::string &key, const Estimate &e) {
          j.set(key, e.mean);
          j.set(key + "_error", e.error);
        };
        j.set(keys::scene, walled_scene_names.name(s_.scene));
        j.set(keys::dimension, dim);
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
        j.set("production_samples", static_cast<int>(k.size()));
        const Estimate T = block_average(pick(temperature_, k));
        put(keys::granular_temperature, T);
        const Estimate in = block_average(rate(injected_, window_, k));
        const Estimate out = block_average(rate(dissipated_, window_, k));
        put("power_injected", in);
        put("power_dissipated", out);
        put(keys::floor_power, block_average(rate(floor_energy_, window_, k)));
        put(keys::lid_power, block_average(rate(lid_energy_, window_, k)));
        double injected = 0, dissipated = 0;
        for (auto i : k)
          {
            injected += injected_[i];
            dissipated += dissipated_[i];
          }
        j.set("energy_injected", injected);
        j.set("energy_dissipated", dissipated);
        // momentum balance: the floor and the lid carry the weight
        std::vector<double> support;
        for (auto i : k)
          support.push_back(window_[i] > 0 ? (floor_impulse_[i] + lid_impulse_[i]) / window_[i] : nan);
        put("wall_force", block_average(support));
        j.set("weight", s_.n * s_.gravity);
        j.set("lid_hits", lid_hits_);
        const Estimate floor_force = block_average(rate(floor_impulse_, window_, k));
        j.set(keys::floor_pressure, floor_force.mean / cross_section());
        j.set("floor_pressure_error", floor_force.error / cross_section());
        const Estimate lid_force = block_average(rate(lid_impulse_, window_, k));
        j.set(keys::lid_pressure, -lid_force.mean / cross_section());
        j.set("lid_pressure_error", lid_force.error / cross_section());
        if (s_.scene == WalledScene::inclined_channel)
          {
            const Estimate u = block_average(pick(flow_, k));
            put(keys::flow_velocity, u);
            put(keys::wall_shear_force, block_average(rate(shear_, window_, k)));
            j.set("gravity_along", s_.gravity_along);
            j.set("driving_force", s_.n * s_.gravity_along);
            j.set("gravity_power", s_.n * s_.gravity_along * u.mean);
            j.set("gravity_power_error", s_.n * s_.gravity_along * u.error);
            // drift of the flow: first against second half of the production
            std::vector<double> a, b;
            for (std::size_t m = 0; m < k.size(); ++m)
              (m < k.size() / 2 ? a : b).push_back(flow_[k[m]]);
            const Estimate ea = block_average(a, 10), eb = block_average(b, 10);
            j.set("flow_velocity_first_half", ea.mean);
            j.set("flow_velocity_second_half", eb.mean);
            j.set("flow_steady", std::abs(ea.mean - eb.mean) < 3.0 * std::hypot(ea.error, eb.error));
          }
        if (s_.scene == WalledScene::dlk_thermal_wall)
          {
            put("leftmost_energy_fraction", block_average(pick(leftmost_fraction_, k)));
            j.set("leftmost_energy_fraction_equipartition", 1.0 / s_.n);
          }
        // steady-state check: first and second half of the production agree
        const std::size_t half = k.size() / 2;
        std::vector<double> a, b;
        for (std::size_t m = 0; m < k.size(); ++m)
          (m < half ? a : b).push_back(temperature_[k[m]]);
        const Estimate ea = block_average(a, 10), eb = block_average(b, 10);
        const bool steady = std::abs(ea.mean - eb.mean) < 3.0 * std::hypot(ea.error, eb.error);
        j.set("steady", steady);
        j.set("temperature_first_half", ea.mean);
        j.set("temperature_second_half", eb.mean);
        {
          std::vector<coupling::PooledMoments> samples;
          for (std::size_t i = 0; i + 2 < pooled_a2_.size(); i += 3)
            samples.push_back({pooled_a2_[i], pooled_a2_[i + 1], pooled_a2_[i + 2]});
          const auto [mean, error] = coupling::pooled_sonine_a2(samples, dim);
          const Estimate e{mean, error, 20};
          j.set(keys::slab_sonine_a2, e.mean);
          j.set("slab_sonine_a2_error", e.error);
        }
        evaluate_slab_correlations(&j, nullptr);
        evaluate_velocity_histograms(&j, nullptr);
        if (s_.lateral_modes > 0)
          {
            const coupling::LateralModeProfile p = coupling::lateral_mode_profile(lateral_);
            j.set(keys::lateral_roll_amplitude, p.roll_amplitude);
            j.set(keys::lateral_roll_mode, p.roll_mode);
            j.set(keys::lateral_roll_height, p.roll_height);
            const std::vector<double> c = coupling::lateral_mode_correlation(lateral_, lateral_lags);
            j.set(keys::lateral_roll_correlation_time,
                  p.roll_mode > 0 ? s_.sample_interval * coupling::correlation_time(c, s_.lateral_modes, p.roll_mode - 1)
                                  : std::nan(""));
          }
        statistics_.evaluate(statistics_samples(), j, nullptr);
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
        h5.write("/timeseries/time", time_);
        h5.write("/timeseries/window", window_);
        h5.write("/timeseries/temperature", temperature_);
        h5.write("/timeseries/collisions", collisions_);
        h5.write("/timeseries/energy_injected", injected_);
        h5.write("/timeseries/energy_dissipated", dissipated_);
        h5.write("/timeseries/floor_impulse", floor_impulse_);
        h5.write("/timeseries/lid_impulse", lid_impulse_);
        h5.write("/timeseries/floor_energy", floor_energy_);
        h5.write("/timeseries/lid_energy", lid_energy_);
        if (s_.scene == WalledScene::dlk_thermal_wall)
          h5.write("/timeseries/leftmost_energy_fraction", leftmost_fraction_);
        if (s_.scene == WalledScene::inclined_channel)
          {
            h5.write("/timeseries/flow_velocity", flow_);
            h5.write("/timeseries/wall_shear", shear_);
          }

        // profiles: block averages over 20 blocks of production samples
        const auto k = production();
        const int blocks = std::min<int>(20, static_cast<int>(k.size()));
        const int stride = 1 + dim + dim * dim;
        const double bin_volume = s_.profile_bin * cross_section();
        std::vector<std::vector<double>> n_blocks(bins_), u_blocks(std::size_t(bins_) * dim),
          t_blocks(bins_), s_blocks(std::size_t(bins_) * dim * dim);
        const std::size_t per_block = blocks > 0 ? k.size() / blocks : 0;
        for (int blk = 0; blk < blocks; ++blk)
          {
            std::vector<double> sum(std::size_t(bins_) * stride, 0.0);
            for (std::size_t m = blk * per_block; m < (blk + 1) * per_block; ++m)
              for (std::size_t q = 0; q < sum.size(); ++q)
                sum[q] += profiles_[k[m]][q];
            for (int b = 0; b < bins_; ++b)
              {
                const double *row = &sum[std::size_t(b) * stride];
                const double count = row[0];
                n_blocks[b].push_back(count / (per_block * bin_volume));
                double trace = 0.0;
                for (int a = 0; a < dim; ++a)
                  {
                    const double u = count > 0 ? row[1 + a] / count : nan;
                    u_blocks[std::size_t(b) * dim + a].push_back(u);
                    for (int c = 0; c < dim; ++c)
                      {
                        const double uc = count > 0 ? row[1 + c] / count : nan;
                        // kinetic stress sum m (v - u)(v - u) per volume
                        const double stress =
                          count > 0 ? (row[1 + dim + a * dim + c] - count * u * uc) / (per_block * bin_volume) : nan;
                        s_blocks[(std::size_t(b) * dim + a) * dim + c].push_back(stress);
                        if (a == c && count > 0)
                          trace += row[1 + dim + a * dim + c] / count - u * u;
                      }
                  }
                t_blocks[b].push_back(count > 1 ? trace / dim : nan);
              }
          }
        auto summarize = [&](const std::vector<std::vector<double>> &data, std::vector<double> &mean,
                             std::vector<double> &error) {
          // blocks in which a bin was empty have no velocity, temperature or stress there (NaN): the
          // bin's estimate is over the blocks that visited it (NaN if none; no error below two)
          for (const auto &d : data)
            {
              std::vector<double> visited;
              for (double v : d)
                if (!std::isnan(v))
                  visited.push_back(v);
              const Estimate e = block_average(visited, static_cast<int>(visited.size()));
              mean.push_back(visited.empty() ? nan : e.mean);
              error.push_back(visited.size() < 2 ? nan : e.error);
            }
        };
        std::vector<double> y(bins_), n, dn, u, du, t, dt, st, dst;
        for (int b = 0; b < bins_; ++b)
          y[b] = (b + 0.5) * s_.profile_bin;
        summarize(n_blocks, n, dn);
        summarize(u_blocks, u, du);
        summarize(t_blocks, t, dt);
        summarize(s_blocks, st, dst);
        h5.write("/profiles/position", y);
        h5.write("/profiles/density", n);
        h5.write("/profiles/density_error", dn);
        h5.write("/profiles/velocity", u, bins_, dim);
        h5.write("/profiles/velocity_error", du, bins_, dim);
        h5.write("/profiles/temperature", t);
        h5.write("/profiles/temperature_error", dt);
        h5.write("/profiles/kinetic_stress", st, bins_, dim * dim);
        h5.write("/profiles/kinetic_stress_error", dst, bins_, dim * dim);
        if (!moments_.empty())
          {
            // non-Gaussianity per slab, pooled over the production samples
            const std::vector<double> a2 = coupling::slab_sonine_a2(moments_, dim),
                                      flat = coupling::slab_flatness(moments_);
            h5.write("/profiles/sonine_a2", a2);
            h5.write("/profiles/flatness_x", flat);
          }
        h5.attribute("/", "scene", std::string(walled_scene_names.name(s_.scene)));
        h5.attribute("/", "dimension", std::int64_t(dim));
        h5.attribute("/", "N", std::int64_t(s_.n));
        h5.attribute("/", "format", std::string("granscale walled-scene output v1 (docs/outputs.md)"));
        write_coarse_grained(h5);
        evaluate_slab_correlations(nullptr, &h5);
        evaluate_velocity_histograms(nullptr, &h5);
        if (s_.lateral_modes > 0)
          {
            const coupling::LateralModeProfile p = coupling::lateral_mode_profile(lateral_);
            h5.write("/lateral_modes/y", p.y);
            h5.write("/lateral_modes/excess_power", p.excess, p.y.size(), std::size_t(s_.lateral_modes));
            h5.write("/lateral_modes/amplitude", p.amplitude, p.y.size(), std::size_t(s_.lateral_modes));
            h5.write("/lateral_modes/particles", p.particles);
            h5.write("/lateral_modes/temperature", p.temperature);
            h5.write("/lateral_modes/samples", std::vector<double>{lateral_.samples});
            if (lateral_.samples > 0)
              h5.write("/lateral_modes/series", lateral_.series, std::size_t(lateral_.samples),
                       2 * std::size_t(s_.lateral_modes));
            const std::vector<double> c = coupling::lateral_mode_correlation(lateral_, lateral_lags);
            h5.write("/lateral_modes/correlation", c, c.size() / s_.lateral_modes, std::size_t(s_.lateral_modes));
            h5.attribute("/lateral_modes/correlation", "lag", s_.sample_interval);
            h5.attribute("/lateral_modes", "description",
                         "per slab (rows) and lateral mode m = 1.. (columns) of the walled velocity: the excess "
                         "power <|sum v exp(-i k x)|^2> - <sum v^2> and the roll amplitude sqrt(2 max(excess, 0)) "
                         "/ (<N> sqrt(T)), T = <sum v^2> / <N> (docs/outputs.md)");
          }
        {
          JsonObject unused;
          coupling::Datasets datasets;
          statistics_.evaluate(statistics_samples(), unused, &datasets);
          write_datasets(h5, datasets);
        }
        h5.close();
        if constexpr (Observed)
          if (s_.event_log)
            write_event_log(dir + "/events.h5", recorder_.log(),
                            EventLogHeader{walled_scene_names.name(s_.scene), dim, s_.height, cross_section(), s_.diameter});
      }

      WalledSceneSettings s_;
      Vec<dim> box_;
      EngineType engine_;
      int bins_;
      SamplingLoopState loop_; ///< samples taken, the next snapshot's time
      std::uint64_t lid_hits_ = 0; ///< over the production
      std::vector<std::vector<double>> profiles_;
      std::vector<double> moments_; ///< per bin: 1, |w|^2, |w|^4, w_0^2, w_0^4 (production samples)
      std::vector<double> pooled_a2_; ///< per production sample: the PooledMoments x, x^2, count
      std::vector<double> time_, window_, temperature_, collisions_, injected_, dissipated_, floor_energy_, lid_energy_, floor_impulse_,
        lid_impulse_, leftmost_fraction_, flow_, shear_;
      std::vector<std::unique_ptr<coupling::SlabObserver<dim>>> cg_;
      std::vector<std::unique_ptr<coupling::GridWallObserver<dim>>> grids_; ///< Coarse graining/Grid cell size
      particles::ObserverPair<dim> pair_;
      int current_block_ = -1;
      bool in_production_ = false;
      std::string dir_;
      std::vector<double> slab_pairs_; ///< per production sample and slab: pair counts per radius, N (N - 1)
      std::size_t slab_samples_ = 0;
      std::vector<std::vector<double>> velocity_histograms_; ///< per velocity slab: component histogram
      coupling::LateralModeSums lateral_;                    ///< Statistics/Lateral modes
      static constexpr int lateral_lags = 200;               ///< lags of its time correlation
      std::vector<double> velocity_sums_; ///< per velocity slab: count, sum of v, sum of |v|^2 (production)
      coupling::EventRecorder<dim> recorder_; ///< Run/Event log: every production event, for granscale cg
      double production_index_ = 0, production_windows_ = 1;
      coupling::SeedStatistics statistics_; ///< P(m), T_g(m), global C(R) of the production samples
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
