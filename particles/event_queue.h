// The event calendar: an indexed binary min-heap with one entry per particle.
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
      n_ = n;
      heap_.resize(n + 1);
      position_.resize(n);
      for (int i = 0; i < n; ++i)
        {
          heap_[i] = {0.0, i};
          position_[i] = i;
        }
      heap_[n] = sentinel();
    }

    int size() const { return n_; }
    int top() const { return heap_[0].id; }
    double top_time() const { return heap_[0].time; }
    double time_of(int id) const { return heap_[position_[id]].time; }

    /// Set the key of `id` and restore the heap order.
    void update(int id, double time)
    {
      int pos = position_[id];
      const double old = heap_[pos].time;
      heap_[pos].time = time;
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
      heap_.resize(n + 1);
      position_.resize(n);
      for (int i = 0; i < n; ++i)
        heap_[i] = {times[i], i};
      heap_[n] = sentinel();
      for (int pos = n / 2 - 1; pos >= 0; --pos)
        sift_down<false>(pos);
      for (int pos = 0; pos < n; ++pos)
        position_[heap_[pos].id] = pos;
    }

    /// Subtract `dt` from every key: used when the engine moves its time origin.
    /// A uniform shift keeps the heap order except where round-off makes two
    /// keys equal, which does not matter for a min-heap.
    void shift(double dt)
    {
      for (int pos = 0; pos < n_; ++pos)
        heap_[pos].time -= dt;
    }

    /// True if the heap property holds everywhere (for tests).
    bool valid() const
    {
      for (int pos = 1; pos < size(); ++pos)
        if (heap_[(pos - 1) / 2].time > heap_[pos].time)
          return false;
      for (int pos = 0; pos < size(); ++pos)
        if (position_[heap_[pos].id] != pos)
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
      int id;
    };

    void sift_up(int pos)
    {
      const Node node = heap_[pos];
      while (pos > 0)
        {
          const int parent = (pos - 1) / 2;
          if (heap_[parent].time <= node.time)
            break;
          heap_[pos] = heap_[parent];
          position_[heap_[pos].id] = pos;
          pos = parent;
        }
      heap_[pos] = node;
      position_[node.id] = pos;
    }

    // The smaller child is chosen without a branch (a coin toss that would be
    // mispredicted half the time); the sentinel after the last node makes the
    // right child always readable.  `track` keeps position_ up to date on the
    // way (build() fixes all positions at the end instead).
    template <bool track = true>
    void sift_down(int pos)
    {
      const int n = n_;
      const Node node = heap_[pos];
      while (true)
        {
          int child = 2 * pos + 1;
          if (child >= n)
            break;
          child += heap_[child + 1].time < heap_[child].time;
          if (node.time <= heap_[child].time)
            break;
          heap_[pos] = heap_[child];
          if constexpr (track)
            position_[heap_[pos].id] = pos;
          pos = child;
        }
      heap_[pos] = node;
      if constexpr (track)
        position_[node.id] = pos;
    }

    static Node sentinel() { return {std::numeric_limits<double>::infinity(), -1}; }

    int n_ = 0;
    std::vector<Node, HugePageAllocator<Node>> heap_; ///< n_ nodes and a sentinel at +infinity
    std::vector<int, HugePageAllocator<int>> position_;
  };
} // namespace granscale::particles
