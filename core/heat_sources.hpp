#pragma once
// Heat that enters or leaves the particles from outside the pair sum of eq. 6.7:
// objects in contact, region sources, and dissipation to the environment
// (-beta_h theta_i, the seed's text after eq. 6.8), with a ledger of each.

#include <limits>
#include <string>
#include <vector>

#include "box.hpp"
#include "objects.hpp"
#include "particle_store.hpp"

namespace molten {

// A region of space adding heat at a given total power, shared equally by the
// particles inside it, between start and end.
struct RegionSource {
  std::string name;
  ObjectShape shape = ObjectShape::sphere;  // sphere or box
  Vec3 centre = Vec3::Zero();
  double radius = 1.0;
  Vec3 half_extent = Vec3::Ones();
  double power = 1.0;  // energy per time into the region; negative removes heat
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();

  [[nodiscard]] bool contains(const Vec3& x) const;
  [[nodiscard]] bool active(double t) const { return t >= start && t < end; }
};

struct HeatSources {
  std::vector<RegionSource> regions;
  double dissipation = 0.0;  // beta_h
};

// The ledger's entries, in order: the pair sum's own imbalance (zero to
// round-off under the symmetric scaling), dissipation, then one per heated
// object and one per region. Entry values are cumulative energies: positive
// entered the particles, negative left them. sum psi(t) - sum psi(0) equals
// their total to round-off.
class HeatLedger {
 public:
  HeatLedger() = default;
  HeatLedger(const std::vector<CollisionObject>& objects, const HeatSources& sources);

  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  [[nodiscard]] const std::vector<double>& energy() const { return energy_; }
  [[nodiscard]] std::vector<double>& energy() { return energy_; }
  [[nodiscard]] std::size_t size() const { return names_.size(); }
  [[nodiscard]] double total() const;
  [[nodiscard]] double entered() const;  // sum of positive entries
  [[nodiscard]] double left() const;     // minus the sum of negative entries
  // energy += dt * power, entry by entry.
  void book(const std::vector<double>& power, double dt);

 private:
  std::vector<std::string> names_;
  std::vector<double> energy_;
};

// Adds every source's d psi / dt to heat_rate (which holds the pair sum) and
// returns the power of each ledger entry. Reads theta, which the heat kernel
// has just filled. Elementwise, with block sums: thread-count independent.
std::vector<double> apply_heat_sources(ParticleStore& store, const std::vector<CollisionObject>& objects,
                                       const HeatSources& sources, double t, double particle_radius);

}  // namespace molten
