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

void add_body(ParticleStore& store, const Body& b, double r_o, double specific_heat) {
  if (b.shape == BodyShape::data) {
    const io::LammpsData data = io::read_lammps_data(b.file);
    for (std::size_t i = 0; i < data.store.size(); ++i) {
      const double m = data.store.mass[i];
      const double psi = b.temperature ? *b.temperature * specific_heat * m : b.psi;
      store.add({data.store.position(i), data.store.velocity(i), m, psi, 0});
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
      if ((p - b.centre).norm() <= b.radius) store.add({p, b.velocity, b.mass, b.psi, 0});
    }
    return;
  }
  spec.cells = b.cells;
  spec.origin = b.origin;
  add_lattice(store, spec);
  for (std::size_t i = first; i < store.size(); ++i) {
    store.vx[i] = b.velocity[0], store.vy[i] = b.velocity[1], store.vz[i] = b.velocity[2];
  }
}

}  // namespace

Built build_particles(const Scene& scene) {
  Built out;
  for (const Body& b : scene.bodies) add_body(out.store, b, scene.model.material.r_o, scene.model.material.specific_heat);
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
      add_body(probe, b, scene.model.material.r_o, scene.model.material.specific_heat);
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
