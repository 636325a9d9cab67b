// The double-well scene; see double_well.h.
#include "particles/double_well.h"

#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/progress.h"
#include "common/random.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace granscale::particles
{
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
    RandomStream rng(s.seed, 0xd0ab1eULL);

    // rods ordered x[0] < x[1] (they cannot pass); start in separate wells at rest
    double x[2] = {-x_min, x_min}, v[2] = {0.0, 0.0};
    int well[2] = {-1, 1};
    std::uint64_t collisions = 0;
    double dissipated = 0.0;

    // Straight flight for `tau` with the collision, if any, done exactly.
    auto drift = [&](double tau) {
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
          dissipated += 0.25 * (1.0 - s.restitution * s.restitution) * approach * approach;
          ++collisions;
          tau -= t_hit;
        }
    };

    Mean tau[2], temperature[2]; // [0]: separate wells (single occupation), [1]: same well
    constexpr int n_blocks = 20;
    std::vector<Mean> block_temperature[2] = {std::vector<Mean>(n_blocks), std::vector<Mean>(n_blocks)};
    const double block_length = (s.end_time - s.transient) / n_blocks;
    std::vector<double> sojourns[2];
    double time = 0.0, state_since = 0.0;
    auto state = [&]() { return well[0] == well[1] ? 1 : 0; };
    int current = state();
    bool counting = false; // the sojourn in progress when the transient ends is not counted
    const std::uint64_t steps = static_cast<std::uint64_t>(std::ceil(s.end_time / h));
    Progress progress("double_well", 10.0, s.quiet);
    for (std::uint64_t step = 0; step < steps; ++step)
      {
        for (int i = 0; i < 2; ++i)
          v[i] += 0.5 * h * force(x[i]); // B
        drift(0.5 * h);                    // A
        for (int i = 0; i < 2; ++i)
          v[i] = c1 * v[i] + c2 * rng.normal(); // O
        drift(0.5 * h);                         // A
        for (int i = 0; i < 2; ++i)
          v[i] += 0.5 * h * force(x[i]); // B
        time += h;
        for (int i = 0; i < 2; ++i)
          {
            if (x[i] < -threshold)
              well[i] = -1;
            else if (x[i] > threshold)
              well[i] = 1;
          }
        const int now_state = state();
        if (time > s.transient)
          {
            // temperatures by the instantaneous state (sides of the barrier top x = 0):
            // a state with hysteresis depends on the past and would correlate with v
            const int side_state = (x[0] < 0.0) == (x[1] < 0.0) ? 1 : 0;
            const double kinetic = 0.5 * (v[0] * v[0] + v[1] * v[1]);
            temperature[side_state].add(kinetic);
            const int blk = std::min(n_blocks - 1, static_cast<int>((time - s.transient) / block_length));
            block_temperature[side_state][blk].add(kinetic);
          }
        if (now_state != current)
          {
            if (counting)
              {
                tau[current].add(time - state_since);
                sojourns[current].push_back(time - state_since);
              }
            counting = time > s.transient;
            current = now_state;
            state_since = time;
          }
        if ((step & 0xfffff) == 0)
          {
            char status[96];
            std::snprintf(status, sizeof status, "t = %.4g / %.4g | %llu transitions", time, s.end_time,
                          (unsigned long long)(tau[0].n + tau[1].n));
            progress.update(time / s.end_time, status);
          }
      }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    const double barrier = s.a * s.a / (4.0 * s.b);
    const double half = 0.5 * s.length;
    const double excluded = s.a * half * half + 0.25 * s.b * std::pow(half, 4);
    const double omega_min = std::sqrt(2.0 * s.a);
    const double q = omega_min / (4.0 * M_PI * s.friction);
    JsonObject j;
    j.set("scene", "double_well");
    j.set("restitution", s.restitution);
    j.set("bath_temperature", s.bath_temperature);
    j.set("friction", s.friction);
    j.set("time_step", s.time_step);
    j.set("simulated_time", time);
    j.set("wall_seconds", wall);
    j.set("collisions", collisions);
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
        Mean blocks;
        for (const Mean &m : block_temperature[k])
          if (m.n > 0)
            blocks.add(m.mean());
        const char *name = k == 0 ? "T_single" : "T_double";
        j.set(name, temperature[k].mean());
        j.set(std::string(name) + "_error", blocks.error());
      }
    j.set("barrier", barrier);
    j.set("barrier_double", barrier - excluded);
    j.set("excluded_volume_correction", excluded);
    j.set("T_double_seed_estimate", s.bath_temperature / (1.0 + q * (1.0 - s.restitution * s.restitution)));
    if (!dir.empty())
      {
        make_directories(dir);
        j.write(dir + "/summary.json");
        Hdf5File h5(dir + "/output.h5");
        h5.write("/sojourns/single", sojourns[0]);
        h5.write("/sojourns/double", sojourns[1]);
        h5.attribute("/", "scene", std::string("double_well"));
        h5.close();
      }
    return j;
  }
} // namespace granscale::particles
