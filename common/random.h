// Counter-based random numbers.
//
// Every random number in granscale is a pure function of (seed, stream,
// counter): a stream is, for example, one particle's bath kicks, and the
// counter is the number of kicks it has had.  This makes a run independent of
// the order in which events are processed, makes checkpoints trivial (the
// counters are part of the particle state), and lets MPI ranks draw
// replicas without communication.  The mixing function is the SplitMix64
// finaliser applied twice (Steele, Lea and Flood 2014), which passes BigCrush
// as a counter-based generator when keys are distinct.  std::
// distributions are not used: their output differs between standard
// libraries, which would break bitwise reproducibility across machines.
#pragma once

#include <cmath>
#include <cstdint>

namespace granscale
{
  inline std::uint64_t mix64(std::uint64_t z)
  {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /// A sequential generator on top of the counter-based hash: (seed, stream)
  /// select the sequence, `counter` walks along it.  Copyable, 24 bytes.
  class RandomStream
  {
  public:
    RandomStream(std::uint64_t seed = 0, std::uint64_t stream = 0, std::uint64_t counter = 0)
      : key_(mix64(seed ^ mix64(stream + 0x632be59bd9b4e019ULL)))
      , counter_(counter)
    {}

    std::uint64_t next_u64() { return mix64(key_ ^ mix64(counter_++)); }

    /// Uniform in the open interval (0, 1): never exactly 0 or 1, so logs are safe.
    double uniform()
    {
      return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53;
    }

    /// Standard normal deviate by the Box-Muller transform (both values used).
    double normal()
    {
      if (has_spare_)
        {
          has_spare_ = false;
          return spare_;
        }
      const double u1 = uniform(), u2 = uniform();
      const double r = std::sqrt(-2.0 * std::log(u1));
      const double phi = 6.283185307179586476925 * u2;
      spare_ = r * std::sin(phi);
      has_spare_ = true;
      return r * std::cos(phi);
    }

    std::uint64_t counter() const { return counter_; }

  private:
    std::uint64_t key_;
    std::uint64_t counter_;
    double spare_ = 0.0;
    bool has_spare_ = false;
  };
} // namespace granscale
