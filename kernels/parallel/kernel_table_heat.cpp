#include "kernels/parallel/kernel_table.hpp"
#include "kernels/parallel/pair_kernel_impl.hpp"

namespace molten::parallel {

KernelFn find_heat_kernel(KernelFeatures f) {
  static constexpr auto table =
      table_slice<false, true, false>(std::make_integer_sequence<std::uint32_t, kFeatureCombinations>{});
  return table[feature_index(f)];
}

}  // namespace molten::parallel
