// The event calendar: an indexed 8-ary min-heap with one entry per particle.
//
// Each particle owns exactly one scheduled event, its earliest predicted one
// (collision, cell crossing, bath kick, ...).  Whenever a particle's
// trajectory changes, its entry is re-keyed in place (O(log N)); events of
// other particles that pointed at it are not searched for but invalidated
// lazily: an event records the partner's event counter at prediction time and
// is re-predicted when it reaches the top with a stale counter.  This keeps
// the queue exactly N entries long, so memory is fixed and there is no
// garbage to collect.
//
// The keys are kept apart from the particle ids, eight siblings to one
// aligned cache line (the arrays are offset by seven entries so that each
// group of siblings starts a line): a sift down from the root at N = 1e6 walks
// 7 levels and reads one line of keys per level, which is what counts once
// the heap no longer fits in the cache (docs/performance.md, "Scaling with
// N"); the ids are only read for the entries that move.
#pragma once

#include "common/huge_page_allocator.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace granscale::particles
{
  class EventQueue
  {
  public:
    static constexpr int arity = 8;

    void resize(int n)
    {
      std::vector<double> zeros(n, 0.0);
      build(zeros);
    }

    int size() const { return n_; }
    int top() const { return id(0); }
    double top_time() const { return key(0); }
    double time_of(int id) const { return key(position_[id]); }
    /// The particle of child k < arity of the top (-1 past the end): likely next events, for prefetching.
    int near_top(int k) const { return id(1 + k); }
    /// Start loading the entry of `id` (before an update at large N).
    void prefetch(int id) const
    {
      const int pos = position_[id];
      __builtin_prefetch(&keys_[std::size_t(pos) + offset]);
      __builtin_prefetch(&ids_[std::size_t(pos) + offset]);
    }

    /// Set the key of `id` and restore the heap order.
    void update(int id, double time)
    {
      const int pos = position_[id];
      const double old = key(pos);
      if (time < old)
        sift_up(pos, time, id);
      else
        sift_down(pos, time, id);
    }

    /// Rebuild from scratch with the given keys (Floyd's O(N) heapify).
    void build(const std::vector<double> &times)
    {
      const int n = static_cast<int>(times.size());
      n_ = n;
      keys_.assign(std::size_t(n) + offset + padding, infinity());
      ids_.assign(keys_.size(), -1);
      position_.resize(n);
      for (int i = 0; i < n; ++i)
        {
          key(i) = times[i];
          id(i) = i;
          position_[i] = i;
        }
      for (int pos = (n - 2) / arity; pos >= 0 && n > 1; --pos)
        sift_down(pos, key(pos), id(pos));
    }

    /// Subtract `dt` from every key: used when the engine moves its time origin.
    /// A uniform shift keeps the heap order except where round-off makes two
    /// keys equal, which does not matter for a min-heap.
    void shift(double dt)
    {
      for (int pos = 0; pos < n_; ++pos)
        key(pos) -= dt;
    }

    /// True if the heap property holds everywhere (for tests).
    bool valid() const
    {
      for (int pos = 1; pos < size(); ++pos)
        if (key((pos - 1) / arity) > key(pos))
          return false;
      for (int pos = 0; pos < size(); ++pos)
        if (position_[id(pos)] != pos)
          return false;
      for (std::size_t k = std::size_t(n_) + offset; k < keys_.size(); ++k)
        if (keys_[k] != infinity())
          return false;
      return true;
    }

    template <class Writer>
    void save(Writer &w) const
    {
      w(keys_);
      w(ids_);
      w(position_);
    }
    template <class Reader>
    void load(Reader &r)
    {
      r(keys_);
      r(ids_);
      r(position_);
      n_ = static_cast<int>(position_.size());
    }

    /// Bytes per entry.
    static constexpr double bytes_per_entry() { return sizeof(double) + 2 * sizeof(std::int32_t); }

  private:
    /// Logical position p is stored at p + offset, so the children 8p+1..8p+8
    /// start at a multiple of eight keys (64 bytes).
    static constexpr std::size_t offset = arity - 1;
    /// Sentinels after the last entry: any group of siblings is readable.
    static constexpr std::size_t padding = arity;

    double &key(int pos) { return keys_[std::size_t(pos) + offset]; }
    double key(int pos) const { return keys_[std::size_t(pos) + offset]; }
    std::int32_t &id(int pos) { return ids_[std::size_t(pos) + offset]; }
    std::int32_t id(int pos) const { return ids_[std::size_t(pos) + offset]; }

    void sift_up(int pos, double time, int moving)
    {
      while (pos > 0)
        {
          const int parent = (pos - 1) / arity;
          if (key(parent) <= time)
            break;
          key(pos) = key(parent);
          id(pos) = id(parent);
          position_[id(pos)] = pos;
          pos = parent;
        }
      key(pos) = time;
      id(pos) = moving;
      position_[moving] = pos;
    }

    // The smallest of the eight children is chosen without branches (a
    // tournament of selects); the sentinels at +infinity after the last entry
    // make every group of siblings readable.
    void sift_down(int pos, double time, int moving)
    {
      const int n = n_;
      while (true)
        {
          const int first = arity * pos + 1;
          if (first >= n)
            break;
          const double *c = &key(first);
          // the grandchildren's lines, one level ahead: their misses overlap this level's work
          if (arity * first + 1 < n)
            for (int k = 0; k < arity; ++k)
              __builtin_prefetch(&keys_[std::size_t(arity) * (first + k) + 1 + offset]);
          const int a0 = c[1] < c[0] ? 1 : 0, a1 = c[3] < c[2] ? 3 : 2;
          const int a2 = c[5] < c[4] ? 5 : 4, a3 = c[7] < c[6] ? 7 : 6;
          const int b0 = c[a1] < c[a0] ? a1 : a0, b1 = c[a3] < c[a2] ? a3 : a2;
          const int child = first + (c[b1] < c[b0] ? b1 : b0);
          if (time <= key(child))
            break;
          key(pos) = key(child);
          id(pos) = id(child);
          position_[id(pos)] = pos;
          pos = child;
        }
      key(pos) = time;
      id(pos) = moving;
      position_[moving] = pos;
    }

    static constexpr double infinity() { return std::numeric_limits<double>::infinity(); }

    int n_ = 0;
    std::vector<double, HugePageAllocator<double>> keys_;       ///< offset, n_ keys, then sentinels at +infinity
    std::vector<std::int32_t, HugePageAllocator<std::int32_t>> ids_; ///< the particle of each key
    std::vector<int, HugePageAllocator<int>> position_;
  };
} // namespace granscale::particles
