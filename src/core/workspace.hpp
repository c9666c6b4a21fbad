#pragma once
// Scratch arrays shared by the stages of a step. Each stage's temporaries (the viscous stage's
// velocity gradients, the Krylov vectors of the pressure solve, the shifts) live only while the
// stage runs, so one set of arrays, kept from step to step (their pages stay resident: a fresh
// block costs its first touch again), serves all of them in turn. The memory a particle costs is
// then that of the deepest stage, not the sum over the stages.
//
// A stage borrows what it needs for as long as a Lease lives; leases nest (a stage that borrows
// while its caller holds a lease gets other arrays) and end in the reverse order. A borrowed
// array's contents are whatever its last user left: the borrower writes before it reads.
#include <cstddef>
#include <deque>
#include <exception>

#include "core/work_array.hpp"

namespace isph {

class Workspace {
 public:
  class Lease {
   public:
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { ws_->release(first_, count_); }
    // The k-th borrowed array, of at least the size asked for.
    double* operator[](std::size_t k) const { return ws_->arrays_[first_ + k].data(); }

   private:
    friend class Workspace;
    Lease(Workspace* ws, std::size_t first, std::size_t count) : ws_(ws), first_(first), count_(count) {}
    Workspace* ws_;
    std::size_t first_, count_;
  };

  Workspace() = default;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  // `count` arrays of n doubles each, until the lease ends.
  Lease borrow(std::size_t count, std::size_t n) {
    const std::size_t first = in_use_;
    while (arrays_.size() < first + count) arrays_.emplace_back();
    for (std::size_t k = first; k < first + count; ++k)
      if (arrays_[k].size() < n) resize_for_overwrite(arrays_[k], n);
    in_use_ += count;
    return Lease(this, first, count);
  }

  // The arrays held: the deepest nesting of leases so far.
  std::size_t arrays() const { return arrays_.size(); }
  std::size_t in_use() const { return in_use_; }

 private:
  void release(std::size_t first, std::size_t count) {
    // Leases are scoped objects, so they end in the reverse order of their making.
    if (first + count != in_use_) std::terminate();
    in_use_ = first;
  }

  std::deque<WorkArray<double>> arrays_;  // a deque: growing it leaves the lent arrays in place
  std::size_t in_use_ = 0;
};

}  // namespace isph
