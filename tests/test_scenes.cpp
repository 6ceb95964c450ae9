// The ready scenes: each parses, runs, and passes `validate`; heat_bar against
// the continuum; the heat ledger balances.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "scene/scene_builder.hpp"
#include "scene/scene_reader.hpp"
#include "scenes_dir.hpp"
#include "small_scenes.hpp"
#include "validate.hpp"

namespace molten {
namespace {

TEST(ReadyScenes, AllFourArePresent) {
  std::vector<std::string> names;
  for (const auto& p : testing::ready_scenes()) names.push_back(p.stem().string());
  EXPECT_EQ(names, (std::vector<std::string>{"beam_melt", "freeze_cycle", "heat_bar", "sheet_iron"}));
}

TEST(ReadyScenes, EachParsesAndRuns) {
  for (const auto& path : testing::ready_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene s = scene::read_scene_file(path.string());
    Simulation sim = scene::build_simulation(s);
    EXPECT_GT(sim.store().size(), 1000u);
    sim.run(20);
    EXPECT_EQ(sim.step_count(), 20);
  }
}

TEST(ReadyScenes, ValidatePassesOnEach) {
  for (const auto& path : testing::ready_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene s = scene::read_scene_file(path.string());
    std::FILE* sink = std::tmpfile();
    EXPECT_TRUE(validate_scene(s, {5, 1e-8}, sink));
    std::fclose(sink);
  }
}

// sum psi(t) - sum psi(0) equals the ledger's total to round-off.
void expect_ledger_balances(Simulation& sim, long steps) {
  const double before = sim.energies().thermal;
  sim.run(steps);
  const double after = sim.energies().thermal;
  const double booked = sim.ledger().total();
  EXPECT_GT(std::abs(booked), 1.0) << "heat should have flowed in";
  EXPECT_NEAR(after - before, booked, 1e-12 * std::max({std::abs(after), std::abs(before), 1.0}));
}

TEST(HeatLedger, BalancesOnHeatBar) {
  const scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  Simulation sim = scene::build_simulation(s);
  expect_ledger_balances(sim, 500);
  EXPECT_EQ(sim.ledger().names().at(2), "heater");
  EXPECT_GT(sim.ledger().energy().at(2), 0.0);
}

TEST(HeatLedger, BalancesWithEverySourceKind) {
  // Seed scaling on an open block (a conduction imbalance), dissipation, a hot
  // plate and a region source at once.
  scene::Scene s = scene::read_scene_text(testing::kEverySourceScene, "every_source.toml");
  Simulation sim = scene::build_simulation(s);
  expect_ledger_balances(sim, 300);
  const std::vector<double>& e = sim.ledger().energy();
  EXPECT_NE(e.at(0), 0.0);  // conduction imbalance of 1/n_i at the surfaces
  EXPECT_LT(e.at(1), 0.0);  // dissipation removes heat
  EXPECT_GT(e.at(2), 0.0);  // the plate is hotter than the block
  EXPECT_NEAR(e.at(3), 3.0 * sim.time(), 1e-9 * 3.0 * sim.time());  // the lamp's power, all of it
}

TEST(HeatBar, FollowsTheContinuumSolution) {
  // theta(x, t) = erfc(x / (2 sqrt(D t))) with D = k / (sigma m) for the
  // `dimension` scaling, x from the heated first layer. Layer means are
  // compared at t = 40, when the heat has gone about 13 r_o of the 28 r_o bar.
  const scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  Simulation sim = scene::build_simulation(s);
  sim.run(s.steps);
  const double D = s.model.material.conductivity / s.model.material.specific_heat;
  std::map<long, std::pair<double, int>> layers;  // layer index -> (sum theta, count)
  const double spacing = std::sqrt(2.0) / 2.0;
  for (std::size_t i = 0; i < sim.store().size(); ++i) {
    auto& l = layers[std::lround(sim.store().x[i] / spacing)];
    l.first += sim.store().psi[i] / (s.model.material.specific_heat * sim.store().mass[i]);
    l.second += 1;
  }
  double worst = 0.0;
  for (const auto& [k, l] : layers) {
    const double x = static_cast<double>(k) * spacing;
    if (x > 20.0) break;
    const double expected = std::erfc(x / (2.0 * std::sqrt(D * sim.time())));
    worst = std::max(worst, std::abs(l.first / l.second - expected));
  }
  EXPECT_LT(worst, 0.03) << "largest deviation of a layer's temperature, in units of the heater's";
}

}  // namespace
}  // namespace molten
