#pragma once
// The parallel kernels by feature set. The table is split by the force and heat
// bits across three translation units so their instantiations compile in parallel.

#include "kernels/parallel/pair_kernel.hpp"

namespace molten::parallel {

using KernelFn = KernelResult (*)(const pair::Constants&, const Box&, const NeighbourList&, ParticleStore&);

// The kernel for a canonical feature set, or nullptr when none is instantiated.
KernelFn find_kernel(KernelFeatures f);

KernelFn find_force_heat_kernel(KernelFeatures f);
KernelFn find_force_heat_damping_kernel(KernelFeatures f);
KernelFn find_force_kernel(KernelFeatures f);
KernelFn find_force_damping_kernel(KernelFeatures f);
KernelFn find_heat_kernel(KernelFeatures f);

}  // namespace molten::parallel
