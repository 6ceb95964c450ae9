#pragma once
// Blocks of work shared by an OpenMP team through compare-and-swap claims:
// BlockClaims for one range taken from either end, OwnedBlocks for one range
// per thread, each taken by its owner first.

#include <atomic>
#include <cassert>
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
  static std::uint64_t word(std::size_t front, std::size_t back) {
    assert(front <= back && back <= 0xffffffffu);
    return std::uint64_t{back} << 32 | front;
  }
  std::atomic<std::uint64_t> unclaimed_;
};

// The blocks of `rows` rows, `rows_per_block` (> 0) each, as the pair
// kernels share them: thread t owns the blocks over the rows that
// schedule(static) gives it in the streaming passes (contiguous shares in
// thread order, the first rows % threads one row longer, as GCC's libgomp
// splits them; LLVM's libomp gives each ceil(rows / threads) and the last the
// rest, at most threads - 1 rows away, which the rounding to whole blocks
// mostly absorbs), takes them from the front, and then takes the other
// threads' from the back. Below kStreamingParallelMin rows the other passes
// run on one thread (core/streaming_pass.hpp), and only the kernel's own
// packing of its records (parallel::pack_pair_records) keeps this locality.
//
// Why: on the benchmark VM a pass over lines the other core wrote last took
// about six times as long as over its own (docs/performance.md, "The
// kernel's rows stay with their thread"). Under schedule(dynamic) the rows went to the threads
// at random each call, so the packing of the records and the passes after the
// kernel read half their lines from the other core; under schedule(static)
// the slower vCPU kept the other waiting. Here only the stolen tail moves.
//
// Which thread runs a block never changes its result: each row's sums are the
// row's own, and per-block energies are stored by block.
class OwnedBlocks {
 public:
  OwnedBlocks(std::size_t rows, std::size_t rows_per_block, int threads);

  [[nodiscard]] std::size_t blocks() const { return blocks_; }
  // The first block `thread` owns: within half a block of its share's first row.
  [[nodiscard]] std::size_t first_block(int thread) const { return first_[static_cast<std::size_t>(thread)]; }

  // The next block for `thread` (any thread number: one past the owners only
  // steals), or blocks() when every block is taken. Out of line: inlined into
  // the kernels' rows, it made the force-only and mixed-precision rows
  // 10-15 % slower under GCC 12 (docs/performance.md).
  std::size_t take(int thread);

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
