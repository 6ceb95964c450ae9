// Presets and precision in scene files (core/scene/presets.hpp): the keys, their
// conflicts, and what applying a preset does to dt, step counts and outputs.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/runner.hpp"
#include "core/scene/presets.hpp"
#include "core/scene/scene_builder.hpp"
#include "core/scene/scene_reader.hpp"
#include "scene_errors.hpp"
#include "scenes_dir.hpp"

namespace molten::scene {
namespace {

constexpr const char* kBlock = R"(
name = "block"
[[material]]
name = "solid"
conductivity = 0.5
[[body]]
shape = "block"
cells = [3, 3, 3]
jitter = 0.02
psi = 1.0
[output]
thermo_every = 100
frames_every = 500
)";

std::string with_run(const std::string& run) { return std::string(kBlock) + "[run]\n" + run; }

using molten::testing::errors_of;

TEST(Presets, SceneKeysAreRead) {
  EXPECT_EQ(read_scene_text(with_run("preset = \"draft\"\n"), "t").preset, Preset::draft);
  EXPECT_EQ(read_scene_text(with_run("preset = \"accurate\"\n"), "t").preset, Preset::accurate);
  EXPECT_FALSE(read_scene_text(with_run("dt = 0.01\n"), "t").preset.has_value());
  EXPECT_EQ(read_scene_text(with_run("precision = \"mixed\"\n"), "t").integrator.precision, Precision::mixed);
  EXPECT_EQ(read_scene_text(with_run("precision = \"double\"\n"), "t").integrator.precision, Precision::fp64);
}

TEST(Presets, ConflictsAndBadValuesNameTheKeyAndLine) {
  for (const char* key : {"dt = 0.01", "precision = \"double\""}) {
    const std::vector<Diagnostic> d = errors_of(with_run(std::string("preset = \"draft\"\n") + key + "\n"));
    ASSERT_EQ(d.size(), 1u) << key;
    EXPECT_EQ(d[0].key, std::string("run.") + std::string(key).substr(0, std::string(key).find(' ')));
    EXPECT_GT(d[0].line, 0);
    EXPECT_NE(d[0].hint.find("not both"), std::string::npos);
  }
  const std::vector<Diagnostic> unknown = errors_of(with_run("preset = \"fast\"\n"));
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0].key, "run.preset");
  const std::vector<Diagnostic> substeps = errors_of(with_run("preset = \"draft\"\n") + "[heat]\nsubsteps = 2\n");
  ASSERT_EQ(substeps.size(), 1u);
  EXPECT_EQ(substeps[0].key, "run.preset");
}

TEST(Presets, MixedPrecisionIsRefusedWhereItIsNotCompiled) {
  const std::string two = std::string(kBlock) + "[[material]]\nname = \"other\"\ne_o = 2.0\n[run]\nprecision = \"mixed\"\n";
  const std::vector<Diagnostic> d = errors_of(two);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "run.precision");
}

TEST(Presets, ApplyingSetsDtFromTheEstimateAndKeepsTimes) {
  Scene s = read_scene_text(with_run("dt = 0.004\nsteps = 5000\n"), "t");
  const double limit = build_simulation(s).stability().dt_mechanics;
  ASSERT_TRUE(std::isfinite(limit));
  for (const Preset p : {Preset::draft, Preset::balanced, Preset::accurate}) {
    SCOPED_TRACE(to_string(p));
    Scene r = s;
    r.preset = p;
    r = resolved(r);
    const Numerics n = numerics_of(p);
    // Three significant digits, rounded down, of the fraction times the estimate.
    EXPECT_LE(r.integrator.dt, n.dt_fraction * limit);
    EXPECT_GT(r.integrator.dt, 0.99 * n.dt_fraction * limit);
    EXPECT_NEAR(r.integrator.dt * 1000.0 / std::pow(10.0, std::floor(std::log10(r.integrator.dt)) + 1.0),
                std::round(r.integrator.dt * 1000.0 / std::pow(10.0, std::floor(std::log10(r.integrator.dt)) + 1.0)),
                1e-6);
    // The simulated duration and the time between outputs stay as the scene has them, within a step.
    EXPECT_NEAR(static_cast<double>(r.steps) * r.integrator.dt, 5000 * 0.004, r.integrator.dt);
    EXPECT_NEAR(static_cast<double>(r.outputs.thermo_every) * r.integrator.dt, 100 * 0.004, r.integrator.dt);
    EXPECT_NEAR(static_cast<double>(r.outputs.frames_every) * r.integrator.dt, 500 * 0.004, r.integrator.dt);
    EXPECT_EQ(r.integrator.precision, n.precision);
    EXPECT_TRUE(r.auto_heat_substeps);
    EXPECT_FALSE(r.preset.has_value());
    // Deterministic: resolving again (as a resumed run does) gives the same dt.
    Scene again = s;
    again.preset = p;
    EXPECT_EQ(resolved(again).integrator.dt, r.integrator.dt);
  }
  // Draft is coarser than balanced, which is coarser than accurate.
  EXPECT_GT(numerics_of(Preset::draft).dt_fraction, numerics_of(Preset::balanced).dt_fraction);
  EXPECT_GT(numerics_of(Preset::balanced).dt_fraction, numerics_of(Preset::accurate).dt_fraction);
}

TEST(Presets, MixedKnobFallsBackToDoubleWhereItDoesNotCover) {
  Scene one = read_scene_text(kBlock, "t");
  apply_numerics(one, {0.3, Precision::mixed, true});
  EXPECT_EQ(one.integrator.precision, Precision::mixed);
  Scene two = read_scene_text(std::string(kBlock) + "[[material]]\nname = \"other\"\ne_o = 2.0\n", "t");
  apply_numerics(two, {0.3, Precision::mixed, true});
  EXPECT_EQ(two.integrator.precision, Precision::fp64);
}

TEST(Presets, CommandLineOverrides) {
  Scene s = read_scene_text(with_run("dt = 0.004\n"), "t");
  RunOptions o;
  o.preset = Preset::accurate;
  o.precision = Precision::mixed;
  apply_overrides(s, o);
  EXPECT_EQ(s.preset, Preset::accurate);
  EXPECT_EQ(s.integrator.precision, Precision::mixed);
  Scene two = read_scene_text(std::string(kBlock) + "[[material]]\nname = \"other\"\ne_o = 2.0\n", "two.toml");
  try {
    apply_overrides(two, o);
    FAIL() << "mixed precision was accepted for two materials";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--precision mixed"), std::string::npos) << e.what();
  }
}

TEST(Presets, EveryReadySceneRunsUnderEveryPreset) {
  for (const std::filesystem::path& file : molten::testing::ready_scenes()) {
    for (const Preset p : {Preset::draft, Preset::balanced, Preset::accurate}) {
      SCOPED_TRACE(file.string() + " " + to_string(p));
      Scene s = read_scene_file(file.string());
      s.preset = p;
      Simulation sim = build_simulation(resolved(s));
      sim.run(20);
      EXPECT_EQ(sim.step_count(), 20);
    }
  }
}

}  // namespace
}  // namespace molten::scene
