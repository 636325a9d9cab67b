// Forcing policies for the event-driven engine.
//
// A forcing is a compile-time policy of `Engine`: the engine asks it for the
// next time a particle is forced and lets it change that particle's velocity
// then.  `NoForcing` has `active = false`, and every use in the engine is
// behind `if constexpr`, so a free-cooling run contains no forcing code at all.
#pragma once

#include "common/random.h"
#include "common/vec.h"

#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

namespace granscale::particles
{
  struct NoForcing
  {
    static constexpr bool active = false;
    static constexpr const char *name = "none";
  };

  /// The Kramers (Langevin) bath of the seed paper,
  ///   dv = -v dt / tau_b + sqrt(2 T_b / tau_b) dW,
  /// applied to each particle at intervals dt_kick as the exact
  /// Ornstein-Uhlenbeck velocity update over dt_kick,
  ///   v <- v exp(-dt/tau_b) + sqrt(T_b (1 - exp(-2 dt/tau_b)) / m) xi.
  /// Between kicks a particle flies freely and collides exactly: this is a
  /// first-order splitting of the Kramers dynamics whose only error is in the
  /// positions, O(dt_kick / tau_b) relative.  Kicks are staggered: particle i
  /// is kicked at times (k + phase_i) dt_kick, so no global synchronisation is
  /// needed and each kick costs one event.  The noise of kick k of particle i
  /// is a pure function of (seed, particle id, k).
  template <int dim>
  class KramersBath
  {
  public:
    static constexpr bool active = true;
    static constexpr const char *name = "kramers";

    KramersBath() = default;
    KramersBath(double bath_temperature, double damping_time, double kick_interval, std::uint64_t seed)
      : temperature_(bath_temperature)
      , damping_time_(damping_time)
      , interval_(kick_interval)
      , seed_(seed)
      , decay_(std::exp(-kick_interval / damping_time))
      , noise_(std::sqrt(bath_temperature * (1.0 - std::exp(-2.0 * kick_interval / damping_time))))
    {}

    /// Give every particle its phase; `now` is the engine clock.
    void initialize(int n, double now)
    {
      next_.resize(n);
      count_.assign(n, 0);
      RandomStream phases(seed_, 0xba7ULL);
      for (int i = 0; i < n; ++i)
        next_[i] = now + phases.uniform() * interval_;
    }

    double next_kick(int i) const { return next_[i]; }

    /// Apply kick to particle i (original id `id`): changes v, schedules the
    /// next kick, returns nothing; the engine accounts for the energy.
    void kick(int i, std::uint64_t id, Vec<dim> &v)
    {
      RandomStream rng(seed_, id + 1, count_[i] * (dim + 1));
      for (int k = 0; k < dim; ++k)
        v[k] = decay_ * v[k] + noise_ * rng.normal();
      ++count_[i];
      next_[i] += interval_;
    }

    void shift(double dt)
    {
      for (auto &t : next_)
        t -= dt;
    }

    /// Reorder per-particle state: new index k takes old index order[k].
    void permute(const std::vector<int> &order)
    {
      std::vector<double> n2(next_.size());
      std::vector<std::uint64_t> c2(count_.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        {
          n2[k] = next_[order[k]];
          c2[k] = count_[order[k]];
        }
      next_.swap(n2);
      count_.swap(c2);
    }

    template <class Writer>
    void save(Writer &w) const
    {
      w(next_);
      w(count_);
    }
    template <class Reader>
    void load(Reader &r)
    {
      r(next_);
      r(count_);
    }

    double temperature() const { return temperature_; }
    double damping_time() const { return damping_time_; }
    double interval() const { return interval_; }

  private:
    double temperature_ = 1.0, damping_time_ = 1.0, interval_ = 1.0;
    std::uint64_t seed_ = 0;
    double decay_ = 1.0, noise_ = 0.0;
    std::vector<double> next_;
    std::vector<std::uint64_t> count_;
  };
} // namespace granscale::particles
