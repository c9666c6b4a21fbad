#pragma once
// Work arrays that are rewritten each time they are built (a neighbour list, the pairs, the PPE
// matrix), to a size that wanders by a few per cent from one build to the next.
#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace isph {

// An allocator whose containers leave new elements of trivial types uninitialised: growing a
// WorkArray does not write it, so the parts of a large block that are never written (the slack of
// a row, the headroom below) stay untouched pages, which the system does not make resident.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using WorkArray = std::vector<T, UninitialisedAllocator<T>>;

// Sets v's size to n, for a caller that then writes what it reads of [0, n): the contents are not
// kept when v grows. Where n exceeds the capacity, the old storage is freed first and a quarter
// more than n reserved, so that the next builds' slightly larger sizes neither reallocate nor
// copy. std::vector's own growth on resize() would copy the old contents beside the new block.
template <class T, class A>
void resize_for_overwrite(std::vector<T, A>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T, A>().swap(v);
    v.reserve(n + n / 4);
  }
  v.resize(n);
}

}  // namespace isph
