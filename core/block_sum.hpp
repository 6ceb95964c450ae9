#pragma once
// Sums over particles whose result does not depend on the thread count:
// fixed blocks summed in parallel, then the block sums in order. A single
// block (n up to kSumBlock) is summed without a parallel region, whose fork
// and join would cost more than the sum (core/streaming_pass.hpp).

#include <cstddef>
#include <vector>

namespace molten {

inline constexpr std::size_t kSumBlock = 4096;

template <class Term>
double block_sum(std::size_t n, Term&& term) {
  const std::size_t blocks = (n + kSumBlock - 1) / kSumBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if(blocks > 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0.0;
    const std::size_t end = b * kSumBlock + kSumBlock < n ? b * kSumBlock + kSumBlock : n;
    for (std::size_t i = b * kSumBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  double total = 0.0;
  for (double s : partial) total += s;
  return total;
}

}  // namespace molten
