#pragma once
// A running system: the store, its box, the pair model, the neighbour list and
// the integrator, advanced step by step through the parallel or the reference path.
//
// One step (velocity Verlet; symplectic Euler kicks a whole dt and skips the last kick):
//   1. v += dt/2 (F/m + g - drag v), x += dt v       (kick_drift)
//   2. contacts with collision objects at t + dt     (resolve_contacts)
//   3. rebuild the neighbour list if needed          (parallel path)
//   4. psi += dt/S * dpsi/dt, S heat substeps        (eq. 6.6; substeps 2..S rerun a heat-only kernel);
//      the heat ledger books each source's share
//   5. F, dpsi/dt (pair sum, then sources), n_i at (x, psi, t) of step n+1
//   6. v += dt/2 (F/m + g - drag v)
//   7. stop with NonFiniteError if any x, v, F, psi or dpsi/dt is not finite (also checked
//      after the first evaluation, as step 0, so a bad initial state names its own particle)
// The stored F, dpsi/dt and n_i therefore always belong to the current (x, psi).
// Two checks catch a time step far past the stability estimate before it turns
// non-finite: after the drift (1.), UnstableError when it moved a particle more
// than kMaxDriftPerStep r_o (the step is abandoned there); and the first step
// refuses a heat substep dt/S above dt_heat_diverges, where every field grows.

#include <stdexcept>
#include <string>

#include "box.hpp"
#include "heat_sources.hpp"
#include "integrator.hpp"
#include "objects.hpp"
#include "neighbour_list.hpp"
#include "particle_store.hpp"
#include "stability.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/pair_model.hpp"

namespace molten {

enum class Path { parallel, reference };
const char* to_string(Path p);

struct IntegratorSettings {
  Scheme scheme = Scheme::velocity_verlet;
  double dt = 0.005;
  int heat_substeps = 1;
  bool mechanics = true;  // integrate x and v (off: particles stay put, only heat flows)
  bool heat = true;       // integrate psi (off: psi is frozen and no heat code runs)
  Precision precision = Precision::fp64;  // the parallel kernel's pair arithmetic; the reference is always double
};

// What surrounds the particles: body forces, collision objects, heat sources.
struct Environment {
  BodyForces body;
  std::vector<CollisionObject> objects;
  HeatSources heat;
  double particle_radius = 0.5;  // contact radius against objects (r_o / 2)
};

struct Energies {
  double kinetic = 0.0;    // E_K = sum 1/2 m v^2
  double potential = 0.0;  // E_P, each pair once
  double thermal = 0.0;    // sum psi
  [[nodiscard]] double mechanical() const { return kinetic + potential; }
};

// Everything that changes during a run, beyond what the scene defines: what a
// checkpoint holds. Restoring it continues bitwise like the uninterrupted run.
struct RunState {
  ParticleStore store;  // includes F, d psi/dt and n_i of the current state
  long step = 0;
  double time = 0.0;
  long list_builds = 0;
  std::vector<double> built_x, built_y, built_z;  // positions at the last list build
  std::vector<double> ledger;                     // HeatLedger::energy()
  std::vector<double> source_power;               // ledger entries' power at the current state
};

// A start with two particles closer than this (in r_o) is refused: the m-n
// repulsion is singular at r = 0 and about 1e4 e_o at 0.1 r_o (m = 2, n = 4).
inline constexpr double kMinStartSeparation = 0.1;

class NonFiniteError : public std::runtime_error {
 public:
  NonFiniteError(long step, const NonFinite& what);
  long step;
  NonFinite where;

 protected:
  NonFiniteError(const std::string& message, long step, const NonFinite& what);
};

// One step may move a particle at most this many r_o (the smallest material's).
// A longer step jumps across the repulsive wall (from r_o to r_o / 2 the m = 2,
// n = 4 pair rises from -e to 8 e) and past the contact radius r_o / 2, so no
// collision is resolved. Legitimate runs stay far below it (docs/tradeoff.md).
inline constexpr double kMaxDriftPerStep = 0.5;

// A blow-up caught while still finite: `where` names the particle, with
// quantity "displacement" and its value in r_o. A NonFiniteError, so it is
// handled as one (exit code 4, nothing written after it).
class UnstableError : public NonFiniteError {
 public:
  UnstableError(long step, const NonFinite& what, double dt, double dt_estimate);
};

// A particle reached psi >= h e_o under the `error` validity policy.
class ValidityError : public std::runtime_error {
 public:
  ValidityError(long step, ParticleId id, double psi, double limit);
  long step;
  ParticleId id;
};

class Simulation {
 public:
  Simulation(ParticleStore store, Box box, PairModel model, IntegratorSettings integrator = {},
             NeighbourSettings neighbours = {}, Path path = Path::parallel, Environment environment = {});

  // Continues a run from a saved state, with the scene's model and settings.
  static Simulation resume(RunState state, Box box, PairModel model, IntegratorSettings integrator,
                           NeighbourSettings neighbours, Path path, Environment environment);
  [[nodiscard]] RunState state() const;

  void step();
  void run(long steps);

  // Energies of the current state. Measuring never perturbs the run: the
  // columns the energy pass overwrites are restored afterwards.
  Energies energies();
  [[nodiscard]] StabilityEstimate stability() const;

  [[nodiscard]] const ParticleStore& store() const { return store_; }
  [[nodiscard]] const Box& box() const { return box_; }
  [[nodiscard]] const PairModel& model() const { return kernel_.model(); }
  [[nodiscard]] const IntegratorSettings& integrator() const { return integrator_; }
  [[nodiscard]] const NeighbourList& neighbours() const { return list_; }
  [[nodiscard]] const Environment& environment() const { return environment_; }
  [[nodiscard]] const HeatLedger& ledger() const { return ledger_; }
  [[nodiscard]] KernelFeatures features() const { return features_; }
  // The kernel the parallel path runs at this state, its capacity as the
  // store says (ParallelPairKernel::choose; fills theta, as every heat
  // evaluation does).
  [[nodiscard]] KernelFeatures parallel_kernel() { return kernel_.choose(features_, store_).features; }
  [[nodiscard]] Path path() const { return path_; }
  [[nodiscard]] long step_count() const { return step_; }
  [[nodiscard]] double time() const { return time_; }

 private:
  struct Resuming {};
  Simulation(Resuming, ParticleStore store, Box box, PairModel model, IntegratorSettings integrator,
             NeighbourSettings neighbours, Path path, Environment environment);
  void evaluate(KernelFeatures features);  // runs the path's kernel at the current state
  void check_finite() const;
  void check_separations() const;  // no pair of the initial state closer than kMinStartSeparation r_o
  void check_initial_validity() const;  // the `error` policy's psi < h e_o, at step 0
  [[nodiscard]] bool checks_validity() const;  // whether that policy applies to this run
  [[noreturn]] void throw_invalid(long step, std::size_t i) const;  // particle i broke it
  void check_drift(double largest_v2) const;  // a drift by dt |v| within kMaxDriftPerStep r_o
  void check_heat_step() const;               // dt / S below dt_heat_diverges

  ParticleStore store_;
  Box box_;
  ParallelPairKernel kernel_;
  IntegratorSettings integrator_;
  NeighbourList list_;
  Path path_;
  Environment environment_;
  HeatLedger ledger_;
  std::vector<double> source_power_;  // ledger entries' power at the current state
  std::vector<double> validity_limits_;  // per material: the psi the `error` policy allows below
  KernelFeatures features_;       // the step's kernel
  KernelFeatures heat_features_;  // heat-only kernel for substeps 2..S
  long step_ = 0;
  double time_ = 0.0;
  double last_potential_ = 0.0;
  bool heat_step_checked_ = false;  // check_heat_step runs on this object's first step
};

}  // namespace molten
