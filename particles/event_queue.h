// The event calendar: an indexed 8-ary min-heap of the near future, and beyond it (at large N)
// unsorted time buckets, with one entry per particle.
//
// Each particle owns exactly one scheduled event, its earliest predicted one
// (collision, cell crossing, wall hit; a bath's kicks come from the bath).  Whenever a particle's
// trajectory changes, its entry is re-keyed (O(log N) in the heap); events of
// other particles that pointed at it are not searched for but invalidated
// lazily: an event records the partner's event counter at prediction time and
// is re-predicted when it reaches the top with a stale counter.
//
// The keys are kept apart from the particle ids, eight siblings to one
// aligned cache line (the arrays are offset by seven entries so that each
// group of siblings starts a line); the ids are only read for the entries
// that move.
//
// Two tiers (above 16 times the near target (4096) particles): the heap holds only the keys
// below a horizon, about the near target of them, so that it stays in a core's
// cache however large N is; a key at or beyond the horizon is appended to the
// bucket of width W that its time falls in (a ring of 8 N / near target
// buckets, then an overflow list), and the particle's key is kept in far_key_.  When the heap
// runs empty the horizon moves on by W and the next bucket's entries come
// into the heap.  A bucket entry is a copy: it is valid only while the
// particle is still far with that key (a particle re-keyed since has left a
// stale copy behind, dropped when its bucket is taken).  Every key in the heap
// is below the horizon and every far key at or beyond it, so the heap's top
// is the earliest event, exactly as with one heap: the order of events is the
// same but for exactly equal keys (docs/design.md, "The calendar").
#pragma once

#include "common/huge_page_allocator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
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

    /// The heap's target size with two tiers (4096: 32 KiB of keys); tiers are used above 16 times
    /// this many particles, where the one heap no longer stays in a core's cache (measured:
    /// docs/performance.md, "The calendar's two tiers").
    /// Takes effect at the next build (tests use small values to exercise the tiers).
    void set_near_target(int n) { near_target_ = std::max(8, n); }
    bool tiered() const { return tiered_; }

    int top() const { return id(0); }
    double top_time() const { return key(0); }
    double time_of(int id) const
    {
      const int pos = position_[id];
      return pos >= 0 ? key(pos) : far_key_[id];
    }
    /// The particle of child k < arity of the top (-1 past the end): likely next events, for prefetching.
    int near_top(int k) const { return id(1 + k); }
    /// Start loading the entry of `id` (before an update at large N).
    void prefetch(int id) const
    {
      const int pos = position_[id];
      if (pos < 0)
        return; // far: its update is an append to a bucket whose tail is in cache
      __builtin_prefetch(&keys_[std::size_t(pos) + offset]);
      __builtin_prefetch(&ids_[std::size_t(pos) + offset]);
    }

    /// Set the key of `id` and restore the order.
    void update(int id, double time)
    {
      const int pos = position_[id];
      if (time < horizon_ || !tiered_)
        {
          if (pos < 0)
            insert(id, time); // its bucket copy goes stale
          else if (time < key(pos))
            sift_up(pos, time, id);
          else
            sift_down(pos, time, id);
          return;
        }
      if (pos >= 0)
        remove(pos);
      far_key_[id] = time;
      append(id, time);
      if (n_ == 0)
        refill();
    }

    /// Rebuild from scratch with the given keys (Floyd's O(N) heapify of the near ones).
    void build(const std::vector<double> &times)
    {
      const int n = static_cast<int>(times.size());
      n_total_ = n;
      tiered_ = n > 16 * near_target_;
      keys_.assign(std::size_t(n) + offset + padding, infinity());
      ids_.assign(keys_.size(), -1);
      position_.assign(n, -1);
      far_key_.clear();
      // the ring covers about eight times the heap's span per N / near_target: several mean
      // times between a particle's events, so that few keys go to the overflow
      clear_buckets(tiered_ ? std::clamp(8 * (n / near_target_), 64, 1 << 16) : 0);
      ring_start_ = 0;
      horizon_ = infinity();
      width_ = 1.0;
      if (tiered_)
        {
          // the horizon leaves about near_target_ keys in the heap; a bucket is as wide as the
          // span of those keys, so each brings about as many
          far_key_.assign(n, infinity());
          std::vector<double> sorted(times);
          std::nth_element(sorted.begin(), sorted.begin() + near_target_, sorted.end());
          const double cut = sorted[near_target_];
          const double lowest = *std::min_element(sorted.begin(), sorted.begin() + near_target_);
          if (std::isfinite(cut))
            {
              horizon_ = cut;
              width_ = cut > lowest ? cut - lowest : 1.0;
            }
        }
      n_ = 0;
      for (int i = 0; i < n; ++i)
        if (times[i] < horizon_ || !tiered_)
          {
            key(n_) = times[i];
            id(n_) = i;
            position_[i] = n_++;
          }
        else
          {
            far_key_[i] = times[i];
            append(i, times[i]);
          }
      for (int pos = (n_ - 2) / arity; pos >= 0 && n_ > 1; --pos)
        sift_down(pos, key(pos), id(pos));
      if (tiered_ && n_ == 0)
        refill();
    }

    /// Subtract `dt` from every key: used when the engine moves its time origin.  One heap: a
    /// uniform shift keeps its order except where round-off makes two keys equal, which does not
    /// matter for a min-heap.  Two tiers: rebuilt (O(N)), so that no key crosses the horizon by
    /// round-off.
    void shift(double dt)
    {
      if (!tiered_)
        {
          for (int pos = 0; pos < n_; ++pos)
            key(pos) -= dt;
          return;
        }
      std::vector<double> times(n_total_);
      for (int i = 0; i < n_total_; ++i)
        times[i] = time_of(i) - dt;
      build(times);
    }

    /// True if the order holds everywhere (for tests): the heap property, the positions, the
    /// sentinels, every heap key below the horizon (unless only infinite keys were left, which
    /// then all sit in the heap) and every far key at or beyond it.
    bool valid() const
    {
      for (int pos = 1; pos < n_; ++pos)
        if (key((pos - 1) / arity) > key(pos))
          return false;
      for (int pos = 0; pos < n_; ++pos)
        if (position_[id(pos)] != pos || !(key(pos) < horizon_ || !tiered_ || std::isinf(horizon_)))
          return false;
      for (std::size_t k = std::size_t(n_) + offset; k < keys_.size(); ++k)
        if (keys_[k] != infinity())
          return false;
      int far = 0;
      for (int i = 0; i < n_total_; ++i)
        if (position_[i] < 0)
          {
            ++far;
            if (!tiered_ || !(far_key_[i] >= horizon_))
              return false;
          }
      return far + n_ == n_total_;
    }

    template <class Writer>
    void save(Writer &w) const
    {
      w(n_);
      w(n_total_);
      w(near_target_);
      w(std::uint8_t(tiered_));
      w(horizon_);
      w(width_);
      w(ring_start_);
      w(keys_);
      w(ids_);
      w(position_);
      w(far_key_);
      w(std::int32_t(buckets_.size()));
      for (const auto &b : buckets_)
        w(entries(b));
      w(entries(overflow_));
    }
    template <class Reader>
    void load(Reader &r)
    {
      std::uint8_t tiered = 0;
      r(n_);
      r(n_total_);
      r(near_target_);
      r(tiered);
      tiered_ = tiered != 0;
      r(horizon_);
      r(width_);
      r(ring_start_);
      r(keys_);
      r(ids_);
      r(position_);
      r(far_key_);
      std::int32_t n_buckets = 0;
      r(n_buckets);
      if (n_buckets < 0 || n_buckets > (1 << 16))
        throw std::runtime_error("checkpoint is corrupt (event buckets)");
      clear_buckets(n_buckets);
      std::vector<Entry> list;
      for (auto &b : buckets_)
        {
          r(list);
          for (const Entry &e : list)
            push(b, e);
        }
      r(list);
      for (const Entry &e : list)
        push(overflow_, e);
    }

    /// Bytes per entry of the heap (keys, ids, positions).
    static constexpr double bytes_per_entry() { return sizeof(double) + 2 * sizeof(std::int32_t); }
    /// Bytes held in all (with two tiers: the far keys and the buckets' entries, stale ones included).
    double bytes() const
    {
      double b = keys_.capacity() * sizeof(double) + ids_.capacity() * sizeof(std::int32_t) +
                 position_.capacity() * sizeof(int) + far_key_.capacity() * sizeof(double);
      // the chunks made (the arena's spare capacity is never touched, so never resident)
      return b + chunks_.size() * sizeof(Chunk) + buckets_.capacity() * sizeof(List);
    }

  private:
    /// Logical position p is stored at p + offset, so the children 8p+1..8p+8
    /// start at a multiple of eight keys (64 bytes).
    static constexpr std::size_t offset = arity - 1;
    /// Sentinels after the last entry: any group of siblings is readable.
    static constexpr std::size_t padding = arity;
    struct Entry
    {
      double key;
      std::int32_t id;
    };
    /// The buckets' entries live in chunks of one arena (huge pages at large N), linked per
    /// bucket; a taken bucket's chunks go to a free list and are reused while still in cache.
    /// Until session 8 each bucket was a std::vector (malloc'd, 4 KiB pages, copied when grown).
    struct Chunk
    {
      static constexpr int capacity = 255;
      Entry entries[capacity];
      std::int32_t next = -1; ///< the bucket's next chunk, or the next free one
      std::int32_t count = 0;
      std::int32_t unused[2] = {0, 0}; ///< to a page
    };
    static_assert(sizeof(Chunk) == 4096);
    struct List
    {
      std::int32_t head = -1, tail = -1;
    };
    /// Append e, taking a chunk from the free list (or a new one) when the tail is full.
    void push(List &list, const Entry &e)
    {
      if (list.tail < 0 || chunks_[list.tail].count == Chunk::capacity)
        {
          std::int32_t c = free_;
          if (c >= 0)
            free_ = chunks_[c].next;
          else
            {
              c = static_cast<std::int32_t>(chunks_.size());
              chunks_.emplace_back();
            }
          chunks_[c].next = -1;
          chunks_[c].count = 0;
          if (list.tail >= 0)
            chunks_[list.tail].next = c;
          else
            list.head = c;
          list.tail = c;
        }
      Chunk &t = chunks_[list.tail];
      t.entries[t.count++] = e;
    }
    /// The entries in order (the checkpoint's layout: one array per bucket).
    std::vector<Entry> entries(const List &list) const
    {
      std::vector<Entry> out;
      for (std::int32_t c = list.head; c >= 0; c = chunks_[c].next)
        out.insert(out.end(), chunks_[c].entries, chunks_[c].entries + chunks_[c].count);
      return out;
    }
    /// Empty buckets (n of them) and overflow; the arena's chunks are all free.
    void clear_buckets(int n)
    {
      buckets_.assign(n, List{});
      overflow_ = List{};
      free_ = -1;
      for (std::int32_t c = static_cast<std::int32_t>(chunks_.size()) - 1; c >= 0; --c)
        {
          chunks_[c].next = free_;
          free_ = c;
        }
    }

    double &key(int pos) { return keys_[std::size_t(pos) + offset]; }
    double key(int pos) const { return keys_[std::size_t(pos) + offset]; }
    std::int32_t &id(int pos) { return ids_[std::size_t(pos) + offset]; }
    std::int32_t id(int pos) const { return ids_[std::size_t(pos) + offset]; }

    void insert(int who, double time)
    {
      const int pos = n_++;
      sift_up(pos, time, who);
    }

    /// Take the entry at `pos` out of the heap (the last one fills the hole).
    void remove(int pos)
    {
      position_[id(pos)] = -1;
      const int last = --n_;
      const double k = key(last);
      const int moving = id(last);
      key(last) = infinity();
      id(last) = -1;
      if (pos == last)
        return;
      if (pos > 0 && k < key((pos - 1) / arity))
        sift_up(pos, k, moving);
      else
        sift_down(pos, k, moving);
    }

    void append(int who, double time)
    {
      const double slot = (time - horizon_) / width_; // >= 0; infinite or NaN: the overflow
      const int n_buckets = static_cast<int>(buckets_.size());
      if (slot < n_buckets)
        push(buckets_[(ring_start_ + static_cast<int>(slot)) % n_buckets], {time, who});
      else
        push(overflow_, {time, who});
    }

    /// A bucket entry is current if its particle is still far with that key.
    bool current(const Entry &e) const { return position_[e.id] < 0 && far_key_[e.id] == e.key; }

    /// Bring the current entries of `list` (detached from its bucket) below the horizon into the
    /// heap, the others back to the buckets (round-off at a bucket's edge; the overflow after a
    /// turn of the ring); its chunks go back to the free list.
    void take(const List list)
    {
      for (std::int32_t c = list.head; c >= 0;)
        {
          // by index: an append may grow the arena
          const int m = chunks_[c].count;
          for (int k = 0; k < m; ++k)
            {
              if (k + 8 < m)
                {
                  __builtin_prefetch(&position_[chunks_[c].entries[k + 8].id]);
                  __builtin_prefetch(&far_key_[chunks_[c].entries[k + 8].id]);
                }
              const Entry e = chunks_[c].entries[k];
              if (current(e))
                {
                  if (e.key < horizon_)
                    insert(e.id, e.key);
                  else
                    append(e.id, e.key);
                }
            }
          const std::int32_t next = chunks_[c].next;
          chunks_[c].next = free_;
          free_ = c;
          c = next;
        }
    }

    /// The heap ran empty: move the horizon on by a bucket at a time until it holds an entry.
    void refill()
    {
      int turns = 0;
      while (n_ == 0)
        {
          const int taken = ring_start_;
          horizon_ += width_;
          ring_start_ = (ring_start_ + 1) % static_cast<int>(buckets_.size());
          // the entries of the taken bucket lie below the new horizon (or, by round-off, in the
          // first bucket of the ring now), never in the taken bucket itself
          const List bucket = buckets_[taken];
          buckets_[taken] = List{};
          take(bucket);
          if (ring_start_ == 0)
            {
              const List over = overflow_;
              overflow_ = List{};
              take(over);
              if (++turns > 2 && n_ == 0)
                {
                  // only infinite keys are left: one heap of them
                  horizon_ = infinity();
                  for (int i = 0; i < n_total_; ++i)
                    if (position_[i] < 0)
                      insert(i, far_key_[i]);
                  clear_buckets(static_cast<int>(buckets_.size()));
                }
            }
        }
    }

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

    int n_ = 0;          ///< entries in the heap
    int n_total_ = 0;    ///< particles
    int near_target_ = 4096;
    bool tiered_ = false;
    double horizon_ = infinity(); ///< every heap key is below it, every far key at or beyond it
    double width_ = 1.0;          ///< of a bucket
    int ring_start_ = 0;          ///< the bucket that starts at the horizon
    std::vector<double, HugePageAllocator<double>> keys_;            ///< offset, n_ keys, then sentinels at +infinity
    std::vector<std::int32_t, HugePageAllocator<std::int32_t>> ids_; ///< the particle of each key
    std::vector<int, HugePageAllocator<int>> position_;              ///< heap position, -1: far
    std::vector<double, HugePageAllocator<double>> far_key_;         ///< the key of a far particle
    std::vector<Chunk, HugePageAllocator<Chunk>> chunks_;
    std::int32_t free_ = -1;
    std::vector<List> buckets_; ///< the ring, from ring_start_ on
    List overflow_;
  };
} // namespace granscale::particles
