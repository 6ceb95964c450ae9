// The TOML scene reader: every validation error names the key, line and column
// with a useful hint, all errors of a file come out together, a minimal scene
// gets the defaults docs/scene-format.md states, and every ready scene parses.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/builtin_scenes.hpp"
#include "core/scene/scene_builder.hpp"
#include "core/scene/scene_reader.hpp"
#include "scene_errors.hpp"
#include "scenes_dir.hpp"

namespace molten::scene {
namespace {

namespace fs = std::filesystem;
using molten::testing::ready_scenes;
using molten::testing::scenes_dir;

using molten::testing::errors_of;

// The one diagnostic of a scene with exactly one error.
Diagnostic only_error(std::string_view text) {
  const std::vector<Diagnostic> d = errors_of(text);
  if (d.size() != 1) {
    std::string all;
    for (const Diagnostic& x : d) all += x.format() + "\n";
    ADD_FAILURE() << "expected one diagnostic, got " << d.size() << ":\n" << all;
    return d.empty() ? Diagnostic{} : d.front();
  }
  return d.front();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void expect_at(const Diagnostic& d, const std::string& key, long line, long column) {
  EXPECT_EQ(d.file, "test.toml");
  EXPECT_EQ(d.key, key) << d.format();
  EXPECT_EQ(d.line, line) << d.format();
  EXPECT_EQ(d.column, column) << d.format();
}

// ---- Errors, one per rule -------------------------------------------------

TEST(SceneReaderErrors, UnknownKeyGetsDidYouMeanHint) {
  const Diagnostic d = only_error(R"([[body]]
[forces]
gravty = [0.0, 0.0, -1.0]
)");
  expect_at(d, "forces.gravty", 3, 1);
  EXPECT_EQ(d.message, "unknown key");
  EXPECT_EQ(d.hint, "did you mean 'gravity'?");
  EXPECT_EQ(d.format(), "test.toml:3:1: key 'forces.gravty': unknown key (did you mean 'gravity'?)");
}

TEST(SceneReaderErrors, UnknownKeyWithNothingCloseSaysWhereTheKeysAreListed) {
  const Diagnostic d = only_error(R"([[body]]
colour = "red"
)");
  expect_at(d, "body[0].colour", 2, 1);
  EXPECT_TRUE(contains(d.hint, "docs/scene-format.md")) << d.hint;
}

TEST(SceneReaderErrors, UnknownTopLevelTable) {
  const Diagnostic d = only_error(R"([[body]]
[force]
drag = 0.1
)");
  expect_at(d, "force", 2, 2);  // the name inside the brackets
  EXPECT_EQ(d.hint, "did you mean 'forces'?");
}

TEST(SceneReaderErrors, StringWhereANumberIsExpected) {
  const Diagnostic d = only_error(R"([[body]]
[run]
dt = "fast"
)");
  expect_at(d, "run.dt", 3, 6);
  EXPECT_EQ(d.message, "expected a number > 0, found a string");
}

TEST(SceneReaderErrors, DecimalWhereAWholeNumberIsExpected) {
  const Diagnostic d = only_error(R"([[body]]
[run]
steps = 1e4
)");
  expect_at(d, "run.steps", 3, 9);
  EXPECT_EQ(d.message, "expected a whole number");
  EXPECT_TRUE(contains(d.hint, "without a decimal point")) << d.hint;
}

TEST(SceneReaderErrors, ExponentsNeedMBelowN) {
  const Diagnostic d = only_error(R"([[material]]
m = 4
n = 4
[[body]]
)");
  expect_at(d, "material[0].n", 3, 5);
  EXPECT_TRUE(contains(d.message, "m < n")) << d.message;
  EXPECT_TRUE(contains(d.hint, "m = 2, n = 4")) << d.hint;
}

TEST(SceneReaderErrors, WeightRadiiNeedRbAboveRa) {
  const Diagnostic d = only_error(R"([[material]]
r_a = 1.5
r_b = 1.5
[[body]]
)");
  expect_at(d, "material[0].r_b", 3, 7);
  EXPECT_TRUE(contains(d.message, "r_b must exceed r_a")) << d.message;
  EXPECT_TRUE(contains(d.hint, "sqrt(3) r_o")) << d.hint;
}

TEST(SceneReaderErrors, SharpCutoffDoesNotNeedTheWeightRadii) {
  // With weight = "none" r_a and r_b are unused, so their order does not matter.
  EXPECT_NO_THROW(read_scene_text(R"([[material]]
weight = "none"
r_a = 1.5
r_b = 1.2
r_c = 2.5
[[body]]
)",
                                  "test.toml"));
}

TEST(SceneReaderErrors, NegativeMass) {
  const Diagnostic d = only_error(R"([[body]]
mass = -1.0
)");
  expect_at(d, "body[0].mass", 2, 8);
  EXPECT_EQ(d.message, "value -1 is out of range");
  EXPECT_EQ(d.hint, "expected a number > 0");
}

TEST(SceneReaderErrors, TimeStepMustBePositive) {
  for (const char* dt : {"0.0", "-0.01"}) {
    const Diagnostic d = only_error(std::string("[[body]]\n[run]\ndt = ") + dt + "\n");
    expect_at(d, "run.dt", 3, 6);
    EXPECT_TRUE(contains(d.message, "is out of range")) << d.message;
    EXPECT_EQ(d.hint, "expected a number > 0");
  }
}

TEST(SceneReaderErrors, PsiAtTheValidityLimit) {
  // h e_o = 6 here; the model holds only for psi < h e_o (eq. 6.13).
  const Diagnostic d = only_error(R"([[material]]
h = 6.0
[[body]]
psi = 6.0
)");
  expect_at(d, "body[0].psi", 4, 7);
  EXPECT_TRUE(contains(d.message, "at or above h e_o")) << d.message;
  EXPECT_TRUE(contains(d.hint, "6.13")) << d.hint;
}

TEST(SceneReaderErrors, TemperatureAboveTheValidityLimitIsNamedAsTemperature) {
  // psi = sigma m T = 1 * 2 * 7 = 14 >= h e_o = 12.
  const Diagnostic d = only_error(R"([[body]]
mass = 2.0
temperature = 7.0
)");
  expect_at(d, "body[0].temperature", 3, 15);
  EXPECT_TRUE(contains(d.message, "psi = 14")) << d.message;
}

TEST(SceneReaderErrors, TemperatureAndPsiBoth) {
  const Diagnostic d = only_error(R"([[body]]
psi = 1.0
temperature = 1.0
)");
  expect_at(d, "body[0].temperature", 3, 15);
  EXPECT_EQ(d.message, "give psi or temperature, not both");
}

TEST(SceneReaderErrors, UnknownChoiceValueGetsDidYouMeanHint) {
  const Diagnostic d = only_error(R"([[body]]
lattice = "bcc"
)");
  expect_at(d, "body[0].lattice", 2, 11);
  EXPECT_EQ(d.message, R"("bcc" is not one of "fcc", "hcp")");
  EXPECT_EQ(d.hint, R"(did you mean "fcc"?)");
}

TEST(SceneReaderErrors, UnknownHeatSubstepsWord) {
  const Diagnostic d = only_error(R"([[body]]
[heat]
substeps = "automatic"
)");
  expect_at(d, "heat.substeps", 3, 12);
  EXPECT_EQ(d.message, R"("automatic" is not one of "auto")");
}

TEST(SceneReaderErrors, VelocityAndPathBoth) {
  const Diagnostic d = only_error(R"([[body]]
[[object]]
shape = "sphere"
velocity = [1.0, 0.0, 0.0]
path = [[0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]]
)");
  expect_at(d, "object[0].path", 5, 8);
  EXPECT_EQ(d.message, "give velocity or path, not both");
}

TEST(SceneReaderErrors, PathTimesMustIncrease) {
  const Diagnostic d = only_error(R"([[body]]
[[object]]
shape = "sphere"
path = [[0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
)");
  expect_at(d, "object[0].path", 4, 8);
  EXPECT_EQ(d.message, "path times must increase strictly");
}

TEST(SceneReaderErrors, ScheduleTimesMustIncrease) {
  const Diagnostic d = only_error(R"([[body]]
[[object]]
[object.heat]
temperature = [[0.0, 1.0], [5.0, 2.0], [5.0, 3.0]]
)");
  expect_at(d, "object[0].heat.temperature", 4, 15);
  EXPECT_EQ(d.message, "schedule times must increase strictly");
  EXPECT_TRUE(contains(d.hint, "sort")) << d.hint;
}

TEST(SceneReaderErrors, ScheduleRowsNeedTwoNumbers) {
  const Diagnostic d = only_error(R"([[body]]
[[object]]
[object.heat]
temperature = [[0.0, 1.0, 2.0]]
)");
  expect_at(d, "object[0].heat.temperature", 4, 15);
  EXPECT_EQ(d.message, "expected a list of rows of 2 numbers");
}

TEST(SceneReaderErrors, StepsAndDurationBoth) {
  const Diagnostic d = only_error(R"([[body]]
[run]
steps = 100
duration = 10.0
)");
  expect_at(d, "run.duration", 4, 12);
  EXPECT_EQ(d.message, "give steps or duration, not both");
}

TEST(SceneReaderErrors, DurationOfTooManySteps) {
  const Diagnostic d = only_error(R"([[body]]
[run]
dt = 1e-300
duration = 1e300
)");
  expect_at(d, "run.duration", 4, 12);
  EXPECT_EQ(d.message, "duration / dt is more than 2^50 steps");
}

TEST(SceneReaderErrors, BoxNeedsHiAboveLo) {
  const Diagnostic d = only_error(R"([[body]]
[box]
lo = [0.0, 0.0, 0.0]
hi = [10.0, 0.0, 10.0]
)");
  expect_at(d, "box.hi", 4, 6);
  EXPECT_EQ(d.message, "every edge of the box needs hi > lo");
}

TEST(SceneReaderErrors, SecondMaterialWithOtherExponents) {
  const Diagnostic d = only_error(R"([[material]]
name = "wax"
[[material]]
name = "steel"
m = 3
n = 6
[[body]]
)");
  expect_at(d, "material[1].m", 5, 5);
  EXPECT_EQ(d.message, "every material needs the first one's exponents m, n");
}

TEST(SceneReaderErrors, ConductivityTensorNotSymmetric) {
  const Diagnostic d = only_error(R"([[material]]
conductivity_tensor = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]
[[body]]
)");
  expect_at(d, "material[0].conductivity_tensor", 2, 23);
  EXPECT_TRUE(contains(d.message, "symmetric")) << d.message;
}

TEST(SceneReaderErrors, ExpansionTooLarge) {
  const Diagnostic d = only_error(R"([[material]]
expansion = 0.1
[[body]]
)");
  expect_at(d, "material[0].expansion", 2, 13);
  EXPECT_TRUE(contains(d.message, "exceeds 0.5")) << d.message;
}

TEST(SceneReader, TwoMaterials) {
  const scene::Scene s = scene::read_scene_text(R"([[material]]
name = "wax"
conductivity = 0.5
[[material]]
name = "steel"
e_o = 4.0
r_o = 1.2
r_a = 1.2
r_b = 2.0
conductivity = 2.0
specific_heat = 3.0
expansion = 0.001
[[body]]
material = "wax"
[[body]]
material = "steel"
origin = [10, 0, 0]
)", "two.toml");
  ASSERT_EQ(s.model.material_count(), 2u);
  EXPECT_EQ(s.bodies[0].material_index, 0);
  EXPECT_EQ(s.bodies[1].material_index, 1);
  EXPECT_DOUBLE_EQ(s.model.material_at(1).e_o, 4.0);
  EXPECT_TRUE(s.model.mixed_pairs());
  const scene::Built built = scene::build_particles(s);
  ASSERT_TRUE(built.store.has_conductivity());
  ASSERT_TRUE(built.store.has_specific_heat());
  for (std::size_t i = 0; i < built.store.size(); ++i) {
    const bool steel = built.store.material[i] == 1;
    EXPECT_EQ(built.store.conductivity[i], steel ? 2.0 : 0.5);
    EXPECT_EQ(built.store.specific_heat[i], steel ? 3.0 : 1.0);
    EXPECT_EQ(steel, built.store.x[i] >= 10.0);
  }
}

TEST(SceneReaderErrors, BodyNamingAnotherMaterial) {
  const Diagnostic d = only_error(R"([[material]]
name = "wax"
[[body]]
material = "steel"
)");
  expect_at(d, "body[0].material", 4, 12);
  EXPECT_TRUE(contains(d.hint, "[[material]]")) << d.hint;
}

TEST(SceneReaderErrors, NoBody) {
  const Diagnostic d = only_error(R"(name = "empty"
[run]
steps = 10
)");
  expect_at(d, "body", 1, 1);  // no [[body]] to point at: the file's start
  EXPECT_EQ(d.message, "the scene has no particles");
  EXPECT_EQ(d.hint, "add a [[body]] table");
}

TEST(SceneReaderErrors, InvalidTomlNamesTheLineOfTheSyntaxError) {
  const Diagnostic d = only_error(R"([[body]]
[run]
dt = 0.01
steps = = 10
)");
  EXPECT_EQ(d.file, "test.toml");
  EXPECT_EQ(d.line, 4);
  EXPECT_GT(d.column, 0);
  EXPECT_EQ(d.key, "");
  EXPECT_EQ(d.hint, "the file is not valid TOML");
}

TEST(SceneReaderErrors, NothingToIntegrate) {
  const Diagnostic d = only_error(R"([[material]]
conductivity = 0.0
[[body]]
[run]
mechanics = false
)");
  EXPECT_EQ(d.key, "run");
  EXPECT_EQ(d.line, 4);
}

TEST(SceneReaderErrors, SeveralErrorsAreReportedTogether) {
  const std::vector<Diagnostic> d = errors_of(R"([[body]]
mass = -1.0
lattice = "bcc"
[forces]
gravty = [0.0, 0.0, -1.0]
[run]
dt = 0.0
)");
  // In the order the reader checks them: a body's lattice before its mass.
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].key, "body[0].lattice");
  EXPECT_EQ(d[1].key, "body[0].mass");
  EXPECT_EQ(d[2].key, "forces.gravty");
  EXPECT_EQ(d[3].key, "run.dt");
  EXPECT_EQ(d[3].line, 7);
  // what() lists every diagnostic, one per line.
  try {
    read_scene_text("[[body]]\nmass = -1.0\n[run]\ndt = 0.0\n", "test.toml");
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.toml:2:8: key 'body[0].mass': value -1 is out of range (expected a number > 0)\n"
              "test.toml:4:6: key 'run.dt': value 0 is out of range (expected a number > 0)");
  }
}

TEST(SceneReaderErrors, MissingFileIsASceneError) {
  EXPECT_THROW(read_scene_file((scenes_dir() / "no-such-scene.toml").string()), SceneError);
}

// ---- Accepted scenes --------------------------------------------------------

TEST(SceneReader, MinimalSceneGetsTheDocumentedDefaults) {
  const Scene s = read_scene_text("[[body]]\n", "test.toml");
  EXPECT_EQ(s.file, "test.toml");
  EXPECT_EQ(s.name, "scene");
  EXPECT_EQ(s.material_names, std::vector<std::string>{"material"});
  const Material& m = s.model.material;
  EXPECT_EQ(m.e_o, 1.0);
  EXPECT_EQ(m.r_o, 1.0);
  EXPECT_EQ(m.m, 2);
  EXPECT_EQ(m.n, 4);
  EXPECT_EQ(m.h, 12.0);
  EXPECT_EQ(m.r_a, 1.0);
  EXPECT_DOUBLE_EQ(m.r_b, std::sqrt(3.0));
  EXPECT_EQ(m.r_c, m.r_b);
  EXPECT_EQ(m.weight, WeightKind::cubic);
  EXPECT_EQ(m.specific_heat, 1.0);
  EXPECT_EQ(m.conductivity, 1.0);
  EXPECT_EQ(s.model.heat_scaling, HeatScaling::seed);
  EXPECT_EQ(s.model.dimension, 3);
  EXPECT_EQ(s.model.pair_damping, 0.0);

  ASSERT_EQ(s.bodies.size(), 1u);
  const Body& b = s.bodies.front();
  EXPECT_EQ(b.shape, BodyShape::block);
  EXPECT_EQ(b.lattice, LatticeKind::fcc);
  EXPECT_EQ(b.cells, (std::array<int, 3>{4, 4, 4}));
  EXPECT_EQ(b.mass, 1.0);
  EXPECT_EQ(b.psi, 0.0);
  EXPECT_EQ(b.seed, 1u);

  EXPECT_FALSE(s.box.has_value());
  EXPECT_EQ(s.environment.particle_radius, 0.5);
  EXPECT_EQ(s.environment.body.gravity, Vec3::Zero());
  EXPECT_TRUE(s.environment.objects.empty());
  EXPECT_EQ(s.integrator.dt, 0.005);
  EXPECT_EQ(s.integrator.scheme, Scheme::velocity_verlet);
  EXPECT_EQ(s.integrator.heat_substeps, 1);
  EXPECT_FALSE(s.auto_heat_substeps);
  EXPECT_TRUE(s.integrator.heat);
  EXPECT_TRUE(s.integrator.mechanics);
  EXPECT_EQ(s.steps, 1000);
  EXPECT_EQ(s.path, Path::parallel);
  EXPECT_EQ(s.neighbours.skin, 0.2);
  EXPECT_EQ(s.neighbours.reorder_every, 10);
  EXPECT_EQ(s.outputs.dir, "molten-out");
  EXPECT_EQ(s.outputs.thermo_every, 100);
  EXPECT_EQ(s.outputs.frames_every, 0);
  EXPECT_EQ(s.outputs.checkpoint_every, 0);
  EXPECT_TRUE(s.outputs.xyz && s.outputs.png);
  EXPECT_FALSE(s.outputs.vtk || s.outputs.lammps);
  EXPECT_TRUE(s.outputs.camera.automatic);
}

TEST(SceneReader, LengthDefaultsFollowRo) {
  const Scene s = read_scene_text("[[material]]\nr_o = 2.0\n[[body]]\n", "test.toml");
  EXPECT_EQ(s.model.material.r_a, 2.0);
  EXPECT_DOUBLE_EQ(s.model.material.r_b, 2.0 * std::sqrt(3.0));
  EXPECT_EQ(s.environment.particle_radius, 1.0);
}

TEST(SceneReader, TemperatureConvertsToPsi) {
  // psi = sigma m T (eq. 6.5): 2 * 1.5 * 3 = 9.
  const Scene s = read_scene_text(R"([[material]]
specific_heat = 2.0
[[body]]
mass = 1.5
temperature = 3.0
)",
                                  "test.toml");
  EXPECT_DOUBLE_EQ(s.bodies.front().psi, 9.0);
}

TEST(SceneReader, SheetOnlySceneIsTwoDimensional) {
  const Scene flat = read_scene_text("[[material]]\nh = 6.0\n[[body]]\nshape = \"sheet\"\n", "test.toml");
  EXPECT_EQ(flat.model.dimension, 2);
  EXPECT_EQ(flat.bodies.front().lattice, LatticeKind::hex_sheet);
  EXPECT_EQ(flat.bodies.front().cells, (std::array<int, 3>{4, 4, 1}));

  const Scene mixed = read_scene_text("[[body]]\nshape = \"sheet\"\n[[body]]\nshape = \"block\"\n", "test.toml");
  EXPECT_EQ(mixed.model.dimension, 3);
  EXPECT_EQ(mixed.bodies[1].seed, 2u);  // each body its own default jitter seed
}

TEST(SceneReader, DurationBecomesSteps) {
  const Scene s = read_scene_text("[[body]]\n[run]\ndt = 0.01\nduration = 2.5\n", "test.toml");
  EXPECT_EQ(s.steps, 250);
}

TEST(SceneReader, SchedulesPathsAndSubsteps) {
  const Scene s = read_scene_text(R"([[body]]
[[object]]
name = "iron"
shape = "sphere"
path = [[0.0, 0.0, 0.0, 0.0], [10.0, 10.0, 0.0, 0.0]]
[object.heat]
temperature = [[0.0, 0.0], [10.0, 5.0]]
[[object]]
point = [0.0, 0.0, -1.0]
[object.heat]
temperature = 2.0
[heat]
substeps = "auto"
[box]
lo = [-5.0, -5.0, -5.0]
hi = [15.0, 5.0, 5.0]
periodic = [false, true, true]
)",
                                  "test.toml");
  ASSERT_EQ(s.environment.objects.size(), 2u);
  const CollisionObject& iron = s.environment.objects[0];
  EXPECT_EQ(iron.shape, ObjectShape::sphere);
  EXPECT_DOUBLE_EQ(iron.path.position(5.0)[0], 5.0);
  ASSERT_TRUE(iron.heat.has_value());
  EXPECT_DOUBLE_EQ(iron.heat->temperature.at(4.0), 2.0);
  EXPECT_DOUBLE_EQ(iron.heat->temperature.at(20.0), 5.0);  // constant after the last point
  const CollisionObject& plane = s.environment.objects[1];
  EXPECT_EQ(plane.name, "object 1");
  EXPECT_DOUBLE_EQ(plane.heat->temperature.at(7.0), 2.0);
  EXPECT_EQ(plane.path.position(3.0)[2], -1.0);
  EXPECT_TRUE(s.auto_heat_substeps);
  ASSERT_TRUE(s.box.has_value());
  EXPECT_FALSE(s.box->periodic(0));
  EXPECT_TRUE(s.box->periodic(1) && s.box->periodic(2));
}

TEST(SceneReader, EveryReadySceneParses) {
  const std::vector<fs::path> files = ready_scenes();
  ASSERT_GE(files.size(), 4u) << scenes_dir();
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    Scene s;
    EXPECT_NO_THROW(s = read_scene_file(f.string()));
    EXPECT_EQ(s.name, f.stem().string());
    EXPECT_FALSE(s.bodies.empty());
  }
}

TEST(SceneReader, DocumentedExampleParses) {
  // The complete scene in docs/scene-format.md: the first toml block after its heading.
  std::ifstream in(scenes_dir().parent_path() / "docs" / "scene-format.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const std::size_t heading = text.find("## A minimal complete scene");
  ASSERT_NE(heading, std::string::npos);
  const std::string fence = "```toml\n";
  const std::size_t begin = text.find(fence, heading);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + fence.size());
  ASSERT_NE(end, std::string::npos);
  const Scene s = read_scene_text(text.substr(begin + fence.size(), end - begin - fence.size()), "scene-format.md");
  EXPECT_EQ(s.name, "drop");
  EXPECT_EQ(s.steps, 6000);
  ASSERT_EQ(s.environment.objects.size(), 1u);
  EXPECT_TRUE(s.environment.objects.front().heat.has_value());
}

TEST(SceneReader, BuiltInSceneIsScenesBeamMelt) {
  const Scene s = read_scene_text(builtin_beam_melt(), "<built-in beam_melt>");
  const Scene file = read_scene_file((molten::testing::scenes_dir() / "beam_melt.toml").string());
  EXPECT_EQ(s.name, "beam_melt");
  EXPECT_EQ(s.steps, file.steps);
  EXPECT_EQ(s.integrator.dt, file.integrator.dt);
  EXPECT_EQ(s.bodies.size(), file.bodies.size());
  EXPECT_EQ(s.environment.objects.size(), 2u);
}

TEST(SceneReader, ScaleDoublesCellsAndLengths) {
  Scene s = read_scene_text(R"([[body]]
origin = [1.0, -2.0, 3.0]
cells = [5, 4, 3]
[[body]]
shape = "sheet"
cells = [6, 6, 1]
[[body]]
shape = "sphere"
centre = [0.0, 0.0, 20.0]
radius = 2.0
[box]
lo = [-10.0, -10.0, -10.0]
hi = [30.0, 20.0, 40.0]
periodic = true
[[object]]
shape = "sphere"
centre = [1.0, 2.0, 3.0]
radius = 4.0
[[object]]
shape = "box"
size = [2.0, 4.0, 6.0]
velocity = [0.5, 0.0, 0.0]
[[source]]
centre = [1.0, 1.0, 1.0]
radius = 1.5
power = 2.0
[output.camera]
position = [0.0, -30.0, 10.0]
look_at = [1.0, 1.0, 1.0]
)",
                            "test.toml");
  scale_scene(s, 2);
  EXPECT_EQ(s.bodies[0].origin, Vec3(2.0, -4.0, 6.0));
  EXPECT_EQ(s.bodies[0].cells, (std::array<int, 3>{10, 8, 6}));
  EXPECT_EQ(s.bodies[1].cells, (std::array<int, 3>{12, 12, 1}));  // a sheet stays one layer
  EXPECT_EQ(s.bodies[2].centre, Vec3(0.0, 0.0, 40.0));
  EXPECT_EQ(s.bodies[2].radius, 4.0);
  EXPECT_EQ(s.box->lo(), Vec3(-20.0, -20.0, -20.0));
  EXPECT_EQ(s.box->hi(), Vec3(60.0, 40.0, 80.0));
  EXPECT_TRUE(s.box->periodic(0) && s.box->periodic(1) && s.box->periodic(2));
  EXPECT_EQ(s.environment.objects[0].radius, 8.0);
  EXPECT_EQ(s.environment.objects[0].path.position(0.0), Vec3(2.0, 4.0, 6.0));
  EXPECT_EQ(s.environment.objects[1].half_extent, Vec3(2.0, 4.0, 6.0));
  EXPECT_EQ(s.environment.objects[1].path.velocity(0.0), Vec3(1.0, 0.0, 0.0));  // keeps its timing
  const RegionSource& r = s.environment.heat.regions.front();
  EXPECT_EQ(r.centre, Vec3(2.0, 2.0, 2.0));
  EXPECT_EQ(r.radius, 3.0);
  EXPECT_EQ(r.power, 16.0);  // 8 times the volume, 8 times the particles
  EXPECT_EQ(s.outputs.camera.position, Vec3(0.0, -60.0, 20.0));
  EXPECT_EQ(s.outputs.camera.look_at, Vec3(2.0, 2.0, 2.0));

  EXPECT_THROW(scale_scene(s, 0), std::invalid_argument);
}

}  // namespace
}  // namespace molten::scene
