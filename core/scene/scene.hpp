#pragma once
// A validated scene: everything a run needs, in the engine's own types.
// docs/scene-format.md lists every key of the file form, with defaults and units.

#include <optional>
#include <string>
#include <vector>

#include "box.hpp"
#include "lattice.hpp"
#include "neighbour_list.hpp"
#include "simulation.hpp"
#include "kernels/pair_model.hpp"

namespace molten::scene {

// Named speed-accuracy trade-offs (presets.hpp).
enum class Preset { draft, balanced, accurate };

enum class BodyShape { block, sphere, sheet, data };

struct Body {
  std::string material;
  std::int32_t material_index = 0;  // into PairModel::material_at
  BodyShape shape = BodyShape::block;
  LatticeKind lattice = LatticeKind::fcc;  // block and sphere: fcc or hcp; a sheet is hexagonal
  Vec3 origin = Vec3::Zero();              // block and sheet: the lattice's lower corner
  std::array<int, 3> cells{4, 4, 4};       // block and sheet: unit cells
  Vec3 centre = Vec3::Zero();              // sphere
  double radius = 3.0;                     // sphere
  Vec3 velocity = Vec3::Zero();
  double mass = 1.0;
  double psi = 0.0;  // from `psi`, or sigma m times `temperature`
  std::optional<double> temperature;  // data bodies: psi = sigma m_i T per particle
  double jitter = 0.0;
  std::uint64_t seed = 1;
  std::string file;  // data: a LAMMPS data file (positions, velocities, masses), relative to the scene
};

struct Camera {
  bool automatic = true;  // no [output.camera] position: look at the particles from above
  Vec3 position = Vec3(0, -30, 20);
  Vec3 look_at = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  double fov_degrees = 40.0;
  int width = 960, height = 540;
  double t_min = 0.0, t_max = 0.0;  // colour range; t_max <= t_min: each frame's own range
};

struct Outputs {
  std::string dir = "molten-out";
  long thermo_every = 100;        // 0: no thermo table
  long frames_every = 0;          // 0: no frames
  bool xyz = true, vtk = false, png = true, lammps = false;
  long checkpoint_every = 0;      // 0: only the final checkpoint
  Camera camera;
};

struct Units {
  std::string length = "r_o", energy = "e_o", mass = "m", time = "tau";
};

struct Scene {
  std::string file;  // where it was read from ("<built-in>" for the default)
  std::string name;
  std::string description;
  Units units;
  std::vector<std::string> material_names;
  PairModel model;  // every material, in material_names order (docs/model.md: mixing rules)
  std::vector<Body> bodies;
  std::optional<Box> box;  // absent: an open box around the bodies
  IntegratorSettings integrator;
  bool auto_heat_substeps = false;
  NeighbourSettings neighbours;
  Environment environment;
  long steps = 1000;
  Path path = Path::parallel;
  // A named speed-accuracy trade-off (presets.hpp) not yet applied: it sets dt
  // from the stability estimate, which needs the particles built (resolved()).
  std::optional<Preset> preset;
  Outputs outputs;
};

}  // namespace molten::scene
