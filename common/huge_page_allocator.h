// An allocator for the engine's large per-particle arrays.  Allocations of
// 2 MiB and more are aligned to 2 MiB and marked with madvise(MADV_HUGEPAGE),
// so that on Linux (transparent huge pages in "madvise" mode, the Debian
// default) they are backed by huge pages.  The event loop touches these
// arrays at random places; with 4 KiB pages every such access at N = 1e6
// also misses the TLB.  Elsewhere it is a plain aligned allocation.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#  include <sys/mman.h>
#endif

namespace granscale
{
  template <class T>
  struct HugePageAllocator
  {
    using value_type = T;
    static constexpr std::size_t huge = std::size_t(2) << 20;

    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U> &)
    {}

    T *allocate(std::size_t n)
    {
      const std::size_t bytes = n * sizeof(T);
      const std::size_t alignment = bytes >= huge ? huge : (alignof(T) > 64 ? alignof(T) : 64);
      const std::size_t rounded = (bytes + alignment - 1) / alignment * alignment;
      void *p = std::aligned_alloc(alignment, rounded == 0 ? alignment : rounded);
      if (!p)
        throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      if (bytes >= huge)
        madvise(p, rounded, MADV_HUGEPAGE);
#endif
      return static_cast<T *>(p);
    }
    void deallocate(T *p, std::size_t) noexcept { std::free(p); }

    template <class U>
    bool operator==(const HugePageAllocator<U> &) const
    {
      return true;
    }
    template <class U>
    bool operator!=(const HugePageAllocator<U> &) const
    {
      return false;
    }
  };
} // namespace granscale
