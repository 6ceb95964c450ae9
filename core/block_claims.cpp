#include "block_claims.hpp"

namespace molten {

OwnedBlocks::OwnedBlocks(std::size_t rows, std::size_t rows_per_block, int threads)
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

std::size_t OwnedBlocks::take(int thread) {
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

}  // namespace molten
