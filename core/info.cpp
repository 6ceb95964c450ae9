#include "info.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>

#include "memory_estimate.hpp"
#include "scene/presets.hpp"
#include "scene/scene_builder.hpp"

namespace molten {

void print_scene_info(const scene::Scene& input, std::FILE* out) {
  const scene::Scene scene = scene::resolved(input);
  Simulation sim = scene::build_simulation(scene);
  const std::size_t n = sim.store().size();
  const StabilityEstimate est = sim.stability();
  const KernelFeatures f = sim.parallel_kernel();
  const double per_particle =
      static_cast<double>(sim.store().bytes() + sim.neighbours().bytes()) / static_cast<double>(std::max<std::size_t>(n, 1));

  fmt::print(out, "scene        {} ({})\n", scene.name, scene.file);
  if (!scene.description.empty()) fmt::print(out, "             {}\n", scene.description);
  fmt::print(out, "particles    {}\n", n);
  fmt::print(out, "memory       {:.1f} MiB ({:.0f} bytes per particle: store and neighbour lists)\n",
             per_particle * static_cast<double>(n) / (1024.0 * 1024.0), per_particle);
  const MemoryEstimate estimate = estimate_memory(scene);
  fmt::print(out, "estimate     {} at the peak on {}, the figure checked against --memory-limit; {:.0f} neighbours "
                  "per particle\n",
             format_bytes(estimate.total()), describe_parts(estimate), estimate.neighbours_per_particle);
  fmt::print(out, "neighbours   {:.1f} listed per particle (range {:.4g} {})\n",
             static_cast<double>(sim.neighbours().pair_entries()) / static_cast<double>(std::max<std::size_t>(n, 1)),
             sim.neighbours().range(), scene.units.length);
  fmt::print(out, "time step    dt = {} {}; stable below {:.4g} (mechanics), {:.4g} (heat); heat substeps {}\n",
             scene.integrator.dt, scene.units.time, est.dt_mechanics, est.dt_heat, sim.integrator().heat_substeps);
  if (input.preset) {
    fmt::print(out, "preset       {}: dt = {} x the stability estimate, {} precision, heat substeps auto\n",
               scene::to_string(*input.preset), scene::numerics_of(*input.preset).dt_fraction,
               scene.integrator.precision == Precision::mixed ? "mixed" : "double");
  }
  fmt::print(out, "run          {} steps, {} {}\n", scene.steps, static_cast<double>(scene.steps) * scene.integrator.dt,
             scene.units.time);
  fmt::print(out, "kernel       force {}, heat {}, thermoelastic {}, weight {}, exponents {}, heat norm {}, damping {}, "
                  "precision {}\n",
             f.force ? "on" : "off", f.heat ? "on" : "off", f.thermoelastic ? "on" : "off", to_string(f.weight),
             f.exponents == Exponents::m2n4 ? "m=2,n=4 fast path" : "general",
             f.norm == HeatNorm::symmetric ? "symmetric" : "1/n_i", f.damping ? "on" : "off",
             f.precision == Precision::mixed ? "mixed (float pairs, double sums)" : "double");
  if (f.heat) {
    const char* capacity =
        f.capacity == Capacity::uniform ? "one sigma m for every particle: the heat sum runs on psi, no theta gathered"
        : reads_second_records(f)
            ? "theta read per pair with the velocities, from the damped rows' second records"
            : "theta gathered per pair (the capacities differ, or the extended physics is on)";
    fmt::print(out, "capacity     {}\n", capacity);
  }
  fmt::print(out, "heat scaling {}; validity policy {}\n", to_string(scene.model.heat_scaling),
             to_string(f.validity));
  fmt::print(out, "objects      {}; region sources {}; dissipation {}\n", scene.environment.objects.size(),
             scene.environment.heat.regions.size(), scene.environment.heat.dissipation);
}

}  // namespace molten
