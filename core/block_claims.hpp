#pragma once
// Blocks of work shared by an OpenMP team through compare-and-swap claims:
// BlockClaims for one range taken from either end, OwnedBlocks for one range
// per thread, each taken by its owner first.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace molten {

// The blocks not yet taken, [front, back), in one word so that taking one
// from either end is a single compare-and-swap. Block numbers below 2^32.
class BlockClaims {
 public:
  BlockClaims(std::size_t front, std::size_t back) : unclaimed_(word(front, back)) {}
  // Starts again with [front, back); only while no thread takes.
  void reset(std::size_t front, std::size_t back) { unclaimed_.store(word(front, back), std::memory_order_relaxed); }
  // The block taken, or `none` when every block is taken.
  std::size_t take(bool from_front, std::size_t none) {
    std::uint64_t s = unclaimed_.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = s & 0xffffffffu, back = s >> 32;
      if (front >= back) return none;
      const std::uint64_t next = from_front ? s + 1 : s - (std::uint64_t{1} << 32);
      if (unclaimed_.compare_exchange_weak(s, next, std::memory_order_relaxed)) {
        return static_cast<std::size_t>(from_front ? front : back - 1);
      }
    }
  }

 private:
  static std::uint64_t word(std::size_t front, std::size_t back) { return std::uint64_t{back} << 32 | front; }
  std::atomic<std::uint64_t> unclaimed_;
};

// The blocks of `rows` rows, `rows_per_block` each, as the pair kernels share
// them: thread t owns the blocks over the rows that schedule(static) gives it
// in the streaming passes (contiguous shares in thread order, the first
// rows % threads one row longer, as GCC's libgomp splits them), takes them
// from the front, and then takes the other threads' from the back.
//
// Why: on the benchmark VM a cache line last written by the other core costs
// about six times a local one (docs/performance.md, "The kernel's rows stay
// with their thread"). Under schedule(dynamic) the rows went to the threads
// at random each call, so the packing of the records and the passes after the
// kernel read half their lines from the other core; under schedule(static)
// the slower vCPU kept the other waiting. Here only the stolen tail moves.
//
// Which thread runs a block never changes its result: each row's sums are the
// row's own, and per-block energies are stored by block.
class OwnedBlocks {
 public:
  OwnedBlocks(std::size_t rows, std::size_t rows_per_block, int threads)
      : threads_(threads < 1 ? 1 : threads),
        blocks_((rows + rows_per_block - 1) / rows_per_block),
        ranges_(std::make_unique<Range[]>(static_cast<std::size_t>(threads_))),
        first_(static_cast<std::size_t>(threads_) + 1) {
    const std::size_t t_count = static_cast<std::size_t>(threads_);
    const std::size_t share = rows / t_count, longer = rows % t_count;
    std::size_t front = 0;
    for (std::size_t t = 0; t < t_count; ++t) {
      const std::size_t row_end = (t + 1) * share + (t + 1 < longer ? t + 1 : longer);
      // The block boundary nearest the share's end; the last share takes the rest.
      const std::size_t back = t + 1 == t_count ? blocks_ : (row_end + rows_per_block / 2) / rows_per_block;
      ranges_[t].claims.reset(front, back);
      first_[t + 1] = front = back;
    }
  }

  [[nodiscard]] std::size_t blocks() const { return blocks_; }
  // The first block `thread` owns: within half a block of its share's first row.
  [[nodiscard]] std::size_t first_block(int thread) const { return first_[static_cast<std::size_t>(thread)]; }

  // The next block for `thread` (any thread number: one past the owners only
  // steals), or blocks() when every block is taken.
  std::size_t take(int thread) {
    const std::size_t none = blocks_;
    const std::size_t own = static_cast<std::size_t>(thread), t_count = static_cast<std::size_t>(threads_);
    if (own < t_count) {
      if (const std::size_t b = ranges_[own].claims.take(true, none); b != none) return b;
    }
    for (std::size_t k = 1; k <= t_count; ++k) {
      const std::size_t victim = (own + k) % t_count;
      if (victim == own) continue;
      if (const std::size_t b = ranges_[victim].claims.take(false, none); b != none) return b;
    }
    return none;
  }

 private:
  // One cache line per range: the owners take from their fronts at once.
  struct alignas(64) Range {
    BlockClaims claims{0, 0};
  };
  int threads_;
  std::size_t blocks_;
  std::unique_ptr<Range[]> ranges_;
  std::vector<std::size_t> first_;  // first_[t], t <= threads_: thread t owns [first_[t], first_[t + 1])
};

}  // namespace molten
