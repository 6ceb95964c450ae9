#pragma once
// Per-thread partial sums for the half-list kernel (pair_kernel_half.hpp).

#include <cstddef>

#include "core/aligned_buffer.hpp"
#include "kernels/features.hpp"

namespace molten::parallel {

// Per-thread partial sums of the half-list kernel. Thread t's slice holds, for
// every particle, the force and heat flow its rows gave it, as 32-byte records
// {fx, fy, fz, heat}, and its count of pairs inside the cutoff. The kernel's
// final pass reads every slice and zeroes it, so the slices are all zero
// between calls.
class ThreadSums {
 public:
  // Zeroed slices for n particles and `threads` threads; a no-op when the shape holds.
  void reshape(std::size_t n, int threads) {
    if (n == particles_ && threads == threads_) return;
    particles_ = n;
    threads_ = threads;
    records_ = AlignedBuffer<double>();
    members_ = AlignedBuffer<double>();
    records_.resize(4 * n * static_cast<std::size_t>(threads));
    members_.resize(n * static_cast<std::size_t>(threads));
  }
  [[nodiscard]] double* records(int t) { return records_.data() + 4 * particles_ * static_cast<std::size_t>(t); }
  [[nodiscard]] double* members(int t) { return members_.data() + particles_ * static_cast<std::size_t>(t); }
  [[nodiscard]] int threads() const { return threads_; }
  [[nodiscard]] std::size_t bytes() const {
    return (records_.capacity() + members_.capacity()) * sizeof(double);
  }

 private:
  std::size_t particles_ = 0;
  int threads_ = 0;
  AlignedBuffer<double> records_;
  AlignedBuffer<double> members_;
};

}  // namespace molten::parallel
