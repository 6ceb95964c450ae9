// The extended model against what it should reproduce: thermal expansion
// (6.15) sets a free block's size, a bar of two materials has the interface
// temperature of series conduction, a tensor K spreads a hot spot into the
// ellipse its discrete form predicts, and the smooth heat weight quiets the
// heat sum of a warm solid.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "core/analysis/heat_noise.hpp"
#include "core/lattice.hpp"
#include "core/simulation.hpp"
#include "kernels/dispatch.hpp"

namespace molten {
namespace {

// A free FCC block of 4^3 cells at spacing r_o.
ParticleStore block() {
  LatticeSpec spec;
  spec.cells = {4, 4, 4};
  ParticleStore store;
  add_lattice(store, spec);
  return store;
}

Box room_around(const ParticleStore& s) {
  Vec3 lo = s.position(0), hi = lo;
  for (std::size_t i = 1; i < s.size(); ++i) lo = lo.cwiseMin(s.position(i)), hi = hi.cwiseMax(s.position(i));
  return Box::open(lo - Vec3::Constant(4.0), hi + Vec3::Constant(4.0));
}

// `start` relaxed under drag at uniform psi (heat off, so psi stays put) until
// every particle is at rest. A block that rearranges takes a number of steps
// that depends on round-off, so the run goes on in chunks until it has settled.
ParticleStore relaxed(PairModel model, ParticleStore start, double psi) {
  for (double& p : start.psi) p = psi;
  for (std::size_t i = 0; i < start.size(); ++i) start.vx[i] = start.vy[i] = start.vz[i] = 0.0;
  IntegratorSettings integrator;
  integrator.dt = 0.01;
  integrator.heat = false;
  Environment environment;
  environment.body.drag = 2.0;
  const Box box = room_around(start);
  Simulation sim(std::move(start), box, model, integrator, {0.3, 0}, Path::parallel, environment);
  double speed = 0.0;
  for (int chunk = 0; chunk < 60; ++chunk) {
    sim.run(500);
    speed = 0.0;
    for (std::size_t i = 0; i < sim.store().size(); ++i) speed = std::max(speed, sim.store().velocity(i).norm());
    if (speed < 1e-10) break;
  }
  EXPECT_LT(speed, 1e-10) << "the block should have come to rest";
  return sim.store();
}

double gyration_radius(const ParticleStore& s) {
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) centre += s.position(i);
  centre /= static_cast<double>(s.size());
  double rg2 = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) rg2 += (s.position(i) - centre).squaredNorm();
  return std::sqrt(rg2 / static_cast<double>(s.size()));
}

// `s` with every position moved away from the centroid by the factor `scale`.
ParticleStore scaled_about_centre(ParticleStore s, double scale) {
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) centre += s.position(i);
  centre /= static_cast<double>(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 p = centre + scale * (s.position(i) - centre);
    s.x[i] = p[0], s.y[i] = p[1], s.z[i] = p[2];
  }
  return s;
}

// Mean length of the bonds shorter than `below`.
double bond_length(const ParticleStore& s, double below) {
  double sum = 0.0, count = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double r = (s.position(j) - s.position(i)).norm();
      if (r < below) sum += r, count += 1.0;
    }
  }
  return sum / count;
}

TEST(ThermalExpansion, FirstShellBlockTakesTheExpandedSpacing) {
  // The seed's first case: N_i is the first shell, so a block at uniform psi
  // rests with every bond at r_o (1 + alpha psi), eq. 6.15.
  PairModel model;
  model.material.r_b = 1.3;
  model.material.expansion = 0.004;
  for (double psi : {0.0, 3.0, 6.0, -3.0}) {
    EXPECT_NEAR(bond_length(relaxed(model, block(), psi), 1.2), 1.0 + 0.004 * psi, 1e-6) << "psi = " << psi;
  }
}

TEST(ThermalExpansion, ExtendedNeighbourhoodBlockIsCompressedAndContractsAsItCools) {
  // The seed's second case: r_b = 1.6 r_o takes in FCC's second shell (at
  // sqrt(2) r_o, weight 0.23), whose attraction compresses the block: it
  // rearranges into a denser cluster with bonds below r_o.
  PairModel model;
  model.material.r_b = 1.6;
  const ParticleStore cold = relaxed(model, block(), 0.0);
  EXPECT_LT(bond_length(cold, 1.2), 0.95);
  // Without expansion the resting shape does not depend on psi: e_ij scales
  // the whole pair potential, so a cold rest state is a warm one too.
  const ParticleStore warm_same = relaxed(model, cold, 6.0);
  EXPECT_NEAR(gyration_radius(warm_same) / gyration_radius(cold), 1.0, 1e-9);
  // With expansion every length of every pair scales by 1 + alpha psi, so the
  // cold rest state scaled by 1.024 is a warm rest state: relaxed at psi = 6
  // it stays where it is.
  model.material.expansion = 0.004;
  const ParticleStore scaled = scaled_about_centre(cold, 1.024);
  EXPECT_NEAR(gyration_radius(relaxed(model, scaled, 6.0)) / gyration_radius(cold), 1.024, 1e-6);
  // Warmed from the cold state itself, the block grows to that size. The
  // dense cluster has nearby rest states, and which one the expansion ends in
  // depends on round-off (the kernels for one material and for expansion sum
  // a row in different orders): within 0.1 %, not exactly.
  const ParticleStore warm = relaxed(model, cold, 6.0);
  EXPECT_NEAR(gyration_radius(warm) / gyration_radius(cold), 1.024, 1e-3);
  // Cooling contracts it again. The dense cluster has nearby rest states, and
  // the contraction may end in another of them: back within 0.1 %, not exactly.
  const ParticleStore cooled = relaxed(model, warm, 0.0);
  EXPECT_NEAR(gyration_radius(cooled) / gyration_radius(cold), 1.0, 1e-3);
  EXPECT_LT(gyration_radius(cooled), gyration_radius(warm) / 1.02);
}

TEST(SeriesConduction, TwoMaterialBarHasTheSeriesInterfaceTemperature) {
  // A bar along x, periodic across it, first shell only, of material A (k = 1)
  // then B (k = 4); its end layers are held at 1 and 0. The bonds couple
  // adjacent layers only, and k_AB is the harmonic mean, i.e. the two half-bonds
  // in series, so the steady profile is linear in each part with the flux k dT/dx
  // continuous, and the interface sits at the series value.
  LatticeSpec spec;
  spec.cells = {16, 2, 2};
  PairModel model;
  model.material.r_b = 1.3;
  model.heat_scaling = HeatScaling::dimension;
  Material b = model.material;
  b.conductivity = 4.0;
  model.other_materials.push_back(b);
  ParticleStore store(OptionalColumns{false, true});
  add_lattice(store, spec);
  const Box box = lattice_box(spec);
  const Box bar(box.lo(), box.hi(), {false, true, true});
  const double layer = std::sqrt(2.0) / 2.0;  // FCC (100) layers are a/2 apart
  const double interface = 16 * layer - 0.5 * layer;  // between layer 15 and 16 (of 32)
  std::vector<int> layer_of(store.size());
  for (std::size_t i = 0; i < store.size(); ++i) {
    layer_of[i] = static_cast<int>(std::lround((store.x[i] - box.lo()[0]) / layer));
    store.material[i] = store.x[i] > interface ? 1 : 0;
    store.conductivity[i] = store.material[i] == 1 ? 4.0 : 1.0;
  }
  const int last = 31;
  NeighbourList list(model.cutoff(), {0.0, 0});
  list.build(store, bar);
  const ParallelPairKernel kernel(model);
  const KernelFeatures f = select_features(model, {false, true, false}, false, true);
  ASSERT_EQ(f.conduction, Conduction::per_particle);
  const double dt = 0.02;
  for (int step = 0; step < 40000; ++step) {
    for (std::size_t i = 0; i < store.size(); ++i) {
      if (layer_of[i] == 0) store.psi[i] = 1.0;
      if (layer_of[i] == last) store.psi[i] = 0.0;
    }
    kernel(f, bar, list, store);
    for (std::size_t i = 0; i < store.size(); ++i) store.psi[i] += dt * store.heat_rate[i];
  }
  // Layer temperatures, and the series prediction: the resistances from each end
  // to the interface are (distance) / k, counted in bond lengths along x.
  std::vector<double> t(last + 1, 0.0), count(last + 1, 0.0);
  for (std::size_t i = 0; i < store.size(); ++i) t[layer_of[i]] += store.psi[i], count[layer_of[i]] += 1.0;
  for (int l = 0; l <= last; ++l) t[l] /= count[l];
  const double la = 15.5, lb = 15.5, ka = 1.0, kb = 4.0;
  const double expected = (ka / la * 1.0 + kb / lb * 0.0) / (ka / la + kb / lb);
  // Each part's linear profile, extrapolated half a layer to the interface.
  const double from_a = t[15] + 0.5 * (t[15] - t[14]);
  const double from_b = t[16] - 0.5 * (t[17] - t[16]);
  EXPECT_NEAR(from_a, expected, 1e-6);
  EXPECT_NEAR(from_b, expected, 1e-6);
  // Flux continuity: the gradients stand in the ratio k_B / k_A.
  EXPECT_NEAR((t[14] - t[5]) / (t[26] - t[17]), kb / ka, 1e-5);
}

// Second moments of the excess temperature of a hot spot about its centre.
Eigen::Matrix3d spread(const ParticleStore& s, const Box& box, const Vec3& centre) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 d = box.minimum_image(s.position(i) - centre);
    const double excess = s.psi[i] - 1.0;
    m += excess * d * d.transpose();
    total += excess;
  }
  return m / total;
}

TEST(TensorConduction, HotSpotSpreadsAsTheDiscreteTensorPredicts) {
  // k_ij = d^T K d / r^2 on FCC's first shell gives, to second order in the
  // spacing, an effective conductivity K_eff = (M4 : K) / 4 with M4 the shell's
  // fourth moment: K_eff,aa = (K_aa + tr K) / 4, K_eff,ab = K_ab / 2
  // (docs/model.md). On a perfect lattice the spot's covariance grows exactly
  // as 2 K_eff t (each shell is symmetric, so the second moment's rate is the
  // shell sum itself), as long as its tails stay clear of the periodic edges.
  const double angle = std::numbers::pi / 6.0;
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d rot;
  rot << c, -s, 0, s, c, 0, 0, 0, 1;
  const Eigen::Matrix3d K = rot * Eigen::Vector3d(4.0, 1.0, 1.0).asDiagonal() * rot.transpose();
  Eigen::Matrix3d k_eff;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) k_eff(a, b) = a == b ? (K(a, a) + K.trace()) / 4.0 : K(a, b) / 2.0;
  }

  LatticeSpec spec;
  spec.cells = {18, 18, 18};
  ParticleStore store;
  add_lattice(store, spec);
  const Box box = lattice_box(spec);
  const Vec3 centre = box.lo() + 0.5 * box.lengths();
  for (std::size_t i = 0; i < store.size(); ++i) {
    const double r2 = box.minimum_image(store.position(i) - centre).squaredNorm();
    store.psi[i] = 1.0 + std::exp(-r2 / (2.0 * 1.5 * 1.5));
  }
  PairModel model;
  model.material.r_b = 1.3;
  model.heat_scaling = HeatScaling::dimension;
  model.material.conductivity_tensor = ConductivityTensor{K(0, 0), K(1, 1), K(2, 2), K(0, 1), K(0, 2), K(1, 2)};
  IntegratorSettings integrator;
  integrator.dt = 0.01;
  integrator.mechanics = false;
  Simulation sim(store, box, model, integrator);
  const Eigen::Matrix3d before = spread(sim.store(), box, centre);
  sim.run(100);
  const Eigen::Matrix3d growth = (spread(sim.store(), box, centre) - before) / (2.0 * 1.0);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(growth(a, b), k_eff(a, b), 1e-4 * k_eff.norm()) << a << ", " << b;
  }
  // The ellipse's long axis: K's is at 30 degrees; the discrete form turns it
  // towards the lattice's own anisotropy, to the angle K_eff predicts.
  const double measured = 0.5 * std::atan2(2.0 * growth(0, 1), growth(0, 0) - growth(1, 1));
  const double predicted = 0.5 * std::atan2(2.0 * k_eff(0, 1), k_eff(0, 0) - k_eff(1, 1));
  EXPECT_NEAR(measured, predicted, 1e-4);
  EXPECT_GT(predicted, angle);
}

TEST(HeatWeight, SmoothSumIsQuieterInAWarmSolid) {
  // The seed's N_i = {r < r_b} at r_b = sqrt(3) r_o puts FCC's third shell on
  // the cutoff: thermal motion moves particles across it and n_i jumps.
  analysis::HeatNoiseSettings settings;
  settings.cells = 5;
  settings.samples = 4;
  settings.displacement = 0.06;
  const analysis::HeatNoise noise = analysis::measure_heat_noise(settings);
  EXPECT_GT(noise.full.n_std, 1.0) << "n_i should wander by whole neighbours";
  EXPECT_LT(noise.smooth.n_std, 0.5 * noise.full.n_std);
  EXPECT_LT(noise.smooth.rate_noise, 0.7 * noise.full.rate_noise);
  // With r_b = 1.3 r_o the cutoff sits between shells: N_i holds still and
  // what noise is left comes from the bond lengths alone.
  settings.r_b = 1.3;
  const analysis::HeatNoise first_shell = analysis::measure_heat_noise(settings);
  EXPECT_LT(first_shell.full.n_std, 0.1);
  EXPECT_LT(first_shell.full.rate_noise, 0.5 * noise.full.rate_noise);
}

}  // namespace
}  // namespace molten
