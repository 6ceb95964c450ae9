#pragma once
// The parallel kernels by feature set. The table is split by the force, heat,
// damping and validity fields across translation units so their instantiations
// compile in parallel; within a slice, the extended fields pick one of twelve tables,
// and mixed precision a thirteenth; in the heat slices without damping, a
// uniform heat capacity picks two more (double and mixed precision).

#include "kernels/parallel/pair_kernel.hpp"

namespace molten::parallel {

using KernelFn = KernelResult (*)(const pair::Constants&, const pair::MixingTable&, const Box&, const NeighbourList&,
                                  ParticleStore&);

// The kernel for a canonical feature set, or nullptr when none is instantiated.
KernelFn find_kernel(KernelFeatures f);

// One slice of the table: the kernels with these force, heat, damping and
// validity values (nullptr elsewhere). Defined in pair_kernel_impl.hpp and
// explicitly instantiated once per slice in a generated translation unit
// (kernels/CMakeLists.txt).
template <bool Force, bool Heat, bool Damping, Validity V>
KernelFn find_in_slice(KernelFeatures f);

}  // namespace molten::parallel
