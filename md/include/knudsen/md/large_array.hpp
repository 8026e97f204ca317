#pragma once
// Arrays indexed by particle or cell. Events visit particles in an order that is random in
// memory, so for large systems (N ≳ 10⁵: tens to hundreds of MB) most accesses would miss the
// TLB with 4 kB pages; arrays of 2 MB or more are therefore allocated on 2 MB boundaries and the
// kernel is asked for transparent huge pages (madvise; a no-op where unsupported). Nothing else
// differs from std::vector.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace knudsen::md {

// Asks for the cache line at p ahead of its use; changes nothing else. An asm statement on x86,
// since GCC deletes a loop whose body is only __builtin_prefetch calls.
inline void prefetch(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

template <class T>
struct LargeArrayAllocator {
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t{1} << 21;

  LargeArrayAllocator() = default;
  template <class U>
  LargeArrayAllocator(const LargeArrayAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < huge_page) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < huge_page) {
      std::allocator<T>{}.deallocate(p, n);
    } else {
      std::free(p);
    }
  }
  template <class U>
  bool operator==(const LargeArrayAllocator<U>&) const {
    return true;
  }
};

template <class T>
using LargeArray = std::vector<T, LargeArrayAllocator<T>>;

// Reorders `a` so that element k is the one that was at order[k] (order: a permutation).
template <class T>
void permute(LargeArray<T>& a, const std::vector<std::int32_t>& order) {
  LargeArray<T> moved(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) moved[k] = a[static_cast<std::size_t>(order[k])];
  a.swap(moved);
}

}  // namespace knudsen::md
