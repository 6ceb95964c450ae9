#include "scene/scene_builder.hpp"

#include <algorithm>
#include <cmath>

#include "io/lammps_data.hpp"

namespace molten::scene {
namespace {

LatticeSpec lattice_of(const Body& b) {
  LatticeSpec spec;
  spec.kind = b.lattice;
  spec.spacing = 1.0;
  spec.mass = b.mass;
  spec.psi = b.psi;
  spec.jitter = b.jitter;
  spec.seed = b.seed;
  return spec;
}

// Appends body b's particles, of material b.material_index, spaced at its r_o.
void add_body(ParticleStore& store, const Body& b, const Material& material) {
  const double r_o = material.r_o;
  const std::int32_t index = b.material_index;
  if (b.shape == BodyShape::data) {
    const io::LammpsData data = io::read_lammps_data(b.file);
    for (std::size_t i = 0; i < data.store.size(); ++i) {
      const double m = data.store.mass[i];
      const double psi = b.temperature ? *b.temperature * material.specific_heat * m : b.psi;
      store.add({data.store.position(i), data.store.velocity(i), m, psi, index});
    }
    return;
  }
  LatticeSpec spec = lattice_of(b);
  spec.spacing = r_o;
  const std::size_t first = store.size();
  if (b.shape == BodyShape::sphere) {
    // Carve the sphere out of a block of lattice centred on it.
    const int n = static_cast<int>(std::ceil(2.0 * b.radius / r_o)) + 2;
    spec.cells = {n, n, n};
    const Vec3 extent = lattice_box(spec).lengths();
    spec.origin = b.centre - 0.5 * extent;
    ParticleStore block;
    add_lattice(block, spec);
    for (std::size_t i = 0; i < block.size(); ++i) {
      const Vec3 p = block.position(i);
      if ((p - b.centre).norm() <= b.radius) store.add({p, b.velocity, b.mass, b.psi, index});
    }
    return;
  }
  spec.cells = b.cells;
  spec.origin = b.origin;
  add_lattice(store, spec);
  for (std::size_t i = first; i < store.size(); ++i) {
    store.vx[i] = b.velocity[0], store.vy[i] = b.velocity[1], store.vz[i] = b.velocity[2];
    store.material[i] = index;
  }
}

// Per-particle sigma_i and k_i columns exist only where materials differ in them.
OptionalColumns columns_for(const PairModel& model) {
  OptionalColumns c;
  for (std::size_t k = 1; k < model.material_count(); ++k) {
    c.specific_heat = c.specific_heat || model.material_at(k).specific_heat != model.material.specific_heat;
    c.conductivity = c.conductivity || model.material_at(k).conductivity != model.material.conductivity;
  }
  return c;
}

}  // namespace

Built build_particles(const Scene& scene) {
  Built out{ParticleStore(columns_for(scene.model)), Box()};
  for (const Body& b : scene.bodies) {
    add_body(out.store, b, scene.model.material_at(static_cast<std::size_t>(b.material_index)));
  }
  for (std::size_t i = 0; i < out.store.size(); ++i) {
    const Material& m = scene.model.material_at(static_cast<std::size_t>(out.store.material[i]));
    if (out.store.has_specific_heat()) out.store.specific_heat[i] = m.specific_heat;
    if (out.store.has_conductivity()) out.store.conductivity[i] = m.conductivity;
  }
  if (scene.box) {
    out.box = *scene.box;
  } else {
    Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(1.0);
    if (!out.store.empty()) {
      lo = hi = out.store.position(0);
      for (std::size_t i = 1; i < out.store.size(); ++i) {
        lo = lo.cwiseMin(out.store.position(i));
        hi = hi.cwiseMax(out.store.position(i));
      }
    }
    const double margin = scene.model.cutoff();
    out.box = Box::open(lo - Vec3::Constant(margin), hi + Vec3::Constant(margin));
  }
  return out;
}

std::size_t count_particles(const Scene& scene) {
  std::size_t total = 0;
  for (const Body& b : scene.bodies) {
    if (b.shape == BodyShape::sphere || b.shape == BodyShape::data) {
      ParticleStore probe;
      add_body(probe, b, scene.model.material_at(static_cast<std::size_t>(b.material_index)));
      total += probe.size();
    } else {
      LatticeSpec spec = lattice_of(b);
      spec.cells = b.cells;
      total += lattice_count(spec);
    }
  }
  return total;
}

Simulation build_simulation(const Scene& scene) {
  Built built = build_particles(scene);
  IntegratorSettings integrator = scene.integrator;
  if (scene.auto_heat_substeps) {
    const Simulation probe(built.store, built.box, scene.model, integrator, scene.neighbours, scene.path,
                           scene.environment);
    integrator.heat_substeps = probe.stability().heat_substeps_for(integrator.dt);
  }
  return Simulation(std::move(built.store), built.box, scene.model, integrator, scene.neighbours, scene.path,
                    scene.environment);
}

}  // namespace molten::scene
