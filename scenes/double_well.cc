// The double-well scene; see double_well.h.
#include "scenes/double_well.h"

#include "common/binary_io.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "common/random.h"
#include "common/statistics.h"
#include "scenes/checkpoint.h"
#include "scenes/statistics_file.h"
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
    struct Mean
    {
      double sum = 0, sum2 = 0;
      std::uint64_t n = 0;
      void add(double x)
      {
        sum += x;
        sum2 += x * x;
        ++n;
      }
      double mean() const { return n ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
      /// standard error of the mean, assuming independent entries (sojourns are)
      double error() const
      {
        if (n < 2)
          return std::numeric_limits<double>::quiet_NaN();
        const double m = mean();
        return std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1));
      }
    };
  } // namespace

  namespace
  {
    /// Everything the loop carries from step to step (trivially copyable: the checkpoint is its bytes,
    /// then the growing series).
    struct LoopState
    {
      double x[2], v[2]; ///< rods ordered x[0] < x[1] (they cannot pass)
      int well[2];
      std::uint64_t collisions = 0;
      double dissipated = 0.0;
      Mean tau[2];         ///< [0]: separate wells (single occupation), [1]: same well
      Mean temperature[2]; ///< by the instantaneous state
      /// the same-well state's kinetic temperature in its two modes: the centre of mass (v_1 + v_2)^2 / 2
      /// and the relative motion (v_1 - v_2)^2 / 2, whose mean is the rods' T
      Mean mode[2];
      double time = 0.0, state_since = 0.0;
      int current = 0;
      bool counting = false; ///< the sojourn in progress when the transient ends is not counted
      std::uint64_t step = 0;
      RandomStream rng;
    };
    static_assert(std::is_trivially_copyable_v<LoopState>);

    /// Identifies the set-up a checkpoint belongs to (all but the end time and the output options).
    std::uint64_t hash_settings(const DoubleWellSettings &s)
    {
      std::ostringstream o;
      o.precision(17);
      o << "double well checkpoint v3 " << s.a << ' ' << s.b << ' ' << s.length << ' ' << s.restitution << ' '
        << s.friction << ' ' << s.bath_temperature << ' ' << s.time_step << ' ' << s.transient << ' ' << s.hysteresis
        << ' ' << s.seed;
      if (s.start != DoubleWellSettings::Start::separate_wells)
        o << " start " << double_well_start_names.name(s.start);
      return text_hash(o.str());
    }
  } // namespace

  HarmonicPairEstimate harmonic_pair_estimate(double omega, double friction, double bath_temperature, double restitution)
  {
    // E just before a reflection, E_b = T_b + (r^2 E_b - T_b) e^{-x}, x = gamma pi / omega; the
    // mean of E(t) = T_b + (E_a - T_b) e^{-gamma t} over the half period from E_a = r^2 E_b
    const double x = friction * M_PI / omega, e = std::exp(-x), r2 = restitution * restitution;
    const double before = bath_temperature * (1.0 - e) / (1.0 - r2 * e), after = r2 * before;
    HarmonicPairEstimate h;
    h.relative = bath_temperature + (after - bath_temperature) * (1.0 - e) / x;
    h.rod = 0.5 * (bath_temperature + h.relative);
    return h;
  }

  JsonObject run_double_well(const DoubleWellSettings &s, const std::string &dir)
  {
    if (!(s.a > 0 && s.b > 0 && s.length > 0 && s.restitution > 0 && s.restitution <= 1 && s.friction > 0 &&
          s.bath_temperature > 0 && s.time_step > 0 && s.end_time > s.transient))
      throw std::invalid_argument("double well: parameters out of range");
    const auto wall_start = std::chrono::steady_clock::now();
    const double x_min = std::sqrt(s.a / s.b), threshold = s.hysteresis * x_min;
    const double h = s.time_step, c1 = std::exp(-s.friction * h),
                 c2 = std::sqrt(s.bath_temperature * (1.0 - c1 * c1));
    auto force = [&](double x) { return s.a * x - s.b * x * x * x; };

    LoopState st;
    // start at rest, in separate wells or in contact in the right well
    const bool same = s.start == DoubleWellSettings::Start::same_well;
    st.x[0] = same ? x_min - s.length : -x_min;
    st.x[1] = x_min;
    st.v[0] = st.v[1] = 0.0;
    st.well[0] = same ? 1 : -1;
    st.well[1] = 1;
    st.rng = RandomStream(s.seed, 0xd0ab1eULL);
    auto state = [&]() { return st.well[0] == st.well[1] ? 1 : 0; };
    st.current = state();
    // Temperature samples in fine blocks of a fixed duration, merged into 20 blocks at the end: the
    // blocks do not depend on the end time, so a restarted run with a later end time matches the
    // uninterrupted one.
    const double fine_block = std::max(10.0 / s.friction, 100.0 * h);
    std::vector<Mean> fine[2], fine_mode[2]; ///< by state; the same-well state's two modes
    std::vector<double> sojourns[2];
    // energy of the production per fine block: the bath's net work (its O steps) and the collisions' loss
    std::vector<double> fine_bath, fine_dissipated;
    if (!s.restart_from.empty())
      load_restart(s.restart_from, [&] {
        CheckpointReader r(s.restart_from, hash_settings(s),
                           "potential, rods, bath, step, transient, hysteresis or seed");
        BinaryReader &get = r.get;
        get(st);
        bool finite = std::isfinite(st.time) && std::isfinite(st.state_since) && std::isfinite(st.dissipated);
        for (int k = 0; k < 2; ++k)
          finite = finite && std::isfinite(st.x[k]) && std::isfinite(st.v[k]);
        if (!finite || !(st.x[1] - st.x[0] >= s.length * (1.0 - 1e-9)) || st.current < 0 || st.current > 1)
          throw std::runtime_error("checkpoint holds a state no run can reach: the rods overlap, are out of order "
                                   "or not finite");
        check_restart_time(st.time, s.end_time, s.restart_from);
        for (int k = 0; k < 2; ++k)
          {
            get(fine[k]);
            get(sojourns[k]);
            get(fine_mode[k]);
          }
        get(fine_bath);
        get(fine_dissipated);
      });
    auto write_checkpoint = [&]() {
      CheckpointWriter w(hash_settings(s));
      BinaryWriter &put = w.put;
      put(st);
      for (int k = 0; k < 2; ++k)
        {
          put(fine[k]);
          put(sojourns[k]);
          put(fine_mode[k]);
        }
      put(fine_bath);
      put(fine_dissipated);
      make_directories(dir);
      w.write(dir);
    };

    // Straight flight for `tau` with the collision, if any, done exactly.
    auto drift = [&](double tau) {
      double *x = st.x, *v = st.v;
      while (tau > 0.0)
        {
          const double gap = x[1] - x[0] - s.length;
          const double approach = v[0] - v[1];
          const double t_hit = approach > 0.0 ? std::max(gap, 0.0) / approach : tau + 1.0;
          if (t_hit >= tau)
            {
              x[0] += v[0] * tau;
              x[1] += v[1] * tau;
              return;
            }
          x[0] += v[0] * t_hit;
          x[1] = x[0] + s.length; // exactly in contact
          const double dv = 0.5 * (1.0 + s.restitution) * approach;
          v[0] -= dv;
          v[1] += dv;
          st.dissipated += 0.25 * (1.0 - s.restitution * s.restitution) * approach * approach;
          ++st.collisions;
          tau -= t_hit;
        }
    };

    const std::uint64_t steps = static_cast<std::uint64_t>(std::ceil(s.end_time / h));
    Progress progress(double_well_scene_name, 10.0, s.quiet);
    auto last_checkpoint = std::chrono::steady_clock::now();
    // a line at the end of every fine block of simulated time
    std::unique_ptr<StatisticsFile> statistics_file;
    double next_line = (std::floor(st.time / fine_block) + 1.0) * fine_block;
    if (!dir.empty())
      statistics_file = std::make_unique<StatisticsFile>(
        dir,
        StatisticsFile::Columns{{"time", "simulated time"},
                                {"collisions", "of the two rods since t = 0"},
                                {"sojourns_single", "completed sojourns in separate wells, after the transient"},
                                {"sojourns_double", "completed sojourns in one well, after the transient"},
                                {"state", "0: separate wells, 1: the same well, with the hysteresis"},
                                {"kinetic_energy", "v_1^2 / 2 + v_2^2 / 2, instantaneous"},
                                {"energy_dissipated", "in collisions since t = 0"},
                                {"wall_seconds", "since this run, or its continuation, started"}},
        s.restart_from, st.time);
    for (; st.step < steps; ++st.step)
      {
        double *x = st.x, *v = st.v;
        for (int i = 0; i < 2; ++i)
          v[i] += 0.5 * h * force(x[i]); // B
        const double lost_before = st.dissipated;
        drift(0.5 * h);                    // A
        const double kinetic_before = 0.5 * (v[0] * v[0] + v[1] * v[1]);
        for (int i = 0; i < 2; ++i)
          v[i] = c1 * v[i] + c2 * st.rng.normal(); // O
        const double bath_work = 0.5 * (v[0] * v[0] + v[1] * v[1]) - kinetic_before;
        drift(0.5 * h);                            // A
        for (int i = 0; i < 2; ++i)
          v[i] += 0.5 * h * force(x[i]); // B
        st.time += h;
        for (int i = 0; i < 2; ++i)
          {
            if (x[i] < -threshold)
              st.well[i] = -1;
            else if (x[i] > threshold)
              st.well[i] = 1;
          }
        const int now_state = state();
        if (st.time > s.transient)
          {
            // temperatures by the instantaneous state (sides of the barrier top x = 0):
            // a state with hysteresis depends on the past and would correlate with v
            const int side_state = (x[0] < 0.0) == (x[1] < 0.0) ? 1 : 0;
            const double kinetic = 0.5 * (v[0] * v[0] + v[1] * v[1]);
            st.temperature[side_state].add(kinetic);
            const std::size_t blk = static_cast<std::size_t>((st.time - s.transient) / fine_block);
            for (auto &f : fine)
              if (f.size() <= blk)
                f.resize(blk + 1);
            fine[side_state][blk].add(kinetic);
            if (side_state == 1)
              {
                const double modes[2] = {0.5 * (v[0] + v[1]) * (v[0] + v[1]), 0.5 * (v[0] - v[1]) * (v[0] - v[1])};
                for (int m = 0; m < 2; ++m)
                  {
                    st.mode[m].add(modes[m]);
                    if (fine_mode[m].size() <= blk)
                      fine_mode[m].resize(blk + 1);
                    fine_mode[m][blk].add(modes[m]);
                  }
              }
            if (fine_bath.size() <= blk)
              {
                fine_bath.resize(blk + 1, 0.0);
                fine_dissipated.resize(blk + 1, 0.0);
              }
            fine_bath[blk] += bath_work;
            fine_dissipated[blk] += st.dissipated - lost_before;
          }
        if (now_state != st.current)
          {
            if (st.counting)
              {
                st.tau[st.current].add(st.time - st.state_since);
                sojourns[st.current].push_back(st.time - st.state_since);
              }
            st.counting = st.time > s.transient;
            st.current = now_state;
            st.state_since = st.time;
          }
        if (statistics_file && st.time >= next_line)
          {
            statistics_file->add({st.time, double(st.collisions), double(st.tau[0].n), double(st.tau[1].n),
                                  double(st.current), 0.5 * (v[0] * v[0] + v[1] * v[1]), st.dissipated,
                                  std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()});
            next_line += fine_block;
          }
        if ((st.step & 0xfffff) == 0)
          {
            char status[96];
            std::snprintf(status, sizeof status, "t = %.4g / %.4g | %llu transitions", st.time, s.end_time,
                          (unsigned long long)(st.tau[0].n + st.tau[1].n));
            progress.update(st.time / s.end_time, status);
            const auto now = std::chrono::steady_clock::now();

            if (!dir.empty() && s.checkpoint_interval > 0 &&
                std::chrono::duration<double>(now - last_checkpoint).count() >= s.checkpoint_interval)
              {
                ++st.step; // the checkpoint holds the state after this step
                write_checkpoint();
                --st.step;
                last_checkpoint = now;
              }
            if (interrupted())
              {
                ++st.step; // a SIGTERM or SIGINT: stop after this step (common/interrupt.h)
                break;
              }
          }
      }
    if (!dir.empty())
      final_checkpoint(s.keep_checkpoint, dir, write_checkpoint);
    const double time = st.time;
    const Mean *tau = st.tau, *temperature = st.temperature;
    const std::uint64_t collisions = st.collisions;
    const double dissipated = st.dissipated;
    // 20 blocks of consecutive fine blocks; a quantity's error is the scatter of its block means
    constexpr int n_blocks = 20;
    const auto block_error = [&](const std::vector<Mean> &f) {
      std::vector<Mean> merged(n_blocks);
      for (std::size_t b = 0; b < f.size(); ++b)
        {
          Mean &target = merged[std::min<std::size_t>(n_blocks - 1, b * n_blocks / f.size())];
          target.sum += f[b].sum;
          target.sum2 += f[b].sum2;
          target.n += f[b].n;
        }
      Mean blocks;
      for (const Mean &m : merged)
        if (m.n > 0)
          blocks.add(m.mean());
      return blocks.error();
    };
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    const double barrier = s.a * s.a / (4.0 * s.b);
    const double half = 0.5 * s.length;
    const double excluded = s.a * half * half + 0.25 * s.b * std::pow(half, 4);
    const double omega_min = std::sqrt(2.0 * s.a);
    const double q = omega_min / (4.0 * M_PI * s.friction);
    JsonObject j;
    j.set(keys::scene, double_well_scene_name);
    j.set(keys::restitution, s.restitution);
    j.set(keys::bath_temperature, s.bath_temperature);
    j.set("friction", s.friction);
    j.set("time_step", s.time_step);
    j.set(keys::simulated_time, time);
    j.set(keys::wall_seconds, wall);
    j.set(keys::collisions, collisions);
    j.set("energy_dissipated", dissipated);
    j.set("tau_single", tau[0].mean());
    j.set("tau_single_error", tau[0].error());
    j.set("tau_double", tau[1].mean());
    j.set("tau_double_error", tau[1].error());
    j.set("sojourns_single", tau[0].n);
    j.set("sojourns_double", tau[1].n);
    // kinetic temperatures: samples are correlated, so the error is from 20 time blocks of the run
    for (int k = 0; k < 2; ++k)
      {
        const char *name = k == 0 ? "T_single" : "T_double";
        j.set(name, temperature[k].mean());
        j.set(std::string(name) + "_error", block_error(fine[k]));
      }
    for (int m = 0; m < 2; ++m)
      {
        const char *name = m == 0 ? "T_double_centre_of_mass" : "T_double_relative";
        j.set(name, st.mode[m].mean());
        j.set(std::string(name) + "_error", block_error(fine_mode[m]));
      }
    // energy balance: the bath's net power against the collisions' dissipation, block averages
    // (common/statistics.h, as the walled scenes' powers) of the whole fine blocks' rates
    {
      const std::size_t whole = static_cast<std::size_t>((time - s.transient) / fine_block + 1e-9);
      const std::size_t count = std::min(whole, fine_bath.size());
      std::vector<double> in(count), out(count);
      for (std::size_t f = 0; f < count; ++f)
        {
          in[f] = fine_bath[f] / fine_block;
          out[f] = fine_dissipated[f] / fine_block;
        }
      const Estimate a = block_average(in, n_blocks), b = block_average(out, n_blocks);
      j.set("power_injected", a.mean);
      j.set("power_injected_error", a.error);
      j.set("power_dissipated", b.mean);
      j.set("power_dissipated_error", b.error);
    }
    j.set("barrier", barrier);
    j.set("barrier_double", barrier - excluded);
    j.set("excluded_volume_correction", excluded);
    j.set("T_double_seed_estimate", s.bath_temperature / (1.0 + q * (1.0 - s.restitution * s.restitution)));
    const HarmonicPairEstimate harmonic =
      harmonic_pair_estimate(omega_min, s.friction, s.bath_temperature, s.restitution);
    j.set("T_double_harmonic_estimate", harmonic.rod);
    j.set("T_double_relative_harmonic_estimate", harmonic.relative);
    set_interrupted(j);
    if (!dir.empty())
      {
        make_directories(dir);
        j.write(dir + "/summary.json");
        Hdf5File h5(dir + "/output.h5");
        h5.write("/sojourns/single", sojourns[0]);
        h5.write("/sojourns/double", sojourns[1]);
        h5.attribute("/", "scene", std::string(double_well_scene_name));
        h5.close();
      }
    return j;
  }
} // namespace granscale::scenes
