// Forcing policies for the event-driven engine.
//
// A forcing is a compile-time policy of `Engine`: the engine asks it for the
// next time a particle is forced and lets it change that particle's velocity
// then.  `NoForcing` has `active = false`, and every use in the engine is
// behind `if constexpr`, so a free-cooling run contains no forcing code at all.
#pragma once

#include "common/random.h"
#include "common/vec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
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
  /// Between kicks a particle flies freely and collides exactly: a first-order splitting of the
  /// Kramers dynamics (its measured error: docs/performance.md, "The bath's kick interval").
  /// Kicks are staggered: particle i is kicked at times origin + (k + phase_i) dt_kick, so no
  /// global synchronisation is needed. The noise of kick k of particle i is a pure function of
  /// (seed, particle id, k).
  ///
  /// The kicks come in a fixed cyclic order, that of the phases: the bath keeps that order (the
  /// wheel) and hands the engine the next kick in O(1), outside the event calendar. The kick
  /// times are computed from (k + phase_i), never accumulated, so the wheel's order is exactly
  /// the order of the times (floating-point + and * are monotone).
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
      origin_ = now;
      phase_.resize(n);
      count_.assign(n, 0);
      RandomStream phases(seed_, 0xba7ULL);
      for (int i = 0; i < n; ++i)
        phase_[i] = phases.uniform();
      wheel_.resize(n);
      for (int i = 0; i < n; ++i)
        wheel_[i] = i;
      std::stable_sort(wheel_.begin(), wheel_.end(), [&](int a, int b) { return phase_[a] < phase_[b]; });
      position_ = 0;
    }

    double next_kick(int i) const { return origin_ + (double(count_[i]) + phase_[i]) * interval_; }
    /// The particle kicked next, and when.
    int next_kicked() const { return wheel_[position_]; }
    double next_kick_time() const { return next_kick(wheel_[position_]); }

    /// Apply the next kick (to particle i = next_kicked(), original id `id`): changes v and moves
    /// the wheel on; the engine accounts for the energy.
    void kick(int i, std::uint64_t id, Vec<dim> &v)
    {
      RandomStream rng(seed_, id + 1, count_[i] * (dim + 1));
      for (int k = 0; k < dim; ++k)
        v[k] = decay_ * v[k] + noise_ * rng.normal();
      ++count_[i];
      if (++position_ == wheel_.size())
        position_ = 0;
    }

    void shift(double dt) { origin_ -= dt; }

    /// Reorder per-particle state: new index k takes old index order[k].
    void permute(const std::vector<int> &order)
    {
      std::vector<double> p2(phase_.size());
      std::vector<std::uint64_t> c2(count_.size());
      std::vector<std::int32_t> inverse(order.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        {
          p2[k] = phase_[order[k]];
          c2[k] = count_[order[k]];
          inverse[order[k]] = static_cast<std::int32_t>(k);
        }
      phase_.swap(p2);
      count_.swap(c2);
      for (auto &w : wheel_)
        w = inverse[w];
    }

    template <class Writer>
    void save(Writer &w) const
    {
      w(origin_);
      w(phase_);
      w(count_);
      w(wheel_);
      w(position_);
    }
    /// Throws std::runtime_error on a state no bath can be in (a corrupt checkpoint).
    template <class Reader>
    void load(Reader &r)
    {
      r(origin_);
      r(phase_);
      r(count_);
      r(wheel_);
      r(position_);
      const std::size_t n = phase_.size();
      bool valid = count_.size() == n && wheel_.size() == n && position_ < n && std::isfinite(origin_);
      std::vector<char> seen(valid ? n : 0, 0);
      for (std::size_t k = 0; valid && k < n; ++k)
        {
          const std::int32_t w = wheel_[k];
          valid = w >= 0 && std::size_t(w) < n && !seen[w] && phase_[w] >= 0.0 && phase_[w] < 1.0;
          if (valid)
            seen[w] = 1;
        }
      if (!valid)
        throw std::runtime_error("corrupt checkpoint: the bath's kick schedule is not a valid one");
    }

    double temperature() const { return temperature_; }
    double damping_time() const { return damping_time_; }
    double interval() const { return interval_; }

  private:
    double temperature_ = 1.0, damping_time_ = 1.0, interval_ = 1.0;
    std::uint64_t seed_ = 0;
    double decay_ = 1.0, noise_ = 0.0;
    double origin_ = 0.0;
    std::vector<double> phase_;
    std::vector<std::uint64_t> count_;
    std::vector<std::int32_t> wheel_;
    std::uint64_t position_ = 0;
  };
} // namespace granscale::particles
