// The data behind docs/model.md's figures, as CSV on stdout; plotted by
// docs/figures/make_figures.py.
//
//   molten_figure_data potentials   U(r) of the seed's Figure 6.2 family (m = 2, n = 4,
//                                   r_o = 1, r_a = r_o, r_b = sqrt(3) r_o, e = 1..14)
//   molten_figure_data heat_decay   amplitude of a cosine temperature mode against time:
//                                   the particle model (seed and dimension scalings, FCC
//                                   and the hexagonal sheet) and the spectral continuum

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/analysis/spectral_heat.hpp"
#include "core/lattice.hpp"
#include "core/simulation.hpp"
#include "kernels/pair_formulas.hpp"

namespace {

using namespace molten;

void potentials() {
  const pair::Constants c = pair::Constants::from(PairModel{});
  std::printf("r");
  for (int e = 1; e <= 14; ++e) std::printf(",e%d", e);
  std::printf("\n");
  for (double r = 0.75; r <= 1.9 + 1e-9; r += 0.005) {
    std::printf("%.4f", r);
    for (int k = 1; k <= 14; ++k) {
      const double e = k;  // pair_terms takes the depth in the type of r^2
      const double u = r * r < c.geometry.cutoff2
                           ? pair::pair_terms<Exponents::m2n4, WeightKind::cubic>(r * r, e, c.geometry, c).energy
                           : 0.0;
      std::printf(",%.6f", u);
    }
    std::printf("\n");
  }
}

// Amplitude of cos(q x) in theta over the particles.
double amplitude(const ParticleStore& s, double q) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double c = std::cos(q * s.x[i]);
    num += s.psi[i] * c;
    den += c * c;
  }
  return num / den;
}

void heat_decay() {
  struct Case {
    const char* name;
    LatticeKind lattice;
    std::array<int, 3> cells;
    HeatScaling scaling;
  };
  const Case cases[] = {{"fcc_seed", LatticeKind::fcc, {12, 3, 3}, HeatScaling::seed},
                        {"fcc_dimension", LatticeKind::fcc, {12, 3, 3}, HeatScaling::dimension},
                        {"sheet_seed", LatticeKind::hex_sheet, {16, 2, 1}, HeatScaling::seed}};
  std::printf("case,time,particles,continuum\n");
  for (const Case& c : cases) {
    LatticeSpec spec;
    spec.kind = c.lattice;
    spec.cells = c.cells;
    ParticleStore store;
    add_lattice(store, spec);
    const Box box = lattice_box(spec);
    const double L = box.lengths()[0];
    const double q = 2.0 * std::numbers::pi / L;
    for (std::size_t i = 0; i < store.size(); ++i) store.psi[i] = 1.0 + 0.1 * std::cos(q * store.x[i]);
    PairModel model;
    model.material.r_b = 1.3;
    model.heat_scaling = c.scaling;
    model.dimension = c.lattice == LatticeKind::hex_sheet ? 2 : 3;
    IntegratorSettings integrator;
    integrator.dt = 0.02;
    integrator.mechanics = false;
    Simulation sim(store, box, model, integrator);
    // The continuum reference: the same mode under d theta/dt = k lap(theta), solved spectrally.
    const int dimension = model.dimension;
    analysis::SpectralHeat spectral(analysis::Grid::over(box, {32, 4, dimension == 2 ? 1 : 4}, dimension), 1.0);
    spectral.set([](const Vec3& s) { return 1.0 + 0.1 * std::cos(2.0 * std::numbers::pi * s[0]); });
    const auto spectral_amplitude = [&] {
      const analysis::Grid& g = spectral.grid();
      double num = 0.0, den = 0.0;
      for (int i = 0; i < g.n[0]; ++i) {
        const double cq = std::cos(2.0 * std::numbers::pi * i / g.n[0]);
        num += spectral.field()[g.index(i, 0, 0)] * cq;
        den += cq * cq;
      }
      return num / den;
    };
    const long steps_per_sample = 25;
    for (int k = 0; k <= 40; ++k) {
      std::printf("%s,%.3f,%.6e,%.6e\n", c.name, sim.time(), amplitude(sim.store(), q), spectral_amplitude());
      sim.run(steps_per_sample);
      spectral.advance(steps_per_sample * integrator.dt);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "potentials") {
    potentials();
  } else if (what == "heat_decay") {
    heat_decay();
  } else {
    std::fprintf(stderr, "usage: molten_figure_data potentials|heat_decay\n");
    return 2;
  }
  return 0;
}
