// The event calendar: an indexed 4-ary min-heap with one entry per particle.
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
// Nodes store the key next to the id, so sifting touches one array only.
// Four children per node, stored in one aligned cache line (the array is
// offset by three nodes so that each group of siblings starts a line): a
// sift down from the root at N = 1e6 walks 10 levels instead of 20, and each
// level is one cache line, which is what counts once the heap no longer fits
// in the cache (see docs/performance.md, "Scaling with N").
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
    void resize(int n)
    {
      std::vector<double> zeros(n, 0.0);
      build(zeros);
    }

    int size() const { return n_; }
    int top() const { return node(0).id; }
    double top_time() const { return node(0).time; }
    double time_of(int id) const { return node(position_[id]).time; }
    /// The particles of the two earliest children of the top: likely next events (for prefetching).
    int near_top(int k) const { return node(1 + k).id; }

    /// The earliest child of the top (-1 if there is none).
    int near_top_min() const
    {
      const Node *c = &node(1);
      const int a = c[1].time < c[0].time ? 1 : 0;
      const int b = c[3].time < c[2].time ? 3 : 2;
      return static_cast<int>(c[c[b].time < c[a].time ? b : a].id);
    }
    /// Start loading the node of `id` (before an update at large N).
    void prefetch(int id) const { __builtin_prefetch(&node(position_[id])); }

    /// Set the key of `id` and restore the heap order.
    void update(int id, double time)
    {
      const int pos = position_[id];
      const double old = node(pos).time;
      node(pos).time = time;
      if (time < old)
        sift_up(pos);
      else
        sift_down(pos);
    }

    /// Rebuild from scratch with the given keys (Floyd's O(N) heapify).
    void build(const std::vector<double> &times)
    {
      const int n = static_cast<int>(times.size());
      n_ = n;
      heap_.assign(std::size_t(n) + offset + padding, sentinel());
      position_.resize(n);
      for (int i = 0; i < n; ++i)
        node(i) = {times[i], i};
      for (int pos = (n - 2) / 4; pos >= 0 && n > 1; --pos)
        sift_down<false>(pos);
      for (int pos = 0; pos < n; ++pos)
        position_[node(pos).id] = pos;
    }

    /// Subtract `dt` from every key: used when the engine moves its time origin.
    /// A uniform shift keeps the heap order except where round-off makes two
    /// keys equal, which does not matter for a min-heap.
    void shift(double dt)
    {
      for (int pos = 0; pos < n_; ++pos)
        node(pos).time -= dt;
    }

    /// True if the heap property holds everywhere (for tests).
    bool valid() const
    {
      for (int pos = 1; pos < size(); ++pos)
        if (node((pos - 1) / 4).time > node(pos).time)
          return false;
      for (int pos = 0; pos < size(); ++pos)
        if (position_[node(pos).id] != pos)
          return false;
      for (std::size_t k = std::size_t(n_) + offset; k < heap_.size(); ++k)
        if (heap_[k].time != sentinel().time)
          return false;
      return true;
    }

    template <class Writer>
    void save(Writer &w) const
    {
      w(heap_);
      w(position_);
    }
    template <class Reader>
    void load(Reader &r)
    {
      r(heap_);
      r(position_);
      n_ = static_cast<int>(position_.size());
    }

    /// Bytes per entry.
    static constexpr double bytes_per_entry() { return sizeof(Node) + sizeof(int); }

  private:
    struct Node
    {
      double time;
      std::int64_t id;
    };
    static_assert(sizeof(Node) == 16, "four siblings must fill one cache line");
    /// Logical position p is stored at p + offset, so the children 4p+1..4p+4
    /// start at a multiple of four nodes (64 bytes).
    static constexpr std::size_t offset = 3;
    /// Sentinels after the last node: any group of four siblings is readable.
    static constexpr std::size_t padding = 4;

    Node &node(int pos) { return heap_[std::size_t(pos) + offset]; }
    const Node &node(int pos) const { return heap_[std::size_t(pos) + offset]; }

    void sift_up(int pos)
    {
      const Node moving = node(pos);
      while (pos > 0)
        {
          const int parent = (pos - 1) / 4;
          if (node(parent).time <= moving.time)
            break;
          node(pos) = node(parent);
          position_[node(pos).id] = pos;
          pos = parent;
        }
      node(pos) = moving;
      position_[moving.id] = pos;
    }

    // The smallest of the four children is chosen without branches (a
    // tournament of selects); the sentinels at +infinity after the last node
    // make every group of siblings readable.  `track` keeps position_ up to
    // date on the way (build() fixes all positions at the end instead).
    template <bool track = true>
    void sift_down(int pos)
    {
      const int n = n_;
      const Node moving = node(pos);
      while (true)
        {
          const int first = 4 * pos + 1;
          if (first >= n)
            break;
          const Node *c = &node(first);
          // the grandchildren's lines, one level ahead: their misses overlap this level's work
          if (4 * first + 1 < n)
            for (int k = 0; k < 4; ++k)
              __builtin_prefetch(&node(4 * (first + k) + 1));
          const int a = c[1].time < c[0].time ? 1 : 0;
          const int b = c[3].time < c[2].time ? 3 : 2;
          const int child = first + (c[b].time < c[a].time ? b : a);
          if (moving.time <= node(child).time)
            break;
          node(pos) = node(child);
          if constexpr (track)
            position_[node(pos).id] = pos;
          pos = child;
        }
      node(pos) = moving;
      if constexpr (track)
        position_[moving.id] = pos;
    }

    static Node sentinel() { return {std::numeric_limits<double>::infinity(), -1}; }

    int n_ = 0;
    std::vector<Node, HugePageAllocator<Node>> heap_; ///< offset, n_ nodes, then sentinels at +infinity
    std::vector<int, HugePageAllocator<int>> position_;
  };
} // namespace granscale::particles
