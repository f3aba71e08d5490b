#pragma once
// An allocator for large, long-lived buffers (a forest's nodes): blocks of 2 MiB and more are
// aligned to 2 MiB and offered to the kernel for transparent huge pages, so that filling them
// takes a few page faults instead of one per 4 KiB. A 15 MB model's nodes were a third of its
// loading time in page faults on a virtual machine. Smaller blocks come from operator new.

#include <cstddef>
#include <cstdlib>
#include <new>

namespace handseg::detail {

/// Offers [p, p + bytes) to the kernel for transparent huge pages (madvise on Linux; nothing
/// elsewhere). Advice only: without huge pages it is ordinary memory.
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: converting, as allocators are

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return static_cast<T*>(::operator new(bytes));
    void* p = std::aligned_alloc(kHugePage, (bytes + kHugePage - 1) / kHugePage * kHugePage);
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, bytes);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePage)
      ::operator delete(p);
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

}  // namespace handseg::detail
